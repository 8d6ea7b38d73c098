// A deep self task's rounds (loops/pair_task_loop.hpp): the tournament meets every pair of children
// once with no child twice in a round, and the rounds shared over four threads give the sums of
// the rounds run in turn, bit for bit. (Under TSan, .ci/run: the pieces of one round write
// disjoint particles.)
#include <doctest/doctest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <set>

#include "../support/random_particles.hpp"
#include "tasks/cells/cell_grid.hpp"
#include "tasks/graph/parallel_loop.hpp"
#include "tasks/loops/density_interaction.hpp"
#include "tasks/loops/pair_task_loop.hpp"
#include "tasks/schemes/gadget2/scheme.hpp"

using namespace sphtask;
using test::Store;

TEST_CASE("the tournament meets every two children once, and no child twice in a round") {
  for (int n = 1; n <= 8; ++n) {
    CAPTURE(n);
    std::set<std::array<int, 2>> met;
    for (int r = 0; r < tasks::tournament_rounds(n); ++r) {
      std::array<std::array<int, 2>, 4> games;
      const int count = tasks::tournament_round(n, r, games);
      std::set<int> playing;
      for (int g = 0; g < count; ++g) {
        REQUIRE(games[g][0] < games[g][1]);
        REQUIRE(games[g][1] < n);
        CHECK(playing.insert(games[g][0]).second);
        CHECK(playing.insert(games[g][1]).second);
        CHECK(met.insert(games[g]).second);
      }
    }
    CHECK(met.size() == static_cast<std::size_t>(n * (n - 1) / 2));
  }
}

namespace {

// The fan under test: the graph's parallel_pieces, noting the threads that ran a piece.
std::mutex seen_mutex;
std::set<int> seen_threads;
std::atomic<int> shared_calls{0};
void shared(std::size_t n, tasks::Piece body) {
  if (n > 1) ++shared_calls;
  tasks::parallel_pieces(n, [body](std::size_t k) {
    {
      const std::lock_guard lock(seen_mutex);
      seen_threads.insert(tbb::this_task_arena::current_thread_index());
    }
    body(k);
  });
}

}  // namespace

TEST_CASE("a deep self's rounds shared over four threads give the sums of the rounds in turn, bit for bit") {
  using K = physics::CubicSpline<3>;
  constexpr int D = 3;
  // Three quarters of the particles in a clump a tenth across with h a tenth as large: its cell
  // (sized for the largest h) holds a tree several levels deep.
  const std::size_t n = 8000;
  const std::array<double, 3> box{1, 1, 1};
  Store base = test::clumped_particles<D>(n, 3 * n / 4, 21);
  const tasks::DensityInteraction<K, true, true, false> clear(base);
  for (std::size_t i = 0; i < n; ++i) clear.clear(i);
  const double h_max = *std::max_element(base.h.begin(), base.h.end());
  tasks::CellGrid<D> grid(tasks::GridRegion{{}, box, true}, physics::kernel_gamma<K> * h_max, n, 64);
  grid.sort(base);
  int deep = 0;
  for (int c = 0; c < grid.num_cells(); ++c)
    deep += tasks::self_in_rounds(grid, grid.root(c)) &&
            grid.node(grid.root(c)).size() >= tasks::shared_rounds_particles;
  REQUIRE(deep > 0);  // the rounds are shared out, not run in turn for want of particles
  std::vector<tasks::Bounds<D>> bounds(grid.node_count());
  for (int c = 0; c < grid.num_cells(); ++c) tasks::bound_cell_tree<K>(base, grid, c, bounds, false);

  // Density, then the force from the same sums (its outputs cleared as the ghost does).
  auto run = [&](Store& p, tasks::Fanout fan) {
    for (const auto& task : grid.pair_tasks())
      tasks::pair_task_loop(tasks::DensityInteraction<K, true, true, false>(p), grid, bounds, task, false, fan);
    test::clear_force_outputs(p);
    const tasks::gadget2::ForceTerms<K, false> terms(p, physics::ViscosityParams{3.0}, 0.0);
    const tasks::gadget2::Force<K, true, false, false> force{p, p.Adot, tasks::LimiterParams{}, terms};
    for (const auto& task : grid.pair_tasks()) tasks::pair_task_loop(force, grid, bounds, task, false, fan);
  };
  Store in_turn = base, four = base;
  run(in_turn, tasks::in_turn);
  {
    const tbb::global_control allow(tbb::global_control::max_allowed_parallelism, 4);
    tbb::task_arena arena(4);
    arena.execute([&] { run(four, shared); });
  }
  CHECK(shared_calls > 0);
  CHECK(seen_threads.size() >= 2);  // the pieces really were spread over threads
  std::size_t with_neighbours = 0;
  for (std::size_t i = 0; i < n; ++i) {
    REQUIRE(four.rho[i] == in_turn.rho[i]);
    REQUIRE(four.div_v[i] == in_turn.div_v[i]);
    REQUIRE(four.Adot[i] == in_turn.Adot[i]);
    REQUIRE(four.v_sig[i] == in_turn.v_sig[i]);
    for (int d = 0; d < D; ++d) REQUIRE(four.a[d][i] == in_turn.a[d][i]);
    with_neighbours += in_turn.wcount[i] > 0;
  }
  CHECK(with_neighbours > n / 2);
}
