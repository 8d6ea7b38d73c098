#pragma once
// A solver's state as a checkpoint (named, typed arrays) and back, bit for bit: every particle
// field by name, the time bins, the cell grid and its particle ranges, the blocks' slots. Like
// SWIFT's restart files it carries a format version and a signature of the scheme, the kernel
// and every parameter the state depends on; a checkpoint of another format or signature is
// refused with a message that names the difference.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "tasks/solver/checkpoint_arrays.hpp"
#include "tasks/solver/grid_policy.hpp"
#include "tasks/solver/solver_state.hpp"

namespace sphtask::tasks {

// The block slots' fields, one array each over the blocks: the one list that saving and
// restoring both read.
template <class Fn> void for_each_slot_field(Fn&& fn) {
  fn("drift_since_sort", [](auto& s) -> auto& { return s.drift_since_sort; });
  fn("predicted_to", [](auto& s) -> auto& { return s.predicted_to; });
  fn("ghost_max_iterations", [](auto& s) -> auto& { return s.ghost.max_iterations; });
  fn("ghost_recomputed", [](auto& s) -> auto& { return s.ghost.recomputed; });
  fn("ghost_capped", [](auto& s) -> auto& { return s.ghost.capped; });
  fn("ghost_extrapolated", [](auto& s) -> auto& { return s.ghost.extrapolated; });
  fn("ghost_failed", [](auto& s) -> auto& { return s.ghost.failed; });
  fn("ghost_failed_h", [](auto& s) -> auto& { return s.ghost.failed_h; });
  fn("ghost_failed_wcount", [](auto& s) -> auto& { return s.ghost.failed_wcount; });
  fn("next_end", [](auto& s) -> auto& { return s.next_end; });
  fn("min_bin", [](auto& s) -> auto& { return s.min_bin; });
  fn("max_bin", [](auto& s) -> auto& { return s.max_bin; });
  fn("active", [](auto& s) -> auto& { return s.active; });
  fn("h_max", [](auto& s) -> auto& { return s.h_max; });
  fn("v_max", [](auto& s) -> auto& { return s.v_max; });
  fn("a_max", [](auto& s) -> auto& { return s.a_max; });
  fn("bad", [](auto& s) -> auto& { return s.bad; });
  fn("slow", [](auto& s) -> auto& { return s.slow; });
  fn("slow_dt", [](auto& s) -> auto& { return s.slow_dt; });
}

// "key=value" lines: the scheme, the kernel and dimension and the parameters.
std::string checkpoint_signature(const HydroParams& params);

// Throws std::invalid_argument unless the checkpoint has this build's format and the signature
// of these parameters.
void check_checkpoint_header(const Checkpoint& s, const HydroParams& params);

// ranges: the cells' particle ranges of one rank holding every particle, where st's grid is a
// rank's (across ranks); otherwise the grid's.
template <class S> Checkpoint save_checkpoint(const SolverState<S>& st, const std::vector<std::uint32_t>* ranges = nullptr) {
  Checkpoint out;
  put_value(out, "solver/format", checkpoint_format);
  put_text(out, "solver/signature", checkpoint_signature(st.prm));
  st.p.for_each_field([&](const FieldInfo& info, std::span<const Column* const> cols) {
    for (std::size_t k = 0; k < cols.size(); ++k) put(out, fmt::format("particles/{}/{}", info.name, k), *cols[k]);
  });
  st.p.for_each_integer_field(
      [&](std::string_view name, const auto& col) { put(out, fmt::format("particles/{}", name), col); });
  const TimeBins& c = st.clock;
  put_value(out, "solver/clock/t0", c.t0);
  put_value(out, "solver/clock/tick", c.tick);
  put_value(out, "solver/clock/time", c.time);
  put_value(out, "solver/clock/ti_cur", c.ti_cur);
  put_value(out, "solver/clock/ti_next", c.ti_next);
  put_value(out, "solver/clock/global_bin", c.global_bin);
  put_value(out, "solver/h_cell_limit", st.h_cell_limit);
  put_value(out, "solver/graph_builds", st.graph_builds);
  const GridRegion& r = st.grid->region();
  put(out, "solver/grid/region_lo", r.lo.data(), r.lo.size());
  put(out, "solver/grid/region_size", r.size.data(), r.size.size());
  put_value(out, "solver/grid/periodic", r.periodic);
  put_value(out, "solver/grid/cell_width", st.grid->requested_width());
  put_value(out, "solver/grid/block_particles", st.grid->particles_per_block());
  put_value(out, "solver/grid/particles", static_cast<std::uint64_t>(st.grid->particle_count()));
  put(out, "solver/cell_ranges", ranges ? *ranges : st.grid->ranges());
  for_each_slot_field([&](const char* name, auto get) {
    using T = std::remove_cvref_t<decltype(get(st.slots.front()))>;
    std::vector<T> column;
    for (const BlockSlot& slot : st.slots) column.push_back(get(slot));
    put(out, std::string("solver/blocks/") + name, column);
  });
  put(out, "solver/blocks_active", st.active_before);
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
    if (st.p.ti_end_woken[i] != 0 && st.p.ti_end_woken[i] <= st.p.ti_begin[i])
      fail(fmt::format("particle {} has a woken step ending at tick {}, not after its start {}", i,
                       st.p.ti_end_woken[i], st.p.ti_begin[i]));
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
  if (value_of<std::uint64_t>(s, "solver/grid/particles") != st.p.size() || st.p.size() != n)
    throw std::invalid_argument("checkpoint: the saved particles do not match its solver state");
  std::vector<double> lo, size;
  restore_from(lo, s, "solver/grid/region_lo");
  restore_from(size, s, "solver/grid/region_size");
  const double cell_width = value_of<double>(s, "solver/grid/cell_width");
  const int block_particles = value_of<int>(s, "solver/grid/block_particles");
  bool region_ok =
      lo.size() == 3 && size.size() == 3 && std::isfinite(cell_width) && cell_width > 0 && block_particles >= 1;
  for (int d = 0; region_ok && d < D; ++d)
    region_ok = std::isfinite(lo[d]) && std::isfinite(size[d]) && size[d] > 0;
  if (!region_ok) throw std::invalid_argument("checkpoint: its cell grid is not valid (damaged?)");
  TimeBins& c = st.clock;
  c.t0 = value_of<double>(s, "solver/clock/t0");
  c.tick = value_of<double>(s, "solver/clock/tick");
  c.time = value_of<double>(s, "solver/clock/time");
  c.ti_cur = value_of<std::int64_t>(s, "solver/clock/ti_cur");
  c.ti_next = value_of<std::int64_t>(s, "solver/clock/ti_next");
  c.global_bin = value_of<int>(s, "solver/clock/global_bin");
  st.h_cell_limit = value_of<double>(s, "solver/h_cell_limit");
  st.graph_builds = value_of<int>(s, "solver/graph_builds") - 1;  // the caller's build of the graph counts again
  const bool periodic = value_of<std::uint8_t>(s, "solver/grid/periodic") != 0;
  const GridRegion region{{lo[0], lo[1], lo[2]}, {size[0], size[1], size[2]}, periodic};
  st.grid = std::make_unique<CellGrid<D>>(region, cell_width, n, block_particles);
  std::vector<std::uint32_t> ranges;
  restore_from(ranges, s, "solver/cell_ranges");
  st.grid->restore_ranges(ranges);
  const auto blocks = static_cast<std::size_t>(st.grid->num_blocks());
  st.slots.assign(blocks, BlockSlot{});
  for_each_slot_field([&](const char* name, auto get) {
    using T = std::remove_cvref_t<decltype(get(st.slots.front()))>;
    std::vector<T> column;
    restore_from(column, s, std::string("solver/blocks/") + name);
    if (column.size() != blocks) throw std::invalid_argument("checkpoint: the saved blocks do not fit the cell grid");
    for (std::size_t b = 0; b < blocks; ++b) get(st.slots[b]) = column[b];
  });
  restore_from(st.active_before, s, "solver/blocks_active");
  if (st.active_before.size() != blocks)
    throw std::invalid_argument("checkpoint: the saved blocks do not fit the cell grid");
  validate_restored(st);
  st.bounds.assign(st.grid->node_count(), Bounds<D>{});
  st.neighbours.clear();
  for (int b = 0; b < st.grid->num_blocks(); ++b) st.neighbours.push_back(st.grid->block_neighbours(b));
}

}  // namespace sphtask::tasks
