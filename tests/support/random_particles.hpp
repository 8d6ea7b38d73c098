#pragma once
// Test particles: random or lattice positions in a periodic box, with the fields the density
// and force loops read.
#include <array>
#include <cmath>
#include <random>

#include "tasks/schemes/gadget2/fields.hpp"
#include "tasks/solver/hydro_solver.hpp"

namespace sphtask::test {

using Store = tasks::gadget2::Store;  // the default scheme's particles

// n particles uniform in the box (one in 17 within 1e-3 of a face), masses and
// velocities random, h about eta times the mean spacing, force inputs random but physical.
template <int D>
Store random_particles(std::size_t n, const std::array<double, 3>& box, unsigned seed, double h_spread = 0.3) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  Store p;
  p.resize(n);
  double volume = 1;
  for (int d = 0; d < D; ++d) volume *= box[d];
  const double spacing = std::pow(volume / static_cast<double>(n), 1.0 / D);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < D; ++d) {
      double x = uni(rng) * box[d];
      if (i % 17 == 0) x = box[d] * ((i % 2) ? 1e-3 * uni(rng) : 1 - 1e-3 * uni(rng));  // at the faces
      p.x[d][i] = x;
      p.v[d][i] = p.v_pred[d][i] = uni(rng) - 0.5;
    }
    p.m[i] = 0.5 + uni(rng);
    p.h[i] = 1.2348 * spacing * (1 + h_spread * (uni(rng) - 0.5));
    p.A[i] = p.A_pred[i] = 1 + uni(rng);
    p.rho[i] = 0.5 + uni(rng);
    p.pterm[i] = 0.1 + uni(rng);
    p.c[i] = 1 + uni(rng);
    p.visc[i] = uni(rng);
    p.id[i] = static_cast<std::int64_t>(i + 1);
  }
  return p;
}

// The same in a unit box, with the first `clumped` particles squeezed into a clump a tenth across
// (at 0.45-0.55) with h a tenth as large: the cells, sized for the largest h, hold trees several
// levels deep.
template <int D> Store clumped_particles(std::size_t n, std::size_t clumped, unsigned seed) {
  Store p = random_particles<D>(n, {1, 1, 1}, seed);
  for (std::size_t i = 0; i < clumped; ++i) {
    for (int d = 0; d < D; ++d) p.x[d][i] = 0.45 + 0.1 * p.x[d][i];
    p.h[i] *= 0.1;
  }
  return p;
}

// What the ghost does between the loops: the force accumulators cleared. The curl and d wcount/dh
// share their columns with a and v_sig (particles.hpp), so the density sums are read before this.
inline void clear_force_outputs(Store& p) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (int d = 0; d < 3; ++d) p.a[d][i] = 0;
    p.Adot[i] = p.v_sig[i] = 0;
  }
}

// A cubic (square, linear) lattice of n_side^D particles of mass 1 at cell centres of a box.
template <int D> Store lattice(int n_side, double box_side, double h_factor = 1.0) {
  Store p;
  std::size_t n = 1;
  for (int d = 0; d < D; ++d) n *= n_side;
  p.resize(n);
  const double dx = box_side / n_side;
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t r = i;
    for (int d = 0; d < D; ++d) {
      p.x[d][i] = (static_cast<double>(r % n_side) + 0.5) * dx;
      r /= n_side;
    }
    p.m[i] = 1;
    p.h[i] = 1.2348 * dx * h_factor;
    p.A[i] = p.A_pred[i] = 1;
    p.id[i] = static_cast<std::int64_t>(i + 1);
  }
  return p;
}

// What make_hydro_solver() takes: the core fields and A as the initial internal energy.
inline tasks::InitialParticles initial(Store p) {
  tasks::InitialParticles ip;
  for (int d = 0; d < 3; ++d) {
    ip.x[d] = std::move(p.x[d]);
    ip.v[d] = std::move(p.v[d]);
  }
  ip.m = std::move(p.m);
  ip.h = std::move(p.h);
  ip.id = std::move(p.id);
  ip.thermal = std::move(p.A);
  return ip;
}

// A copy of a solver's particles, field by field through its public field views.
inline Store particles_of(const tasks::HydroSolver& solver) {
  Store p;
  p.resize(solver.size());
  p.for_each_field([&](const tasks::FieldInfo& info, std::span<tasks::Column* const> cols) {
    tasks::FieldColumns f;
    try {
      f = solver.field(info.name);
    } catch (const std::invalid_argument&) {
      return;  // an optional field this run does not use
    }
    for (int k = 0; k < info.ncomp; ++k) cols[k]->assign(f.data[k], f.data[k] + f.size);
  });
  const auto ids = solver.ids();
  p.id.assign(ids.begin(), ids.end());
  return p;
}

}  // namespace sphtask::test
