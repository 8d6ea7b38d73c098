#pragma once
// A scheme's force loop as an interaction of the pair loop: acceleration, the rate of the
// scheme's thermal variable and the signal velocity, plus the time-step limiter's bookkeeping
// with individual steps. What a pair contributes is the scheme's Terms:
//   Side side(i)                                   particle i's inputs
//   Term term(r, r_inv, dvdx, side_i, side_j)      with .acc (a_i -= m_j acc dx, a_j += m_i acc dx),
//                                                  .rate_i, .rate_j (rate_i += m_j rate_i, ...), .v_sig
//   Symmetric: update both particles of each pair (a pair task); else only i (tests).
//   Bins: individual time steps; only active particles are updated, sleeping ones may be woken.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "tasks/loops/limiter.hpp"
#include "tasks/loops/pair_loop.hpp"
#include "tasks/particles/particles.hpp"
#include "tasks/physics/density.hpp"
#include "tasks/physics/kernel.hpp"

namespace sphtask::tasks {

template <class K, bool Symmetric, bool Bins, class Terms> struct ForceInteraction {
  static constexpr int dim = K::dim;
  static constexpr int D = K::dim;
  static constexpr bool symmetric = Symmetric, j_support = true;  // pairs within either support
  static constexpr double support2 = physics::kernel_gamma<K> * physics::kernel_gamma<K>;
  using Side = typename Terms::Side;

  std::array<const double*, D> x, v;
  const double *m, *h;
  std::array<double*, D> a;
  double *rate, *v_sig;
  const std::uint8_t* active_flag;
  LimiterView limiter;
  LimiterParams limits;
  Terms terms;

  // rate: the scheme's thermal rate column (dA/dt, du/dt), summed here.
  ForceInteraction(CoreFields& p, Column& rate_column, const LimiterParams& lp, const Terms& t)
      : m(p.m.data()), h(p.h.data()), rate(rate_column.data()), v_sig(p.v_sig.data()), active_flag(p.active.data()),
        limiter(p), limits(lp), terms(t) {
    for (int d = 0; d < D; ++d) {
      x[d] = p.x[d].data();
      v[d] = p.v_pred[d].data();
      a[d] = p.a[d].data();
    }
  }

  // ---- the pair loop's interface ----
  bool active(std::uint32_t i) const { return !Bins || active_flag[i]; }

  struct Acc {
    std::array<double, D> a;
    double m, rate, vsig;
    LimiterView::Acc lim;
  };
  Acc begin(std::uint32_t i) const {
    Acc acc;
    for (int d = 0; d < D; ++d) acc.a[d] = a[d][i];
    acc.m = m[i];
    acc.rate = rate[i];
    acc.vsig = v_sig[i];
    acc.lim = Bins ? limiter.begin(i) : LimiterView::Acc{0, 0};
    return acc;
  }
  // The scheme's terms of a pair (pair_loop.hpp's PairList).
  struct Batch {
    double acc[pair_batch], rate_i[pair_batch], rate_j[pair_batch], v_sig[pair_batch];
  };
  void term(Batch& b, std::uint32_t f, std::uint32_t i, std::uint32_t j, const std::array<double, D>& dx,
            double r2) const {
    const double r = std::sqrt(r2);
    std::array<double, D> dv;
    for (int d = 0; d < D; ++d) dv[d] = v[d][i] - v[d][j];
    const auto t = terms.term(r, safe_inverse(r), physics::dot<D>(dv, dx), terms.side(i), terms.side(j));
    b.acc[f] = t.acc;
    b.rate_i[f] = t.rate_i;
    b.rate_j[f] = t.rate_j;
    b.v_sig[f] = t.v_sig;
  }
  void apply(Acc& acc, std::uint32_t i, std::uint32_t j, const std::array<double, D>& dx, double, double, double,
             bool active_i, bool active_j, const Batch& b, std::uint32_t f) const {
    const double mj = m[j], t_acc = b.acc[f], v_sig_ij = b.v_sig[f];
    if (active_i) {
      for (int d = 0; d < D; ++d) acc.a[d] -= mj * t_acc * dx[d];
      acc.rate += mj * b.rate_i[f];
      acc.vsig = std::max(acc.vsig, v_sig_ij);
    }
    if constexpr (Symmetric) {
      if (active_j) {
        for (int d = 0; d < D; ++d) a[d][j] += acc.m * t_acc * dx[d];
        rate[j] += acc.m * b.rate_j[f];
        v_sig[j] = std::max(v_sig[j], v_sig_ij);
      }
    }
    if constexpr (Bins) limiter.pair<Symmetric>(acc.lim, i, j, active_i, active_j, v_sig_ij, limits);
  }
  void end(std::uint32_t i, const Acc& acc) const {
    for (int d = 0; d < D; ++d) a[d][i] = acc.a[d];
    rate[i] = acc.rate;
    v_sig[i] = acc.vsig;
    if constexpr (Bins) limiter.end(i, acc.lim);
  }
};

}  // namespace sphtask::tasks
