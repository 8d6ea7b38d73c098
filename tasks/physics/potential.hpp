#pragma once
// External potentials a scene can switch on: a constant acceleration, or a softened point mass
// (Plummer softening). The acceleration is added to the hydro one at the end of the force phase.
#include <array>
#include <cmath>
#include <limits>

namespace sphtask::physics {

struct ExternalPotential {
  enum class Type { none, constant, point_mass };
  Type type = Type::none;
  std::array<double, 3> acceleration{};  // constant
  std::array<double, 3> position{};      // point mass
  double mass = 0, softening = 0, G = 1;
  double timestep_mult = 0.03;           // point mass: dt <= mult * the local circular-orbit time
};

template <int D> std::array<double, D> external_acceleration(const ExternalPotential& p, const double* x) {
  std::array<double, D> a{};
  if (p.type == ExternalPotential::Type::constant) {
    for (int d = 0; d < D; ++d) a[d] = p.acceleration[d];
  } else if (p.type == ExternalPotential::Type::point_mass) {
    double r2 = p.softening * p.softening;
    for (int d = 0; d < D; ++d) r2 += (x[d] - p.position[d]) * (x[d] - p.position[d]);
    const double f = -p.G * p.mass / (r2 * std::sqrt(r2));
    for (int d = 0; d < D; ++d) a[d] = f * (x[d] - p.position[d]);
  }
  return a;
}

// Point mass: a fraction of the orbital time 2 pi sqrt(r^3 / GM) (SWIFT's point-mass potential).
template <int D> double external_timestep(const ExternalPotential& p, const double* x) {
  if (p.type != ExternalPotential::Type::point_mass) return std::numeric_limits<double>::infinity();
  double r2 = p.softening * p.softening;
  for (int d = 0; d < D; ++d) r2 += (x[d] - p.position[d]) * (x[d] - p.position[d]);
  return p.timestep_mult * 2 * 3.141592653589793 * std::sqrt(r2 * std::sqrt(r2) / (p.G * p.mass));
}

}  // namespace sphtask::physics
