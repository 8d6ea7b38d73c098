#pragma once
// One step as a oneTBB flow graph, built from a declaration: the step is a list of phases, each a
// node per block, a node per pair task, or a single node, and each waits for the phases it names
// (by default the one declared before it). The graph is built once per grid geometry and fired
// once per step. It knows only block indices and which blocks each pair task touches; what a node
// does is its phase's body, so re-sorting particles never changes it.
//
// How a phase waits for another, per block b:
//   per block after per block      X[b] -> Y[b]
//   pairs after anything           the first pair task on b waits for b's predecessors; every
//                                  later task on b waits for the one before it (the chain)
//   per block after pairs          the last pair task on b -> Y[b] (b's predecessors if none)
//   single after per block/pairs   through ~sqrt(blocks) fan-in nodes (no node with thousands
//   per block/pairs after single   of edges); single after single: one edge
// Conflicting writes: every pair task updates all blocks it touches, so tasks that share a block
// are chained in one fixed global order by plain edges. No locks, no atomics, and the same
// summation order for any number of threads: results are bitwise reproducible.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace sphtask::tasks {

enum class PhaseShape { per_block, pairs, single };

struct Phase {
  std::string kind;                 // names the phase's nodes in timelines, dumps and counts
  PhaseShape shape = PhaseShape::per_block;
  std::function<void(int)> body;    // called with the block, the pair task, or -1
  std::vector<std::string> after;   // phases it waits for; empty: the one before it (the start for the first)
};

struct GraphDeclaration {
  int num_blocks = 0;
  std::vector<std::vector<int>> pair_task_blocks;  // touched blocks of each pair task, in chain order
  // Estimated cost of each block's node and of each pair task's (empty: all equal): they only set
  // the order in which ready nodes run (the longest path to the step's end first).
  std::vector<double> block_weights, pair_task_weights;
  std::vector<Phase> phases;
};

// A node of the built graph: its kind (an index into TaskGraph::kinds()) and its block or pair
// task (-1 for single and fan nodes).
struct GraphNode {
  int kind = 0;
  int index = -1;
};

// One executed node's timing, written into the node's own slot (no locks, no allocation).
struct NodeTiming {
  int thread = -1;              // this_task_arena::current_thread_index()
  std::int64_t t0 = 0, t1 = 0;  // steady-clock nanoseconds
};

class TaskGraph {
 public:
  // Throws std::invalid_argument for a phase that waits for an unknown or later phase.
  explicit TaskGraph(GraphDeclaration declaration);
  ~TaskGraph();
  TaskGraph(const TaskGraph&) = delete;
  TaskGraph& operator=(const TaskGraph&) = delete;

  // Runs every node once and waits; call from inside the engine's task arena.
  void fire(bool record_timeline);

  // The declared phases' kinds, then "fan" (the start and the fan-out/fan-in nodes).
  const std::vector<std::string>& kinds() const { return kinds_; }
  const std::vector<PhaseShape>& shapes() const { return shapes_; }  // of each kind (fan: single)
  const std::vector<GraphNode>& nodes() const { return nodes_; }
  // successors()[k]: the nodes node k's edges lead to.
  const std::vector<std::vector<std::size_t>>& successors() const;
  std::size_t edges() const { return edges_; }
  double build_seconds() const { return build_seconds_; }
  // Whether ready nodes run in the order of their estimated paths to the step's end.
  bool prioritised() const { return prioritised_; }
  // The declared weights' total over the longest weighted path: the parallelism the graph offers.
  double estimated_parallelism() const { return parallelism_; }
  // Timings of the last fire with record_timeline set (one per node).
  const std::vector<NodeTiming>& timings() const { return timings_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> kinds_;
  std::vector<PhaseShape> shapes_;
  std::vector<GraphNode> nodes_;
  std::vector<NodeTiming> timings_;
  std::size_t edges_ = 0;
  double build_seconds_ = 0;
  bool prioritised_ = false;
  double parallelism_ = 0;
};

}  // namespace sphtask::tasks
