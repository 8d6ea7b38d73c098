#pragma once
// The ghost of one block: finish the density sums, iterate h to the target neighbour number
// (recomputing the sums of unconverged particles by a gather over their stencil), then let the
// scheme prepare the force inputs, and clear the force accumulators.
#include <cstdint>
#include <limits>
#include <vector>

#include "tasks/loops/density_interaction.hpp"
#include "tasks/loops/pair_loop.hpp"
#include "tasks/physics/density.hpp"
#include "tasks/solver/solver_state.hpp"

namespace sphtask::tasks {

// Curl: whether the density sums hold the velocity curl. The block's own tree nodes' supports are
// updated to the converged h for the force loop.
template <bool Curl, class S> GhostReport ghost_block(SolverState<S>& st, int block) {
  using K = typename SolverState<S>::K;
  constexpr int D = K::dim;
  using namespace physics;
  const StepContext& ctx = st.ctx;
  const HydroParams& prm = st.prm;
  auto& p = st.p;
  const CellGrid<D>& grid = *st.grid;
  GhostReport rep;
  const DensityInteraction<K, true, Curl, false> sums(p);
  const DensityInteraction<K, false, Curl, false> gather(p);  // one particle over its stencil
  const double h_limit = std::min(prm.h_max, ctx.h_cell_limit);

  struct Pending {
    std::uint32_t i;
    int cell;
    double h, wcount;  // the next h to try; the neighbour number density at the last one
    HBracket bracket;
  };
  std::vector<Pending> pending;

  auto finish = [&](std::uint32_t i, DensitySums<D> s, const HStep& step) {
    if (step.extrapolated) {
      s = extrapolate_density<D>(s, step.h - p.h[i]);
      p.h[i] = step.h;
      ++rep.extrapolated;
    }
    sums.store(i, s);
    if (step.at_limit && ctx.h_cell_limit < prm.h_max) ++rep.capped;
    const double c = st.scheme.prepare_force(i, s, ctx.first_pass);
    if (ctx.bins) p.min_ngb_bin[i] = std::numeric_limits<std::int8_t>::max();
    for (int d = 0; d < D; ++d) p.a[d][i] = 0;
    p.v_sig[i] = c;  // an isolated particle still has a sound-crossing time step
  };

  const int c0 = grid.block_first_cell(block), c1 = grid.block_first_cell(block + 1);
  for (int c = c0; c < c1; ++c)
    for (std::uint32_t i = grid.cell_begin(c); i < grid.cell_end(c); ++i) {
      if (ctx.bins && !p.active[i]) continue;
      const DensitySums<D> s = end_density<K>(sums.load(i), p.m[i], p.h[i]);
      HBracket bracket;
      const HStep step = h_iteration_step<D>(s, p.h[i], bracket, prm.eta, prm.h_tolerance, h_limit);
      if (step.converged) finish(i, s, step);
      else pending.push_back({i, c, step.h, s.wcount, bracket});
    }
  rep.max_iterations = pending.empty() ? 1 : 2;

  std::vector<NeighbourCell<D>> neighbours;
  int current_cell = -1;
  for (int iteration = 2; !pending.empty(); ++iteration) {
    if (iteration > prm.max_ghost_iterations) {
      const Pending& f = pending.front();
      rep.failed = f.i;
      rep.failed_h = f.h;
      rep.failed_wcount = f.wcount;
      break;
    }
    rep.max_iterations = iteration;
    std::size_t kept = 0;
    for (Pending& q : pending) {
      if (q.cell != current_cell) {  // pending particles are in cell order
        stencil_cells(grid, q.cell, neighbours);
        current_cell = q.cell;
      }
      p.h[q.i] = q.h;
      gather.clear(q.i);
      gather_loop(gather, q.i, grid, st.bounds, neighbours);
      const DensitySums<D> s = end_density<K>(gather.load(q.i), p.m[q.i], q.h);
      ++rep.recomputed;
      const HStep step = h_iteration_step<D>(s, q.h, q.bracket, prm.eta, prm.h_tolerance, h_limit);
      if (step.converged) {
        finish(q.i, s, step);
      } else {
        q.h = step.h;
        q.wcount = s.wcount;
        pending[kept++] = q;
      }
    }
    pending.resize(kept);
  }
  // Only the supports: neighbouring ghosts may be reading these boxes in their gathers.
  for (int c = c0; c < c1; ++c) support_cell_tree<K>(p, grid, c, st.bounds);
  return rep;
}

}  // namespace sphtask::tasks
