// Checkpoints of the engine: the solver's state (tasks/solver/checkpoint.hpp), the engine's scalar
// state and the scene, in one file; continuing one bit for bit; finding them in a directory.
#include <sphtask/engine.hpp>

#include <fmt/format.h>

#include <cstring>
#include <span>

#include "engine_state.hpp"
#include "io/checkpoint_file.hpp"
#include "run_files.hpp"

namespace sphtask {

namespace {

// The engine's scalar state in a checkpoint, byte for byte.
struct SavedEngine {
  double time, dt_next;
  std::int64_t steps;
  int dimension;
  std::array<double, 3> box;
  std::uint64_t run_id;
  double run_start;
  std::int64_t run_first_step;
  int next_snapshot;
  double last_written;
};

}  // namespace

void Engine::write_checkpoint(const std::string& path, const RunPlan& plan) const {
  const EngineState& e = *impl_;
  const SavedEngine saved{e.time,      e.dt_next,        e.steps,         e.dimension, e.box,
                          e.run_id,    e.run_start,      e.run_first_step, e.next_snapshot, e.last_written};
  const tasks::Checkpoint state = e.solver->save();
  const std::string scene = to_yaml(Scene{e.config, plan, e.ic_file});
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
    throw input_error(fmt::format("{}: engine/state has {} bytes, expected {} (another version's checkpoint?)", path,
                                  saved_bytes.size(), sizeof(SavedEngine)));
  SavedEngine saved;
  std::memcpy(&saved, saved_bytes.data(), sizeof saved);
  Scene scene = detail::scene_from_yaml(
      std::string(reinterpret_cast<const char*>(scene_bytes.data()), scene_bytes.size()), path);
  if (threads >= 0) scene.config.scheduler.threads = threads;
  if (plan) *plan = scene.plan;
  std::unique_ptr<Impl> impl;
  try {
    impl = std::make_unique<Impl>(scene.config, saved.dimension, saved.box, state);
  } catch (const input_error& err) {
    throw input_error(fmt::format("{}: {}", path, err.what()));
  }
  impl->time = saved.time;
  impl->dt_next = saved.dt_next;
  impl->steps = saved.steps;
  impl->ic_file = scene.ic_file;
  impl->plan = scene.plan;
  impl->resumed = true;
  impl->run_id = saved.run_id;
  impl->run_start = saved.run_start;
  impl->run_first_step = saved.run_first_step;
  impl->next_snapshot = saved.next_snapshot;
  impl->last_written = saved.last_written;
  return Engine(std::move(impl));
}

std::vector<std::string> Engine::checkpoints(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& p : detail::checkpoint_files(dir)) out.insert(out.begin(), p.string());
  return out;
}

std::string Engine::newest_checkpoint(const std::string& dir) {
  const std::vector<std::string> all = checkpoints(dir);
  return all.empty() ? std::string() : all.front();
}

}  // namespace sphtask
