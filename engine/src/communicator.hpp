#pragma once
// The solver's view of a public Communicator.
#include <sphtask/engine.hpp>

#include "tasks/comm/comm.hpp"

namespace sphtask::detail {
tasks::Comm comm_of(const Communicator& c);
}  // namespace sphtask::detail
