// The run loop: Engine::run writes snapshots at the output times and checkpoints as the plan asks,
// holding a lock on its output directory. Everything that can fail is checked before the first
// step, and an earlier run's files are replaced only once this run's first snapshot is written.
#include <sphtask/engine.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <vector>

#include "engine_state.hpp"
#include "io/durable_file.hpp"
#include "io/error.hpp"
#include "io/xdmf_writer.hpp"
#include "output_lock.hpp"
#include "run_files.hpp"
#include "run_logs.hpp"

namespace sphtask {

namespace fs = std::filesystem;

namespace {

// The first time start + k dt after t (k >= 1), or infinity without a schedule. k comes from a
// division, corrected for its round-off; a dt below one ulp of t makes every step due.
double next_on_schedule(double start, double dt, double t) {
  if (!(dt > 0)) return unlimited;
  double k = std::max(1.0, std::floor((t - start) / dt) + 1);
  for (int guard = 0; guard < 4 && start + k * dt <= t; ++guard) k += 1;
  for (int guard = 0; guard < 4 && k > 1 && start + (k - 1) * dt > t; ++guard) k -= 1;
  const double next = start + k * dt;
  return next > t ? next : std::nextafter(t, unlimited);
}

// How many times a schedule of step dt fires in (start, end): a bound for the refusal and notice.
double count_on_schedule(double start, double dt, double end) {
  return dt > 0 && std::isfinite(end) ? std::floor((end - start) / dt) : 0;
}

// The plan's numbers, checked before anything is written. Throws input_error naming the key.
void check_plan(const RunPlan& plan, double start, std::int64_t particles, const RunObserver& observer) {
  if (plan.max_steps < 0 && !std::isfinite(plan.t_end)) throw input_error("run: give an end time or a step count");
  if (!(plan.t_end > start))
    throw input_error(fmt::format("run: end time {} (TimeIntegration:time_end) is not after the initial time {}",
                                  plan.t_end, start));
  if (!(plan.snapshot_dt >= 0))
    throw input_error(fmt::format("run: Snapshots:delta_time = {} must be >= 0 (0: no snapshots in between)",
                                  plan.snapshot_dt));
  if (plan.compression < 0 || plan.compression > 9)
    throw input_error(fmt::format("run: Snapshots:compression = {} must be a deflate level 0-9 (0: none)",
                                  plan.compression));
  if (!(plan.statistics_dt >= 0))
    throw input_error(fmt::format("run: Statistics:delta_time = {} must be >= 0 (0: a hundredth of the run)",
                                  plan.statistics_dt));
  if (!(plan.checkpoint_dt >= 0) || !(plan.checkpoint_hours >= 0))
    throw input_error(fmt::format("run: Restarts:delta_time = {} and Restarts:delta_hours = {} must be >= 0 (0: off)",
                                  plan.checkpoint_dt, plan.checkpoint_hours));
  // A snapshot holds ~14 doubles per particle (coordinates, velocities, masses, h, rho, u, P, A, ids).
  const double bytes = 14.0 * 8 * static_cast<double>(particles) + (1 << 20);
  const double snapshots = count_on_schedule(start, plan.snapshot_dt, plan.t_end);
  if (snapshots > static_cast<double>(max_snapshots))
    throw input_error(fmt::format(
        "run: Snapshots:delta_time = {} asks for {:.3g} snapshots between t = {} and {} (about {:.3g} GiB); at most {}",
        plan.snapshot_dt, snapshots, start, plan.t_end, snapshots * bytes / 1073741824.0, max_snapshots));
  const double checkpoints = count_on_schedule(start, plan.checkpoint_dt, plan.t_end);
  if (checkpoints > static_cast<double>(max_snapshots))
    throw input_error(fmt::format("run: Restarts:delta_time = {} asks for {:.3g} checkpoints between t = {} and {}; at most {}",
                                  plan.checkpoint_dt, checkpoints, start, plan.t_end, max_snapshots));
  if (snapshots > 1000 && observer.on_notice) {
    const std::int64_t free = io::free_bytes(plan.output_dir.empty() ? "." : plan.output_dir);
    observer.on_notice(fmt::format("Snapshots:delta_time = {} asks for {:.0f} snapshots of about {:.1f} MiB each "
                                   "({:.1f} GiB{})",
                                   plan.snapshot_dt, snapshots, bytes / 1048576.0, snapshots * bytes / 1073741824.0,
                                   free >= 0 ? fmt::format("; {:.1f} GiB free", static_cast<double>(free) / 1073741824.0)
                                             : std::string()));
  }
}

// BASENAME.xmf beside the snapshots, for ParaView and VisIt, rewritten after each one. Each
// snapshot's grid is read from its file once (a run of 10^5 snapshots must not reread them all
// each time); a continued run starts from the earlier run's snapshots on disk.
class XdmfIndex {
 public:
  explicit XdmfIndex(const RunPlan& plan) : plan_(plan) {}
  // After each snapshot: the first time, every snapshot of the directory in order (a continued
  // run's earlier ones, then this one), afterwards the new one.
  void add(const std::string& snapshot) {
    try {
      if (started_) grids_.push_back(io::xdmf_grid(snapshot));
      else
        for (const fs::path& p : detail::snapshots_in(plan_.output_dir, plan_.basename))
          grids_.push_back(io::xdmf_grid(p.string()));
      started_ = true;
      io::write_xdmf((fs::path(plan_.output_dir) / (plan_.basename + ".xmf")).string(), grids_);
    } catch (const io::OutputError& e) {
      throw output_error(e.what());
    } catch (const io::InputError& e) {
      throw output_error(e.what());
    }
  }

 private:
  const RunPlan& plan_;
  bool started_ = false;
  std::vector<std::string> grids_;
};
}  // namespace

RunResult Engine::run(const RunPlan& plan, const RunObserver& observer, const std::string& used_parameters) {
  EngineState& e = *impl_;
  // Across ranks every rank runs this loop alike (its decisions read only what all ranks share),
  // and rank 0 alone touches the output directory.
  const bool root = e.root();
  const bool resume = e.resumed;
  const double start = resume ? e.run_start : e.time;
  check_plan(plan, start, static_cast<std::int64_t>(e.solver->size()), observer);

  // Directories, the lock, the run's identity: all before anything is written or removed.
  const bool periodic_checkpoints = plan.checkpoint_dt > 0 || plan.checkpoint_hours > 0;
  const bool checkpoints = periodic_checkpoints || observer.stop_requested;
  const std::string checkpoint_dir = plan.checkpoint_dir.empty() ? plan.output_dir + "/restart" : plan.checkpoint_dir;
  if (root) detail::prepare_output_dir(plan.output_dir);
  if (root && checkpoints) detail::check_can_create(checkpoint_dir);
  if (resume && root) {
    const std::optional<std::uint64_t> last = detail::OutputLock::last_run(plan.output_dir);
    if (last && *last != e.run_id)
      throw input_error(fmt::format(
          "{}: holds the outputs of another run ({:016x}) than the checkpoint's ({:016x}); continue it into "
          "another directory (-o)",
          plan.output_dir, *last, e.run_id));
  } else if (!resume) {
    e.run_id = detail::new_run_id();  // (rank 0's is the one written)
  }
  std::optional<detail::OutputLock> lock;
  if (root) lock.emplace(plan.output_dir, e.run_id);
  std::optional<detail::OutputLock> checkpoint_lock;
  if (root && checkpoints && fs::weakly_canonical(checkpoint_dir).parent_path() != fs::weakly_canonical(plan.output_dir) &&
      fs::exists(checkpoint_dir))
    checkpoint_lock.emplace(checkpoint_dir, e.run_id);
  // A new run's outputs replace an earlier run's: set aside now, removed once this run has
  // written its first snapshot (and put back if it fails before).
  detail::ReplacedFiles replaced;
  if (!resume && root) {
    const std::vector<fs::path> snapshots = detail::snapshots_in(plan.output_dir, plan.basename);
    std::vector<fs::path> others = detail::failed_snapshot(plan.output_dir, plan.basename);
    for (const char* name : {detail::timesteps_file, detail::statistics_file})
      if (fs::exists(fs::path(plan.output_dir) / name)) others.push_back(fs::path(plan.output_dir) / name);
    const std::vector<fs::path> old_checkpoints =
        checkpoints && fs::exists(checkpoint_dir) ? detail::checkpoint_files(checkpoint_dir) : std::vector<fs::path>{};
    if (observer.on_notice && !(snapshots.empty() && others.empty() && old_checkpoints.empty()))
      observer.on_notice(detail::replacing_notice(plan.output_dir, snapshots, others, old_checkpoints));
    replaced.set_aside(snapshots);
    replaced.set_aside(others);
    replaced.set_aside(old_checkpoints);
  }

  e.resumed = false;
  e.plan = plan;
  if (!resume) {
    e.run_start = e.time;
    e.run_first_step = e.steps;
    e.next_snapshot = 0;
    e.last_written = -unlimited;
  }
  e.next_checkpoint = next_on_schedule(e.run_start, plan.checkpoint_dt, e.time);
  if (root && !used_parameters.empty()) io::write_text_file(plan.output_dir + "/used_parameters.yml", used_parameters);
  std::optional<detail::RunLogs> logs;
  if (root) logs.emplace(plan.output_dir, resume);
  const auto wall_start = std::chrono::steady_clock::now();
  const double statistics_dt = plan.statistics_dt > 0 ? plan.statistics_dt
                               : std::isfinite(plan.t_end) ? (plan.t_end - start) / 100
                                                           : 0;
  double last_statistics = resume ? e.time : -unlimited;  // (continued: the schedule goes on from here)
  auto statistics = [&](bool synchronised) {
    const Totals t = totals();  // (collective)
    if (logs)
      logs->statistics(e.steps, e.time, synchronised, t,
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
    last_statistics = e.time;
  };
  // (without a schedule: every step)
  auto statistics_due = [&] {
    return !(statistics_dt > 0) || e.time >= next_on_schedule(start, statistics_dt, last_statistics);
  };

  // Output times strictly inside (start, t_end), explicit or on the schedule start + k dt; the
  // initial and final states are always written.
  std::vector<double> explicit_times;
  for (double t : plan.snapshot_times)
    if (t > start && t < plan.t_end) explicit_times.push_back(t);
  std::sort(explicit_times.begin(), explicit_times.end());
  auto next_output = [&] {
    const auto it = std::upper_bound(explicit_times.begin(), explicit_times.end(), e.time);
    return std::min({it == explicit_times.end() ? unlimited : *it,
                     next_on_schedule(e.run_start, plan.snapshot_dt, e.time), plan.t_end});
  };

  XdmfIndex xdmf(plan);
  auto snapshot = [&] {
    const std::string path = detail::snapshot_name(plan.output_dir, plan.basename, e.next_snapshot);
    write_snapshot(path);
    ++e.next_snapshot;
    e.last_written = e.time;
    if (root) {
      replaced.discard();
      xdmf.add(path);
    }
    if (observer.on_snapshot) observer.on_snapshot(path, e.time);
  };
  RunResult result;
  auto checkpoint = [&] {
    if (root) detail::prepare_output_dir(checkpoint_dir);
    result.checkpoint = detail::checkpoint_name(checkpoint_dir, e.steps);
    write_checkpoint(result.checkpoint, plan);
    if (root) detail::keep_newest_checkpoints(checkpoint_dir, 2);
    if (observer.on_checkpoint) observer.on_checkpoint(result.checkpoint, e.time);
  };

  if (!resume) {
    snapshot();
    statistics(true);
  }
  auto last_checkpoint_wall = std::chrono::steady_clock::now();
  auto finished = [&] { return e.time >= plan.t_end || (plan.max_steps >= 0 && e.steps - e.run_first_step >= plan.max_steps); };
  while (!finished()) {
    const double output = next_output();
    StepInfo info;
    try {
      info = e.step(output);
    } catch (const physics_error& err) {
      // Keep the state that went wrong for inspection, then stop with the diagnostic.
      const std::string path = detail::failed_snapshot_name(plan.output_dir, plan.basename);
      try {
        write_snapshot(path);
      } catch (const error&) {
        throw err;
      }
      throw physics_error(fmt::format("{}; the last state is in {}", err.what(), path));
    }
    if (observer.on_step) observer.on_step(info);
    if (logs) logs->step(info);
    if (statistics_due() || finished()) statistics(info.synchronised);
    if (e.time >= output && e.time < plan.t_end) snapshot();
    // A signal may reach the ranks in different steps: they stop together (one reduction a step).
    const bool stop = e.comm.any(observer.stop_requested && observer.stop_requested());
    if (finished()) break;  // a stop asked for during the last step: the run ends as planned
    const bool due_time = e.time >= e.next_checkpoint;
    const bool due_wall = e.comm.any(plan.checkpoint_hours > 0 && std::chrono::steady_clock::now() - last_checkpoint_wall >=
                                                                     std::chrono::duration<double>(3600 * plan.checkpoint_hours));
    e.next_checkpoint = next_on_schedule(e.run_start, plan.checkpoint_dt, e.time);
    if (stop || due_time || due_wall) {
      checkpoint();
      last_checkpoint_wall = std::chrono::steady_clock::now();
    }
    if (stop) {
      result.stopped = true;
      return result;
    }
  }
  if (e.last_written != e.time) snapshot();
  // The end as a checkpoint too: a finished run can be extended (--restart --t-end later).
  if (periodic_checkpoints) checkpoint();
  return result;
}

std::int64_t Engine::steps_in_run() const { return impl_->steps - impl_->run_first_step; }

}  // namespace sphtask
