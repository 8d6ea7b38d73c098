// The public Communicator and MpiSession over tasks::Comm (tasks/comm/comm.hpp), where MPI lives.
#include <sphtask/engine.hpp>

#include <stdexcept>

#include "communicator.hpp"

namespace sphtask {

Communicator Communicator::from_fortran(int handle) {
  tasks::Comm c;
  try {
    c = tasks::Comm::from_fortran(handle);
  } catch (const std::invalid_argument& e) {
    throw input_error(e.what());
  }
  Communicator out;
  out.handle_ = handle;
  out.rank_ = c.rank();
  out.size_ = c.size();
  return out;
}

bool Communicator::mpi_available() { return tasks::Comm::built_with_mpi(); }

MpiSession::MpiSession() : initialised_(tasks::Comm::initialise_if_launched()) {}
MpiSession::~MpiSession() {
  if (initialised_) tasks::Comm::finalise();
}

Communicator MpiSession::world() const {
  const tasks::Comm w = tasks::Comm::world();
  return w.handle() < 0 ? Communicator{} : Communicator::from_fortran(w.handle());
}

void MpiSession::abort(int code) const { tasks::Comm::world().abort(code); }
bool MpiSession::all_fail_together(double seconds) const { return tasks::Comm::all_fail_together(seconds); }

namespace detail {
tasks::Comm comm_of(const Communicator& c) {
  return c.fortran_handle() < 0 ? tasks::Comm{} : tasks::Comm::from_fortran(c.fortran_handle());
}
}  // namespace detail

}  // namespace sphtask
