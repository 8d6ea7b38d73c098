#pragma once
// The snapshot's contents: which particle fields are written, under SWIFT's names and units, and
// the metadata groups that say how they were made.
#include <sphtask/engine.hpp>

#include <string>

#include "tasks/particles.hpp"

namespace sphtask::detail {

struct SnapshotState {
  const tasks::Particles& particles;
  const Config& config;
  int dimension;
  std::array<double, 3> box;
  double time;
  double kernel_gamma;  // H / h of the kernel in use
};

void write_snapshot(const std::string& path, const SnapshotState& state);

}  // namespace sphtask::detail
