#pragma once
// The density sums as an interaction of the pair loop: every scheme here estimates the density
// the same way (physics/density.hpp), into the core fields.
//   Symmetric: update both particles of each pair (a pair task); else only i (the ghost's gather).
//   Curl: also sum the velocity curl (only the Balsara switch needs it).
//   Bins: individual time steps; only particles flagged active are updated (inactive ones still
//         count as neighbours).
#include <array>
#include <cmath>
#include <cstdint>

#include "tasks/loops/pair_loop.hpp"
#include "tasks/particles/particles.hpp"
#include "tasks/physics/density.hpp"
#include "tasks/physics/kernel.hpp"

namespace sphtask::tasks {

template <class K, bool Symmetric, bool Curl, bool Bins> struct DensityInteraction {
  static constexpr int dim = K::dim;
  static constexpr int D = K::dim;
  static constexpr bool symmetric = Symmetric, j_support = Symmetric;
  static constexpr double support2 = physics::kernel_gamma<K> * physics::kernel_gamma<K>;
  static constexpr int NC = physics::curl_components<D>;
  using Sums = physics::DensitySums<D>;

  std::array<const double*, D> x, v;
  const double *m, *h;
  const std::uint8_t* active_flag;
  double *rho, *rho_dh, *wcount, *wcount_dh, *div_v;
  std::array<double*, NC> curl;

  explicit DensityInteraction(CoreFields& p)
      : m(p.m.data()), h(p.h.data()), active_flag(p.active.data()), rho(p.rho.data()), rho_dh(p.rho_dh.data()),
        wcount(p.wcount.data()), wcount_dh(p.wcount_dh().data()), div_v(p.div_v.data()) {
    for (int d = 0; d < D; ++d) {
      x[d] = p.x[d].data();
      v[d] = p.v_pred[d].data();
    }
    // 2D has only the z component of the curl
    for (int k = 0; k < NC; ++k) curl[k] = p.curl_v()[D == 2 ? 2 : k].data();
  }

  Sums load(std::uint32_t i) const {
    Sums s{rho[i], rho_dh[i], wcount[i], wcount_dh[i], div_v[i], {}};
    for (int k = 0; k < NC; ++k) s.curl_v[k] = curl[k][i];
    return s;
  }
  void store(std::uint32_t i, const Sums& s) const {
    rho[i] = s.rho;
    rho_dh[i] = s.rho_dh;
    wcount[i] = s.wcount;
    wcount_dh[i] = s.wcount_dh;
    div_v[i] = s.div_v;
    for (int k = 0; k < NC; ++k) curl[k][i] = s.curl_v[k];
  }
  void clear(std::uint32_t i) const { store(i, {}); }

  // ---- the pair loop's interface ----
  bool active(std::uint32_t i) const { return !Bins || active_flag[i]; }

  struct Acc {
    double m;
    Sums s;
  };
  Acc begin(std::uint32_t i) const { return {m[i], load(i)}; }
  // Both particles' kernel terms and the velocity products of a pair (pair_loop.hpp's PairList).
  struct Batch {
    double w_i[pair_batch], w_dh_i[pair_batch], dw_r_i[pair_batch];
    double w_j[pair_batch], w_dh_j[pair_batch], dw_r_j[pair_batch];
    double dvdx[pair_batch], curl[NC > 0 ? NC : 1][pair_batch];
  };
  void term(Batch& b, std::uint32_t f, std::uint32_t i, std::uint32_t j, const std::array<double, D>& dx,
            double r2) const {
    using namespace physics;
    const double r = std::sqrt(r2);
    const double r_inv = safe_inverse(r);
    std::array<double, D> dv;
    for (int d = 0; d < D; ++d) dv[d] = v[d][i] - v[d][j];
    b.dvdx[f] = dot<D>(dv, dx);
    if constexpr (Curl) {
      const auto cr = cross<D>(dv, dx);
      for (int k = 0; k < NC; ++k) b.curl[k][f] = cr[k];
    }
    const DensityTerm ti = density_term<K>(r, r_inv, 1.0 / h[i]);
    b.w_i[f] = ti.w;
    b.w_dh_i[f] = ti.w_dh;
    b.dw_r_i[f] = ti.dw_r;
    if constexpr (Symmetric) {
      const DensityTerm tj = density_term<K>(r, r_inv, 1.0 / h[j]);
      b.w_j[f] = tj.w;
      b.w_dh_j[f] = tj.w_dh;
      b.dw_r_j[f] = tj.dw_r;
    }
  }
  void apply(Acc& a, std::uint32_t, std::uint32_t j, const std::array<double, D>&, double r2, double Hi2, double Hj2,
             bool active_i, bool active_j, const Batch& b, std::uint32_t f) const {
    using namespace physics;
    std::array<double, NC> cr{};
    if constexpr (Curl)
      for (int k = 0; k < NC; ++k) cr[k] = b.curl[k][f];
    if (active_i && r2 < Hi2)
      density_accumulate<D, Curl>(a.s, m[j], DensityTerm{b.w_i[f], b.w_dh_i[f], b.dw_r_i[f]}, b.dvdx[f], cr);
    if (Symmetric && active_j && r2 < Hj2) {
      Sums sj = load(j);
      density_accumulate<D, Curl>(sj, a.m, DensityTerm{b.w_j[f], b.w_dh_j[f], b.dw_r_j[f]}, b.dvdx[f], cr);
      store(j, sj);
    }
  }
  void end(std::uint32_t i, const Acc& a) const { store(i, a.s); }
};

}  // namespace sphtask::tasks
