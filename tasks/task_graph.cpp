#include "tasks/task_graph.hpp"

#include <tbb/flow_graph.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <deque>

#include "tasks/tsan_annotations.hpp"

namespace sphtask::tasks {

std::string_view task_kind_name(TaskKind k) {
  static constexpr std::string_view names[] = {"kick1", "drift",    "density", "ghost", "force",
                                               "kick2", "timestep", "collect", "fan"};
  return names[static_cast<int>(k)];
}

namespace {
using Msg = tbb::flow::continue_msg;
using Node = tbb::flow::continue_node<Msg>;

// Orders every graph construction before any node body for TSan (a fixed address, because the
// body's own captures are what the construction wrote).
char graph_built = 0;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

struct TaskGraph::Impl {
  tbb::flow::graph graph;
  std::deque<Node> nodes;  // a deque: node addresses must not move once edges exist
  bool recording = false;
  std::vector<std::vector<std::size_t>> successors;  // of each node, by slot
  // Addresses that carry the graph's edges to ThreadSanitizer (tsan_annotations.hpp): one per
  // node, and one for "the fire is over".
  std::vector<char> sync;
  char done = 0;
};

TaskGraph::TaskGraph(const GraphTopology& topo, GraphBodies bodies) : impl_(std::make_unique<Impl>()) {
  const auto t_start = std::chrono::steady_clock::now();
  Impl* impl = impl_.get();
  auto shared = std::make_shared<GraphBodies>(std::move(bodies));
  std::vector<TaskRecord>* recs = &records_;

  // Nodes are named by their slot: the index of their record and of their TSan sync address.
  using Slot = std::size_t;
  auto add = [&](TaskKind kind, int a, int b, std::function<void()> work) -> Slot {
    const Slot slot = records_.size();
    records_.push_back({kind, a, b});
    ++counts_.nodes[static_cast<int>(kind)];
    impl->successors.emplace_back();
    impl->nodes.emplace_back(impl->graph, [impl, recs, slot, work = std::move(work)](const Msg&) {
      happens_after(&graph_built);
      happens_after(&impl->sync[slot]);
      if (!impl->recording) {
        work();
      } else {
        const std::int64_t t0 = now_ns();
        work();
        TaskRecord& r = (*recs)[slot];
        r.t0 = t0;
        r.t1 = now_ns();
        r.thread = tbb::this_task_arena::current_thread_index();
      }
      for (Slot next : impl->successors[slot]) happens_before(&impl->sync[next]);
      happens_before(&impl->done);
    });
    return slot;
  };
  auto edge = [&](Slot from, Slot to) {
    tbb::flow::make_edge(impl->nodes[from], impl->nodes[to]);
    impl->successors[from].push_back(to);
    ++counts_.edges;
  };
  auto per_block = [&](TaskKind kind, std::function<void(int)> GraphBodies::*fn) {
    std::vector<Slot> out;
    for (int b = 0; b < topo.num_blocks; ++b) out.push_back(add(kind, b, -1, [shared, fn, b] { ((*shared).*fn)(b); }));
    return out;
  };

  const int nb = topo.num_blocks;
  const Slot root = add(TaskKind::fan, -1, -1, [] {});
  const std::vector<Slot> kick1 = per_block(TaskKind::kick1, &GraphBodies::kick1);
  const std::vector<Slot> drift = per_block(TaskKind::drift, &GraphBodies::drift);
  const std::vector<Slot> ghost = per_block(TaskKind::ghost, &GraphBodies::ghost);
  const std::vector<Slot> kick2 = per_block(TaskKind::kick2, &GraphBodies::kick2);
  const std::vector<Slot> timestep = per_block(TaskKind::timestep, &GraphBodies::timestep);
  const Slot collect = add(TaskKind::collect, -1, -1, [shared] { shared->collect(); });

  // Fan out from the root and in to collect through ~sqrt(nb) intermediate nodes each, so no
  // single node has thousands of successors or predecessors.
  const int group = std::max(1, static_cast<int>(std::ceil(std::sqrt(nb))));
  for (int g0 = 0; g0 < nb; g0 += group) {
    const Slot out = add(TaskKind::fan, -1, -1, [] {});
    const Slot in = add(TaskKind::fan, -1, -1, [] {});
    edge(root, out);
    for (int b = g0; b < std::min(nb, g0 + group); ++b) {
      edge(out, kick1[b]);
      edge(timestep[b], in);
    }
    edge(in, collect);
  }
  for (int b = 0; b < nb; ++b) {
    edge(kick1[b], drift[b]);
    edge(kick2[b], timestep[b]);
  }

  // Pair tasks of one phase: each waits for the phase's start node of every block it touches
  // (first task on that block) or for the previous task on that block (chain), then the phase's
  // end node of each block waits for the last task on it.
  auto pair_phase = [&](TaskKind kind, std::function<void(int)> GraphBodies::*fn, const std::vector<Slot>& before,
                        const std::vector<Slot>& after) {
    std::vector<Slot> last(before);
    const int ntasks = static_cast<int>(topo.pair_task_blocks.size());
    for (int t = 0; t < ntasks; ++t) {
      const Slot node = add(kind, t, -1, [shared, fn, t] { ((*shared).*fn)(t); });
      std::vector<Slot> preds;
      for (int b : topo.pair_task_blocks[t]) {
        preds.push_back(last[b]);
        last[b] = node;
      }
      std::sort(preds.begin(), preds.end());
      preds.erase(std::unique(preds.begin(), preds.end()), preds.end());
      for (Slot p : preds) edge(p, node);
    }
    for (int b = 0; b < nb; ++b) edge(last[b], after[b]);
  };
  // A block's ghost gathers over its 3^D neighbour blocks; their drifts are done because every
  // density task touching the block waited for the drift of each block it touches, and those
  // tasks cover the whole neighbourhood.
  pair_phase(TaskKind::density, &GraphBodies::density, drift, ghost);
  pair_phase(TaskKind::force, &GraphBodies::force, ghost, kick2);

  impl->sync.assign(impl->nodes.size(), 0);
  happens_before(&graph_built);
  counts_.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
}

TaskGraph::~TaskGraph() = default;

std::size_t TaskGraph::num_nodes() const { return records_.size(); }

const std::vector<std::vector<std::size_t>>& TaskGraph::successors() const { return impl_->successors; }

void TaskGraph::fire(bool record_timeline) {
  impl_->recording = record_timeline;
  happens_before(&impl_->sync.front());  // what the host wrote before the fire
  impl_->nodes.front().try_put(Msg{});
  impl_->graph.wait_for_all();
  happens_after(&impl_->done);
}

}  // namespace sphtask::tasks
