// sphtask: run SPH (Gadget-2 entropy SPH by default) from a parameter file, an initial-conditions file, or the built-in Sod tube.
// A thin user of the public API; exit codes: 0 ok, 1 internal error, 2 bad input or options,
// 3 numerical failure at run time, 4 output could not be written, 5 stopped by SIGINT, SIGTERM or
// SIGUSR1 after writing a checkpoint.
#include <sphtask/engine.hpp>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <thread>

#include "default_scene.hpp"
#include "task_output.hpp"

namespace {

enum Exit { ok = 0, internal = 1, bad_input = 2, numerical = 3, output = 4, stopped = 5 };

// Under mpirun: the run's ranks. Rank 0 prints; the others print only their own failures.
const sphtask::MpiSession* mpi = nullptr;
sphtask::Communicator world;
bool root() { return world.rank() == 0; }

// The first SIGINT, SIGTERM or SIGUSR1 asks the run to stop after the current step (with a
// checkpoint); a second signal, of any of the three, ends the process at once: the handler
// restores that signal's default action and raises it again, which kills the process as soon as
// the handler returns (the signal is blocked until then). SIGUSR1 is for MPI runs: mpirun passes it
// to every rank as it is, while its SIGTERM to the ranks is followed by SIGKILL one second later
// (OpenMPI's odls_base_sigkill_timeout), often before a step and a checkpoint are done.
volatile std::sig_atomic_t stop_signal = 0;
extern "C" void on_signal(int sig) {
  if (stop_signal != 0) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  stop_signal = sig;
}

struct Options {
  std::string params;                  // parameter file (positional)
  std::string ic;
  std::vector<std::string> overrides;  // -P Section:key=value, applied last
  std::vector<std::string> shorthand;  // the dedicated options below, as overrides
  int default_res = 16;
  bool quiet = false, dry_run = false;
  bool quiet_rank = false;  // -q as given (every rank's last line says what it sent)
  std::string timeline, timeline_steps, dump_graph, restart;
  bool restart_given = false;
  bool output_given = false;  // -o or Snapshots:output_dir on the command line
};

// CLI11's NonNegativeNumber prints its upper bound (DBL_MAX) in full; this says what is meant.
const CLI::Validator non_negative(
    [](std::string& value) {
      return !value.empty() && value[0] != '-' ? std::string() : "must be >= 0, not " + value;
    },
    ">= 0");

// A YAML single-quoted scalar: only ' itself needs doubling.
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

void add_options(CLI::App& app, Options& o) {
  app.add_option("params", o.params, "parameter file (YAML, SWIFT-style sections)");
  // A missing or unreadable IC is reported by the reader, like every other bad file.
  app.add_option("-i,--ic", o.ic, "initial conditions (SWIFT/Gadget HDF5); none: the built-in 3D Sod tube");
  app.add_option("-P,--param", o.overrides, "override a parameter: -P SPH:CFL_condition=0.05 (repeatable)")
      ->allow_extra_args(false);
  // Shorthands for the most used parameters: each becomes an override "Section:key=value".
  struct Shorthand {
    const char* flags;
    const char* key;
    const char* help;
    bool non_negative = false;
    bool text = false;  // taken literally (a path may hold ": " or "#", which YAML would parse)
  };
  std::string scheme_help = "SPH scheme:";
  for (const std::string& name : sphtask::schemes()) scheme_help += " " + name;
  for (const Shorthand& sh : {Shorthand{"-t,--threads", "Scheduler:threads", "worker threads (0: all cores)", true},
                              Shorthand{"--t-end", "TimeIntegration:time_end", "end time"},
                              Shorthand{"--steps", "TimeIntegration:max_steps", "maximum number of steps", true},
                              Shorthand{"--snapshot-dt", "Snapshots:delta_time", "time between snapshots", true},
                              Shorthand{"-o,--output", "Snapshots:output_dir", "output directory (default: output)", false, true},
                              Shorthand{"--cfl", "SPH:CFL_condition", "Courant factor (0.1)"},
                              Shorthand{"--eta", "SPH:resolution_eta", "resolution_eta, h = eta (m/rho)^(1/D) (1.2348)"},
                              Shorthand{"--alpha", "SPH:viscosity_alpha", "artificial viscosity alpha (0.8)"},
                              Shorthand{"--gamma", "EoS:gamma", "adiabatic index (5/3)"},
                              Shorthand{"--scheme", "SPH:scheme", ""},
                              Shorthand{"--kernel", "SPH:kernel", "cubic_spline | quintic_spline | wendland_c2 | wendland_c4 | wendland_c6"},
                              Shorthand{"--viscosity", "SPH:viscosity", "constant | balsara | morris_monaghan | cullen_dehnen"},
                              Shorthand{"--h-tolerance", "SPH:h_tolerance", "tolerance of the h iteration (1e-4)"},
                              Shorthand{"--dt-min", "TimeIntegration:dt_min", "stop below this time step (1e-10)"},
                              Shorthand{"--dt-max", "TimeIntegration:dt_max", "largest time step"},
                              Shorthand{"--block-particles", "Scheduler:block_particles", "particles per task block (256)"},
                              Shorthand{"--checkpoint-dt", "Restarts:delta_time", "simulation time between checkpoints", true},
                              Shorthand{"--checkpoint-hours", "Restarts:delta_hours", "wall-clock hours between checkpoints", true}}) {
    const std::string key = sh.key;
    const std::string help = key == "SPH:scheme" ? scheme_help + " (gadget2 is the default)" : sh.help;
    const bool text = sh.text;
    CLI::Option* opt = app.add_option_function<std::string>(
        sh.flags, [&o, key, text](const std::string& v) { o.shorthand.push_back(key + "=" + (text ? quoted(v) : v)); },
        help + "  [" + key + "]");
    if (sh.non_negative) opt->check(non_negative);
  }
  app.add_option("--snapshot-times", [&o](const std::vector<std::string>& v) {
      std::string list = "Snapshots:output_times=[";
      for (std::size_t k = 0; k < v.size(); ++k) list += (k ? "," : "") + v[k];
      o.shorthand.push_back(list + "]");
      return true;
    }, "explicit output times  [Snapshots:output_times]")
      ->delimiter(',')
      // one argument (a positional parameter file may follow), split at the commas into any number
      ->expected(1, CLI::detail::expected_max_vector_size)
      ->allow_extra_args(false);
  app.add_option("--default-res", o.default_res, "built-in scene: particles across the tube's dense side")
      ->capture_default_str()
      ->check(CLI::Range(2, 1000));
  app.add_flag_callback("--global-dt", [&o] { o.shorthand.push_back("TimeIntegration:global_time_step=1"); },
                        "one shared time step instead of individual ones  [TimeIntegration:global_time_step]");
  app.add_option_function<std::string>(
      "--restart",
      [&o](const std::string& dir) {
        o.restart = dir;
        o.restart_given = true;
      },
      "continue from the newest checkpoint in this directory (outputs go beside it)");
  app.add_option("--timeline", o.timeline, "write every task node's thread and start/end time to this CSV");
  app.add_option("--timeline-steps", o.timeline_steps, "steps to record: A:B, A: or A (default: all)");
  app.add_option("--dump-graph", o.dump_graph, "write the task graph as Graphviz DOT");
  app.add_flag("--dry-run", o.dry_run, "check the IC and parameters, print the graph size and memory, run nothing");
  app.add_flag("-q,--quiet", o.quiet, "no progress lines");
  app.set_version_flag("--version", std::string(sphtask::version()));
}

// "1 h 02 min", "3 min 05 s", "12 s": a wall-clock estimate, to the precision it has.
std::string duration_text(double seconds) {
  const auto s = static_cast<long long>(std::llround(std::max(seconds, 0.0)));
  if (s >= 3600) return fmt::format("{} h {:02d} min", s / 3600, static_cast<int>(s % 3600 / 60));
  if (s >= 60) return fmt::format("{} min {:02d} s", s / 60, static_cast<int>(s % 60));
  return fmt::format("{} s", s);
}

class Progress {
 public:
  // The run goes from t0 to t_end (or max_steps steps, if that comes first; -1: no limit).
  Progress(bool quiet, double t0, double t_end, std::int64_t max_steps)
      : quiet_(quiet), t0_(t0), t_end_(t_end), max_steps_(max_steps) {}

  void step(const sphtask::StepInfo& s) {
    step_seconds_ += s.wall_seconds;
    last_time_ = s.time;
    updates_ += s.updates;
    h_recomputed_ += s.h_recomputed;
    h_extrapolated_ += s.h_extrapolated;
    sorts_ += s.rebuilt;
    ++steps_;
    if (s.h_capped > 0)
      fmt::print(stderr, "sphtask: warning: step {}: {} particles could not reach their target h within the cells "
                         "(fewer neighbours this step; the grid is rebuilt)\n", s.step, s.h_capped);
    const auto now = std::chrono::steady_clock::now();
    // Every step at first, then about once a second.
    if (quiet_ || (steps_ > 10 && now - last_ < std::chrono::seconds(1))) return;
    last_ = now;
    fmt::print("step {:6d}  t {:.6e}  dt {:.3e}  bins {:2d}-{:2d}  updated {:9d}  wall {:8.2f} ms  {:.3e} updates/s{}{}\n",
               s.step, s.time, s.dt, s.min_bin, s.max_bin, s.updates, 1e3 * s.wall_seconds,
               static_cast<double>(s.updates) / s.wall_seconds, s.rebuilt ? "  (re-sorted)" : "", eta(now));
    std::fflush(stdout);
  }

  // "  41.2% done, ~1 min 05 s left": the fraction of the simulated time (or of the steps, if the
  // step limit comes first) and the wall time left at the rate so far.
  std::string eta(std::chrono::steady_clock::time_point now) const {
    double done = std::isfinite(t_end_) && t_end_ > t0_ ? (last_time_ - t0_) / (t_end_ - t0_) : 0;
    if (max_steps_ > 0) done = std::max(done, static_cast<double>(steps_) / static_cast<double>(max_steps_));
    done = std::min(done, 1.0);
    if (!(done > 0)) return "";
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    return fmt::format("  {:.1f}% done, ~{} left", 100 * done, duration_text(elapsed * (1 - done) / done));
  }

  void summary(const sphtask::Engine& e, const sphtask::Totals& start, const sphtask::Totals& end, int threads,
               double total_seconds) const {
    const sphtask::MemoryStats m = e.memory();
    const sphtask::GraphStats g = e.graph_stats();
    const double n = static_cast<double>(e.size());
    fmt::print("done: {} steps to t = {:.6g} in {:.3f} s ({:.3f} s in steps): {:.3e} particle-updates/s on {} threads\n",
               steps_, e.time(), total_seconds, step_seconds_,
               step_seconds_ > 0 ? static_cast<double>(updates_) / step_seconds_ : 0.0, threads);
    // Counts that do not depend on the machine: the work done, to compare runs and codes by.
    fmt::print("work: {} particle updates, {} densities recomputed by the h iteration ({:.2f} per update; {} last "
               "Newton steps extrapolated instead), {} re-sorts into cells\n",
               updates_, h_recomputed_, updates_ > 0 ? static_cast<double>(h_recomputed_) / updates_ : 0.0,
               h_extrapolated_, sorts_);
    fmt::print("memory: peak {:.1f} MiB ({:.0f} bytes/particle), particle arrays {:.1f} MiB ({:.0f} bytes/particle)\n",
               m.peak_rss_bytes / 1048576.0, m.peak_rss_bytes / n, m.particle_bytes / 1048576.0,
               m.particle_bytes / n);
    const double dp = std::hypot(end.momentum[0] - start.momentum[0], end.momentum[1] - start.momentum[1],
                                 end.momentum[2] - start.momentum[2]);
    fmt::print("conservation: E/E0 - 1 = {:.3e}, |P - P0| / sum m|v| = {:.3e}\n",
               (end.kinetic + end.thermal) / (start.kinetic + start.thermal) - 1,
               end.momentum_scale > 0 ? dp / end.momentum_scale : 0.0);
    fmt::print("graph: {} cells in {} blocks, {} nodes, {} edges, built {} time(s), last in {:.2f} ms; estimated "
               "work/critical path {:.1f}{}\n",
               g.cells[0] * g.cells[1] * g.cells[2], g.blocks[0] * g.blocks[1] * g.blocks[2], g.nodes, g.edges,
               g.builds, 1e3 * g.build_seconds, g.parallelism,
               g.prioritised ? ", so ready nodes run longest path first" : "");
  }

 private:
  bool quiet_;
  double t0_, t_end_;
  std::int64_t max_steps_;
  double last_time_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::int64_t steps_ = 0;
  std::uint64_t updates_ = 0;
  std::uint64_t h_recomputed_ = 0;
  std::uint64_t h_extrapolated_ = 0;
  std::int64_t sorts_ = 0;
  double step_seconds_ = 0;
  std::chrono::steady_clock::time_point last_{};
};

void print_dry_run(const std::string& source, const sphtask::DryRun& d) {
  const sphtask::GraphStats& g = d.graph;
  fmt::print("dry run: {}: {} particles, {}D; inputs and parameters are valid\n", source, d.particles, d.dimension);
  fmt::print("cells {} x {} x {} in {} x {} x {} blocks, {} pair tasks per phase\n", g.cells[0], g.cells[1], g.cells[2],
             g.blocks[0], g.blocks[1], g.blocks[2], g.pair_tasks);
  fmt::print("graph: {} nodes, {} edges;", g.nodes, g.edges);
  for (const auto& [kind, count] : g.nodes_per_kind) fmt::print(" {} {}", kind, count);
  fmt::print("\npredicted memory: {:.1f} MiB peak resident ({:.0f} bytes/particle): this dry run's {:.1f} MiB "
             "(particle arrays {:.1f} MiB) and the run's sort and output buffers\n",
             d.predicted_bytes / 1048576.0, d.predicted_bytes / static_cast<double>(d.particles),
             d.dry_run_rss / 1048576.0, d.particle_bytes / 1048576.0);
}

// Across ranks: a failure every rank sees alike (they all read the same input and share every
// decision) is reported once, by rank 0, and every rank exits with its code; a failure of one
// rank alone is reported by that rank, naming it, and ends every rank (MPI_Abort), so that none
// waits for a rank that is gone.
int fail(Exit code, const std::string& message) {
  if (world.size() > 1 && !mpi->all_fail_together(5.0)) {
    fmt::print(stderr, "sphtask: error (rank {} of {}): {}\n", world.rank(), world.size(), message);
    std::fflush(stderr);
    mpi->abort(code);
  }
  if (root()) fmt::print(stderr, "sphtask: error: {}\n", message);
  return code;
}

void warn(const std::string& message) {
  if (root()) fmt::print(stderr, "sphtask: warning: {}\n", message);
}

// Across ranks each writes its own timeline: tl.csv becomes tl.rank0.csv, tl.rank1.csv, ...
std::string timeline_path(const std::string& path) {
  if (world.size() == 1) return path;
  const std::filesystem::path p(path);
  return (p.parent_path() / fmt::format("{}.rank{}{}", p.stem().string(), world.rank(), p.extension().string())).string();
}

// The run itself, the same for a new engine and a restarted one.
int run(const Options& o, sphtask::Engine& engine, const sphtask::Scene& scene, const std::string& source,
        std::chrono::steady_clock::time_point t0) {
  if (scene.plan.t_end <= engine.time())
    return fail(bad_input, fmt::format("{}: --t-end {} (TimeIntegration:time_end) is not after the initial time {}",
                                       source, scene.plan.t_end, engine.time()));
  const int threads = scene.config.scheduler.threads;
  const int used_threads = threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
  if (!o.quiet)
    fmt::print("sphtask {}: {}: {} particles, {}D, {} threads, t = {:.6g} -> {:.6g}, first dt {:.3e}, output {}\n",
               sphtask::version(), source, engine.size(), engine.dimension(), used_threads, engine.time(),
               scene.plan.t_end, engine.next_dt(), scene.plan.output_dir);
  for (const std::string& notice : engine.notices()) warn(notice);

  if (!o.dump_graph.empty() && root()) {
    const std::string summary = sphtask::tools::write_graph_dot(engine.graph_structure(), o.dump_graph);
    if (!o.quiet) fmt::print("graph {}: {}\n", o.dump_graph, summary);
  }
  std::optional<sphtask::tools::TimelineWriter> timeline;
  if (!o.timeline.empty()) timeline.emplace(timeline_path(o.timeline), o.timeline_steps);
  if (timeline && timeline->wants(1)) engine.record_timeline(true);

  Progress progress(o.quiet, engine.time(), scene.plan.t_end, scene.plan.max_steps);
  const sphtask::Totals start = engine.totals();
  sphtask::RunObserver observer;
  observer.on_step = [&](const sphtask::StepInfo& s) {
    progress.step(s);
    if (!timeline) return;
    if (timeline->wants(s.step)) timeline->write(engine, s.step);
    engine.record_timeline(timeline->wants(s.step + 1));
  };
  observer.on_snapshot = [&](const std::string& path, double t) {
    if (!o.quiet) fmt::print("snapshot {} at t = {:.6g}\n", path, t);
  };
  observer.on_checkpoint = [&](const std::string& path, double t) {
    if (!o.quiet) fmt::print("checkpoint {} at t = {:.6g}\n", path, t);
  };
  observer.stop_requested = [] { return stop_signal != 0; };
  observer.on_notice = [](const std::string& message) { warn(message); };
  sphtask::RunResult result;
  try {
    result = engine.run(scene.plan, observer, sphtask::to_yaml(scene));
  } catch (const sphtask::physics_error& e) {
    return fail(numerical, fmt::format("{}: {}", source, e.what()));
  }
  const sphtask::Totals end = engine.totals();  // (collective)
  if (result.stopped) {
    if (root())
      fmt::print(stderr, "sphtask: stopped by signal {} at t = {:.6g} (step {}); continue with --restart {}\n",
               static_cast<int>(stop_signal), engine.time(), engine.steps(),
               result.checkpoint.substr(0, result.checkpoint.rfind('/')));
    return stopped;
  }
  if (!o.quiet)
    progress.summary(engine, start, end, used_threads,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  const sphtask::CommunicationStats c = engine.communication();
  if (c.ranks > 1 && !o.quiet_rank) {
    const double steps = std::max<double>(1, static_cast<double>(engine.steps_in_run()));
    const sphtask::MemoryStats m = engine.memory();
    fmt::print("rank {} of {}: sent {:.3f} MiB in {} messages ({:.1f} KiB and {:.1f} messages a step), {:.3f} s in "
               "communication; blocks partitioned by {}, {} repartition(s); particle arrays {:.1f} MiB, peak {:.1f} MiB\n",
               c.rank, c.ranks, c.bytes / 1048576.0, c.messages, c.bytes / 1024.0 / steps, c.messages / steps, c.seconds,
               c.metis ? "METIS" : "runs of blocks", c.repartitions, m.particle_bytes / 1048576.0,
               m.peak_rss_bytes / 1048576.0);
  }
  return ok;
}

// --restart DIR: the newest complete checkpoint's engine and run (an unreadable newest one is
// skipped, saying so). The command line may change the run's end, outputs and checkpoints, and
// the thread count (results do not depend on it), not the physics; --steps counts from here;
// outputs go beside DIR unless -o says where.
int restart(const Options& o, const std::vector<std::string>& overrides) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.restart.empty()) return fail(bad_input, "--restart: give the directory of the checkpoints");
  if (!o.params.empty() || !o.ic.empty())
    return fail(bad_input, "--restart continues the checkpoint's run with its own initial conditions and parameters; "
                           "-i and a parameter file cannot be given with it");
  const std::vector<std::string> found = sphtask::Engine::checkpoints(o.restart);
  if (found.empty()) return fail(bad_input, fmt::format("{}: no checkpoint to restart from", o.restart));
  sphtask::Scene probe;  // the overrides on their own: the thread count, and what they set
  sphtask::apply_overrides(probe, overrides);
  const int threads = probe.config.scheduler.threads;
  std::optional<sphtask::ThreadAllowance> allowance;
  if (threads > 0) allowance.emplace(threads);
  sphtask::RunPlan plan;
  std::optional<sphtask::Engine> engine;
  std::string checkpoint;
  for (const std::string& path : found) {
    try {
      engine.emplace(sphtask::Engine::from_checkpoint(path, &plan, threads > 0 ? threads : -1, world));
      checkpoint = path;
      break;
    } catch (const sphtask::input_error& e) {
      if (&path == &found.back()) throw;
      warn(fmt::format("{}; continuing from the previous checkpoint instead", e.what()));
    }
  }
  const sphtask::Scene saved{engine->config(), plan, {}};
  sphtask::Scene scene = saved;
  sphtask::apply_overrides(scene, overrides);
  for (const std::string& key : sphtask::changed_parameters(saved, scene))
    if (!sphtask::may_change_on_restart(key))
      return fail(bad_input, fmt::format("{}: {} cannot change when a run continues (the checkpoint has the run's "
                                         "physics and numerics; the end, the outputs, the checkpoints and the "
                                         "threads may change)",
                                         checkpoint, key));
  if (!o.output_given) {
    // Beside the checkpoints' directory when they were the run's own OUT/restart: a copied run
    // directory continues in the copy.
    const std::filesystem::path dir = std::filesystem::absolute(o.restart).lexically_normal();
    const std::filesystem::path up = (dir.filename().empty() ? dir.parent_path() : dir).parent_path();
    if (plan.checkpoint_dir.empty()) scene.plan.output_dir = up.string();
  }
  scene.plan.checkpoint_dir = o.restart;
  // --steps counts from here; a new end alone ends the saved run's step limit.
  if (probe.plan.max_steps >= 0) scene.plan.max_steps = engine->steps_in_run() + probe.plan.max_steps;
  else if (std::isfinite(probe.plan.t_end)) scene.plan.max_steps = -1;
  return run(o, *engine, scene, "restart from " + checkpoint, t0);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sphtask: SPH on a oneTBB task graph (Gadget-2 entropy SPH by default)"};
  Options o;
  add_options(app, o);
  const sphtask::MpiSession session;  // MPI, if mpirun started this process
  mpi = &session;
  world = session.world();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(bad_input, e.what());
  }
  o.quiet_rank = o.quiet;
  if (!root()) o.quiet = true;  // one rank's progress lines

  // From here on a signal stops the run after its current (or first) step, with a checkpoint. A
  // file-size limit (ulimit -f) is a write error, not a signal that kills the process.
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGUSR1, on_signal);
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    const auto t0 = std::chrono::steady_clock::now();
    // Defaults, then the parameter file, then the shorthand options, then -P.
    std::vector<std::string> overrides = o.shorthand;
    overrides.insert(overrides.end(), o.overrides.begin(), o.overrides.end());
    for (const std::string& ov : overrides) o.output_given |= ov.rfind("Snapshots:output_dir=", 0) == 0;
    if (o.restart_given) return restart(o, overrides);
    sphtask::Scene scene;
    if (!o.params.empty()) scene = sphtask::load_scene(o.params);
    sphtask::apply_overrides(scene, overrides);
    if (!o.ic.empty()) scene.ic_file = o.ic;
    const bool builtin = scene.ic_file.empty();
    if (builtin && !o.params.empty()) return fail(bad_input, o.params + ": InitialConditions:file_name is not set");
    if (builtin && scene.plan.max_steps < 0 && !std::isfinite(scene.plan.t_end)) scene.plan.t_end = 0.1;
    if (scene.plan.max_steps < 0 && !std::isfinite(scene.plan.t_end))
      return fail(bad_input, "give --t-end or --steps (TimeIntegration:time_end or max_steps)");

    const int threads = scene.config.scheduler.threads;
    std::optional<sphtask::ThreadAllowance> allowance;
    if (threads > 0) allowance.emplace(threads);
    const std::string source =
        builtin ? fmt::format("built-in 3D Sod tube (res {})", o.default_res) : scene.ic_file;
    auto arrays = [&] { return sphtask::tools::sod_tube_3d(o.default_res, scene.config.eos.gamma); };

    if (o.dry_run) {
      const sphtask::DryRun d = builtin ? sphtask::dry_run(arrays(), scene.config)
                                        : sphtask::dry_run(scene.ic_file, scene.config);
      if (root()) print_dry_run(source, d);
      return ok;
    }

    try {
      sphtask::Engine engine = builtin ? sphtask::Engine::from_arrays(arrays(), scene.config, world)
                                       : sphtask::Engine::from_file(scene.ic_file, scene.config, world);
      return run(o, engine, scene, source, t0);
    } catch (const sphtask::physics_error& e) {  // in the first density pass
      return fail(numerical, fmt::format("{}: {}", source, e.what()));
    }
  } catch (const sphtask::input_error& e) {
    return fail(bad_input, e.what());
  } catch (const sphtask::physics_error& e) {
    return fail(numerical, e.what());
  } catch (const sphtask::output_error& e) {
    return fail(output, e.what());
  } catch (const std::exception& e) {
    return fail(internal, e.what());
  }
}

