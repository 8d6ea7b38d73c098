#pragma once
// The CLI's task-graph outputs: per-node timelines of chosen steps as CSV (with the graph's edges
// beside them, for the critical path), and the graph as Graphviz DOT.
#include <sphtask/engine.hpp>

#include <cstdint>
#include <fstream>
#include <set>
#include <string>

namespace sphtask::tools {

class TimelineWriter {
 public:
  // path: FILE.csv (rows: step, graph, node, kind, index, particles, thread, t0_ns, t1_ns); the
  // edges of every graph met go to FILE.edges.csv (graph, from, to). steps "A:B", "A:" or "A".
  TimelineWriter(const std::string& path, const std::string& steps);
  bool wants(std::int64_t step) const { return step >= first_ && step <= last_; }
  void write(const Engine& engine, std::int64_t step);

 private:
  std::string path_;
  std::int64_t first_ = 1, last_ = INT64_MAX;
  std::ofstream rows_, edges_;
  std::set<int> graphs_written_;
};

// The graph as DOT (nodes coloured by kind); returns a one-line summary of nodes and edges per kind.
std::string write_graph_dot(const GraphStructure& graph, const std::string& path);

}  // namespace sphtask::tools
