#pragma once
// The cubic spline (M4) kernel in SWIFT's smoothing-length convention (Dehnen & Aly 2012):
// the support is H = gamma_K h, and
//     W(r, h) = h^-D * w_hat(r / h),   w_hat(u) = (sigma_D / gamma_K^D) f(u / gamma_K),
//     f(q) = 1 - 6 q^2 + 6 q^3  (q < 1/2),   2 (1 - q)^3  (1/2 <= q < 1),   0 beyond,
// with sigma_D the normalisation of f over the unit ball (Monaghan & Lattanzio 1985;
// Price 2012, eq. 6 and Table 1: 4/3, 40/(7 pi), 8/pi for the support-1 form).
// Sums over neighbours are accumulated with w_hat and dw_hat/du; the h^-D factors are applied
// once per particle at the end (hydro.hpp), as SWIFT does.
#include <numbers>

namespace sphtask::physics {

template <int D> struct CubicSpline;

// gamma_K = H / h: Dehnen & Aly (2012), Table 1, the values SWIFT uses ("kernel_gamma").
template <> struct CubicSpline<1> {
  static constexpr double gamma = 1.732051;
  static constexpr double sigma = 4.0 / 3.0;
};
template <> struct CubicSpline<2> {
  static constexpr double gamma = 1.778002;
  static constexpr double sigma = 40.0 / (7.0 * std::numbers::pi);
};
template <> struct CubicSpline<3> {
  static constexpr double gamma = 1.825742;
  static constexpr double sigma = 8.0 / std::numbers::pi;
};

template <int D> constexpr double ipow(double x) {
  if constexpr (D == 0) return 1.0;
  else return x * ipow<D - 1>(x);
}

template <int D> constexpr double kernel_gamma = CubicSpline<D>::gamma;
// w_hat(0): a particle's contribution to its own sums.
template <int D> constexpr double kernel_root = CubicSpline<D>::sigma / ipow<D>(CubicSpline<D>::gamma);

struct KernelValue {
  double w;      // w_hat(u)
  double dw_du;  // d w_hat / du
};

// w_hat(u) and its derivative at u = r / h; exactly zero for u >= gamma_K.
template <int D> constexpr KernelValue kernel(double u) {
  constexpr double g_inv = 1.0 / CubicSpline<D>::gamma;
  constexpr double norm = kernel_root<D>;
  const double q = u * g_inv;
  double f = 0, df = 0;
  if (q < 0.5) {
    f = 1.0 + q * q * (6.0 * q - 6.0);
    df = q * (18.0 * q - 12.0);
  } else if (q < 1.0) {
    const double s = 1.0 - q;
    f = 2.0 * s * s * s;
    df = -6.0 * s * s;
  }
  return {norm * f, norm * g_inv * df};
}

}  // namespace sphtask::physics
