// Work and wall time per step against the fraction of particles updated, for individual or
// global time steps: what individual time bins save, and whether a step with few active particles
// costs in proportion to them.
//   bench_steps IC.hdf5 T_END [threads (2)] [global|individual] [final snapshot path]
#include <sphtask/engine.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_steps IC.hdf5 T_END [threads] [global|individual] [snapshot]\n");
    return 2;
  }
  const double t_end = std::atof(argv[2]);
  sphtask::Config c;
  c.scheduler.threads = argc > 3 ? std::atoi(argv[3]) : 2;
  c.time_integration.global_time_step = argc > 4 && std::string(argv[4]) == "global";
  sphtask::ThreadAllowance allow(c.scheduler.threads);
  try {
    sphtask::Engine e = sphtask::Engine::from_file(argv[1], c);
    const double n = static_cast<double>(e.size());
    // wall seconds of the steps, by the decade of the updated fraction (0: <1%, 1: 1-10%, 2: >10%)
    std::map<int, std::vector<double>> by_fraction;
    double wall = 0, updates = 0;
    std::int64_t steps = 0;
    e.run_until(t_end, [&](const sphtask::StepInfo& s) {
      const double f = s.updates / n;
      by_fraction[f < 0.01 ? 0 : f < 0.1 ? 1 : f < 0.999 ? 2 : 3].push_back(s.wall_seconds);
      wall += s.wall_seconds;
      updates += static_cast<double>(s.updates);
      ++steps;
    });
    std::printf("%s: N = %.0f, %s time steps, %d threads, t = %g\n", argv[1], n,
                c.time_integration.global_time_step ? "global" : "individual", c.scheduler.threads, e.time());
    std::printf("steps %lld, particle updates %.4g = %.3f of N x steps, wall in steps %.3f s, %.3e updates/s\n",
                static_cast<long long>(steps), updates, updates / (n * static_cast<double>(steps)), wall,
                updates / wall);
    if (argc > 5) e.write_snapshot(argv[5]);
    const char* names[] = {"< 1% updated", "1-10% updated", "10-99.9% updated", "all updated"};
    for (auto& [k, w] : by_fraction) {
      std::sort(w.begin(), w.end());
      std::printf("  %-18s %6zu steps, median wall %.3f ms\n", names[k], w.size(), 1e3 * w[w.size() / 2]);
    }
  } catch (const sphtask::error& err) {
    std::fprintf(stderr, "bench_steps: %s\n", err.what());
    return 1;
  }
}
