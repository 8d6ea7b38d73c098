#pragma once
// A snapshot of the engine's state: the solver's datasets (the scheme says which, with their
// units and descriptions) and attributes, and the metadata groups that say how they were made.
#include <sphtask/engine.hpp>

#include <array>
#include <string>

#include "tasks/solver/hydro_solver.hpp"

namespace sphtask::detail {

struct SnapshotState {
  const tasks::HydroSolver& solver;
  Scene scene;
  int dimension;
  std::array<double, 3> box;
  double time;
};

void write_snapshot(const std::string& path, const SnapshotState& state);

}  // namespace sphtask::detail
