#include "task_output.hpp"

#include <fmt/format.h>

#include <map>
#include <stdexcept>

namespace sphtask::tools {

namespace {
std::ofstream open_or_throw(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw output_error(fmt::format("{}: cannot write", path));
  return out;
}
}  // namespace

TimelineWriter::TimelineWriter(const std::string& path, const std::string& steps) : path_(path) {
  try {
    const std::size_t colon = steps.find(':');
    if (!steps.empty()) first_ = std::stoll(steps.substr(0, colon));
    if (colon == std::string::npos && !steps.empty()) last_ = first_;
    else if (colon != std::string::npos && colon + 1 < steps.size()) last_ = std::stoll(steps.substr(colon + 1));
  } catch (const std::exception&) {
    throw input_error(fmt::format("--timeline-steps {}: expected A:B, A: or A (step numbers)", steps));
  }
  if (first_ < 1) throw input_error(fmt::format("--timeline-steps {}: steps are numbered from 1", steps));
  if (last_ < first_) throw input_error(fmt::format("--timeline-steps {}: empty range (B before A)", steps));
  rows_ = open_or_throw(path);
  edges_ = open_or_throw(path.substr(0, path.rfind(".csv")) + ".edges.csv");
  rows_ << "step,graph,node,kind,index,particles,thread,t0_ns,t1_ns\n";
  edges_ << "graph,from,to\n";
}

void TimelineWriter::write(const Engine& engine, std::int64_t step) {
  const GraphStructure g = engine.graph_structure();
  if (graphs_written_.insert(g.build).second)
    for (const auto& [from, to] : g.edges) edges_ << g.build << ',' << from << ',' << to << '\n';
  for (const TaskRecord& r : engine.timeline())
    rows_ << step << ',' << g.build << ',' << r.node << ',' << r.kind << ',' << r.index << ','
          << r.particles << ',' << r.thread << ',' << r.t0_ns << ',' << r.t1_ns << '\n';
  if (!rows_.flush() || !edges_.flush()) throw output_error(fmt::format("{}: cannot write", path_));
}

std::string write_graph_dot(const GraphStructure& graph, const std::string& path) {
  // Colours of the standard phases; a phase a scheme declares gets one from the spare list.
  static const std::map<std::string, const char*, std::less<>> standard = {
      {"kick1", "gold"},   {"drift", "orange"},    {"density", "skyblue"}, {"ghost", "palegreen"},
      {"force", "salmon"}, {"kick2", "goldenrod"}, {"timestep", "plum"},   {"collect", "grey"}, {"fan", "lightgrey"}};
  static const char* const spare[] = {"lightblue", "khaki", "pink", "aquamarine", "wheat", "thistle"};
  std::map<std::string, const char*, std::less<>> colour = standard;
  std::size_t spares = 0;
  for (const TaskRecord& n : graph.nodes)
    if (!colour.count(n.kind)) colour[n.kind] = spare[spares++ % std::size(spare)];
  std::ofstream out = open_or_throw(path);
  out << "digraph sphtask {\n  node [shape=box, style=filled, fontsize=10];\n";
  std::map<std::string, std::size_t, std::less<>> nodes, edges;
  for (const TaskRecord& n : graph.nodes) {
    out << "  n" << n.node << " [label=\"" << n.kind;
    if (n.index >= 0) out << ' ' << n.index;
    out << "\", fillcolor=" << colour.at(n.kind) << "];\n";
    ++nodes[n.kind];
  }
  for (const auto& [from, to] : graph.edges) {
    out << "  n" << from << " -> n" << to << ";\n";
    ++edges[graph.nodes[from].kind];
  }
  out << "}\n";
  if (!out.flush()) throw output_error(fmt::format("{}: cannot write", path));
  std::string summary = fmt::format("{} nodes, {} edges (nodes / edges out, by kind:", graph.nodes.size(),
                                    graph.edges.size());
  for (const auto& [kind, count] : nodes) summary += fmt::format(" {} {}/{}", kind, count, edges[kind]);
  return summary + ")";
}

}  // namespace sphtask::tools
