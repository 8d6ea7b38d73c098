#pragma once
// The ghost of one block: finish the density sums, iterate h to the target neighbour number
// (recomputing the sums of unconverged particles by a gather over their stencil), then prepare
// the force inputs and clear the force accumulators.
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "tasks/cell_bounds.hpp"
#include "tasks/cell_grid.hpp"
#include "tasks/interactions.hpp"
#include "tasks/physics/eos.hpp"
#include "tasks/physics/hydro.hpp"

namespace sphtask::tasks {

struct GhostParams {
  double eta, tolerance, gamma;
  double h_max;         // user limit on h
  double h_cell_limit;  // largest h the cell grid can serve this step
  int max_iterations;
  bool entropy_from_u;  // first pass: A holds u; write A_pred = A(u, rho)
  double alpha;         // constant viscosity alpha (when particles carry no alpha of their own)
  bool balsara;         // multiply alpha by the Balsara factor (needs the curl)
  bool conduction;      // keep u_pred and P for the conduction term
  bool bins;            // individual time steps: only particles flagged active
};

struct GhostReport {
  int max_iterations = 0;         // most density evaluations any particle of the block needed
  std::uint32_t recomputed = 0;   // particle-evaluations done by the gather
  std::uint32_t capped = 0;       // particles whose h was held at the cell limit
  std::int64_t failed = -1;       // first particle that did not converge (index), or -1
  double failed_h = 0, failed_wcount = 0;
};

// bounds: of every sub-cell (positions after the drift); the block's own supports are updated
// to the converged h for the force loop.
template <class K, bool Curl>
GhostReport ghost_block(const CellGrid<K::dim>& grid, std::vector<Bounds<K::dim>>& bounds, Particles& p, int block,
                        const GhostParams& gp) {
  constexpr int D = K::dim;
  using namespace physics;
  GhostReport rep;
  const DensityView<D> dv(p);
  const double h_limit = std::min(gp.h_max, gp.h_cell_limit);
  const bool own_alpha = !p.alpha.empty();

  struct Pending {
    std::uint32_t i;
    int cell;
    double h;
    HBracket bracket;
  };
  std::vector<Pending> pending;

  auto finish = [&](std::uint32_t i, const DensitySums<D>& s, bool at_limit) {
    dv.store(i, s);
    if (at_limit && gp.h_cell_limit < gp.h_max) ++rep.capped;
    if (gp.entropy_from_u) p.A_pred[i] = entropy_from_internal_energy(p.A[i], s.rho, gp.gamma);
    const ForceInputs f =
        prepare_force<D>(s, p.A_pred[i], p.h[i], gp.gamma, own_alpha ? p.alpha[i] : gp.alpha, gp.balsara);
    p.pterm[i] = f.pterm;
    p.c[i] = f.c;
    p.visc[i] = f.visc;
    p.f[i] = f.f;
    if (gp.bins) p.min_ngb_bin[i] = std::numeric_limits<std::int8_t>::max();
    if (gp.conduction) {
      p.P[i] = f.P;
      p.u_pred[i] = f.P / ((gp.gamma - 1) * s.rho);
    }
    for (int d = 0; d < D; ++d) p.a[d][i] = 0;
    p.Adot[i] = 0;
    p.v_sig[i] = f.c;  // an isolated particle still has a sound-crossing time step
  };

  const int c0 = grid.block_first_cell(block), c1 = grid.block_first_cell(block + 1);
  for (int c = c0; c < c1; ++c)
    for (std::uint32_t i = grid.cell_begin(c); i < grid.cell_end(c); ++i) {
      if (gp.bins && !p.active[i]) continue;
      const DensitySums<D> s = end_density<K>(dv.load(i), p.m[i], p.h[i]);
      HBracket bracket;
      const HStep step = h_iteration_step<D>(s, p.h[i], bracket, gp.eta, gp.tolerance, h_limit);
      if (step.converged) finish(i, s, step.at_limit);
      else pending.push_back({i, c, step.h, bracket});
    }
  rep.max_iterations = pending.empty() ? 1 : 2;

  std::vector<NeighbourRange<D>> neighbours;
  int current_cell = -1;
  for (int iteration = 2; !pending.empty(); ++iteration) {
    if (iteration > gp.max_iterations) {
      const Pending& f = pending.front();
      rep.failed = f.i;
      rep.failed_h = f.h;
      rep.failed_wcount = p.wcount[f.i];
      break;
    }
    rep.max_iterations = iteration;
    std::size_t kept = 0;
    for (Pending& q : pending) {
      if (q.cell != current_cell) {  // pending particles are in cell order
        neighbours.clear();
        for (const auto& [c, shift] : grid.stencil(q.cell))
          for (int sub = 0; sub < CellGrid<D>::subcells; ++sub)
            if (grid.subcell_begin(c, sub) < grid.subcell_end(c, sub))
              neighbours.push_back({Range{grid.subcell_begin(c, sub), grid.subcell_end(c, sub)}, shift,
                                    &bounds[c * CellGrid<D>::subcells + sub]});
        current_cell = q.cell;
      }
      p.h[q.i] = q.h;
      const DensitySums<D> s = end_density<K>(density_gather<K, Curl>(dv, q.i, q.h, neighbours), p.m[q.i], q.h);
      ++rep.recomputed;
      const HStep step = h_iteration_step<D>(s, q.h, q.bracket, gp.eta, gp.tolerance, h_limit);
      if (step.converged) {
        finish(q.i, s, step.at_limit);
      } else {
        p.wcount[q.i] = s.wcount;
        q.h = step.h;
        pending[kept++] = q;
      }
    }
    pending.resize(kept);
  }
  // Only the supports: neighbouring ghosts may be reading these boxes in their gathers.
  for (int c = c0; c < c1; ++c)
    for (int sub = 0; sub < CellGrid<D>::subcells; ++sub)
      bounds[c * CellGrid<D>::subcells + sub].support =
          support_of<K>(p, grid.subcell_begin(c, sub), grid.subcell_end(c, sub));
  return rep;
}

}  // namespace sphtask::tasks
