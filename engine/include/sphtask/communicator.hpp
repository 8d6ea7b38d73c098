#pragma once
// Running one simulation on several MPI processes (ranks), without mpi.h in this header: the
// communicator, the MPI session of a program that mpirun may start, and what a rank sent.
#include <cstdint>

#include <sphtask/export.hpp>

namespace sphtask {

// The MPI processes (ranks) that run one simulation together, without mpi.h: the communicator
// as its Fortran handle, MPI_Comm_c2f(comm), which every MPI library makes an int. The default
// is this process alone. Results do not depend on the number of ranks (the same bits).
class SPHTASK_API Communicator {
 public:
  Communicator() = default;
  // Throws input_error if this sphtask was built without MPI or MPI is not initialised.
  static Communicator from_fortran(int handle);
  static bool mpi_available();  // whether this sphtask was built with MPI
  int rank() const { return rank_; }
  int size() const { return size_; }
  int fortran_handle() const { return handle_; }

 private:
  int handle_ = -1, rank_ = 0, size_ = 1;
};

// MPI for a program that may be started by mpirun: initialises MPI (MPI_THREAD_SERIALIZED) if
// this process was (OpenMPI's, MPICH's or a PMI launcher's environment says so), and finalises it.
// Create one at the start of main, before any Engine.
class SPHTASK_API MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  // MPI_COMM_WORLD if MPI was initialised here, else this process alone.
  Communicator world() const;
  // Ends every rank with this exit code (MPI_Abort); alone: exits.
  [[noreturn]] void abort(int code) const;
  // For a rank that fails: whether every rank fails within `seconds` (then all see the same
  // failure, and rank 0 alone need report it); else this rank's failure is its own.
  bool all_fail_together(double seconds) const;

 private:
  bool initialised_ = false;
};

// What this rank sent to others and how long it spent in communication calls.
struct CommunicationStats {
  int rank = 0, ranks = 1;
  std::uint64_t bytes = 0, messages = 0;
  double seconds = 0;
  int repartitions = 0;     // partitions of a grid after its first (DomainDecomposition:trigger)
  bool metis = false;       // partitioned by METIS (else contiguous runs of blocks)
};

}  // namespace sphtask
