#pragma once
// Neighbour loops over particle ranges: the density and force sums of a cell with itself or with
// a neighbour cell, symmetric (both sides updated, each pair evaluated once) or one-sided, and the
// density gather of a single particle over its stencil (the ghost's recomputation).
// They only loop: every formula is in physics/hydro.hpp.
//
// Accumulation order is fixed: particle i's sums are loaded, extended in j order and stored, so a
// symmetric loop gives the same bits as the two one-sided loops it replaces (tested).
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "tasks/cell_bounds.hpp"
#include "tasks/cell_grid.hpp"
#include "tasks/particles.hpp"
#include "tasks/physics/hydro.hpp"
#include "tasks/time_bins.hpp"

namespace sphtask::tasks {

struct Range {
  std::uint32_t begin, end;
};

// ---------------------------------------------------------------------------------------------
// Density

template <int D> struct DensityView {
  static constexpr int NC = physics::curl_components<D>;
  std::array<const double*, D> x, v;
  const double *m, *h;
  const std::uint8_t* active;  // with time bins: only active particles' sums are updated
  double *rho, *rho_dh, *wcount, *wcount_dh, *div_v;
  std::array<double*, NC> curl;

  explicit DensityView(Particles& p)
      : m(p.m.data()), h(p.h.data()), active(p.active.data()), rho(p.rho.data()), rho_dh(p.rho_dh.data()),
        wcount(p.wcount.data()), wcount_dh(p.wcount_dh.data()), div_v(p.div_v.data()) {
    for (int d = 0; d < D; ++d) {
      x[d] = p.x[d].data();
      v[d] = p.v_pred[d].data();
    }
    // 2D has only the z component of the curl
    for (int k = 0; k < NC; ++k) curl[k] = p.curl_v[D == 2 ? 2 : k].data();
  }

  physics::DensitySums<D> load(std::uint32_t i) const {
    physics::DensitySums<D> s{rho[i], rho_dh[i], wcount[i], wcount_dh[i], div_v[i], {}};
    for (int k = 0; k < NC; ++k) s.curl_v[k] = curl[k][i];
    return s;
  }
  void store(std::uint32_t i, const physics::DensitySums<D>& s) const {
    rho[i] = s.rho;
    rho_dh[i] = s.rho_dh;
    wcount[i] = s.wcount;
    wcount_dh[i] = s.wcount_dh;
    div_v[i] = s.div_v;
    for (int k = 0; k < NC; ++k) curl[k][i] = s.curl_v[k];
  }
  void clear(std::uint32_t i) const { store(i, {}); }
};

namespace detail {
// r^-1 with r = 0 (two particles at one point) mapped to 0: the kernel gradient vanishes there.
inline double safe_inverse(double r) { return r > 0 ? 1.0 / r : 0.0; }
}  // namespace detail

// Sums over the pairs (i in ci, j in cj) with x_j + shift; symmetric updates both sides. With
// ci == cj and a zero shift this is the cell with itself (each unordered pair once). With the
// bounds of cj, particles i out of reach of all of cj are skipped.
// Curl: also sum the velocity curl (only the Balsara switch needs it).
// Bins: individual time steps; only particles flagged active are updated (inactive ones still
// count as neighbours).
template <class K, bool Symmetric, bool Curl = true, bool Bins = false>
void density_cells(const DensityView<K::dim>& p, Range ci, Range cj, const std::array<double, K::dim>& shift, bool same_cell,
                   const Bounds<K::dim>* far = nullptr) {
  constexpr int D = K::dim;
  using namespace physics;
  constexpr double g2 = kernel_gamma<K> * kernel_gamma<K>;
  for (std::uint32_t i = ci.begin; i < ci.end; ++i) {
    Vec<D> xi, vi;
    for (int d = 0; d < D; ++d) {
      xi[d] = p.x[d][i] - shift[d];
      vi[d] = p.v[d][i];
    }
    const double hi_inv = 1.0 / p.h[i];
    const double Hi2 = g2 * p.h[i] * p.h[i];
    if (far && gap2<D>(xi, *far) >= std::max(Hi2, Symmetric ? far->support * far->support : 0.0)) continue;
    const bool active_i = !Bins || p.active[i];
    if (!Symmetric && !active_i) continue;
    const double mi = p.m[i];
    DensitySums<D> si = p.load(i);
    const std::uint32_t j0 = (same_cell && Symmetric) ? i + 1 : cj.begin;
    for (std::uint32_t j = j0; j < cj.end; ++j) {
      if (same_cell && j == i) continue;
      const bool active_j = !Bins || p.active[j];
      if (!active_i && !active_j) continue;
      Vec<D> dx;
      double r2 = 0;
      for (int d = 0; d < D; ++d) {
        dx[d] = xi[d] - p.x[d][j];
        r2 += dx[d] * dx[d];
      }
      const double hj = p.h[j];
      const double Hj2 = g2 * hj * hj;
      if (r2 >= Hi2 && (!Symmetric || r2 >= Hj2)) continue;
      const double r = std::sqrt(r2);
      const double r_inv = detail::safe_inverse(r);
      Vec<D> dv;
      for (int d = 0; d < D; ++d) dv[d] = vi[d] - p.v[d][j];
      const double dvdx = dot<D>(dv, dx);
      const auto curl = Curl ? cross<D>(dv, dx) : std::array<double, curl_components<D>>{};
      if (active_i && r2 < Hi2) density_accumulate<D, Curl>(si, p.m[j], density_term<K>(r, r_inv, hi_inv), dvdx, curl);
      if (Symmetric && active_j && r2 < Hj2) {
        DensitySums<D> sj = p.load(j);
        density_accumulate<D, Curl>(sj, mi, density_term<K>(r, r_inv, 1.0 / hj), dvdx, curl);
        p.store(j, sj);
      }
    }
    if (active_i) p.store(i, si);
  }
}

// A sub-cell seen from a particle: its range, its bounds and the shift of its periodic image.
template <int D> struct NeighbourRange {
  Range range;
  std::array<double, D> shift;
  const Bounds<D>* bounds;
};

// The density sums of particle i with smoothing length h over the given neighbour sub-cells
// (x_j + shift), without i itself: what end_density() expects.
template <class K, bool Curl = true>
physics::DensitySums<K::dim> density_gather(const DensityView<K::dim>& p, std::uint32_t i, double h,
                                       const std::vector<NeighbourRange<K::dim>>& neighbours) {
  constexpr int D = K::dim;
  using namespace physics;
  constexpr double g2 = kernel_gamma<K> * kernel_gamma<K>;
  const double h_inv = 1.0 / h;
  const double H2 = g2 * h * h;
  DensitySums<D> s{};
  for (const NeighbourRange<D>& nb : neighbours) {
    Vec<D> xi, vi;
    for (int d = 0; d < D; ++d) {
      xi[d] = p.x[d][i] - nb.shift[d];
      vi[d] = p.v[d][i];
    }
    if (gap2<D>(xi, *nb.bounds) >= H2) continue;
    const bool zero_shift = nb.shift == std::array<double, D>{};
    for (std::uint32_t j = nb.range.begin; j < nb.range.end; ++j) {
      if (zero_shift && j == i) continue;
      Vec<D> dx;
      double r2 = 0;
      for (int d = 0; d < D; ++d) {
        dx[d] = xi[d] - p.x[d][j];
        r2 += dx[d] * dx[d];
      }
      if (r2 >= H2) continue;
      const double r = std::sqrt(r2);
      Vec<D> dv;
      for (int d = 0; d < D; ++d) dv[d] = vi[d] - p.v[d][j];
      density_accumulate<D, Curl>(s, p.m[j], density_term<K>(r, detail::safe_inverse(r), h_inv), dot<D>(dv, dx),
                                  Curl ? cross<D>(dv, dx) : std::array<double, curl_components<D>>{});
    }
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// Force

template <int D> struct ForceView {
  std::array<const double*, D> x, v;
  const double *m, *h, *rho, *pterm, *c, *visc;
  const double *u, *P;  // predicted internal energy and pressure, with conduction only
  std::array<double*, D> a;
  double *Adot, *v_sig;
  // time bins: active flags and bins; the smallest neighbour bin of active particles and the
  // wake-up flags of inactive ones (the time-step limiter)
  const std::uint8_t* active;
  const std::int8_t* bin;
  std::int8_t* min_ngb_bin;
  std::uint8_t* wake;

  explicit ForceView(Particles& p)
      : m(p.m.data()), h(p.h.data()), rho(p.rho.data()), pterm(p.pterm.data()), c(p.c.data()), visc(p.visc.data()),
        u(p.u_pred.data()), P(p.P.data()), Adot(p.Adot.data()), v_sig(p.v_sig.data()), active(p.active.data()),
        bin(p.bin.data()), min_ngb_bin(p.min_ngb_bin.data()), wake(p.wake.data()) {
    for (int d = 0; d < D; ++d) {
      x[d] = p.x[d].data();
      v[d] = p.v_pred[d].data();
      a[d] = p.a[d].data();
    }
  }
  template <bool Conduction> physics::ForceSide side(std::uint32_t i) const {
    if constexpr (Conduction) return {1.0 / h[i], rho[i], pterm[i], c[i], visc[i], u[i], P[i]};
    else return {1.0 / h[i], rho[i], pterm[i], c[i], visc[i]};
  }
};

struct ForceParams {
  physics::ViscosityParams viscosity;
  double conduction_alpha = 0;
  int max_bin_difference = -1;  // time-step limiter: wake neighbours more bins above; < 0: off
  // With the limiter: the Courant step a sleeping neighbour j would take from this pair's signal
  // velocity, dt_j = courant h_j / v_sig_ij, in bins of `tick` (Saitoh & Makino 2009, sec. 3).
  double courant = 0, tick = 1;
};

// Bins: individual time steps (see density_cells), with the limiter's bookkeeping: every active
// particle learns its smallest neighbour bin, and inactive neighbours whose bin is more than
// max_bin_difference above an active particle's are flagged to wake up.
template <class K, bool Symmetric, bool Conduction = false, bool Bins = false>
void force_cells(const ForceView<K::dim>& p, Range ci, Range cj, const std::array<double, K::dim>& shift, bool same_cell,
                 const ForceParams& fp, const Bounds<K::dim>* far = nullptr) {
  constexpr int D = K::dim;
  using namespace physics;
  constexpr double g2 = kernel_gamma<K> * kernel_gamma<K>;
  for (std::uint32_t i = ci.begin; i < ci.end; ++i) {
    Vec<D> xi, vi, ai;
    for (int d = 0; d < D; ++d) xi[d] = p.x[d][i] - shift[d];
    const double Hi2 = g2 * p.h[i] * p.h[i];
    // The force pairs are those within either kernel: reach max(H_i, largest H in cj).
    if (far && gap2<D>(xi, *far) >= std::max(Hi2, far->support * far->support)) continue;
    for (int d = 0; d < D; ++d) {
      vi[d] = p.v[d][i];
      ai[d] = p.a[d][i];
    }
    const bool active_i = !Bins || p.active[i];
    if (!Symmetric && !active_i) continue;
    const ForceSide si = p.template side<Conduction>(i);
    const double mi = p.m[i];
    double adot_i = p.Adot[i], vsig_i = p.v_sig[i];
    int ngb_bin_i = Bins ? p.min_ngb_bin[i] : 0;
    const int bin_i = Bins ? p.bin[i] : 0;
    const std::uint32_t j0 = (same_cell && Symmetric) ? i + 1 : cj.begin;
    for (std::uint32_t j = j0; j < cj.end; ++j) {
      if (same_cell && j == i) continue;
      const bool active_j = !Bins || p.active[j];
      if (!active_i && !active_j) continue;
      Vec<D> dx;
      double r2 = 0;
      for (int d = 0; d < D; ++d) {
        dx[d] = xi[d] - p.x[d][j];
        r2 += dx[d] * dx[d];
      }
      const double Hj2 = g2 * p.h[j] * p.h[j];
      if (r2 >= Hi2 && r2 >= Hj2) continue;
      const double r = std::sqrt(r2);
      Vec<D> dv;
      for (int d = 0; d < D; ++d) dv[d] = vi[d] - p.v[d][j];
      const ForceTerm t = force_term<K, Conduction>(r, detail::safe_inverse(r), dot<D>(dv, dx), si,
                                                    p.template side<Conduction>(j), fp.viscosity, fp.conduction_alpha);
      const double mj = p.m[j];
      if (active_i) {
        for (int d = 0; d < D; ++d) ai[d] -= mj * t.acc * dx[d];
        adot_i += Conduction ? mj * (t.adot + 2 * t.cond) : mj * t.adot;
        vsig_i = std::max(vsig_i, t.v_sig);
      }
      if constexpr (Symmetric) {
        if (active_j) {
          for (int d = 0; d < D; ++d) p.a[d][j] += mi * t.acc * dx[d];
          p.Adot[j] += Conduction ? mi * (t.adot - 2 * t.cond) : mi * t.adot;
          p.v_sig[j] = std::max(p.v_sig[j], t.v_sig);
        }
      }
      if constexpr (Bins) {
        const int bin_j = p.bin[j];
        if (active_i) ngb_bin_i = std::min(ngb_bin_i, bin_j);
        if (Symmetric && active_j) p.min_ngb_bin[j] = static_cast<std::int8_t>(std::min<int>(p.min_ngb_bin[j], bin_i));
        if (fp.max_bin_difference >= 0) {
          // Wake a sleeping neighbour whose bin is too far above the active particle's, or above
          // what the pair's signal velocity allows it (a shock arriving from an active region).
          auto too_slow = [&](int bin_sleeper, int bin_awake, double h_sleeper) {
            const int courant_bin = bin_for(fp.courant * h_sleeper / t.v_sig, fp.tick);
            return bin_sleeper > bin_awake + fp.max_bin_difference || bin_sleeper > courant_bin;
          };
          if (active_i && !active_j && too_slow(bin_j, bin_i, p.h[j])) p.wake[j] = 1;
          if (Symmetric && active_j && !active_i && too_slow(bin_i, bin_j, p.h[i])) p.wake[i] = 1;
        }
      }
    }
    if (active_i) {
      for (int d = 0; d < D; ++d) p.a[d][i] = ai[d];
      p.Adot[i] = adot_i;
      p.v_sig[i] = vsig_i;
      if constexpr (Bins) p.min_ngb_bin[i] = static_cast<std::int8_t>(ngb_bin_i);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// A cell pair as a task body runs it: sub-cell by sub-cell, skipping sub-cell pairs whose boxes
// are farther apart than the larger of their kernel supports.

// With time bins only sub-cell pairs holding an active particle are run.
template <int D, class F>
void for_each_subcell_pair(const CellGrid<D>& grid, const std::vector<Bounds<D>>& bounds, const CellPair<D>& cp,
                           bool bins, F&& f) {
  constexpr int S = CellGrid<D>::subcells;
  const bool self = cp.is_self();
  for (int a = 0; a < S; ++a) {
    const Range ra{grid.subcell_begin(cp.ci, a), grid.subcell_end(cp.ci, a)};
    if (ra.begin == ra.end) continue;
    const Bounds<D>& ba = bounds[cp.ci * S + a];
    if (self && (!bins || ba.active > 0)) f(ra, ra, true, nullptr);
    for (int b = self ? a + 1 : 0; b < S; ++b) {
      const Range rb{grid.subcell_begin(cp.cj, b), grid.subcell_end(cp.cj, b)};
      if (rb.begin == rb.end) continue;
      const Bounds<D>& bb = bounds[cp.cj * S + b];
      if (bins && ba.active == 0 && bb.active == 0) continue;
      const double reach = std::max(ba.support, bb.support);
      if (gap2<D>(ba, bb, cp.shift) >= reach * reach) continue;
      f(ra, rb, false, &bb);
    }
  }
}

template <class K, bool Curl, bool Bins = false>
void density_pair_task(const CellGrid<K::dim>& grid, const std::vector<Bounds<K::dim>>& bounds, const DensityView<K::dim>& p,
                       const PairTask<K::dim>& task) {
  constexpr int D = K::dim;
  for (const CellPair<D>& cp : task.pairs)
    for_each_subcell_pair<D>(grid, bounds, cp, Bins, [&](Range ra, Range rb, bool same, const Bounds<D>* far) {
      density_cells<K, true, Curl, Bins>(p, ra, rb, same ? std::array<double, D>{} : cp.shift, same, far);
    });
}

template <class K, bool Conduction, bool Bins = false>
void force_pair_task(const CellGrid<K::dim>& grid, const std::vector<Bounds<K::dim>>& bounds, const ForceView<K::dim>& p,
                     const PairTask<K::dim>& task, const ForceParams& fp) {
  constexpr int D = K::dim;
  for (const CellPair<D>& cp : task.pairs)
    for_each_subcell_pair<D>(grid, bounds, cp, Bins, [&](Range ra, Range rb, bool same, const Bounds<D>* far) {
      force_cells<K, true, Conduction, Bins>(p, ra, rb, same ? std::array<double, D>{} : cp.shift, same, fp, far);
    });
}

}  // namespace sphtask::tasks
