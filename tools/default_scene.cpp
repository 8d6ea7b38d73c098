#include "default_scene.hpp"

#include <stdexcept>

namespace sphtask::tools {

ParticleArrays sod_tube_3d(int res, double gamma) {
  if (res < 2 || res % 2) throw std::invalid_argument("sod_tube_3d: res must be even and >= 2");
  ParticleArrays a;
  a.dimension = 3;
  a.box = {1.0, 0.125, 0.125};
  const double dx_left = a.box[1] / res;
  // Equal masses: the dense side's particle mass at unit density.
  const double mass = dx_left * dx_left * dx_left;
  struct Side {
    double x0, rho, P, dx;
  };
  for (const Side s : {Side{0.0, 1.0, 1.0, dx_left}, Side{0.5, 0.125, 0.1, 2 * dx_left}}) {
    const int nx = static_cast<int>(0.5 / s.dx + 0.5), ny = static_cast<int>(a.box[1] / s.dx + 0.5);
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j)
        for (int k = 0; k < ny; ++k) {
          a.position.insert(a.position.end(), {s.x0 + (i + 0.5) * s.dx, (j + 0.5) * s.dx, (k + 0.5) * s.dx});
          a.velocity.insert(a.velocity.end(), {0.0, 0.0, 0.0});
          a.mass.push_back(mass);
          a.internal_energy.push_back(s.P / ((gamma - 1) * s.rho));
          a.smoothing_length.push_back(Config{}.sph.resolution_eta * s.dx);
        }
  }
  return a;
}

}  // namespace sphtask::tools
