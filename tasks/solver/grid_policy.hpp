#pragma once
// When particles are re-sorted into their cells and when the cells (and so the graph) change:
// SWIFT's criterion, that the largest kernel support plus twice the distance any particle may
// have drifted since the last sort must fit a cell, with room for h to grow 10% in a step.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include "tasks/graph/parallel_loop.hpp"
#include "tasks/solver/diagnostics.hpp"
#include "tasks/solver/integrator_nodes.hpp"
#include "tasks/solver/solver_state.hpp"

namespace sphtask::tasks {

// What the blocks' slots say about the coming step of length dt.
struct Motion {
  double drifted = 0;     // the most any particle moved since the last sort
  double this_drift = 0;  // the most any particle can move in this step
  double support = 0;     // the largest kernel support
  double v_max = 0, dt = 0;
};

template <class S> Motion motion(const SolverState<S>& st, double dt) {
  double drifted = 0, h_max = 0, v_max = 0, a_max = 0;
  for (const BlockSlot& s : st.slots) {
    drifted = std::max(drifted, s.drift_since_sort);
    h_max = std::max(h_max, s.h_max);
    v_max = std::max(v_max, s.v_max);
    a_max = std::max(a_max, s.a_max);
  }
  return {drifted, (v_max + 0.5 * a_max * dt) * dt, physics::kernel_gamma<typename S::Kernel> * h_max, v_max, dt};
}

// Room for h to grow 10% in the ghost before the cells would be too small.
inline constexpr double h_growth_room = 1.1;
template <class S> bool fits(const SolverState<S>& st, double support, double moved) {
  return h_growth_room * support + 2 * moved <= st.grid->min_cell_width();
}

// Whether a re-sort into these cells would give back at least half the room for drift that new
// cells would: otherwise the cells are rebuilt wider at once. Where the largest support grows (the
// rarefied centre of a blast), each re-sort buys fewer steps than the last, down to one step a
// re-sort: Sedov 3D 64^3 re-sorted 125 times without this rule and 67 times with it (3% less
// time in steps). (With leaves of 32 the wider cells it picks made the 48^3 box 25% slower;
// with today's leaves of 128 they make it 5% faster.)
template <class S> bool sort_would_last(const SolverState<S>& st, double support, double moved) {
  return 0.5 * (h_growth_room + st.prm.cell_margin) * support + 2 * moved <= st.grid->min_cell_width();
}

// Whether cells of half the width (or less) would do: then the grid is rebuilt finer.
template <class S> bool cells_could_halve(const SolverState<S>& st, double support, double moved) {
  const double w = st.prm.cell_margin * support + 2 * moved;
  for (int d = 0; d < SolverState<S>::D; ++d)
    if (std::floor(st.grid->region().size[d] / w) < 2 * st.grid->cells_per_dim()[d]) return false;
  return true;
}

// The widest cells a periodic box holds (one across its narrowest side); an open box has no limit.
// Supports wider than that are capped there: a particle in near-vacuum keeps fewer neighbours
// (reported), the run goes on.
template <class S> double widest_cells(const SolverState<S>& st) {
  if (!st.prm.periodic) return std::numeric_limits<double>::infinity();
  return *std::min_element(st.prm.box.begin(), st.prm.box.begin() + SolverState<S>::D);
}

// The particles this rank speaks for: across ranks, once spread, those of its own blocks (its
// halo copies are its neighbours'); otherwise every particle it holds.
template <class S, class Fn> void for_each_own(const SolverState<S>& st, Fn&& fn) {
  if (!st.spread || !st.grid) {  // (before the first sort a rank's share is its own)
    for (std::size_t i = 0; i < st.p.size(); ++i) fn(i);
    return;
  }
  for (int b = 0; b < st.grid->num_blocks(); ++b)
    if (st.domain.mine[b])
      for (std::uint32_t i = st.grid->block_begin(b); i < st.grid->block_end(b); ++i) fn(i);
}

// Every particle's least and (negated) largest coordinate, over every rank: lo[d], -hi[d].
template <class S> std::vector<double> coordinate_range(const SolverState<S>& st) {
  constexpr int D = SolverState<S>::D;
  std::vector<double> r(2 * D, std::numeric_limits<double>::infinity());
  for_each_own(st, [&](std::size_t i) {
    for (int d = 0; d < D; ++d) {
      r[d] = std::min(r[d], st.p.x[d][i]);
      r[D + d] = std::min(r[D + d], -st.p.x[d][i]);
    }
  });
  return st.prm.comm.minimum(std::move(r));
}

// Periodic: the box. Open: the particles' bounding box with a margin for them to move into.
template <class S> GridRegion grid_region(const SolverState<S>& st, double min_width) {
  constexpr int D = SolverState<S>::D;
  if (st.prm.periodic) return {{}, st.prm.box, true};
  const std::vector<double> range = coordinate_range(st);
  GridRegion r{{}, {}, false};
  for (int d = 0; d < D; ++d) {
    const double lo = range[d], hi = -range[D + d];
    const double margin = std::max(0.05 * (hi - lo), min_width);
    r.lo[d] = lo - margin;
    r.size[d] = hi - lo + 2 * margin;
  }
  return r;
}

// Open boundaries: particles that left the grid's region sort into its edge cells, which is
// correct but slow; re-grid when that happens.
template <class S> bool inside_region(const SolverState<S>& st) {
  constexpr int D = SolverState<S>::D;
  if (st.prm.periodic) return true;
  const GridRegion& r = st.grid->region();
  const std::vector<double> range = coordinate_range(st);
  for (int d = 0; d < D; ++d)
    if (range[d] < r.lo[d] || -range[D + d] > r.lo[d] + r.size[d]) return false;
  return true;
}

// The largest h of every rank's particles.
template <class S> double largest_h(const SolverState<S>& st) {
  double h = 0;
  for (double hi : st.p.h) h = std::max(h, hi);
  return -st.prm.comm.minimum({-h})[0];
}

// The IC's smoothing lengths are a first guess: values above the h of a region 1000 times less
// dense than the mean, eta (1000 V/N)^(1/D), or above what one cell of a periodic box can serve, are
// lowered to it (the h iteration finds the real h from there; the test problems lie well inside:
// the 1D Sod tube's sparse side is 1.8 times less dense than the mean). Without it an h of the size
// of the box makes one cell and O(N^2) work.
template <class S> void limit_initial_h(SolverState<S>& st) {
  constexpr int D = SolverState<S>::D;
  constexpr double gamma_K = physics::kernel_gamma<typename S::Kernel>;
  double volume = 1, smallest = std::numeric_limits<double>::infinity();
  const std::vector<double> range = st.prm.periodic ? std::vector<double>{} : coordinate_range(st);
  for (int d = 0; d < D; ++d) {
    const double extent = st.prm.periodic ? st.prm.box[d] : -range[D + d] - range[d];
    volume *= extent;
    smallest = std::min(smallest, st.prm.box[d]);
  }
  double cap = volume > 0 ? st.prm.eta * std::pow(1000 * volume / static_cast<double>(st.total_particles), 1.0 / D)
                          : std::numeric_limits<double>::infinity();
  if (st.prm.periodic) cap = std::min(cap, smallest / (gamma_K * st.prm.cell_margin));
  for (double& h : st.p.h) h = std::min(h, cap);
}

// Sorts the particles into the grid's cells; returns the permutation (new position k holds old
// position order[k]). Each column is gathered into its new order in parallel over its rows (the
// same bits for any thread count) and takes the scratch's storage, leaving its old one as the next
// column's scratch: one scratch column, allocated by the host, whatever the number of threads (one
// per worker is 2 MiB each at 64^3 particles: 32 MiB at 16 threads). The blocks' summaries are
// summarise_blocks()'s, once the particles are current (across ranks, once each rank holds its own).
template <class S> std::vector<std::uint32_t> sort_particles(SolverState<S>& st) {
  std::vector<std::uint32_t> order = st.grid->sort_order(st.p.x);
  Column scratch(order.size());
  for (Column* c : st.p.columns()) {
    const Column& from = *c;
    parallel_loop(order.size(), 1 << 14, [&](std::size_t k) { scratch[k] = from[order[k]]; });
    c->swap(scratch);
  }
  scratch = Column{};
  st.p.permute_integers(order);
  if (!st.place.empty()) {
    std::vector<std::uint64_t> place(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) place[k] = st.place[order[k]];
    st.place.swap(place);
  }
  // The trees changed: drift and ghost fill these. Old ones go before more are made (not both).
  if (st.bounds.capacity() < st.grid->node_count()) st.bounds = {};
  st.bounds.assign(st.grid->node_count(), {});
  st.active_before.assign(st.grid->num_blocks(), 1);  // which blocks hold starting steps is unknown now
  return order;
}

// After a sort particles are in other blocks: the time-step summaries of this rank's blocks are
// redone (across ranks, share_slots() then brings the others').
template <class S> void summarise_blocks(SolverState<S>& st) {
  parallel_loop(st.grid->num_blocks(), 8, [&](std::size_t b) {
    if (!st.domain.mine[b]) return;
    BlockSlot& s = st.slots[b];
    const Range r = st.block_range(static_cast<int>(b));
    s.drift_since_sort = 0;
    s.predicted_to = st.clock.time;
    summarise_bins(s, st.p, r.begin, r.end);
    s.h_max = s.v_max = s.a_max = 0;
    raise_motion_bounds(st, s, r);
  });
}

// New cells at least min_width wide (at most widest_cells()) and their blocks, still empty: the
// caller sorts the particles into them, builds the graph for them and summarises the blocks.
template <class S> void new_grid(SolverState<S>& st, double min_width) {
  constexpr int D = SolverState<S>::D;
  const double width = std::min(min_width, widest_cells(st));
  const GridRegion region = grid_region(st, width);
  st.grid.reset();  // not two grids at once
  st.grid = std::make_unique<CellGrid<D>>(region, width, st.total_particles, st.prm.block_particles);
  st.slots.assign(st.grid->num_blocks(), BlockSlot{});
  st.neighbours.clear();
  for (int b = 0; b < st.grid->num_blocks(); ++b) st.neighbours.push_back(st.grid->block_neighbours(b));
}

}  // namespace sphtask::tasks
