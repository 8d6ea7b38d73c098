#pragma once
// A solver's state as a checkpoint (named byte strings) and back, bit for bit: every particle
// field by name, the time bins, the cell grid and its particle ranges, the blocks' slots. Like
// SWIFT's restart files it carries a format version and a signature of the scheme, the kernel
// and every parameter the state depends on; a checkpoint of another format or signature is
// refused with a message that names the difference.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "tasks/solver/grid_policy.hpp"
#include "tasks/solver/solver_state.hpp"

namespace sphtask::tasks {

inline constexpr std::uint32_t checkpoint_format = 4;  // 3: the limiter's wake flag holds a bin; 4: cell trees

// The solver's scalar state, saved byte for byte.
struct SavedSolver {
  TimeBins clock;
  double h_cell_limit;
  int graph_builds;
  // the cell grid
  std::array<double, 3> region_lo, region_size;
  bool periodic;
  double cell_width;
  int block_particles;
  std::uint64_t particles;
};
static_assert(std::is_trivially_copyable_v<SavedSolver>, "saved byte for byte");

template <class T> std::vector<std::byte> bytes_of(const T* data, std::size_t n) {
  const auto* b = reinterpret_cast<const std::byte*>(data);
  return {b, b + n * sizeof(T)};
}

template <class T> void restore_from(std::vector<T>& out, const Checkpoint& s, const std::string& name) {
  const auto it = s.find(name);
  if (it == s.end() || it->second.size() % sizeof(T) != 0)
    throw std::invalid_argument("checkpoint: missing or malformed " + name);
  out.resize(it->second.size() / sizeof(T));
  if (!out.empty()) std::memcpy(out.data(), it->second.data(), it->second.size());  // empty: data() may be null
}

// "key=value" lines: the scheme, the kernel and dimension, the parameters, and the byte layout of
// what is saved byte for byte.
std::string checkpoint_signature(const HydroParams& params);

// Throws std::invalid_argument unless the checkpoint has this build's format and the signature
// of these parameters.
void check_checkpoint_header(const Checkpoint& s, const HydroParams& params);

template <class S> Checkpoint save_checkpoint(const SolverState<S>& st) {
  Checkpoint out;
  const std::string signature = checkpoint_signature(st.prm);
  out["solver/format"] = bytes_of(&checkpoint_format, 1);
  out["solver/signature"] = bytes_of(signature.data(), signature.size());
  st.p.for_each_field([&](const FieldInfo& info, std::span<const Column* const> cols) {
    for (std::size_t k = 0; k < cols.size(); ++k)
      out[fmt::format("particles/{}/{}", info.name, k)] = bytes_of(cols[k]->data(), cols[k]->size());
  });
  st.p.for_each_integer_field([&](std::string_view name, const auto& col) {
    out[fmt::format("particles/{}", name)] = bytes_of(col.data(), col.size());
  });
  const GridRegion& r = st.grid->region();
  const SavedSolver saved{st.clock,  st.h_cell_limit, st.graph_builds,         r.lo, r.size, r.periodic,
                          st.grid->requested_width(), st.grid->particles_per_block(), st.grid->particle_count()};
  out["solver/state"] = bytes_of(&saved, 1);
  const std::vector<std::uint32_t> ranges = st.grid->ranges();
  out["solver/cell_ranges"] = bytes_of(ranges.data(), ranges.size());
  out["solver/blocks"] = bytes_of(st.slots.data(), st.slots.size());
  out["solver/blocks_active"] = bytes_of(st.active_before.data(), st.active_before.size());
  return out;
}

// A checkpoint's contents must make sense before anything runs on them: a damaged file would
// otherwise crash a loop (cell ranges) or run on silently (IDs, values). Throws
// std::invalid_argument naming the part and the particle.
template <class S> void validate_restored(const SolverState<S>& st) {
  const std::size_t n = st.p.size();
  auto fail = [](const std::string& what) { throw std::invalid_argument("checkpoint: " + what + " (damaged?)"); };
  st.p.for_each_field([&](const FieldInfo& info, std::span<const Column* const> cols) {
    for (const Column* c : cols) {
      if (c->size() != n && !(info.optional && c->empty()))
        fail(fmt::format("particle field {} has {} values for {} particles", info.name, c->size(), n));
      for (std::size_t i = 0; i < c->size(); ++i)
        if (!std::isfinite((*c)[i])) fail(fmt::format("particle field {} is {} for particle {}", info.name, (*c)[i], i));
    }
  });
  st.p.for_each_integer_field([&](std::string_view name, const auto& col) {
    if (col.size() != n) fail(fmt::format("particle field {} has {} values for {} particles", name, col.size(), n));
  });
  for (std::size_t i = 0; i < n; ++i) {
    if (!(st.p.m[i] > 0) || !(st.p.h[i] > 0)) fail(fmt::format("particle {} has mass {} and h {}", i, st.p.m[i], st.p.h[i]));
    if (st.p.bin[i] < 0 || st.p.bin[i] > physics::max_bin || st.p.ti_begin[i] < 0)
      fail(fmt::format("particle {} has time bin {} starting at tick {}", i, st.p.bin[i], st.p.ti_begin[i]));
  }
  std::vector<std::int64_t> ids = st.p.id;
  std::sort(ids.begin(), ids.end());
  if (const auto twin = std::adjacent_find(ids.begin(), ids.end()); twin != ids.end())
    fail(fmt::format("particle ID {} appears twice", *twin));
  const TimeBins& c = st.clock;
  if (!(c.tick > 0) || !std::isfinite(c.tick) || !std::isfinite(c.t0) || !std::isfinite(c.time) || c.ti_cur < 0 ||
      c.ti_next < c.ti_cur)
    fail("its time line is not valid");
}

// Restores into a solver state of the saved size, made from parameters that passed
// check_checkpoint_header(); the caller builds the graph.
template <class S> void restore_checkpoint(SolverState<S>& st, const Checkpoint& s) {
  constexpr int D = SolverState<S>::D;
  const std::size_t n = st.p.size();
  st.p.for_each_field([&](const FieldInfo& info, std::span<Column* const> cols) {
    for (std::size_t k = 0; k < cols.size(); ++k) restore_from(*cols[k], s, fmt::format("particles/{}/{}", info.name, k));
  });
  st.p.for_each_integer_field([&](std::string_view name, auto& col) {
    restore_from(col, s, fmt::format("particles/{}", name));
  });
  std::vector<SavedSolver> saved;
  restore_from(saved, s, "solver/state");
  if (saved.size() != 1 || st.p.size() != n || saved[0].particles != st.p.size())
    throw std::invalid_argument("checkpoint: the saved particles do not match its solver state");
  const SavedSolver& t = saved[0];
  bool region_ok = std::isfinite(t.cell_width) && t.cell_width > 0 && t.block_particles >= 1;
  for (int d = 0; d < D; ++d)
    region_ok = region_ok && std::isfinite(t.region_lo[d]) && std::isfinite(t.region_size[d]) && t.region_size[d] > 0;
  if (!region_ok) throw std::invalid_argument("checkpoint: its cell grid is not valid (damaged?)");
  st.clock = t.clock;
  st.h_cell_limit = t.h_cell_limit;
  st.graph_builds = t.graph_builds - 1;  // the caller's build of the graph counts again
  st.grid = std::make_unique<CellGrid<D>>(GridRegion{t.region_lo, t.region_size, t.periodic}, t.cell_width,
                                          t.particles, t.block_particles);
  std::vector<std::uint32_t> ranges;
  restore_from(ranges, s, "solver/cell_ranges");
  st.grid->restore_ranges(ranges);
  restore_from(st.slots, s, "solver/blocks");
  restore_from(st.active_before, s, "solver/blocks_active");
  if (st.slots.size() != static_cast<std::size_t>(st.grid->num_blocks()) || st.active_before.size() != st.slots.size())
    throw std::invalid_argument("checkpoint: the saved blocks do not fit the cell grid");
  validate_restored(st);
  st.bounds.assign(st.grid->node_count(), Bounds<D>{});
  st.neighbours.clear();
  for (int b = 0; b < st.grid->num_blocks(); ++b) st.neighbours.push_back(st.grid->block_neighbours(b));
}

}  // namespace sphtask::tasks
