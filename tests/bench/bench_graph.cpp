// Flow-graph overhead: build time and fire time per node of the step graph of a box of about
// n particles, with empty node bodies, so only the scheduling is measured; then the same graph
// with one block declared heavy enough that its nodes get priorities (the cost of oneTBB's
// priority queue, which the graph therefore uses only where the critical path is long).
//   bench_graph [particles (default 250000)] [block particles (default 256)] [fires (default 50)]
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>
#include <vector>

#include "tasks/cells/cell_grid.hpp"
#include "tasks/graph/task_graph.hpp"

using namespace sphtask::tasks;

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 250000;
  const int block = argc > 2 ? std::atoi(argv[2]) : 256;
  const int fires = argc > 3 ? std::atoi(argv[3]) : 50;
  // Cells as the solver makes them for ~48 neighbours: 1.25 kernel supports of a uniform box.
  const double spacing = std::cbrt(1.0 / static_cast<double>(n));
  const CellGrid<3> grid(std::array<double, 3>{1, 1, 1}, 1.25 * 1.825742 * 1.2348 * spacing, n, block);
  // The step's phases (solver/solver.hpp) with empty bodies.
  GraphDeclaration decl;
  decl.num_blocks = grid.num_blocks();
  for (const auto& t : grid.pair_tasks()) decl.pair_task_blocks.push_back(t.touched);
  auto noop = [](int) {};
  using enum PhaseShape;
  for (const auto& [kind, shape] : {std::pair{"kick1", per_block}, {"drift", per_block}, {"density", pairs},
                                    {"ghost", per_block}, {"force", pairs}, {"kick2", per_block},
                                    {"timestep", per_block}, {"collect", single}})
    decl.phases.push_back({kind, shape, noop, {}});

  tbb::global_control allow(tbb::global_control::max_allowed_parallelism, 16);
  std::printf("particles %zu, cells %d, blocks %d, pair tasks %zu\n", n, grid.num_cells(), grid.num_blocks(),
              grid.pair_tasks().size());
  for (bool heavy : {false, true}) {
    if (heavy) {
      decl.block_weights.assign(static_cast<std::size_t>(decl.num_blocks), 1.0);
      decl.block_weights[0] = 1e9;
    }
    for (int threads : {1, 2, 4}) {
      tbb::task_arena arena(threads);
      arena.execute([&] {
        const auto t0 = std::chrono::steady_clock::now();
        TaskGraph g(decl);
        const double build = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::vector<double> times;
        for (int k = 0; k < fires; ++k) {
          const auto f0 = std::chrono::steady_clock::now();
          g.fire(false);
          times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - f0).count());
        }
        std::sort(times.begin(), times.end());
        const double median = times[times.size() / 2];
        const double nodes = static_cast<double>(g.nodes().size());
        std::printf("threads %d%s: %zu nodes, %zu edges; build %.2f ms (%.3f us/node); fire median %.3f ms "
                    "(%.3f us/node, %.3f core-us/node)\n",
                    threads, g.prioritised() ? ", priorities" : "", g.nodes().size(), g.edges(), 1e3 * build,
                    1e6 * build / nodes, 1e3 * median, 1e6 * median / nodes, 1e6 * median * threads / nodes);
      });
    }
  }
}
