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
    std::array<double, D> v;
    double h_inv, m;
    Sums s;
  };
  Acc begin(std::uint32_t i) const {
    Acc a;
    for (int d = 0; d < D; ++d) a.v[d] = v[d][i];
    a.h_inv = 1.0 / h[i];
    a.m = m[i];
    a.s = load(i);
    return a;
  }
  void pair(Acc& a, std::uint32_t, std::uint32_t j, const std::array<double, D>& dx, double r2, double Hi2, double Hj2,
            bool active_i, bool active_j) const {
    using namespace physics;
    const double r = std::sqrt(r2);
    const double r_inv = safe_inverse(r);
    std::array<double, D> dv;
    for (int d = 0; d < D; ++d) dv[d] = a.v[d] - v[d][j];
    const double dvdx = dot<D>(dv, dx);
    const auto cr = Curl ? cross<D>(dv, dx) : std::array<double, NC>{};
    if (active_i && r2 < Hi2) density_accumulate<D, Curl>(a.s, m[j], density_term<K>(r, r_inv, a.h_inv), dvdx, cr);
    if (Symmetric && active_j && r2 < Hj2) {
      Sums sj = load(j);
      density_accumulate<D, Curl>(sj, a.m, density_term<K>(r, r_inv, 1.0 / h[j]), dvdx, cr);
      store(j, sj);
    }
  }
  void end(std::uint32_t i, const Acc& a) const { store(i, a.s); }
};

}  // namespace sphtask::tasks
