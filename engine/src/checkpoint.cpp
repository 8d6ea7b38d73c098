// Checkpoints of the engine: the solver's state (tasks/solver/checkpoint.hpp), the engine's scalar
// state and the scene, in one file; continuing one bit for bit; finding them in a directory.
#include <sphtask/engine.hpp>

#include <fmt/format.h>

#include <array>
#include <stdexcept>
#include <vector>

#include "engine_state.hpp"
#include "io/checkpoint_file.hpp"
#include "run_files.hpp"
#include "tasks/solver/checkpoint_arrays.hpp"

namespace sphtask {

void Engine::write_checkpoint(const std::string& path, const RunPlan& plan) const {
  const EngineState& e = *impl_;
  e.synchronise(false);
  if (!e.root()) return;  // one checkpoint of the whole state: it continues on any number of ranks
  tasks::Checkpoint state = e.solver->save();
  tasks::put_value(state, "engine/time", e.time);
  tasks::put_value(state, "engine/dt_next", e.dt_next);
  tasks::put_value(state, "engine/steps", e.steps);
  tasks::put_value(state, "engine/dimension", e.dimension);
  tasks::put(state, "engine/box", e.box.data(), e.box.size());
  tasks::put_value(state, "engine/run_id", e.run_id);
  tasks::put_value(state, "engine/run_start", e.run_start);
  tasks::put_value(state, "engine/run_first_step", e.run_first_step);
  tasks::put_value(state, "engine/next_snapshot", e.next_snapshot);
  tasks::put_value(state, "engine/last_written", e.last_written);
  tasks::put_text(state, "engine/scene", to_yaml(Scene{e.config, plan, e.ic_file}));
  std::vector<io::NamedArray> arrays;
  for (const auto& [name, a] : state) arrays.push_back({name, {a.kind, a.size}, a.bytes});
  try {
    io::write_checkpoint_file(path, arrays);
  } catch (const io::OutputError& err) {
    throw output_error(err.what());
  }
}

Engine Engine::from_checkpoint(const std::string& path, RunPlan* plan, int threads, const Communicator& comm) {
  tasks::Checkpoint state;
  try {
    for (auto& [name, a] : io::read_checkpoint_file(path)) state[name] = {a.type.kind, a.type.size, std::move(a.bytes)};
  } catch (const io::InputError& err) {
    throw input_error(err.what());
  }
  if (!state.contains("engine/scene"))
    throw input_error(fmt::format("{}: not an sphtask checkpoint (no engine/scene)", path));
  std::unique_ptr<Impl> impl;
  try {
    tasks::check_checkpoint_format(state);
    Scene scene = detail::scene_from_yaml(tasks::text_of(state, "engine/scene"), path);
    if (threads >= 0) scene.config.scheduler.threads = threads;
    if (plan) *plan = scene.plan;
    std::vector<double> box;
    tasks::restore_from(box, state, "engine/box");
    if (box.size() != 3) throw std::invalid_argument("checkpoint: engine/box does not hold 3 values");
    impl = std::make_unique<Impl>(scene.config, tasks::value_of<int>(state, "engine/dimension"),
                                  std::array<double, 3>{box[0], box[1], box[2]}, state, detail::comm_of(comm));
    impl->time = tasks::value_of<double>(state, "engine/time");
    impl->dt_next = tasks::value_of<double>(state, "engine/dt_next");
    impl->steps = tasks::value_of<std::int64_t>(state, "engine/steps");
    impl->ic_file = scene.ic_file;
    impl->plan = scene.plan;
    impl->run_id = tasks::value_of<std::uint64_t>(state, "engine/run_id");
    impl->run_start = tasks::value_of<double>(state, "engine/run_start");
    impl->run_first_step = tasks::value_of<std::int64_t>(state, "engine/run_first_step");
    impl->next_snapshot = tasks::value_of<int>(state, "engine/next_snapshot");
    impl->last_written = tasks::value_of<double>(state, "engine/last_written");
  } catch (const input_error& err) {
    throw input_error(fmt::format("{}: {}", path, err.what()));
  } catch (const std::invalid_argument& err) {
    throw input_error(fmt::format("{}: {}", path, err.what()));
  }
  impl->resumed = true;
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
