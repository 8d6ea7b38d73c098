// Kernel: normalisation in 1D/2D/3D, derivative, compact support.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "tasks/physics/kernel.hpp"

using namespace sphtask::physics;

namespace {
// Integral of W(r, h=1) over R^D: surface of the unit sphere times int w_hat(u) u^(D-1) du,
// Simpson's rule on [0, gamma_K] split at the kernel's joint q = 1/2.
template <int D> double integral() {
  const double surface = D == 1 ? 2.0 : D == 2 ? 2 * std::numbers::pi : 4 * std::numbers::pi;
  auto f = [](double u) { return kernel<D>(u).w * std::pow(u, D - 1); };
  auto simpson = [&](double a, double b) {
    const int n = 20000;
    const double dx = (b - a) / n;
    double s = f(a) + f(b);
    for (int k = 1; k < n; ++k) s += f(a + k * dx) * (k % 2 ? 4 : 2);
    return s * dx / 3;
  };
  const double g = kernel_gamma<D>;
  return surface * (simpson(0, 0.5 * g) + simpson(0.5 * g, g));
}

template <int D> void check_derivative() {
  const double g = kernel_gamma<D>;
  for (double u = 0.01; u < g; u += 0.0173) {
    const double eps = 1e-6;
    const double fd = (kernel<D>(u + eps).w - kernel<D>(u - eps).w) / (2 * eps);
    CHECK(kernel<D>(u).dw_du == doctest::Approx(fd).epsilon(1e-6).scale(kernel_root<D>));
  }
}
}  // namespace

TEST_CASE("the cubic spline integrates to one in 1D, 2D and 3D") {
  CHECK(std::fabs(integral<1>() - 1) < 1e-6);
  CHECK(std::fabs(integral<2>() - 1) < 1e-6);
  CHECK(std::fabs(integral<3>() - 1) < 1e-6);
}

TEST_CASE("dW/du is the derivative of W") {
  check_derivative<1>();
  check_derivative<2>();
  check_derivative<3>();
}

TEST_CASE("the kernel vanishes at and beyond its support and is continuous at the joint") {
  CHECK(kernel<3>(kernel_gamma<3>).w == 0);
  CHECK(kernel<3>(kernel_gamma<3>).dw_du == 0);
  CHECK(kernel<3>(2 * kernel_gamma<3>).w == 0);
  const double joint = 0.5 * kernel_gamma<3>;
  CHECK(kernel<3>(joint - 1e-12).w == doctest::Approx(kernel<3>(joint + 1e-12).w));
  CHECK(kernel<3>(joint - 1e-12).dw_du == doctest::Approx(kernel<3>(joint + 1e-12).dw_du));
  CHECK(kernel<3>(0).w == kernel_root<3>);
  CHECK(kernel<3>(0).dw_du == 0);
}

TEST_CASE("about 48 neighbours in 3D for eta = 1.2348") {
  const double n = 4 * std::numbers::pi / 3 * std::pow(kernel_gamma<3> * 1.2348, 3);
  CHECK(n == doctest::Approx(48).epsilon(0.005));
}
