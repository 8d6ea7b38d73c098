// Engine::Impl owns the state and the step loop: it sizes the time step, runs the solver inside
// its own task arena, and decides when to write snapshots.
#include <sphtask/engine.hpp>
#include <sphtask/version.hpp>

#include <fmt/format.h>
#include <sys/resource.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <span>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "io/error.hpp"
#include "io/checkpoint_file.hpp"
#include "io/ic_reader.hpp"
#include "particle_setup.hpp"
#include "snapshot.hpp"
#include "tasks/hydro_solver.hpp"
#include "tasks/physics/eos.hpp"

namespace sphtask {

std::string_view version() { return SPHTASK_VERSION_STRING; }

// The engine's state and step loop; Engine::Impl is this (dry runs use it without an Engine).
struct EngineState {
  Config config;
  int dimension = 3;
  std::array<double, 3> box{};
  double time = 0;
  std::int64_t steps = 0;
  double dt_next = 0;
  bool recording = false;
  tbb::task_arena arena;
  std::unique_ptr<tasks::HydroSolver> solver;
  // The run in progress, saved with checkpoints so that a restart continues it.
  bool resumed = false;
  double run_start = 0;
  std::int64_t run_first_step = 0;
  int next_snapshot = 0;
  double last_written = -unlimited;
  double next_checkpoint = unlimited;
  mutable std::vector<double> derived_u, derived_P;  // storage behind the field("u") / field("P") views

  // With initialise false only the cells and the graph are built (a dry run).
  EngineState(const Config& c, io::InitialConditions ic, bool initialise = true)
      : config(c), dimension(ic.dimension), box(ic.box), time(ic.time),
        arena(c.scheduler.threads > 0 ? c.scheduler.threads : tbb::info::default_concurrency()) {
    const tasks::HydroParams params = detail::hydro_params(config, dimension, box, time);
    const bool entropy_given = ic.entropy_given;
    guarded([&] {
      try {
        solver = tasks::make_hydro_solver(detail::particles_from_ic(std::move(ic)), params);
      } catch (const std::invalid_argument& e) {
        throw input_error(e.what());
      }
      if (initialise) dt_next = solver->initialise(entropy_given).dt_next;
      else solver->prepare();
    });
  }

  // A solver continuing a checkpoint.
  EngineState(const Config& c, int dim, const std::array<double, 3>& box_size, const tasks::SolverState& state)
      : config(c), dimension(dim), box(box_size),
        arena(c.scheduler.threads > 0 ? c.scheduler.threads : tbb::info::default_concurrency()) {
    const tasks::HydroParams params = detail::hydro_params(config, dimension, box, 0);
    guarded([&] {
      try {
        solver = tasks::restore_hydro_solver(state, params);
      } catch (const std::invalid_argument& e) {
        throw input_error(e.what());
      }
    });
  }

  // Runs f inside the engine's arena and turns the layers' exceptions into the public ones.
  template <class F> void guarded(F&& f) {
    try {
      arena.execute(f);
    } catch (const tasks::PhysicsError& e) {
      throw physics_error(e.what());
    } catch (const io::InputError& e) {
      throw input_error(e.what());
    } catch (const io::OutputError& e) {
      throw output_error(e.what());
    }
  }

  const tasks::Particles& particles() const { return solver->particles(); }

  StepInfo step(double t_limit) {
    if (!(t_limit > time)) throw error(fmt::format("step requested past the time limit {} (time is {})", t_limit, time));
    const auto t0 = std::chrono::steady_clock::now();
    tasks::StepReport rep;
    guarded([&] { rep = solver->step(t_limit, steps + 1, recording); });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++steps;
    time = rep.time;
    dt_next = rep.dt_next;
    return {steps,         time,        rep.dt,      wall,           rep.updated, rep.synchronised,
            rep.min_bin,   rep.max_bin, rep.sorted,  rep.ghost_iterations, rep.ghost_recomputed, rep.h_capped};
  }

  void write_snapshot(const std::string& path) const {
    detail::write_snapshot(path, {particles(), config, dimension, box, time, solver->kernel_gamma()});
  }
};

namespace {
// Fails before the run starts, not at its first snapshot, when the directory cannot be written.
void check_output_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw output_error(fmt::format("{}: cannot create the output directory: {}", dir, ec.message()));
  const std::string probe = dir + "/.sphtask_write_test";
  if (!std::ofstream(probe)) throw output_error(fmt::format("{}: the output directory is not writable", dir));
  std::filesystem::remove(probe, ec);
}

// Written whole under a temporary name, then renamed, like the snapshots.
void write_text_file(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out.flush()) throw output_error(fmt::format("{}: cannot write", tmp));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw output_error(fmt::format("{}: cannot write: {}", path, ec.message()));
}

// A new run replaces the snapshots an earlier run left under the same name, so that the last
// file in name order is always this run's newest.
void remove_old_snapshots(const std::string& dir, const std::string& basename) {
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    const std::size_t k = basename.size();
    if (name.size() == k + 10 && name.compare(0, k, basename) == 0 && name[k] == '_' &&
        name.compare(k + 5, 5, ".hdf5") == 0 &&
        std::all_of(name.begin() + k + 1, name.begin() + k + 5, [](char c) { return c >= '0' && c <= '9'; }))
      std::filesystem::remove(entry.path());
  }
}
}  // namespace

struct Engine::Impl : EngineState {
  using EngineState::EngineState;
};

namespace {

// The engine's scalar state in a checkpoint, byte for byte.
struct SavedEngine {
  double time, dt_next;
  std::int64_t steps;
  int dimension;
  std::array<double, 3> box;
  double run_start;
  std::int64_t run_first_step;
  int next_snapshot;
  double last_written, next_checkpoint;
};

std::string checkpoint_name(const std::string& dir, std::int64_t step) {
  return fmt::format("{}/checkpoint_{:010d}.hdf5", dir, step);
}

std::vector<std::filesystem::path> checkpoints_in(const std::string& dir) {
  std::vector<std::filesystem::path> found;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("checkpoint_", 0) == 0 && name.size() > 5 && name.substr(name.size() - 5) == ".hdf5")
      found.push_back(e.path());
  }
  std::sort(found.begin(), found.end());  // by step: the numbers have a fixed width
  return found;
}

// Keeps the two newest checkpoints of a directory.
void prune_checkpoints(const std::string& dir) {
  const std::vector<std::filesystem::path> found = checkpoints_in(dir);
  for (std::size_t k = 0; k + 2 < found.size(); ++k) std::filesystem::remove(found[k]);
}

}  // namespace

void Engine::write_checkpoint(const std::string& path, const RunPlan& plan) const {
  const EngineState& e = *impl_;
  const SavedEngine saved{e.time,      e.dt_next,       e.steps,         e.dimension,    e.box,
                          e.run_start, e.run_first_step, e.next_snapshot, e.last_written, e.next_checkpoint};
  const tasks::SolverState state = e.solver->save();
  const std::string scene = to_yaml(Scene{e.config, plan, {}});
  std::vector<io::NamedBytes> blobs;
  for (const auto& [name, bytes] : state) blobs.push_back({name, bytes});
  blobs.push_back({"engine/state", std::as_bytes(std::span(&saved, 1))});
  blobs.push_back({"engine/scene", std::as_bytes(std::span(scene.data(), scene.size()))});
  try {
    io::write_checkpoint_file(path, blobs);
  } catch (const io::OutputError& err) {
    throw output_error(err.what());
  }
}

Engine Engine::from_checkpoint(const std::string& path, RunPlan* plan, int threads) {
  tasks::SolverState state;
  try {
    state = io::read_checkpoint_file(path);
  } catch (const io::InputError& err) {
    throw input_error(err.what());
  }
  auto take = [&](const std::string& name) {
    const auto it = state.find(name);
    if (it == state.end()) throw input_error(fmt::format("{}: not an sphtask checkpoint (no {})", path, name));
    std::vector<std::byte> bytes = std::move(it->second);
    state.erase(it);
    return bytes;
  };
  const std::vector<std::byte> scene_bytes = take("engine/scene"), saved_bytes = take("engine/state");
  if (saved_bytes.size() != sizeof(SavedEngine))
    throw input_error(fmt::format("{}: engine/state has {} bytes, expected {}", path, saved_bytes.size(),
                                  sizeof(SavedEngine)));
  SavedEngine saved;
  std::memcpy(&saved, saved_bytes.data(), sizeof saved);
  Scene scene = detail::scene_from_yaml(
      std::string(reinterpret_cast<const char*>(scene_bytes.data()), scene_bytes.size()), path);
  if (threads >= 0) scene.config.scheduler.threads = threads;
  if (plan) *plan = scene.plan;
  auto impl = std::make_unique<Impl>(scene.config, saved.dimension, saved.box, state);
  impl->time = saved.time;
  impl->dt_next = saved.dt_next;
  impl->steps = saved.steps;
  impl->resumed = true;
  impl->run_start = saved.run_start;
  impl->run_first_step = saved.run_first_step;
  impl->next_snapshot = saved.next_snapshot;
  impl->last_written = saved.last_written;
  impl->next_checkpoint = saved.next_checkpoint;
  return Engine(std::move(impl));
}

std::string Engine::newest_checkpoint(const std::string& dir) {
  std::string newest;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("checkpoint_", 0) == 0 && name.size() > 5 && name.substr(name.size() - 5) == ".hdf5" &&
        e.path().string() > newest)
      newest = e.path().string();
  }
  return newest;
}

Engine::Engine(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Engine::~Engine() = default;
Engine::Engine(Engine&&) noexcept = default;
Engine& Engine::operator=(Engine&&) noexcept = default;

Engine Engine::from_file(const std::string& path, const Config& config) {
  io::InitialConditions ic;
  try {
    ic = io::read_ic(path);
  } catch (const io::InputError& e) {
    throw input_error(e.what());
  }
  return Engine(std::make_unique<Impl>(config, std::move(ic)));
}

Engine Engine::from_arrays(const ParticleArrays& arrays, const Config& config) {
  return Engine(std::make_unique<Impl>(config, detail::ic_from_arrays(arrays)));
}

int Engine::dimension() const { return impl_->dimension; }
std::size_t Engine::size() const { return impl_->particles().size(); }
double Engine::time() const { return impl_->time; }
std::int64_t Engine::steps() const { return impl_->steps; }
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

RunResult Engine::run(const RunPlan& plan, const RunObserver& observer, const std::string& used_parameters) {
  EngineState& e = *impl_;
  const bool resume = e.resumed;
  e.resumed = false;
  if (!resume) {
    e.run_start = e.time;
    e.run_first_step = e.steps;
    e.next_snapshot = 0;
    e.last_written = -unlimited;
    e.next_checkpoint = plan.checkpoint_dt > 0 ? e.time + plan.checkpoint_dt : unlimited;
  }
  if (plan.max_steps < 0 && !std::isfinite(plan.t_end)) throw input_error("run: give an end time or a step count");
  if (plan.t_end <= e.run_start)
    throw input_error(fmt::format("run: end time {} is not after the initial time {}", plan.t_end, e.run_start));
  if (plan.snapshot_dt < 0) throw input_error(fmt::format("run: snapshot interval {} is negative", plan.snapshot_dt));

  // Output times strictly inside (start, t_end) and still ahead; the initial and final states are
  // always written. Times count from the run's start, so a restarted run keeps the same ones.
  std::set<double> outputs;
  for (double t : plan.snapshot_times)
    if (t > e.time && t < plan.t_end) outputs.insert(t);
  if (plan.snapshot_dt > 0)
    for (std::int64_t k = 1;; ++k) {
      const double t = e.run_start + static_cast<double>(k) * plan.snapshot_dt;
      if (t >= plan.t_end || k > 1000000) break;
      if (t > e.time) outputs.insert(t);
    }

  check_output_dir(plan.output_dir);
  if (!resume) remove_old_snapshots(plan.output_dir, plan.basename);
  if (!used_parameters.empty()) write_text_file(plan.output_dir + "/used_parameters.yml", used_parameters);
  const bool checkpoints = plan.checkpoint_dt > 0 || plan.checkpoint_hours > 0 || observer.stop_requested;
  const std::string checkpoint_dir = plan.checkpoint_dir.empty() ? plan.output_dir + "/restart" : plan.checkpoint_dir;
  if (checkpoints) check_output_dir(checkpoint_dir);
  // A new run's checkpoints replace an earlier run's: one that went further would otherwise look
  // newer than this run's own and be the one --restart continues.
  if (checkpoints && !resume)
    for (const auto& old : checkpoints_in(checkpoint_dir)) std::filesystem::remove(old);

  auto snapshot = [&] {
    const std::string path = fmt::format("{}/{}_{:04d}.hdf5", plan.output_dir, plan.basename, e.next_snapshot++);
    write_snapshot(path);
    e.last_written = e.time;
    if (observer.on_snapshot) observer.on_snapshot(path, e.time);
  };
  RunResult result;
  auto checkpoint = [&] {
    result.checkpoint = checkpoint_name(checkpoint_dir, e.steps);
    write_checkpoint(result.checkpoint, plan);
    prune_checkpoints(checkpoint_dir);
    if (observer.on_checkpoint) observer.on_checkpoint(result.checkpoint, e.time);
  };

  if (!resume) snapshot();
  auto last_checkpoint_wall = std::chrono::steady_clock::now();
  while (e.time < plan.t_end && (plan.max_steps < 0 || e.steps - e.run_first_step < plan.max_steps)) {
    const double next_output = outputs.empty() ? plan.t_end : std::min(*outputs.begin(), plan.t_end);
    StepInfo info;
    try {
      info = e.step(next_output);
    } catch (const physics_error& err) {
      // Keep the state that went wrong for inspection, then stop with the diagnostic.
      const std::string path = fmt::format("{}/{}_failed.hdf5", plan.output_dir, plan.basename);
      try {
        write_snapshot(path);
      } catch (const error&) {
        throw err;
      }
      throw physics_error(fmt::format("{}; the last state is in {}", err.what(), path));
    }
    if (observer.on_step) observer.on_step(info);
    if (!outputs.empty() && e.time >= *outputs.begin()) {
      outputs.erase(outputs.begin());
      snapshot();
    }
    const bool stop = observer.stop_requested && observer.stop_requested();
    const bool due_time = e.time >= e.next_checkpoint;
    const bool due_wall = plan.checkpoint_hours > 0 &&
                          std::chrono::steady_clock::now() - last_checkpoint_wall >=
                              std::chrono::duration<double>(3600 * plan.checkpoint_hours);
    while (e.next_checkpoint <= e.time) e.next_checkpoint += plan.checkpoint_dt;
    if ((stop || due_time || due_wall) && e.time < plan.t_end) {
      checkpoint();
      last_checkpoint_wall = std::chrono::steady_clock::now();
    }
    if (stop) {
      result.stopped = true;
      return result;
    }
  }
  if (e.last_written != e.time) snapshot();
  return result;
}

FieldView Engine::field(std::string_view name) const {
  const tasks::Particles& p = impl_->particles();
  const std::size_t n = p.size();
  if (name == "u" || name == "P") {
    auto& out = name == "u" ? impl_->derived_u : impl_->derived_P;
    out.resize(n);
    const double g = impl_->config.eos.gamma;
    for (std::size_t i = 0; i < n; ++i)
      out[i] = name == "u" ? physics::internal_energy_from_entropy(p.A[i], p.rho[i], g)
                           : physics::pressure_from_entropy(p.A[i], p.rho[i], g);
    return {name, 1, {out.data(), nullptr, nullptr}, n};
  }
  FieldView view;
  bool unused = false;
  p.for_each_field([&](const tasks::FieldInfo& info, std::span<const tasks::Particles::Column* const> cols) {
    if (info.name != name) return;
    unused = cols[0]->empty();
    view = {info.name, info.ncomp, {}, n};
    for (int k = 0; k < info.ncomp; ++k) view.data[k] = cols[k]->data();
  });
  if (unused) throw error(fmt::format("field '{}' is not used by this scene's scheme", name));
  if (!view.data[0]) throw error(fmt::format("no field named '{}'", name));
  return view;
}

std::span<const std::int64_t> Engine::ids() const { return impl_->particles().id; }

std::vector<std::string> Engine::field_names() const {
  std::vector<std::string> names;
  impl_->particles().for_each_field(
      [&](const tasks::FieldInfo& info, std::span<const tasks::Particles::Column* const> cols) {
        if (!cols[0]->empty()) names.emplace_back(info.name);  // optional fields of other schemes
      });
  names.emplace_back("u");
  names.emplace_back("P");
  return names;
}

Totals Engine::totals() const {
  const tasks::Particles& p = impl_->particles();
  const int D = impl_->dimension;
  Totals t;
  for (std::size_t i = 0; i < p.size(); ++i) {
    double v2 = 0;
    for (int d = 0; d < D; ++d) {
      t.momentum[d] += p.m[i] * p.v[d][i];
      v2 += p.v[d][i] * p.v[d][i];
    }
    t.mass += p.m[i];
    t.kinetic += 0.5 * p.m[i] * v2;
    t.momentum_scale += p.m[i] * std::sqrt(v2);
    t.thermal += p.m[i] * physics::internal_energy_from_entropy(p.A[i], p.rho[i], impl_->config.eos.gamma);
  }
  return t;
}

void Engine::write_snapshot(const std::string& path) const { impl_->write_snapshot(path); }

void Engine::record_timeline(bool on) { impl_->recording = on; }

std::vector<TaskRecord> Engine::timeline() const {
  std::vector<TaskRecord> out;
  const auto& records = impl_->solver->timeline();
  const std::vector<std::size_t> particles = impl_->solver->node_particles();
  for (std::size_t k = 0; k < records.size(); ++k) {
    const tasks::TaskRecord& r = records[k];
    if (r.thread >= 0)
      out.push_back({tasks::task_kind_name(r.kind), static_cast<int>(k), r.a, r.b, particles[k], r.thread, r.t0, r.t1});
  }
  return out;
}

GraphStructure Engine::graph_structure() const {
  GraphStructure g;
  const auto& records = impl_->solver->timeline();
  const std::vector<std::size_t> particles = impl_->solver->node_particles();
  for (std::size_t k = 0; k < records.size(); ++k)
    g.nodes.push_back({tasks::task_kind_name(records[k].kind), static_cast<int>(k), records[k].a, records[k].b,
                       particles[k]});
  const auto& succ = impl_->solver->graph_successors();
  for (std::size_t k = 0; k < succ.size(); ++k)
    for (std::size_t s : succ[k]) g.edges.emplace_back(static_cast<int>(k), static_cast<int>(s));
  g.build = impl_->solver->grid_info().graph_builds;
  return g;
}

namespace {
GraphStats graph_stats_of(const tasks::GridInfo& g) {
  GraphStats s;
  s.cells = g.cells;
  s.blocks = g.blocks;
  s.nodes = g.graph_nodes;
  s.edges = g.graph.edges;
  s.pair_tasks = g.pair_tasks;
  s.build_seconds = g.graph.build_seconds;
  s.builds = g.graph_builds;
  for (int k = 0; k < static_cast<int>(tasks::TaskKind::count); ++k)
    s.nodes_per_kind.emplace_back(tasks::task_kind_name(static_cast<tasks::TaskKind>(k)), g.graph.nodes[k]);
  return s;
}

DryRun dry_run_of(std::unique_ptr<EngineState> impl) {
  DryRun d;
  const tasks::Particles& p = impl->particles();
  d.particles = p.size();
  d.dimension = impl->dimension;
  const tasks::GridInfo g = impl->solver->grid_info();
  d.graph = graph_stats_of(g);
  d.particle_bytes = p.bytes();
  // Per node and edge of a oneTBB continue_node graph, measured here on Debian 12's oneTBB 2021.8
  // (about 300 and 50 bytes); per sub-cell box and range; the sort's key, order and scratch column.
  const std::size_t cells = static_cast<std::size_t>(g.cells[0]) * g.cells[1] * g.cells[2];
  const std::size_t subcells = cells << d.dimension;
  d.predicted_bytes = d.particle_bytes + g.graph_nodes * 300 + g.graph.edges * 50 +
                      subcells * (sizeof(double) * (2 * d.dimension + 1) + 4) + d.particles * 24;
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

GraphStats Engine::graph_stats() const { return graph_stats_of(impl_->solver->grid_info()); }

MemoryStats Engine::memory() const {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return {impl_->particles().bytes(), static_cast<std::size_t>(usage.ru_maxrss) * 1024};
}

}  // namespace sphtask
