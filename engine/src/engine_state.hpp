#pragma once
// Engine::Impl: the settings, the solver inside its own task arena, the step count and the run in
// progress (saved with checkpoints so that a restart continues it). It knows no scheme: fields,
// snapshots and totals come from the solver.
#include <sphtask/engine.hpp>

#include <fmt/format.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <array>
#include <chrono>
#include <memory>
#include <stdexcept>

#include "io/error.hpp"
#include "io/ic_reader.hpp"
#include "communicator.hpp"
#include "particle_setup.hpp"
#include "snapshot.hpp"
#include "thread_check.hpp"
#include "tasks/comm/domain.hpp"
#include "tasks/solver/hydro_solver.hpp"

namespace sphtask {

struct EngineState {
  Config config;
  tasks::Comm comm;                 // the ranks of the run (alone by default)
  int dimension = 3;
  std::array<double, 3> box{};
  std::int64_t steps = 0;
  double time = 0, dt_next = 0;
  bool recording = false;
  tbb::task_arena arena;
  std::unique_ptr<tasks::HydroSolver> solver;
  std::string ic_file;              // where the particles came from, if a file
  std::vector<std::string> notices;
  // The run in progress, saved with checkpoints so that a restart continues it.
  bool resumed = false;
  std::uint64_t run_id = 0;
  double run_start = 0;
  std::int64_t run_first_step = 0;
  int next_snapshot = 0;
  double last_written = -unlimited;
  double next_checkpoint = unlimited;
  RunPlan plan;                     // of the run in progress (its /Parameters in snapshots)

  // With initialise false only the cells and the graph are built (a dry run).
  EngineState(const Config& c, io::InitialConditions ic, bool initialise = true, tasks::Comm ranks = {})
      : config(c), comm(std::move(ranks)), dimension(ic.dimension), box(ic.box), time(ic.time), arena(threads_of(c)) {
    tasks::HydroParams params = detail::hydro_params(config, dimension, box, time);
    params.comm = comm;
    detail::check_threads_can_start(arena.max_concurrency());
    if (ic.path != "arrays") ic_file = ic.path;
    if (ic.other_particles > 0)
      notices.push_back(fmt::format("{}: {} particles of types 1-5 (dark matter, stars, ...) are not read: sphtask "
                                    "evolves the gas (PartType0, {} particles) only",
                                    ic.path, ic.other_particles, ic.total));
    guarded([&] {
      solver = refused_as_input([&] { return tasks::make_hydro_solver(detail::particles_from_ic(std::move(ic)), params); });
      if (initialise) dt_next = solver->initialise().dt_next;
      else solver->prepare();
    });
  }

  // A solver continuing a checkpoint.
  EngineState(const Config& c, int dim, const std::array<double, 3>& box_size, const tasks::Checkpoint& state,
              tasks::Comm ranks = {})
      : config(c), comm(std::move(ranks)), dimension(dim), box(box_size), arena(threads_of(c)) {
    tasks::HydroParams params = detail::hydro_params(config, dimension, box, 0);
    params.comm = comm;
    detail::check_threads_can_start(arena.max_concurrency());
    guarded([&] { solver = refused_as_input([&] { return tasks::restore_hydro_solver(state, params); }); });
  }

  static int threads_of(const Config& c) {
    return c.scheduler.threads > 0 ? c.scheduler.threads : tbb::info::default_concurrency();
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

  // The solver refuses settings or a checkpoint with std::invalid_argument: bad input.
  template <class Make> static std::unique_ptr<tasks::HydroSolver> refused_as_input(Make&& make) {
    try {
      return make();
    } catch (const std::invalid_argument& e) {
      throw input_error(e.what());
    }
  }

  StepInfo step(double t_limit) {
    if (!(t_limit > time)) throw error(fmt::format("step requested past the time limit {} (time is {})", t_limit, time));
    const auto t0 = std::chrono::steady_clock::now();
    tasks::StepReport rep;
    guarded([&] { rep = solver->step(t_limit, steps + 1, recording); });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++steps;
    time = rep.time;
    dt_next = rep.dt_next;
    return {steps,         time,        rep.dt,     wall,
            rep.updated,   rep.synchronised,        rep.min_bin,
            rep.max_bin,   rep.sorted,  rep.ghost_iterations, rep.ghost_recomputed, rep.ghost_extrapolated, rep.h_capped};
  }

  // The scene in force: the settings, the run in progress, the IC file (a snapshot's /Parameters).
  Scene scene() const { return {config, plan, ic_file}; }

  bool root() const { return comm.rank() == 0; }

  // Every particle on rank 0 or on every rank (collective; nothing to do alone or twice in a step).
  void synchronise(bool everywhere) const { solver->synchronise(everywhere); }

  // Collective; rank 0 writes.
  void write_snapshot(const std::string& path) const {
    synchronise(false);
    if (root()) detail::write_snapshot(path, {*solver, scene(), dimension, box, time});
  }
};

struct Engine::Impl : EngineState {
  using EngineState::EngineState;
};

}  // namespace sphtask
