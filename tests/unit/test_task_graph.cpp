// The task graph's order: every node runs once and after all of its predecessors, with and
// without priorities, and the estimate that switches priorities on is the declared weights' total
// over their longest path, worked out here by hand.
#include <doctest/doctest.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <vector>

#include "tasks/graph/task_graph.hpp"

using namespace sphtask::tasks;

namespace {

// Two per-block phases on four blocks, then pair tasks over (0, 1), (1, 2), (2, 3), (3, 0), then
// a single node. Each body records when it ran (a global counter), per node kind and index.
struct Recorder {
  std::atomic<int> clock{0};
  std::vector<std::vector<int>> when;  // [phase][index]
  explicit Recorder(int phases) : when(phases) {}
  std::function<void(int)> body(int phase, int count) {
    when[phase].assign(count, -1);
    return [this, phase](int i) { when[phase][i < 0 ? 0 : i] = clock++; };
  }
};

GraphDeclaration declaration(Recorder& r, std::vector<double> block_weights) {
  GraphDeclaration d;
  d.num_blocks = 4;
  d.pair_task_blocks = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
  d.block_weights = std::move(block_weights);
  using enum PhaseShape;
  d.phases.push_back({"a", per_block, r.body(0, 4), {}});
  d.phases.push_back({"b", per_block, r.body(1, 4), {}});
  d.phases.push_back({"pairs", pairs, r.body(2, 4), {}});
  d.phases.push_back({"end", single, r.body(3, 1), {}});
  return d;
}

}  // namespace

TEST_CASE("a fire runs each node once, after its predecessors, with or without priorities") {
  for (int threads : {1, 2}) {
    tbb::task_arena arena(threads);
    arena.execute([&] {
      Recorder r(4);
      TaskGraph g(declaration(r, {1, 1, 1, 1000}));
      CHECK(g.prioritised() == (threads > 1));  // one worker: the order of ready nodes is moot
      for (int fire = 0; fire < 3; ++fire) {
        r.clock = 0;
        g.fire(false);
        CHECK(r.clock == 4 + 4 + 4 + 1);
        for (int b = 0; b < 4; ++b) CHECK(r.when[0][b] < r.when[1][b]);  // a[b] -> b[b]
        // A pair task waits for b on both its blocks and for the task before it on either block.
        for (int t = 0; t < 4; ++t) {
          CHECK(r.when[1][t] < r.when[2][t]);
          CHECK(r.when[1][(t + 1) % 4] < r.when[2][t]);
          if (t > 0) CHECK(r.when[2][t - 1] < r.when[2][t]);
          CHECK(r.when[2][t] < r.when[3][0]);
        }
      }
    });
  }
}

TEST_CASE("the estimated parallelism is the total weight over the heaviest path") {
  tbb::task_arena arena(2);
  arena.execute([&] {
    Recorder r(4);
    // a[b] and b[b] weigh the block's weight, pair tasks 1 each (none given), fans and the single
    // node 0. The pair tasks form one chain, (0,1) -> (1,2) -> (2,3) -> (3,0), each waiting for
    // the one before on a shared block. Equal blocks: total 4 + 4 + 4 = 12; heaviest path
    // a[0] -> b[0] -> the whole chain: 1 + 1 + 4 = 6.
    TaskGraph even(declaration(r, {1, 1, 1, 1}));
    CHECK(even.estimated_parallelism() == doctest::Approx(12.0 / 6.0));
    CHECK(even.prioritised());  // 6 * 2 workers > 12 / 2: the order of ready nodes matters
    // Block 3 weighing 10: total 13 + 13 + 4 = 30; heaviest path a[3] -> b[3] -> (2,3) -> (3,0):
    // 10 + 10 + 1 + 1 = 22.
    TaskGraph heavy(declaration(r, {1, 1, 1, 10}));
    CHECK(heavy.estimated_parallelism() == doctest::Approx(30.0 / 22.0));
  });
}
