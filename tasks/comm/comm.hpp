#pragma once
// The MPI ranks that share one run, as the solver sees them: who this rank is, and the few
// collective operations the distributed step needs (comm.cpp; the only file of the project that
// includes mpi.h). A default Comm is this process alone, and every operation is then a copy or a
// no-op, so the solver has one code path. Built without MPI (SPHTASK_MPI off), only that exists.
//
// Byte buffers keep the calls free of MPI datatypes: the solver packs its particle columns and
// block slots, which are the same on every rank of one build.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <optional>
#include <utility>
#include <vector>

namespace sphtask::tasks {

// An allocator whose resize() leaves new bytes uninitialised: every buffer is written before it is
// read, and zeroing the halo exchanges' buffers was a tenth of a step at 4 ranks.
template <class T> struct UninitialisedAllocator : std::allocator<T> {
  template <class U> struct rebind {
    using other = UninitialisedAllocator<U>;
  };
  UninitialisedAllocator() = default;
  template <class U> UninitialisedAllocator(const UninitialisedAllocator<U>&) noexcept {}
  template <class U> void construct(U* p) noexcept { ::new (static_cast<void*>(p)) U; }
  template <class U, class... A> void construct(U* p, A&&... a) { ::new (static_cast<void*>(p)) U(std::forward<A>(a)...); }
};
using Bytes = std::vector<std::byte, UninitialisedAllocator<std::byte>>;

// What this rank sent, for the per-rank figures (messages of the halo exchanges and gathers).
struct CommCounters {
  std::uint64_t bytes = 0, messages = 0;
  double wait_seconds = 0;  // inside the calls: sending, receiving and waiting for other ranks
};

class Comm {
 public:
  Comm() = default;  // this process alone
  // The communicator with this Fortran handle (MPI_Comm_c2f); throws std::invalid_argument in a
  // build without MPI, or when MPI is not initialised.
  static Comm from_fortran(int handle);
  static bool built_with_mpi();
  // MPI_Init_thread (MPI_THREAD_SERIALIZED: one thread at a time calls MPI, a host thread or the
  // one graph node that exchanges) if an MPI launcher started this process; whether it did.
  // Throws std::runtime_error if MPI offers less.
  static bool initialise_if_launched();
  static void finalise();
  static Comm world();  // MPI_COMM_WORLD once initialised, else this process alone

  int handle() const { return handle_; }  // the Fortran handle; -1 alone
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool alone() const { return size_ == 1; }

  // Every rank's buffer, in rank order, on every rank (MPI_Allgatherv).
  std::vector<Bytes> allgather(const Bytes& mine) const;
  // Point to point: send[q] goes to rank q, and recv[q], sized by the caller to what q sends,
  // is filled from it; empty buffers are not sent (MPI_Isend / MPI_Irecv, then MPI_Waitall).
  void exchange(const std::vector<Bytes>& send, std::vector<Bytes>& recv) const;
  // The same where the receiver does not know the sizes: send[q] goes to every rank q with to[q]
  // (empty or not), and a message is received from every rank q with from[q], sized as it comes
  // (MPI_Probe).
  void exchange_unsized(const std::vector<Bytes>& send, std::vector<Bytes>& recv, const std::vector<std::uint8_t>& to,
                        const std::vector<std::uint8_t>& from) const;
  // Rank root's buffer on every rank.
  void broadcast(Bytes& data, int root) const;
  // Whether any rank says true (the step's stop and checkpoint decisions).
  bool any(bool mine) const;
  // Each entry's least value over the ranks (exact: a comparison, whatever the order).
  std::vector<double> minimum(std::vector<double> mine) const;
  // Each entry's sum over the ranks (integers: exact).
  std::vector<std::int64_t> sum(std::vector<std::int64_t> mine) const;
  // Of values held across the ranks (this rank's are those at places first, first + 1, ... of
  // the whole), a value held twice: of all such pairs of places, the one whose later place comes
  // first, as one rank sorting the whole would find it. Every rank gets the same answer.
  struct Repeat {
    std::int64_t value;
    std::uint64_t first, second;
  };
  std::optional<Repeat> first_repeat(const std::vector<std::int64_t>& values, std::uint64_t first) const;
  // Ends every rank of the run with this exit code (MPI_Abort).
  [[noreturn]] void abort(int code) const;
  // Called by a rank that fails: whether every rank of MPI_COMM_WORLD called it within `seconds`
  // (a failure all ranks see alike, such as a bad input file, which rank 0 alone then reports),
  // on a communicator of its own, so that it cannot meet another rank's pending collective.
  static bool all_fail_together(double seconds);

  const CommCounters& counters() const { return *counters_; }

 private:
  int handle_ = -1;
  int rank_ = 0, size_ = 1;
  std::shared_ptr<CommCounters> counters_ = std::make_shared<CommCounters>();  // shared by copies
};

}  // namespace sphtask::tasks
