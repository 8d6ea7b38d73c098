#pragma once
// The SPH density sums and the smoothing-length iteration as pure functions on values (the
// density half of SWIFT's hydro_iact.h / hydro.h contract): every scheme here estimates the
// density the same way (Springel & Hernquist 2002, SH02, MNRAS 333, 649; Springel 2005, S05,
// MNRAS 364, 1105) and keeps a fixed neighbour number.
// Conventions: dx = x_i - x_j, dv = v_i - v_j, r = |dx|; u = r / h; w_hat as in kernel.hpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "tasks/physics/kernel.hpp"

namespace sphtask::physics {

template <int D> using Vec = std::array<double, D>;

// Components of the velocity curl that can be non-zero: 3 in 3D, only z in 2D, none in 1D.
template <int D> constexpr int curl_components = D == 3 ? 3 : (D == 2 ? 1 : 0);

template <int D> constexpr std::array<double, curl_components<D>> cross(const Vec<D>& a, const Vec<D>& b) {
  if constexpr (D == 3) return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  else if constexpr (D == 2) return {a[0] * b[1] - a[1] * b[0]};
  else return {};
}

template <int D> constexpr double dot(const Vec<D>& a, const Vec<D>& b) {
  double s = 0;
  for (int k = 0; k < D; ++k) s += a[k] * b[k];
  return s;
}

// ---------------------------------------------------------------------------------------------
// Density (SH02 eq. 5; S05 eq. 5) with the h-derivatives needed for the grad-h term (SH02 eq. 8)
// and the velocity divergence and curl for the Balsara switch. While neighbours are summed the
// h^-D factors are left out; end_density() puts them in.

template <int D> struct DensitySums {
  double rho = 0;        // sum m_j w_hat(u_ij)                -> rho_i
  double rho_dh = 0;     // -sum m_j (D w_hat + u w_hat')      -> d rho_i / d h_i
  double wcount = 0;     // sum w_hat(u_ij)                    -> neighbour-number density
  double wcount_dh = 0;  // -sum (D w_hat + u w_hat')          -> its h-derivative
  double div_v = 0;      // -sum m_j w_hat'/r dv.dx            -> div v
  std::array<double, curl_components<D>> curl_v{};  // sum m_j w_hat'/r dv x dx -> curl v
};

// What neighbour j contributes to i's sums, from i's smoothing length.
struct DensityTerm {
  double w;         // w_hat(u)
  double w_dh;      // -(D w_hat + u w_hat')
  double dw_r;      // w_hat'(u) / r
};

template <class K> inline DensityTerm density_term(double r, double r_inv, double h_inv) {
  const double u = r * h_inv;
  const KernelValue k = kernel<K>(u);
  return {k.w, -(K::dim * k.w + u * k.dw_du), k.dw_du * r_inv};
}

// Adds a neighbour of mass m_j with kernel term t to the sums. dvdx = dv.dx and
// curl = dv x dx are the same for both particles of a pair (both factors flip sign).
template <int D, bool Curl = true>
inline void density_accumulate(DensitySums<D>& s, double m_j, const DensityTerm& t, double dvdx,
                               const std::array<double, curl_components<D>>& curl) {
  s.rho += m_j * t.w;
  s.rho_dh += m_j * t.w_dh;
  s.wcount += t.w;
  s.wcount_dh += t.w_dh;
  const double f = m_j * t.dw_r;
  s.div_v -= f * dvdx;
  if constexpr (Curl)
    for (int k = 0; k < curl_components<D>; ++k) s.curl_v[k] += f * curl[k];
}

// Adds the particle's own contribution and the missing powers of h (SWIFT's hydro_end_density).
template <class K> inline DensitySums<K::dim> end_density(DensitySums<K::dim> s, double m, double h) {
  constexpr int D = K::dim;
  constexpr double root = kernel_root<K>;
  const double h_inv = 1.0 / h;
  const double h_inv_d = ipow<D>(h_inv);
  const double h_inv_d1 = h_inv_d * h_inv;
  s.rho = (s.rho + m * root) * h_inv_d;
  s.rho_dh = (s.rho_dh - D * m * root) * h_inv_d1;
  s.wcount = (s.wcount + root) * h_inv_d;
  s.wcount_dh = (s.wcount_dh - D * root) * h_inv_d1;
  const double f = h_inv_d1 / s.rho;
  s.div_v *= f;
  for (auto& c : s.curl_v) c *= f;
  return s;
}

// The grad-h factor f = 1 / (1 + h/(D rho) d rho/dh) (SH02 eq. 8), with Gadget-2's guard
// (density.c): where the h-derivative term approaches -1 the factor would blow up (irregular
// particle sets, mostly in 1D); fall back to f = 1 there.
template <int D> inline double grad_h_factor(const DensitySums<D>& s, double h) {
  const double dlogrho_dlogh = h * s.rho_dh / (D * s.rho);
  return dlogrho_dlogh > -0.9 ? 1.0 / (1.0 + dlogrho_dlogh) : 1.0;
}

// ---------------------------------------------------------------------------------------------
// Smoothing length: h_i solves  h_i^D * wcount_i(h_i) = eta^D  (a fixed neighbour number,
// SWIFT's form of SH02 eq. 6). Newton-Raphson inside a bisection bracket, each step clamped to
// [h/2, 2h] and to [h_min, h_max].

struct HBracket {
  double left = 0;
  double right = std::numeric_limits<double>::infinity();
};

struct HStep {
  double h;            // the next smoothing length to try, or the converged one
  bool converged;      // |h_new - h| <= tol h: keep h and its sums
  bool at_limit;       // converged only because h is pinned at h_max (too few neighbours)
  bool extrapolated = false;  // converged at the Newton step's h: its sums by extrapolate_density()
};

// A Newton step this small is taken without summing the neighbours again: the sums are carried
// to the new h to first order. The error of rho is c delta^2 relative for a step delta =
// |h_new - h| / h, c ~ D (D+1) / 2 from the h^-D w(r/h) terms' second derivative (random
// particles: c up to 6 in 2D); with delta <= sqrt(tol) / 4 (2.5e-3 at tol = 1e-4) it stays below
// tol / 2 for c <= 8. Sedov 3D 32^3: 98% of the first passes that miss tol = 1e-4 miss it by
// less than that, and each miss cost a second sum over the particle's neighbours; the energy
// error stays 1.9e-3 (a limit three times larger moved it to -1.5e-3).
inline double extrapolation_limit(double tol) { return 0.25 * std::sqrt(tol); }

// The sums at h + dh to first order in dh: rho and the neighbour number density, which the
// force and the time step read (their h-derivatives, div v and curl v are kept: they enter only
// the grad-h factor and the viscosity switch, each through a first-order change of ~delta).
template <int D> inline DensitySums<D> extrapolate_density(DensitySums<D> s, double dh) {
  s.rho += s.rho_dh * dh;
  s.wcount += s.wcount_dh * dh;
  return s;
}

template <int D>
inline HStep h_iteration_step(const DensitySums<D>& s, double h, HBracket& bracket, double eta,
                              double tol, double h_max) {
  const double h_d = ipow<D>(h);
  const double n_sum = s.wcount * h_d;
  const double n_target = ipow<D>(eta);
  const double f = n_sum - n_target;
  const double f_prime = s.wcount_dh * h_d + D * s.wcount * h_d / h;

  if (n_sum < n_target) bracket.left = std::max(bracket.left, h);
  else if (n_sum > n_target) bracket.right = std::min(bracket.right, h);

  if (h >= h_max && f < 0) return {h_max, true, true};

  // Newton step. f' = -(1/h) sum u w_hat'(u) >= 0; with no neighbours it is zero (up to
  // round-off of either sign) and carries no information: double h.
  const double h_newton = f_prime > 0 ? h - f / f_prime : (f < 0 ? 2 * h : 0.5 * h);
  double h_new = std::clamp(h_newton, 0.5 * h, 2.0 * h);
  h_new = std::clamp(h_new, bracket.left, bracket.right);
  h_new = std::min(h_new, h_max);

  if (std::fabs(h_new - h) <= tol * h) return {h, true, false};
  // A small unclamped Newton step: taken, with the sums extrapolated (see extrapolation_limit).
  if (f_prime > 0 && h_new == h_newton && std::fabs(h_new - h) <= extrapolation_limit(tol) * h)
    return {h_new, true, false, true};
  // Stuck on a bracket end twice in a row: bisect the bracket in volume.
  if ((h_new == bracket.left && h == bracket.left) || (h_new == bracket.right && h == bracket.right))
    h_new = std::pow(0.5 * (ipow<D>(bracket.left) + ipow<D>(bracket.right)), 1.0 / D);
  return {h_new, false, false};
}

}  // namespace sphtask::physics
