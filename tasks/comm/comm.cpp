// The ranks of a run over MPI (comm.hpp). Without SPHTASK_MPI only the lone process exists.
#include "tasks/comm/comm.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <thread>

#if SPHTASK_MPI
#include <mpi.h>
#endif

namespace sphtask::tasks {

namespace {
// Adds the wall time of one call to the counters.
struct Timed {
  CommCounters& c;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  ~Timed() { c.wait_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }
};
}  // namespace

#if SPHTASK_MPI
namespace {
MPI_Comm comm_of(int handle) { return MPI_Comm_f2c(handle); }
// MPI counts are ints: a buffer beyond 2 GiB would need another datatype; refuse it clearly.
int count_of(std::size_t n) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::length_error("an MPI message of more than 2 GiB (use more ranks)");
  return static_cast<int>(n);
}
}  // namespace

bool Comm::built_with_mpi() { return true; }

namespace {
MPI_Comm failure_comm = MPI_COMM_NULL;  // a duplicate of MPI_COMM_WORLD for all_fail_together()
}  // namespace

bool Comm::initialise_if_launched() {
  // OpenMPI's mpirun, MPICH's hydra and PMIx launchers (srun) each set one of these.
  bool launched = false;
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) launched = launched || std::getenv(v);
  if (!launched) return false;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
  if (provided < MPI_THREAD_SERIALIZED) {
    MPI_Finalize();
    throw std::runtime_error("the MPI library does not allow calls from more than one thread (MPI_THREAD_SERIALIZED)");
  }
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_ARE_FATAL);
  MPI_Comm_dup(MPI_COMM_WORLD, &failure_comm);
  return true;
}

bool Comm::all_fail_together(double seconds) {
  if (failure_comm == MPI_COMM_NULL) return true;
  MPI_Request request;
  MPI_Ibarrier(failure_comm, &request);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return true;
    if (std::chrono::steady_clock::now() > until) return false;  // (the caller aborts: no cleanup)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void Comm::finalise() {
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  if (initialised && !finalised) MPI_Finalize();
}

Comm Comm::world() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  return initialised ? from_fortran(static_cast<int>(MPI_Comm_c2f(MPI_COMM_WORLD))) : Comm{};
}

Comm Comm::from_fortran(int handle) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) throw std::invalid_argument("MPI is not initialised (sphtask::MpiSession)");
  Comm c;
  c.handle_ = handle;
  MPI_Comm_rank(comm_of(handle), &c.rank_);
  MPI_Comm_size(comm_of(handle), &c.size_);
  return c;
}

std::vector<Bytes> Comm::allgather(const Bytes& mine) const {
  if (alone()) return {mine};
  const Timed timed{*counters_};
  const MPI_Comm comm = comm_of(handle_);
  std::vector<int> counts(size_), displs(size_);
  const int n = count_of(mine.size());
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  std::size_t total = 0;
  for (int q = 0; q < size_; ++q) {
    displs[q] = count_of(total);
    total += static_cast<std::size_t>(counts[q]);
  }
  Bytes all(total);
  MPI_Allgatherv(mine.data(), n, MPI_BYTE, all.data(), counts.data(), displs.data(), MPI_BYTE, comm);
  counters_->bytes += mine.size() * static_cast<std::size_t>(size_ - 1);
  counters_->messages += static_cast<std::uint64_t>(size_ - 1);
  std::vector<Bytes> out(size_);
  for (int q = 0; q < size_; ++q) out[q].assign(all.begin() + displs[q], all.begin() + displs[q] + counts[q]);
  return out;
}

void Comm::exchange(const std::vector<Bytes>& send, std::vector<Bytes>& recv) const {
  if (alone()) {
    recv[0] = send[0];
    return;
  }
  const Timed timed{*counters_};
  const MPI_Comm comm = comm_of(handle_);
  std::vector<MPI_Request> requests;
  for (int q = 0; q < size_; ++q)
    if (q != rank_ && !recv[q].empty()) {
      requests.emplace_back();
      MPI_Irecv(recv[q].data(), count_of(recv[q].size()), MPI_BYTE, q, 0, comm, &requests.back());
    }
  for (int q = 0; q < size_; ++q)
    if (q != rank_ && !send[q].empty()) {
      requests.emplace_back();
      MPI_Isend(send[q].data(), count_of(send[q].size()), MPI_BYTE, q, 0, comm, &requests.back());
      counters_->bytes += send[q].size();
      ++counters_->messages;
    }
  MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
  if (!send[rank_].empty()) recv[rank_] = send[rank_];
}

void Comm::exchange_unsized(const std::vector<Bytes>& send, std::vector<Bytes>& recv,
                            const std::vector<std::uint8_t>& to, const std::vector<std::uint8_t>& from) const {
  if (alone()) return;
  const Timed timed{*counters_};
  const MPI_Comm comm = comm_of(handle_);
  std::vector<MPI_Request> requests;
  for (int q = 0; q < size_; ++q)
    if (q != rank_ && to[q]) {
      requests.emplace_back();
      MPI_Isend(send[q].data(), count_of(send[q].size()), MPI_BYTE, q, 1, comm, &requests.back());
      counters_->bytes += send[q].size();
      ++counters_->messages;
    }
  for (int q = 0; q < size_; ++q)
    if (q != rank_ && from[q]) {
      MPI_Status status;
      MPI_Probe(q, 1, comm, &status);
      int n = 0;
      MPI_Get_count(&status, MPI_BYTE, &n);
      recv[q].resize(static_cast<std::size_t>(n));
      MPI_Recv(recv[q].data(), n, MPI_BYTE, q, 1, comm, MPI_STATUS_IGNORE);
    }
  MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
}

void Comm::broadcast(Bytes& data, int root) const {
  if (alone()) return;
  const Timed timed{*counters_};
  const MPI_Comm comm = comm_of(handle_);
  std::uint64_t n = data.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, root, comm);
  data.resize(n);
  MPI_Bcast(data.data(), count_of(n), MPI_BYTE, root, comm);
  if (rank_ == root) {
    counters_->bytes += n * static_cast<std::size_t>(size_ - 1);
    counters_->messages += static_cast<std::uint64_t>(size_ - 1);
  }
}

bool Comm::any(bool mine) const {
  if (alone()) return mine;
  const Timed timed{*counters_};
  int in = mine, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, comm_of(handle_));
  return out != 0;
}

void Comm::abort(int code) const {
  if (alone()) std::exit(code);
  MPI_Abort(comm_of(handle_), code);
  std::exit(code);  // (MPI_Abort does not return)
}

#else

bool Comm::built_with_mpi() { return false; }
bool Comm::initialise_if_launched() { return false; }
bool Comm::all_fail_together(double) { return true; }
void Comm::finalise() {}
Comm Comm::world() { return {}; }

Comm Comm::from_fortran(int) {
  throw std::invalid_argument("this sphtask was built without MPI (SPHTASK_MPI=OFF)");
}
std::vector<Bytes> Comm::allgather(const Bytes& mine) const { return {mine}; }
void Comm::exchange(const std::vector<Bytes>& send, std::vector<Bytes>& recv) const { recv[0] = send[0]; }
void Comm::exchange_unsized(const std::vector<Bytes>&, std::vector<Bytes>&, const std::vector<std::uint8_t>&,
                            const std::vector<std::uint8_t>&) const {}
void Comm::broadcast(Bytes&, int) const {}
bool Comm::any(bool mine) const { return mine; }
void Comm::abort(int code) const { std::exit(code); }

#endif

// Over allgather, so both builds share them (a few values, a few times a run).
std::vector<double> Comm::minimum(std::vector<double> mine) const {
  if (alone()) return mine;
  Bytes bytes(mine.size() * sizeof(double));
  std::memcpy(bytes.data(), mine.data(), bytes.size());
  for (const Bytes& theirs : allgather(bytes))
    for (std::size_t k = 0; k < mine.size(); ++k) {
      double v;
      std::memcpy(&v, theirs.data() + k * sizeof(double), sizeof(double));
      mine[k] = std::min(mine[k], v);
    }
  return mine;
}

std::vector<std::int64_t> Comm::sum(std::vector<std::int64_t> mine) const {
  if (alone()) return mine;
  Bytes bytes(mine.size() * sizeof(std::int64_t));
  std::memcpy(bytes.data(), mine.data(), bytes.size());
  std::vector<std::int64_t> out(mine.size(), 0);
  for (const Bytes& theirs : allgather(bytes))
    for (std::size_t k = 0; k < mine.size(); ++k) {
      std::int64_t v;
      std::memcpy(&v, theirs.data() + k * sizeof(std::int64_t), sizeof(std::int64_t));
      out[k] += v;
    }
  return out;
}

// Each value goes to the rank of its remainder, which sorts what it gets; the ranks' best pairs
// are then compared (O(N / ranks) a rank).
std::optional<Comm::Repeat> Comm::first_repeat(const std::vector<std::int64_t>& values, std::uint64_t first) const {
  const int R = size_;
  auto bucket = [R](std::int64_t v) { return static_cast<int>(((v % R) + R) % R); };
  std::vector<std::vector<std::int64_t>> out(R);  // value, place pairs
  for (std::size_t k = 0; k < values.size(); ++k) {
    std::vector<std::int64_t>& o = out[bucket(values[k])];
    o.push_back(values[k]);
    o.push_back(static_cast<std::int64_t>(first + k));
  }
  std::vector<std::int64_t> counts(static_cast<std::size_t>(R) * R, 0);
  for (int q = 0; q < R; ++q) counts[static_cast<std::size_t>(rank_) * R + q] = static_cast<std::int64_t>(out[q].size());
  counts = sum(std::move(counts));
  std::vector<Bytes> send(R), recv(R);
  for (int q = 0; q < R; ++q) {
    send[q].resize(out[q].size() * sizeof(std::int64_t));
    std::memcpy(send[q].data(), out[q].data(), send[q].size());
    recv[q].resize(static_cast<std::size_t>(counts[static_cast<std::size_t>(q) * R + rank_]) * sizeof(std::int64_t));
  }
  exchange(send, recv);
  std::vector<std::pair<std::int64_t, std::int64_t>> pairs;
  for (const Bytes& b : recv)
    for (std::size_t at = 0; at < b.size(); at += 2 * sizeof(std::int64_t)) {
      std::int64_t v[2];
      std::memcpy(v, b.data() + at, sizeof(v));
      pairs.emplace_back(v[0], v[1]);
    }
  std::sort(pairs.begin(), pairs.end());
  constexpr std::int64_t none = std::numeric_limits<std::int64_t>::max();
  std::int64_t best[3] = {none, 0, 0};  // second place, first place, value
  for (std::size_t k = 1; k < pairs.size(); ++k)
    if (pairs[k].first == pairs[k - 1].first && pairs[k].second < best[0]) {
      best[0] = pairs[k].second;
      best[1] = pairs[k - 1].second;
      best[2] = pairs[k].first;
    }
  Bytes mine(sizeof(best));
  std::memcpy(mine.data(), best, sizeof(best));
  std::optional<Repeat> found;
  std::int64_t second = none;
  for (const Bytes& theirs : allgather(mine)) {
    std::int64_t b[3];
    std::memcpy(b, theirs.data(), sizeof(b));
    if (b[0] < second) {
      second = b[0];
      found = Repeat{b[2], static_cast<std::uint64_t>(b[1]), static_cast<std::uint64_t>(b[0])};
    }
  }
  return found;
}

}  // namespace sphtask::tasks
