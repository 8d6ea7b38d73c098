#include "tasks/task_graph.hpp"

#include <tbb/flow_graph.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <deque>

namespace sphtask::tasks {

std::string_view task_kind_name(TaskKind k) {
  static constexpr std::string_view names[] = {"kick1", "drift",    "density", "ghost", "force",
                                               "kick2", "timestep", "collect", "fan"};
  return names[static_cast<int>(k)];
}

namespace {
using Msg = tbb::flow::continue_msg;
using Node = tbb::flow::continue_node<Msg>;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

struct TaskGraph::Impl {
  tbb::flow::graph graph;
  std::deque<Node> nodes;  // a deque: node addresses must not move once edges exist
  bool recording = false;
};

TaskGraph::TaskGraph(const GraphTopology& topo, GraphBodies bodies) : impl_(std::make_unique<Impl>()) {
  const auto t_start = std::chrono::steady_clock::now();
  auto& nodes = impl_->nodes;
  auto shared = std::make_shared<GraphBodies>(std::move(bodies));

  auto add = [&](TaskKind kind, int a, int b, std::function<void()> work) -> Node& {
    const std::size_t slot = records_.size();
    records_.push_back({kind, a, b});
    ++counts_.nodes[static_cast<int>(kind)];
    Impl* impl = impl_.get();
    std::vector<TaskRecord>* recs = &records_;
    return nodes.emplace_back(impl->graph, [impl, recs, slot, work = std::move(work)](const Msg&) {
      if (!impl->recording) return work();
      const std::int64_t t0 = now_ns();
      work();
      TaskRecord& r = (*recs)[slot];
      r.t0 = t0;
      r.t1 = now_ns();
      r.thread = tbb::this_task_arena::current_thread_index();
    });
  };
  auto edge = [&](Node& from, Node& to) {
    tbb::flow::make_edge(from, to);
    ++counts_.edges;
  };
  auto per_block = [&](TaskKind kind, std::function<void(int)> GraphBodies::*fn) {
    std::vector<Node*> out;
    for (int b = 0; b < topo.num_blocks; ++b) out.push_back(&add(kind, b, -1, [shared, fn, b] { ((*shared).*fn)(b); }));
    return out;
  };

  const int nb = topo.num_blocks;
  Node& root = add(TaskKind::fan, -1, -1, [] {});
  std::vector<Node*> kick1 = per_block(TaskKind::kick1, &GraphBodies::kick1);
  std::vector<Node*> drift = per_block(TaskKind::drift, &GraphBodies::drift);
  std::vector<Node*> ghost = per_block(TaskKind::ghost, &GraphBodies::ghost);
  std::vector<Node*> kick2 = per_block(TaskKind::kick2, &GraphBodies::kick2);
  std::vector<Node*> timestep = per_block(TaskKind::timestep, &GraphBodies::timestep);
  Node& collect = add(TaskKind::collect, -1, -1, [shared] { shared->collect(); });

  // Fan out from the root and in to collect through ~sqrt(nb) intermediate nodes each, so no
  // single node has thousands of successors or predecessors.
  const int group = std::max(1, static_cast<int>(std::ceil(std::sqrt(nb))));
  for (int g0 = 0; g0 < nb; g0 += group) {
    Node& out = add(TaskKind::fan, -1, -1, [] {});
    Node& in = add(TaskKind::fan, -1, -1, [] {});
    edge(root, out);
    for (int b = g0; b < std::min(nb, g0 + group); ++b) {
      edge(out, *kick1[b]);
      edge(*timestep[b], in);
    }
    edge(in, collect);
  }
  for (int b = 0; b < nb; ++b) {
    edge(*kick1[b], *drift[b]);
    edge(*kick2[b], *timestep[b]);
  }

  // Pair tasks of one phase: each waits for the phase's start node of every block it touches
  // (first task on that block) or for the previous task on that block (chain), then the phase's
  // end node of each block waits for the last task on it.
  auto pair_phase = [&](TaskKind kind, std::function<void(int)> GraphBodies::*fn, const std::vector<Node*>& before,
                        const std::vector<Node*>& after) {
    std::vector<Node*> last(before);
    const int ntasks = static_cast<int>(topo.pair_task_blocks.size());
    for (int t = 0; t < ntasks; ++t) {
      Node& node = add(kind, t, -1, [shared, fn, t] { ((*shared).*fn)(t); });
      std::vector<Node*> preds;
      for (int b : topo.pair_task_blocks[t]) {
        preds.push_back(last[b]);
        last[b] = &node;
      }
      std::sort(preds.begin(), preds.end());
      preds.erase(std::unique(preds.begin(), preds.end()), preds.end());
      for (Node* p : preds) edge(*p, node);
    }
    for (int b = 0; b < nb; ++b) edge(*last[b], *after[b]);
  };
  // A block's ghost gathers over its 3^D neighbour blocks; their drifts are done because every
  // density task touching the block waited for the drift of each block it touches, and those
  // tasks cover the whole neighbourhood.
  pair_phase(TaskKind::density, &GraphBodies::density, drift, ghost);
  pair_phase(TaskKind::force, &GraphBodies::force, ghost, kick2);

  counts_.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
}

TaskGraph::~TaskGraph() = default;

std::size_t TaskGraph::num_nodes() const { return records_.size(); }

void TaskGraph::fire(bool record_timeline) {
  impl_->recording = record_timeline;
  impl_->nodes.front().try_put(Msg{});
  impl_->graph.wait_for_all();
}

}  // namespace sphtask::tasks
