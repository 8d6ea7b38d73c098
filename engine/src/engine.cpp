// The Engine's API over its state (engine_state.hpp): construction, steps, fields, totals,
// timelines and the graph, dry runs. The run loop and checkpoints are run.cpp.
#include <sphtask/engine.hpp>
#include <sphtask/version.hpp>

#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <span>
#include <string>

#include "engine_state.hpp"

namespace sphtask {

std::string_view version() { return SPHTASK_VERSION_STRING; }

Engine::Engine(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Engine::~Engine() = default;
Engine::Engine(Engine&&) noexcept = default;
Engine& Engine::operator=(Engine&&) noexcept = default;

// Across ranks each reads its share of the particles (a rank holds only what its blocks need
// once sorted; duplicate IDs between shares are looked for together).
Engine Engine::from_file(const std::string& path, const Config& config, const Communicator& comm) {
  const tasks::Comm ranks = detail::comm_of(comm);
  io::InitialConditions ic;
  try {
    ic = io::read_ic(path, ranks.rank(), ranks.size());
    if (!ranks.alone())
      if (const auto r = ranks.first_repeat(ic.id, ic.first)) io::fail_repeated_id(ic, r->first, r->second, r->value);
  } catch (const io::InputError& e) {
    throw input_error(e.what());
  }
  return Engine(std::make_unique<Impl>(config, std::move(ic), true, ranks));
}

Engine Engine::from_arrays(const ParticleArrays& arrays, const Config& config, const Communicator& comm) {
  return Engine(std::make_unique<Impl>(config, detail::ic_from_arrays(arrays), true, detail::comm_of(comm)));
}

int Engine::dimension() const { return impl_->dimension; }
std::size_t Engine::size() const { return impl_->solver->size(); }
double Engine::time() const { return impl_->time; }
std::int64_t Engine::steps() const { return impl_->steps; }
const std::vector<std::string>& Engine::notices() const { return impl_->notices; }
double Engine::next_dt() const { return impl_->dt_next; }
const Config& Engine::config() const { return impl_->config; }

StepInfo Engine::step(double t_limit) { return impl_->step(t_limit); }

void Engine::run_until(double t_end, const std::function<void(const StepInfo&)>& on_step, std::int64_t max_steps) {
  const std::int64_t first = impl_->steps;
  while (impl_->time < t_end && (max_steps < 0 || impl_->steps - first < max_steps)) {
    const StepInfo info = impl_->step(t_end);
    if (on_step) on_step(info);
  }
}

FieldView Engine::field(std::string_view name) const {
  impl_->synchronise(true);
  try {
    tasks::FieldColumns f;
    impl_->arena.execute([&] { f = impl_->solver->field(name); });  // a derived field is computed in parallel
    return {f.name, f.components, f.data, f.size};
  } catch (const std::invalid_argument& e) {
    throw error(e.what());
  }
}

std::span<const std::int64_t> Engine::ids() const {
  impl_->synchronise(true);
  return impl_->solver->ids();
}

std::vector<std::string> Engine::field_names() const { return impl_->solver->field_names(); }

Totals Engine::totals() const {
  tasks::SumTotals t;
  impl_->arena.execute([&] { t = impl_->solver->totals(); });  // a derived u is computed in parallel
  return {t.mass, t.kinetic, t.thermal, t.momentum, t.momentum_scale};
}

void Engine::write_snapshot(const std::string& path) const { impl_->write_snapshot(path); }

void Engine::record_timeline(bool on) { impl_->recording = on; }

namespace {
TaskRecord record_of(const tasks::TaskGraph& g, std::size_t k, std::size_t particles) {
  const tasks::GraphNode& n = g.nodes()[k];
  const tasks::NodeTiming& t = g.timings()[k];
  return {g.kinds()[n.kind], static_cast<int>(k), n.index, particles, t.thread, t.t0, t.t1};
}
}  // namespace

std::vector<TaskRecord> Engine::timeline() const {
  std::vector<TaskRecord> out;
  const tasks::TaskGraph& g = impl_->solver->graph();
  const std::vector<std::size_t> particles = impl_->solver->node_particles();
  for (std::size_t k = 0; k < g.nodes().size(); ++k)
    if (g.timings()[k].thread >= 0) out.push_back(record_of(g, k, particles[k]));
  return out;
}

GraphStructure Engine::graph_structure() const {
  GraphStructure s;
  const tasks::TaskGraph& g = impl_->solver->graph();
  const std::vector<std::size_t> particles = impl_->solver->node_particles();
  for (std::size_t k = 0; k < g.nodes().size(); ++k) {
    TaskRecord r = record_of(g, k, particles[k]);
    r.thread = -1;
    r.t0_ns = r.t1_ns = 0;
    s.nodes.push_back(std::move(r));
  }
  for (std::size_t k = 0; k < g.successors().size(); ++k)
    for (std::size_t next : g.successors()[k]) s.edges.emplace_back(static_cast<int>(k), static_cast<int>(next));
  s.build = impl_->solver->grid_info().graph_builds;
  return s;
}

namespace {
GraphStats graph_stats_of(const tasks::HydroSolver& solver) {
  const tasks::GridInfo g = solver.grid_info();
  const tasks::TaskGraph& graph = solver.graph();
  GraphStats s;
  s.cells = g.cells;
  s.blocks = g.blocks;
  s.nodes = graph.nodes().size();
  s.edges = graph.edges();
  s.pair_tasks = g.pair_tasks;
  s.build_seconds = graph.build_seconds();
  s.builds = g.graph_builds;
  s.prioritised = graph.prioritised();
  s.parallelism = graph.estimated_parallelism();
  for (const std::string& kind : graph.kinds()) s.nodes_per_kind.emplace_back(kind, 0);
  for (const tasks::GraphNode& n : graph.nodes()) ++s.nodes_per_kind[n.kind].second;
  return s;
}

// This process's peak resident memory: the kernel's high-water mark of its address space (VmHWM,
// which starts afresh at exec), else getrusage's, which also counts whatever the launching
// process held when it forked (a Python test's 40 MiB, say).
std::size_t peak_resident_bytes() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) return static_cast<std::size_t>(std::stoull(line.substr(6))) * 1024;
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<std::size_t>(usage.ru_maxrss) * 1024;
}

DryRun dry_run_of(std::unique_ptr<EngineState> impl) {
  DryRun d;
  d.particles = impl->solver->size();
  d.dimension = impl->dimension;
  d.graph = graph_stats_of(*impl->solver);
  d.particle_bytes = impl->solver->particle_bytes();
  // The run's peak is this process as the dry run left it (libraries, the IC read, the particle
  // arrays, cells and graph: all really allocated, so measured rather than modelled) plus what
  // only a run allocates: a re-sort's key, order and scratch column (8 + 4 + 8 bytes a
  // particle), a derived field for the statistics and snapshots (8), and the snapshot writer's
  // chunk buffer and HDF5's caches (about 4 MiB).
  d.dry_run_rss = peak_resident_bytes();
  d.predicted_bytes = d.dry_run_rss + d.particles * (8 + 4 + 8 + 8) + (std::size_t{4} << 20);
  return d;
}
}  // namespace

DryRun dry_run(const std::string& ic_path, const Config& config) {
  io::InitialConditions ic;
  try {
    ic = io::read_ic(ic_path);
  } catch (const io::InputError& e) {
    throw input_error(e.what());
  }
  return dry_run_of(std::make_unique<EngineState>(config, std::move(ic), false));
}

DryRun dry_run(const ParticleArrays& arrays, const Config& config) {
  return dry_run_of(std::make_unique<EngineState>(config, detail::ic_from_arrays(arrays), false));
}

GraphStats Engine::graph_stats() const { return graph_stats_of(*impl_->solver); }

MemoryStats Engine::memory() const { return {impl_->solver->particle_bytes(), peak_resident_bytes()}; }

CommunicationStats Engine::communication() const {
  const tasks::Comm& c = impl_->comm;
  return {c.rank(),       c.size(), c.counters().bytes, c.counters().messages, c.counters().wait_seconds,
          impl_->solver->grid_info().repartitions, tasks::partitioned_by_metis()};
}

}  // namespace sphtask
