// The exchange the halo refresh uses (tasks/comm/comm.hpp), between two ranks sending to each
// other at once: time per exchange against message size, for the scaling model's latency and
// bandwidth (tools/scaling_model). Run under mpirun -np 2; alone it says so and exits.
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <vector>

#include "tasks/comm/comm.hpp"

using namespace sphtask::tasks;

int main() {
  if (!Comm::initialise_if_launched()) {
    std::puts("bench_comm: run it under mpirun -np 2");
    return 0;
  }
  {
    const Comm comm = Comm::world();
    if (comm.size() != 2) {
      if (comm.rank() == 0) std::puts("bench_comm: needs exactly 2 ranks");
    } else {
      const int other = 1 - comm.rank();
      if (comm.rank() == 0) fmt::print("{:>12} {:>12} {:>14}\n", "bytes", "us/exchange", "MB/s each way");
      for (std::size_t bytes = 8; bytes <= (std::size_t{1} << 24); bytes *= 8) {
        std::vector<Bytes> send(2), recv(2);
        send[other].assign(bytes, std::byte{1});
        recv[other].resize(bytes);
        const int reps = bytes < (1 << 16) ? 2000 : bytes < (1 << 20) ? 200 : 20;
        for (int k = 0; k < 10; ++k) comm.exchange(send, recv);  // warm up
        const auto t0 = std::chrono::steady_clock::now();
        for (int k = 0; k < reps; ++k) comm.exchange(send, recv);
        const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / reps;
        if (comm.rank() == 0) fmt::print("{:>12} {:>12.2f} {:>14.1f}\n", bytes, us, static_cast<double>(bytes) / us);
      }
    }
  }
  Comm::finalise();
  return 0;
}
