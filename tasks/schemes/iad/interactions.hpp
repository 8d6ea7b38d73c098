#pragma once
// IAD SPH's two pair loops as interactions of the pair loop (loops/pair_loop.hpp): the gradient
// loop's sums (the moment matrix and the raw gradients of v and u) and the force loop, whose
// pair terms are vectors (equations.hpp) rather than the scalar along dx that
// loops/force_interaction.hpp adds. Both update the two particles of a pair (pair tasks) and, with
// individual time steps, only active particles.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "tasks/loops/limiter.hpp"
#include "tasks/loops/pair_loop.hpp"
#include "tasks/particles/particles.hpp"
#include "tasks/physics/kernel.hpp"
#include "tasks/schemes/iad/equations.hpp"
#include "tasks/schemes/iad/fields.hpp"

namespace sphtask::tasks::iad {

// How many components a D-dimensional symmetric matrix has, and which slots they are.
template <int D> constexpr int sym_count = D * (D + 1) / 2;
template <int D> constexpr std::array<int, sym_count<D>> sym_slots() {
  std::array<int, sym_count<D>> out{};
  int n = 0;
  for (int k = 0; k < 6; ++k)
    if (in_dimension(k, D)) out[n++] = k;
  return out;
}

// The gradient loop (Rosswog 2015, eqs. 6-7): into cinv, C_i += V_j w_i dx dx^T; into grad_v,
// B_i += V_j w_i dv dx^T. The same products serve both particles of a pair, since swapping i and
// j flips both dx and dv.
template <class K> struct GradientInteraction {
  static constexpr int dim = K::dim;
  static constexpr int D = K::dim;
  static constexpr bool symmetric = true, j_support = true;
  static constexpr double support2 = physics::kernel_gamma<K> * physics::kernel_gamma<K>;
  static constexpr int NS = sym_count<D>;
  static constexpr std::array<int, NS> slots = sym_slots<D>();
  static constexpr int NV = D * D;

  std::array<const double*, D> x, v;
  const double *m, *h, *rho;
  const std::uint8_t* active_flag;
  std::array<double*, NS> C;
  std::array<double*, NV> Bv;

  explicit GradientInteraction(Store& p)
      : m(p.m.data()), h(p.h.data()), rho(p.rho.data()), active_flag(p.active.data()) {
    for (int d = 0; d < D; ++d) {
      x[d] = p.x[d].data();
      v[d] = p.v_pred[d].data();
      for (int e = 0; e < D; ++e) Bv[d * D + e] = p.grad_v[3 * d + e].data();
    }
    for (int k = 0; k < NS; ++k) C[k] = p.cinv[slots[k]].data();
  }

  struct Sums {
    std::array<double, NS> C;
    std::array<double, NV> Bv;
  };
  Sums load(std::uint32_t i) const {
    Sums s;
    for (int k = 0; k < NS; ++k) s.C[k] = C[k][i];
    for (int k = 0; k < NV; ++k) s.Bv[k] = Bv[k][i];
    return s;
  }
  void store(std::uint32_t i, const Sums& s) const {
    for (int k = 0; k < NS; ++k) C[k][i] = s.C[k];
    for (int k = 0; k < NV; ++k) Bv[k][i] = s.Bv[k];
  }
  // s += weight (dx dx^T, dv dx^T)
  static void accumulate(Sums& s, double weight, const std::array<double, D>& dx, const std::array<double, D>& dv) {
    for (int k = 0; k < NS; ++k) s.C[k] += weight * dx[sym_index[slots[k]][0]] * dx[sym_index[slots[k]][1]];
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) s.Bv[a * D + b] += weight * dv[a] * dx[b];
  }

  // ---- the pair loop's interface ----
  bool active(std::uint32_t i) const { return active_flag[i]; }
  struct Acc {
    double V;  // m_i / rho_i: i's weight in j's sums
    Sums s;
  };
  Acc begin(std::uint32_t i) const { return {m[i] / rho[i], load(i)}; }
  struct Batch {
    double w_i[pair_batch], w_j[pair_batch];
  };
  void term(Batch& b, std::uint32_t f, std::uint32_t i, std::uint32_t j, const std::array<double, D>&,
            double r2) const {
    const double r = std::sqrt(r2);
    b.w_i[f] = physics::kernel<K>(r / h[i]).w;
    b.w_j[f] = physics::kernel<K>(r / h[j]).w;
  }
  void apply(Acc& a, std::uint32_t i, std::uint32_t j, const std::array<double, D>& dx, double r2, double Hi2,
             double Hj2, bool active_i, bool active_j, const Batch& b, std::uint32_t f) const {
    std::array<double, D> dv;
    for (int d = 0; d < D; ++d) dv[d] = v[d][i] - v[d][j];
    if (active_i && r2 < Hi2) accumulate(a.s, m[j] / rho[j] * b.w_i[f], dx, dv);
    if (active_j && r2 < Hj2) {
      Sums sj = load(j);
      accumulate(sj, a.V * b.w_j[f], dx, dv);
      store(j, sj);
    }
  }
  void end(std::uint32_t i, const Acc& a) const { store(i, a.s); }
};

// The force loop: equations.hpp's force_term, with the time-step limiter's bookkeeping.
template <class K> struct ForceInteraction {
  static constexpr int dim = K::dim;
  static constexpr int D = K::dim;
  static constexpr bool symmetric = true, j_support = true;
  static constexpr double support2 = physics::kernel_gamma<K> * physics::kernel_gamma<K>;
  static constexpr int NS = sym_count<D>;
  static constexpr std::array<int, NS> slots = sym_slots<D>();

  std::array<const double*, D> x, v;
  const double *m, *h, *rho, *P, *c, *f, *alpha, *u;
  std::array<const double*, NS> cinv;
  std::array<const double*, D * D> grad_v;
  std::array<double*, D> a;
  double *u_dt, *v_sig;
  const std::uint8_t* active_flag;
  LimiterView limiter;
  LimiterParams limits;
  DissipationParams dissipation;

  // alpha_min, alpha_range: alpha -> shock = (alpha - alpha_min) / alpha_range (range 0: none)
  double alpha_min, alpha_range;

  ForceInteraction(Store& p, const LimiterParams& lp, const DissipationParams& dp, double a_min, double a_range)
      : m(p.m.data()), h(p.h.data()), rho(p.rho.data()), P(p.P.data()), c(p.c.data()), f(p.f.data()),
        alpha(p.alpha.data()),
        u(p.u_pred.data()), u_dt(p.u_dt.data()), v_sig(p.v_sig.data()), active_flag(p.active.data()), limiter(p),
        limits(lp), dissipation(dp), alpha_min(a_min), alpha_range(a_range) {
    for (int d = 0; d < D; ++d) {
      x[d] = p.x[d].data();
      v[d] = p.v_pred[d].data();
      a[d] = p.a[d].data();
      for (int e = 0; e < D; ++e) grad_v[d * D + e] = p.grad_v[3 * d + e].data();
    }
    for (int k = 0; k < NS; ++k) cinv[k] = p.cinv[slots[k]].data();
  }

  [[gnu::always_inline]] ForceSide<D> side(std::uint32_t i) const {
    ForceSide<D> s;
    s.h_inv = 1.0 / h[i];
    s.rho = rho[i];
    s.pterm = P[i] / (rho[i] * rho[i]);
    s.c = c[i];
    s.alpha = alpha[i];
    s.u = u[i];
    s.P = P[i];
    s.f = f[i];
    // the shock indicator: 0 at alpha_min, 1 from half of alpha's range up (equations.hpp)
    // (the division is guarded rather than branched around: no branch in the term loop)
    const double scaled = 2 * (s.alpha - alpha_min) / (alpha_range > 0 ? alpha_range : 1.0);
    s.shock = alpha_range > 0 ? std::clamp(scaled, 0.0, 1.0) : 0.0;
    for (int k = 0; k < NS; ++k) {
      const auto [r, q] = sym_index[slots[k]];
      s.cinv(r, q) = s.cinv(q, r) = cinv[k][i];
    }
    for (int d = 0; d < D; ++d)
      for (int e = 0; e < D; ++e) s.grad_v(d, e) = grad_v[d * D + e][i];
    return s;
  }

  // ---- the pair loop's interface ----
  bool active(std::uint32_t i) const { return active_flag[i]; }
  struct Acc {
    std::array<double, D> a;
    double m, rate, vsig;
    LimiterView::Acc lim;
  };
  Acc begin(std::uint32_t i) const {
    Acc acc;
    for (int d = 0; d < D; ++d) acc.a[d] = a[d][i];
    acc.m = m[i];
    acc.rate = u_dt[i];
    acc.vsig = v_sig[i];
    acc.lim = limiter.begin(i);
    return acc;
  }
  struct Batch {
    double F[D][pair_batch], du_i[pair_batch], du_j[pair_batch], v_sig[pair_batch];
  };
  // (term and side always inlined, and without a branch: the batch's loop runs a pair per lane)
  [[gnu::always_inline]] void term(Batch& b, std::uint32_t f, std::uint32_t i, std::uint32_t j,
                                   const std::array<double, D>& dx, double r2) const {
    Vector<D> e, dv;
    for (int d = 0; d < D; ++d) {
      e[d] = dx[d];
      dv[d] = v[d][i] - v[d][j];
    }
    const ForceTerm<D> t = force_term<K>(e, std::sqrt(r2), dv, side(i), side(j), dissipation);
    for (int d = 0; d < D; ++d) b.F[d][f] = t.F[d];
    b.du_i[f] = t.du_i;
    b.du_j[f] = t.du_j;
    b.v_sig[f] = t.v_sig;
  }
  void apply(Acc& acc, std::uint32_t i, std::uint32_t j, const std::array<double, D>&, double, double, double,
             bool active_i, bool active_j, const Batch& b, std::uint32_t f) const {
    const double mj = m[j], v_sig_ij = b.v_sig[f];
    if (active_i) {
      for (int d = 0; d < D; ++d) acc.a[d] -= mj * b.F[d][f];
      acc.rate += mj * b.du_i[f];
      acc.vsig = std::max(acc.vsig, v_sig_ij);
    }
    if (active_j) {
      for (int d = 0; d < D; ++d) a[d][j] += acc.m * b.F[d][f];
      u_dt[j] += acc.m * b.du_j[f];
      v_sig[j] = std::max(v_sig[j], v_sig_ij);
    }
    limiter.pair<true>(acc.lim, i, j, active_i, active_j, v_sig_ij, limits);
  }
  void end(std::uint32_t i, const Acc& acc) const {
    for (int d = 0; d < D; ++d) a[d][i] = acc.a[d];
    u_dt[i] = acc.rate;
    v_sig[i] = acc.vsig;
    limiter.end(i, acc.lim);
  }
};

}  // namespace sphtask::tasks::iad
