#pragma once
// One leapfrog step as a oneTBB flow graph (DESIGN.md, "One step as nodes"), built once per grid
// geometry and fired once per step. The graph only knows block indices and which blocks each
// pair task touches; what a node does is a callback, so re-sorting particles never changes it.
//
//   root -> fan-out -> kick1[b] -> drift[b] -> density pair tasks (chained per block) -> ghost[b]
//        -> force pair tasks (chained per block) -> kick2[b] -> timestep[b] -> fan-in -> collect
//
// Conflicting writes: every pair task updates all blocks it touches, so tasks that share a block
// are chained in one fixed global order by plain edges. No locks, no atomics, and the same
// summation order for any number of threads: results are bitwise reproducible.
#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string_view>
#include <vector>

namespace sphtask::tasks {

enum class TaskKind : std::uint8_t { kick1, drift, density, ghost, force, kick2, timestep, collect, fan, count };
std::string_view task_kind_name(TaskKind k);

struct GraphTopology {
  int num_blocks = 0;
  std::vector<std::vector<int>> pair_task_blocks;  // touched blocks of each pair task, in chain order
};

struct GraphBodies {
  std::function<void(int block)> kick1, drift, ghost, kick2, timestep;
  std::function<void(int task)> density, force;
  std::function<void()> collect;
};

// One executed node, written into the node's own slot (no locks, no allocation while running).
struct TaskRecord {
  TaskKind kind;
  int a = -1, b = -1;          // block, or pair-task index and -1
  int thread = -1;             // this_task_arena::current_thread_index()
  std::int64_t t0 = 0, t1 = 0; // steady-clock nanoseconds
};

struct GraphCounts {
  std::array<std::size_t, static_cast<int>(TaskKind::count)> nodes{};
  std::size_t edges = 0;
  double build_seconds = 0;
};

class TaskGraph {
 public:
  TaskGraph(const GraphTopology& topology, GraphBodies bodies);
  ~TaskGraph();
  TaskGraph(const TaskGraph&) = delete;
  TaskGraph& operator=(const TaskGraph&) = delete;

  // Runs every node once and waits; call from inside the engine's task_arena.
  void fire(bool record_timeline);

  const GraphCounts& counts() const { return counts_; }
  std::size_t num_nodes() const;
  // Records of the last fire with record_timeline set (one per node).
  const std::vector<TaskRecord>& records() const { return records_; }
  // successors()[k]: the nodes node k's edges lead to.
  const std::vector<std::vector<std::size_t>>& successors() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  GraphCounts counts_;
  std::vector<TaskRecord> records_;
};

}  // namespace sphtask::tasks
