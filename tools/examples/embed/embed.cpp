// Embedding sphtask: a 1D Sod shock tube made from plain arrays, run to t = 0.1, scored against
// the exact Riemann solution (Toro 2009, ch. 4). Prints the L1 error of the density.
#include <sphtask/engine.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>

namespace {

struct State {
  double rho, u, p;
};

// Exact solution of the Riemann problem (L, R) sampled at xi = x / t, for an ideal gas.
State riemann(const State& L, const State& R, double g, double xi) {
  auto f = [g](double p, const State& s, double& df) {  // Toro's pressure function and derivative
    const double a = std::sqrt(g * s.p / s.rho);
    if (p > s.p) {
      const double A = 2 / ((g + 1) * s.rho), B = (g - 1) / (g + 1) * s.p, q = std::sqrt(A / (p + B));
      df = q * (1 - 0.5 * (p - s.p) / (p + B));
      return (p - s.p) * q;
    }
    df = std::pow(p / s.p, -(g + 1) / (2 * g)) / (s.rho * a);
    return 2 * a / (g - 1) * (std::pow(p / s.p, (g - 1) / (2 * g)) - 1);
  };
  double p = 0.5 * (L.p + R.p);
  for (int k = 0; k < 100; ++k) {
    double dl, dr;
    const double step = (f(p, L, dl) + f(p, R, dr) + R.u - L.u) / (dl + dr);
    p = std::max(p - step, 1e-12);
    if (std::fabs(step) < 1e-14 * p) break;
  }
  double dl, dr;
  const double u = 0.5 * (L.u + R.u + f(p, R, dr) - f(p, L, dl));
  const bool left = xi < u;
  const State& s = left ? L : R;
  const double sign = left ? 1 : -1, a = std::sqrt(g * s.p / s.rho);
  if (p > s.p) {  // shock
    const double rho = s.rho * (p / s.p + (g - 1) / (g + 1)) / ((g - 1) / (g + 1) * p / s.p + 1);
    const double speed = s.u - sign * a * std::sqrt((g + 1) / (2 * g) * p / s.p + (g - 1) / (2 * g));
    return (left ? xi < speed : xi > speed) ? s : State{rho, u, p};
  }
  const double a_star = a * std::pow(p / s.p, (g - 1) / (2 * g));  // rarefaction
  const double head = s.u - sign * a, tail = u - sign * a_star;
  if (left ? xi < head : xi > head) return s;
  if (left ? xi > tail : xi < tail) return {s.rho * std::pow(p / s.p, 1 / g), u, p};
  const double c = 2 / (g + 1) + sign * (g - 1) / ((g + 1) * a) * (s.u - xi);
  return {s.rho * std::pow(c, 2 / (g - 1)), 2 / (g + 1) * (sign * a + (g - 1) / 2 * s.u + xi), s.p * std::pow(c, 2 * g / (g - 1))};
}

}  // namespace

int main() {
  const double gamma = 5.0 / 3.0;
  const State left{1.0, 0.0, 1.0}, right{0.125, 0.0, 0.1};

  // 512 particles in the dense half, 64 in the sparse one: equal masses, a periodic unit box.
  sphtask::ParticleArrays tube;
  tube.dimension = 1;
  for (const auto [x0, n, s] : {std::tuple{0.0, 512, left}, std::tuple{0.5, 64, right}})
    for (int i = 0; i < n; ++i) {
      tube.position.insert(tube.position.end(), {x0 + (i + 0.5) * 0.5 / n, 0.0, 0.0});
      tube.velocity.insert(tube.velocity.end(), {0.0, 0.0, 0.0});
      tube.mass.push_back(0.5 / 512);
      tube.internal_energy.push_back(s.p / ((gamma - 1) * s.rho));
    }

  sphtask::Config config;  // SWIFT's defaults: Gadget-2 SPH, cubic spline, ~48 neighbours in 3D
  config.eos.gamma = gamma;
  config.scheduler.threads = 2;
  try {
    auto engine = sphtask::Engine::from_arrays(tube, config);
    engine.run_until(0.1, [](const sphtask::StepInfo& s) {
      if (s.step % 20 == 0) std::printf("step %lld  t = %.4f\n", static_cast<long long>(s.step), s.time);
    });

    const sphtask::FieldView x = engine.field("x"), rho = engine.field("rho");
    double l1 = 0;
    int n = 0;
    for (std::size_t i = 0; i < x.size; ++i)
      if (x.data[0][i] >= 0.25 && x.data[0][i] <= 0.75) {
        l1 += std::fabs(rho.data[0][i] - riemann(left, right, gamma, (x.data[0][i] - 0.5) / engine.time()).rho);
        ++n;
      }
    std::printf("sphtask %s: Sod 1D, %zu particles, t = %g after %lld steps: L1(rho) = %.5f over %d particles\n",
                std::string(sphtask::version()).c_str(), engine.size(), engine.time(),
                static_cast<long long>(engine.steps()), l1 / n, n);
  } catch (const sphtask::error& e) {
    std::fprintf(stderr, "embed: %s\n", e.what());
    return 1;
  }
}
