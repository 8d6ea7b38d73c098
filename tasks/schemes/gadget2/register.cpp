// Gadget-2's solvers, for every kernel and dimension, in a compilation unit of their own.
#include "tasks/schemes/gadget2/scheme.hpp"
#include "tasks/solver/solver_factory.hpp"

namespace sphtask::tasks {
SchemeEntry gadget2_scheme() { return scheme_entry<gadget2::Scheme>(); }
}  // namespace sphtask::tasks
