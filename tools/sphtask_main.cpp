// sphtask: run Gadget-2 SPH on an initial-conditions file (or the built-in Sod tube).
// A thin user of the public API; exit codes: 0 ok, 1 internal error, 2 bad input or options,
// 3 numerical failure at run time, 4 output could not be written.
#include <sphtask/engine.hpp>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <thread>

#include "default_scene.hpp"

namespace {

enum Exit { ok = 0, internal = 1, bad_input = 2, numerical = 3, output = 4 };

struct Options {
  std::string ic;
  int threads = 0;
  double t_end = sphtask::unlimited;
  std::int64_t steps = -1;
  double snapshot_dt = 0;
  std::vector<double> snapshot_times;
  std::string output_dir = "output";
  int default_res = 16;
  bool quiet = false;
  sphtask::Config config;
};

// CLI11's NonNegativeNumber prints its upper bound (DBL_MAX) in full; this says what is meant.
const CLI::Validator non_negative(
    [](std::string& value) {
      return !value.empty() && value[0] != '-' ? std::string() : "must be >= 0, not " + value;
    },
    ">= 0");

void add_options(CLI::App& app, Options& o) {
  // A missing or unreadable IC is reported by the reader, like every other bad file.
  app.add_option("-i,--ic", o.ic, "initial conditions (SWIFT/Gadget HDF5); none: the built-in 3D Sod tube");
  app.add_option("-t,--threads", o.threads, "worker threads (0: all cores)")->check(non_negative);
  app.add_option("--t-end", o.t_end, "end time (default for the built-in scene: 0.1)");
  app.add_option("--steps", o.steps, "maximum number of steps")->check(non_negative);
  app.add_option("--snapshot-dt", o.snapshot_dt, "time between snapshots (0: first and last only)")
      ->check(non_negative);
  app.add_option("--snapshot-times", o.snapshot_times, "explicit output times")->delimiter(',');
  app.add_option("-o,--output", o.output_dir, "output directory")->capture_default_str();
  app.add_option("--cfl", o.config.CFL_condition, "Courant factor")->capture_default_str();
  app.add_option("--eta", o.config.resolution_eta, "resolution_eta (h = eta (m/rho)^(1/D))")->capture_default_str();
  app.add_option("--alpha", o.config.viscosity_alpha, "artificial viscosity alpha")->capture_default_str();
  app.add_option("--gamma", o.config.gamma, "adiabatic index")->capture_default_str();
  app.add_option("--h-tolerance", o.config.h_tolerance, "relative tolerance of the h iteration")->capture_default_str();
  app.add_option("--dt-min", o.config.dt_min, "stop if the time step falls below this")->capture_default_str();
  app.add_option("--dt-max", o.config.dt_max, "largest time step");
  app.add_option("--block-particles", o.config.block_particles, "particles per task block")->capture_default_str();
  app.add_option("--default-res", o.default_res, "built-in scene: particles across the tube's dense side")
      ->capture_default_str();
  app.add_flag("-q,--quiet", o.quiet, "no progress lines");
  app.set_version_flag("--version", std::string(sphtask::version()));
}

class Progress {
 public:
  Progress(bool quiet, std::size_t n) : quiet_(quiet), n_(n) {}

  void step(const sphtask::StepInfo& s) {
    step_seconds_ += s.wall_seconds;
    updates_ += s.updates;
    ++steps_;
    if (s.h_capped > 0)
      fmt::print(stderr, "sphtask: warning: step {}: {} particles could not reach their target h within the cells "
                         "(fewer neighbours this step; the grid is rebuilt)\n", s.step, s.h_capped);
    const auto now = std::chrono::steady_clock::now();
    // Every step at first, then about once a second.
    if (quiet_ || (steps_ > 10 && now - last_ < std::chrono::seconds(1))) return;
    last_ = now;
    fmt::print("step {:6d}  t {:.6e}  dt {:.3e}  wall {:8.2f} ms  {:.3e} particles/s{}\n", s.step, s.time, s.dt,
               1e3 * s.wall_seconds, static_cast<double>(n_) / s.wall_seconds, s.rebuilt ? "  (re-sorted)" : "");
    std::fflush(stdout);
  }

  void summary(const sphtask::Engine& e, const sphtask::Totals& start, int threads, double total_seconds) const {
    const sphtask::MemoryStats m = e.memory();
    const sphtask::Totals end = e.totals();
    const sphtask::GraphStats g = e.graph_stats();
    const double n = static_cast<double>(e.size());
    fmt::print("done: {} steps to t = {:.6g} in {:.3f} s ({:.3f} s in steps): {:.3e} particle-updates/s on {} threads\n",
               steps_, e.time(), total_seconds, step_seconds_,
               step_seconds_ > 0 ? static_cast<double>(updates_) / step_seconds_ : 0.0, threads);
    fmt::print("memory: peak {:.1f} MiB ({:.0f} bytes/particle), particle arrays {:.1f} MiB ({:.0f} bytes/particle)\n",
               m.peak_rss_bytes / 1048576.0, m.peak_rss_bytes / n, m.particle_bytes / 1048576.0,
               m.particle_bytes / n);
    const double dp = std::hypot(end.momentum[0] - start.momentum[0], end.momentum[1] - start.momentum[1],
                                 end.momentum[2] - start.momentum[2]);
    fmt::print("conservation: E/E0 - 1 = {:.3e}, |P - P0| / sum m|v| = {:.3e}\n",
               (end.kinetic + end.thermal) / (start.kinetic + start.thermal) - 1,
               end.momentum_scale > 0 ? dp / end.momentum_scale : 0.0);
    fmt::print("graph: {} cells in {} blocks, {} nodes, {} edges, built {} time(s), last in {:.2f} ms\n",
               g.cells[0] * g.cells[1] * g.cells[2], g.blocks[0] * g.blocks[1] * g.blocks[2], g.nodes, g.edges,
               g.builds, 1e3 * g.build_seconds);
  }

 private:
  bool quiet_;
  std::size_t n_;
  std::int64_t steps_ = 0;
  std::uint64_t updates_ = 0;
  double step_seconds_ = 0;
  std::chrono::steady_clock::time_point last_{};
};

int fail(Exit code, const std::string& message) {
  fmt::print(stderr, "sphtask: error: {}\n", message);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sphtask: Gadget-2 entropy SPH on a oneTBB task graph"};
  Options o;
  add_options(app, o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(bad_input, e.what());
  }

  try {
    const auto t0 = std::chrono::steady_clock::now();
    std::optional<sphtask::ThreadAllowance> allowance;
    if (o.threads > 0) allowance.emplace(o.threads);
    o.config.threads = o.threads;

    sphtask::RunPlan plan;
    plan.output_dir = o.output_dir;
    plan.snapshot_dt = o.snapshot_dt;
    plan.snapshot_times = o.snapshot_times;
    plan.max_steps = o.steps;
    plan.t_end = o.t_end;
    std::string source = o.ic;
    if (o.ic.empty()) {
      source = fmt::format("built-in 3D Sod tube (res {})", o.default_res);
      if (o.steps < 0 && !std::isfinite(o.t_end)) plan.t_end = 0.1;
    } else if (o.steps < 0 && !std::isfinite(o.t_end)) {
      return fail(bad_input, "give --t-end or --steps");
    }

    sphtask::Engine engine = o.ic.empty()
                                 ? sphtask::Engine::from_arrays(sphtask::tools::sod_tube_3d(o.default_res, o.config.gamma), o.config)
                                 : sphtask::Engine::from_file(o.ic, o.config);
    const int threads = o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency());
    if (!o.quiet)
      fmt::print("sphtask {}: {}: {} particles, {}D, {} threads, t = {:.6g} -> {:.6g}, first dt {:.3e}\n",
                 sphtask::version(), source, engine.size(), engine.dimension(), threads, engine.time(), plan.t_end,
                 engine.next_dt());

    Progress progress(o.quiet, engine.size());
    const sphtask::Totals start = engine.totals();
    sphtask::RunObserver observer;
    observer.on_step = [&](const sphtask::StepInfo& s) { progress.step(s); };
    observer.on_snapshot = [&](const std::string& path, double t) {
      if (!o.quiet) fmt::print("snapshot {} at t = {:.6g}\n", path, t);
    };
    engine.run(plan, observer);
    if (!o.quiet)
      progress.summary(engine, start, threads,
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return ok;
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
