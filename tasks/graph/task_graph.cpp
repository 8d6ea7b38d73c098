#include "tasks/graph/task_graph.hpp"

#include <tbb/flow_graph.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <numeric>
#include <stdexcept>

#include "tasks/graph/tsan_annotations.hpp"

namespace sphtask::tasks {

namespace {
using Msg = tbb::flow::continue_msg;
using Node = tbb::flow::continue_node<Msg>;
using Slot = std::size_t;

// Orders every graph construction before any node body for TSan (a fixed address, because the
// body's own captures are what the construction wrote).
char graph_built = 0;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

double weight_of(const std::vector<double>& weights, int index) {
  return weights.empty() ? 1.0 : weights[static_cast<std::size_t>(index)];
}

// The longest weighted path from each node to a node without successors, itself included (the
// graph is acyclic; nodes are not in topological order: a fan-in is made after its successor).
std::vector<double> longest_paths(const std::vector<std::vector<Slot>>& successors, const std::vector<double>& weight) {
  const std::size_t n = successors.size();
  std::vector<int> waiting(n, 0);  // successors not yet done
  std::vector<std::vector<Slot>> predecessors(n);
  for (Slot k = 0; k < n; ++k) {
    waiting[k] = static_cast<int>(successors[k].size());
    for (Slot next : successors[k]) predecessors[next].push_back(k);
  }
  std::vector<double> path(weight);
  std::vector<Slot> ready;
  for (Slot k = 0; k < n; ++k)
    if (waiting[k] == 0) ready.push_back(k);
  while (!ready.empty()) {
    const Slot k = ready.back();
    ready.pop_back();
    for (Slot next : successors[k]) path[k] = std::max(path[k], weight[k] + path[next]);
    for (Slot prev : predecessors[k])
      if (--waiting[prev] == 0) ready.push_back(prev);
  }
  return path;
}

// What a later phase waits for: per block, the nodes to wait for (a single node's are the fan-out
// nodes of the block's group).
using Frontier = std::vector<std::vector<Slot>>;
}  // namespace

struct TaskGraph::Impl {
  tbb::flow::graph graph;
  std::deque<Node> nodes;  // a deque: node addresses must not move once edges exist
  bool recording = false;
  std::vector<std::vector<Slot>> successors;  // of each node, by slot
  // Addresses that carry the graph's edges to ThreadSanitizer (tsan_annotations.hpp): one per
  // node, and one for "the fire is over".
  std::vector<char> sync;
  char done = 0;
};

TaskGraph::TaskGraph(GraphDeclaration decl) : impl_(std::make_unique<Impl>()) {
  const auto t_start = std::chrono::steady_clock::now();
  Impl* impl = impl_.get();
  const int nb = decl.num_blocks;
  for (const Phase& p : decl.phases) {
    kinds_.push_back(p.kind);
    shapes_.push_back(p.shape);
  }
  const int fan = static_cast<int>(kinds_.size());
  kinds_.emplace_back("fan");
  shapes_.push_back(PhaseShape::single);
  // The declaration (and so every body) lives as long as the graph.
  auto phases = std::make_shared<std::vector<Phase>>(std::move(decl.phases));
  std::vector<NodeTiming>* timings = &timings_;

  // Nodes are named by their slot: the index of their timing and of their TSan sync address. They
  // are made once the whole graph is known, with their priority.
  std::vector<std::function<void()>> works;
  std::vector<double> weights;
  auto add = [&](int kind, int index, std::function<void()> work, double weight = 0) -> Slot {
    const Slot slot = nodes_.size();
    nodes_.push_back({kind, index});
    timings_.emplace_back();
    impl->successors.emplace_back();
    works.push_back(std::move(work));
    weights.push_back(weight);
    return slot;
  };
  auto edge = [&](Slot from, Slot to) {
    impl->successors[from].push_back(to);
    ++edges_;
  };
  auto body_of = [&](int phase, int index) -> std::function<void()> {
    return [phases, phase, index] { (*phases)[phase].body(index); };
  };

  // Fan-out and fan-in through groups of ~sqrt(nb) blocks, so no single node has thousands of
  // successors or predecessors.
  const int group = std::max(1, static_cast<int>(std::ceil(std::sqrt(nb))));
  auto fan_out = [&](Slot single) {
    Frontier f(nb);
    for (int g0 = 0; g0 < nb; g0 += group) {
      const Slot out = add(fan, -1, [] {});
      edge(single, out);
      for (int b = g0; b < std::min(nb, g0 + group); ++b) f[b] = {out};
    }
    return f;
  };
  auto fan_in = [&](const Frontier& f, Slot single) {
    for (int g0 = 0; g0 < nb; g0 += group) {
      std::vector<Slot> from;
      for (int b = g0; b < std::min(nb, g0 + group); ++b) from.insert(from.end(), f[b].begin(), f[b].end());
      std::sort(from.begin(), from.end());
      from.erase(std::unique(from.begin(), from.end()), from.end());
      const Slot in = add(fan, -1, [] {});
      for (Slot s : from) edge(s, in);
      edge(in, single);
    }
  };

  // What each declared phase left for the phases after it: its single node, or its frontier.
  struct Done {
    std::string kind;
    bool single;
    Slot node;
    Frontier frontier;  // of a single node: built on first use
  };
  std::vector<Done> done;
  done.push_back({"start", true, add(fan, -1, [] {}), {}});
  auto frontier_of = [&](Done& d) -> const Frontier& {
    if (d.single && d.frontier.empty()) d.frontier = fan_out(d.node);
    return d.frontier;
  };
  auto waits_for = [&](const Phase& p) {
    std::vector<Done*> out;
    if (p.after.empty()) out.push_back(&done.back());
    for (const std::string& name : p.after) {
      const auto it = std::find_if(done.begin(), done.end(), [&](const Done& d) { return d.kind == name; });
      if (it == done.end())
        throw std::invalid_argument("task graph: phase '" + p.kind + "' waits for '" + name +
                                    "', which is not declared before it");
      out.push_back(&*it);
    }
    return out;
  };

  for (int ph = 0; ph < static_cast<int>(phases->size()); ++ph) {
    const Phase& p = (*phases)[ph];
    const std::vector<Done*> before = waits_for(p);
    if (p.shape == PhaseShape::single) {
      const Slot node = add(ph, -1, body_of(ph, -1));
      for (Done* d : before) d->single ? edge(d->node, node) : fan_in(d->frontier, node);
      done.push_back({p.kind, true, node, {}});
      continue;
    }
    // b's predecessors: the union over the phases waited for.
    Frontier preds(nb);
    for (Done* d : before) {
      const Frontier& f = frontier_of(*d);
      for (int b = 0; b < nb; ++b) preds[b].insert(preds[b].end(), f[b].begin(), f[b].end());
    }
    Frontier mine(nb);
    if (p.shape == PhaseShape::per_block) {
      for (int b = 0; b < nb; ++b) {
        const Slot node = add(ph, b, body_of(ph, b), weight_of(decl.block_weights, b));
        for (Slot s : preds[b]) edge(s, node);
        mine[b] = {node};
      }
    } else {
      // Each pair task waits for the last node on every block it touches, then becomes it.
      Frontier& last = preds;
      for (int t = 0; t < static_cast<int>(decl.pair_task_blocks.size()); ++t) {
        const Slot node = add(ph, t, body_of(ph, t), weight_of(decl.pair_task_weights, t));
        std::vector<Slot> from;
        for (int b : decl.pair_task_blocks[t]) {
          from.insert(from.end(), last[b].begin(), last[b].end());
          last[b] = {node};
        }
        std::sort(from.begin(), from.end());
        from.erase(std::unique(from.begin(), from.end()), from.end());
        for (Slot s : from) edge(s, node);
      }
      mine = std::move(last);
    }
    done.push_back({p.kind, false, 0, std::move(mine)});
  }

  // Where the estimated critical path is long against the work per worker (a dense clump whose
  // cell is one long chain), each node gets a priority: its longest weighted path to the step's
  // end (itself included), so that a ready node on the critical path runs first (list
  // scheduling's usual rule). Ranked, because TBB's priorities are integers (0: none). Elsewhere
  // none: a fire with priorities costs 1.5 us a node against 0.13 (bench_graph, 2 threads), a
  // lot for steps of few particles. (Priorities on the heavy paths alone gained less on the clump.)
  const std::vector<double> path = longest_paths(impl->successors, weights);
  const double work = std::accumulate(weights.begin(), weights.end(), 0.0);
  const double critical = path.empty() ? 0.0 : *std::max_element(path.begin(), path.end());
  const int workers = tbb::this_task_arena::max_concurrency();
  parallelism_ = critical > 0 ? work / critical : 0.0;
  prioritised_ = workers > 1 && critical * 2 * workers > work;
  std::vector<double> levels = path;
  std::sort(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  for (Slot k = 0; k < works.size(); ++k) {
    const auto rank = std::lower_bound(levels.begin(), levels.end(), path[k]) - levels.begin();
    const auto priority = prioritised_ ? static_cast<tbb::flow::node_priority_t>(rank + 1) : tbb::flow::no_priority;
    impl->nodes.emplace_back(
        impl->graph,
        [impl, timings, slot = k, work = std::move(works[k])](const Msg&) {
          happens_after(&graph_built);
          happens_after(&impl->sync[slot]);
          if (!impl->recording) {
            work();
          } else {
            const std::int64_t t0 = now_ns();
            work();
            NodeTiming& r = (*timings)[slot];
            r.t0 = t0;
            r.t1 = now_ns();
            r.thread = tbb::this_task_arena::current_thread_index();
          }
          for (Slot next : impl->successors[slot]) happens_before(&impl->sync[next]);
          happens_before(&impl->done);
        },
        priority);
  }
  for (Slot k = 0; k < works.size(); ++k)
    for (Slot next : impl->successors[k]) tbb::flow::make_edge(impl->nodes[k], impl->nodes[next]);

  impl->sync.assign(impl->nodes.size(), 0);
  happens_before(&graph_built);
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
}

TaskGraph::~TaskGraph() = default;

const std::vector<std::vector<std::size_t>>& TaskGraph::successors() const { return impl_->successors; }

void TaskGraph::fire(bool record_timeline) {
  impl_->recording = record_timeline;
  happens_before(&impl_->sync.front());  // what the host wrote before the fire
  impl_->nodes.front().try_put(Msg{});
  impl_->graph.wait_for_all();
  happens_after(&impl_->done);
}

}  // namespace sphtask::tasks
