#pragma once
// The obvious O(N^2) references: every particle against every other and every periodic image,
// with the SPH sums written out from the equations here (Springel & Hernquist 2002 eqs. 5, 8;
// Springel 2005 eqs. 7, 9-11; Monaghan 1997; Price 2008 eq. 28), not through the engine's pair
// functions, which are what the tests check. Only the kernel's w_hat(u) and dw_hat/du come from
// the engine; tests/unit/test_kernel.cpp checks those on their own (normalisation, derivative).
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "tasks/physics/density.hpp"
#include "tasks/physics/kernel.hpp"
#include "tasks/schemes/gadget2/fields.hpp"

namespace sphtask::test {

// Calls f(i, j, dx, r2) for every i, j and image of j within the larger support of the pair; a
// box of zero size means open boundaries (no images).
template <class K, class F>
void for_each_pair_brute(const tasks::gadget2::Store& p, const std::array<double, 3>& box, F&& f) {
  constexpr int D = K::dim;
  const std::size_t n = p.size();
  const int images = box[0] == 0 ? 1 : D == 1 ? 3 : D == 2 ? 9 : 27;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      for (int k = 0; k < images; ++k) {
        std::array<double, D> dx;
        int r = k;
        bool self = i == j;
        for (int d = 0; d < D; ++d) {
          const int o = images == 1 ? 0 : r % 3 - 1;
          r /= 3;
          if (o != 0) self = false;
          dx[d] = p.x[d][i] - (p.x[d][j] + o * box[d]);
        }
        if (self) continue;
        double r2 = 0;
        for (int d = 0; d < D; ++d) r2 += dx[d] * dx[d];
        const double H = K::gamma * std::max(p.h[i], p.h[j]);
        if (r2 < H * H) f(i, j, dx, r2);
      }
}

// The density sums before the particle's own term and the h^-D factors (what the loops hold):
// sum m_j w(u), -sum m_j (D w + u w'), sum w, -sum (D w + u w'), -sum m_j w'/r (v_i - v_j).dx_ij and
// sum m_j w'/r (v_i - v_j) x dx_ij, with u = r / h_i, over the j inside i's support.
template <class K, int D = K::dim>
std::vector<physics::DensitySums<D>> density_brute(const tasks::gadget2::Store& p, const std::array<double, 3>& box) {
  std::vector<physics::DensitySums<D>> s(p.size());
  for_each_pair_brute<K>(p, box, [&](std::size_t i, std::size_t j, const std::array<double, D>& dx, double r2) {
    const double r = std::sqrt(r2), u = r / p.h[i];
    if (u >= K::gamma) return;
    const physics::KernelValue w = physics::kernel<K>(u);
    double dvdx = 0;
    std::array<double, 3> dv{}, cross{};
    for (int d = 0; d < D; ++d) {
      dv[d] = p.v_pred[d][i] - p.v_pred[d][j];
      dvdx += dv[d] * dx[d];
    }
    if (D == 3) cross = {dv[1] * dx[2] - dv[2] * dx[1], dv[2] * dx[0] - dv[0] * dx[2], dv[0] * dx[1] - dv[1] * dx[0]};
    if (D == 2) cross = {dv[0] * dx[1] - dv[1] * dx[0], 0, 0};
    const double grad = r > 0 ? p.m[j] * w.dw_du / r : 0.0;
    s[i].rho += p.m[j] * w.w;
    s[i].rho_dh -= p.m[j] * (D * w.w + u * w.dw_du);
    s[i].wcount += w.w;
    s[i].wcount_dh -= D * w.w + u * w.dw_du;
    s[i].div_v -= grad * dvdx;
    for (int k = 0; k < physics::curl_components<D>; ++k) s[i].curl_v[k] += grad * cross[k];
  });
  return s;
}

struct ForceSums {
  std::array<double, 3> a{};
  double adot = 0, v_sig = 0;
};

// a_i = -sum_j m_j [f_i P_i/rho_i^2 grad W(h_i) + f_j P_j/rho_j^2 grad W(h_j) + Pi_ij grad W_bar]
// with pterm = f P / rho^2; Pi_ij = -(visc_i + visc_j)/4 v_sig mu_ij / rho_bar, mu = min(v_ij.x_ij, 0)/r,
// v_sig = c_i + c_j - beta mu; and the entropy rate before its factor (gamma-1)/(2 rho^(gamma-1)):
// sum_j m_j Pi_ij v_ij . grad W_bar, plus twice Price's conduction du/dt term when it is on.
template <class K, bool Conduction = false>
std::vector<ForceSums> force_brute(const tasks::gadget2::Store& p, const std::array<double, 3>& box, double beta,
                                   double conduction_alpha = 0) {
  constexpr int D = K::dim;
  std::vector<ForceSums> s(p.size());
  auto dW_dr = [](double r, double h) { return physics::kernel<K>(r / h).dw_du / std::pow(h, D + 1); };
  for_each_pair_brute<K>(p, box, [&](std::size_t i, std::size_t j, const std::array<double, D>& dx, double r2) {
    const double r = std::sqrt(r2);
    if (!(r > 0)) return;
    double dvdx = 0;
    for (int d = 0; d < D; ++d) dvdx += (p.v_pred[d][i] - p.v_pred[d][j]) * dx[d];
    const double Wi = dW_dr(r, p.h[i]), Wj = dW_dr(r, p.h[j]), W_bar = 0.5 * (Wi + Wj);
    const double mu = std::min(dvdx, 0.0) / r;
    const double v_sig = p.c[i] + p.c[j] - beta * mu;
    const double rho_bar = 0.5 * (p.rho[i] + p.rho[j]);
    const double Pi = -(p.visc[i] + p.visc[j]) / 4 * v_sig * mu / rho_bar;
    const double acc = (p.pterm[i] * Wi + p.pterm[j] * Wj + Pi * W_bar) / r;
    for (int d = 0; d < D; ++d) s[i].a[d] -= p.m[j] * acc * dx[d];
    s[i].adot += p.m[j] * Pi * W_bar * dvdx / r;
    if (Conduction) {
      const double v_u = std::sqrt(std::fabs(p.P[i] - p.P[j]) / rho_bar);
      s[i].adot += 2 * p.m[j] * conduction_alpha * v_u * (p.u_pred[i] - p.u_pred[j]) / rho_bar * W_bar;
    }
    s[i].v_sig = std::max(s[i].v_sig, v_sig);
  });
  return s;
}

}  // namespace sphtask::test
