// Density-energy SPH's solvers, for every kernel and dimension, in a compilation unit of their own.
#include "tasks/schemes/density_energy/scheme.hpp"
#include "tasks/solver/solver_factory.hpp"

namespace sphtask::tasks {
SchemeEntry density_energy_scheme() { return scheme_entry<density_energy::Scheme>(); }
}  // namespace sphtask::tasks
