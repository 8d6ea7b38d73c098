#pragma once
// A scheme's entry in the registry (registry.cpp): its SPH:scheme name and how to make or restore
// its solver. solver/solver_factory.hpp makes one for a scheme.
#include <memory>
#include <string_view>

#include "tasks/solver/hydro_solver.hpp"

namespace sphtask::tasks {

struct SchemeEntry {
  std::string_view name;
  std::unique_ptr<HydroSolver> (*make)(InitialParticles, const HydroParams&);
  std::unique_ptr<HydroSolver> (*restore)(const Checkpoint&, const HydroParams&);
};

}  // namespace sphtask::tasks
