// The run loop (Engine::run: snapshots at the output times, checkpoints as the plan asks) and
// checkpoints: writing them, finding the newest, and continuing one bit for bit.
#include <sphtask/engine.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <span>

#include "engine_state.hpp"
#include "io/checkpoint_file.hpp"

namespace sphtask {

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
  const tasks::Checkpoint state = e.solver->save();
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
  tasks::Checkpoint state;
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

}  // namespace sphtask
