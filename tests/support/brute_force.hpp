#pragma once
// The obvious O(N^2) references: every particle against every other and every periodic image.
#include <array>
#include <vector>

#include "tasks/schemes/gadget2/equations.hpp"
#include "tasks/schemes/gadget2/fields.hpp"

namespace sphtask::test {

// Calls f(i, j, dx) for every i, j and image of j within the largest support of the pair; a box
// of zero size means open boundaries (no images).
template <class K, class F>
void for_each_pair_brute(const tasks::gadget2::Store& p, const std::array<double, 3>& box, F&& f) {
  using namespace physics;
  constexpr int D = K::dim;
  const std::size_t n = p.size();
  const int images = box[0] == 0 ? 1 : D == 1 ? 3 : D == 2 ? 9 : 27;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      for (int k = 0; k < images; ++k) {
        Vec<D> dx;
        int r = k;
        bool self = i == j;
        for (int d = 0; d < D; ++d) {
          const int o = images == 1 ? 0 : r % 3 - 1;
          r /= 3;
          if (o != 0) self = false;
          dx[d] = p.x[d][i] - (p.x[d][j] + o * box[d]);
        }
        if (self) continue;
        const double r2 = dot<D>(dx, dx);
        const double H = kernel_gamma<K> * std::max(p.h[i], p.h[j]);
        if (r2 < H * H) f(i, j, dx, r2);
      }
}

template <class K, int D = K::dim>
std::vector<physics::DensitySums<D>> density_brute(const tasks::gadget2::Store& p, const std::array<double, 3>& box) {
  using namespace physics;
  std::vector<DensitySums<D>> s(p.size());
  for_each_pair_brute<K>(p, box, [&](std::size_t i, std::size_t j, const Vec<D>& dx, double r2) {
    const double H = kernel_gamma<K> * p.h[i];
    if (r2 >= H * H) return;
    Vec<D> dv;
    for (int d = 0; d < D; ++d) dv[d] = p.v_pred[d][i] - p.v_pred[d][j];
    const double r = std::sqrt(r2);
    density_accumulate(s[i], p.m[j], density_term<K>(r, r > 0 ? 1 / r : 0, 1 / p.h[i]), dot<D>(dv, dx),
                       cross<D>(dv, dx));
  });
  return s;
}

struct ForceSums {
  std::array<double, 3> a{};
  double adot = 0, v_sig = 0;
};

template <class K, bool Conduction = false>
std::vector<ForceSums> force_brute(const tasks::gadget2::Store& p, const std::array<double, 3>& box,
                                   const physics::ViscosityParams& visc, double conduction_alpha = 0) {
  using namespace physics;
  constexpr int D = K::dim;
  std::vector<ForceSums> s(p.size());
  using tasks::gadget2::ForceSide, tasks::gadget2::ForceTerm, tasks::gadget2::force_term;
  auto side = [&](std::size_t i) {
    ForceSide f{1 / p.h[i], p.rho[i], p.pterm[i], p.c[i], p.visc[i]};
    if (Conduction) {
      f.u = p.u_pred[i];
      f.P = p.P[i];
    }
    return f;
  };
  for_each_pair_brute<K>(p, box, [&](std::size_t i, std::size_t j, const Vec<D>& dx, double r2) {
    Vec<D> dv;
    for (int d = 0; d < D; ++d) dv[d] = p.v_pred[d][i] - p.v_pred[d][j];
    const double r = std::sqrt(r2);
    const ForceTerm t =
        force_term<K, Conduction>(r, r > 0 ? 1 / r : 0, dot<D>(dv, dx), side(i), side(j), visc, conduction_alpha);
    for (int d = 0; d < D; ++d) s[i].a[d] -= p.m[j] * t.acc * dx[d];
    s[i].adot += p.m[j] * (t.adot + 2 * t.cond);
    s[i].v_sig = std::max(s[i].v_sig, t.v_sig);
  });
  return s;
}

}  // namespace sphtask::test
