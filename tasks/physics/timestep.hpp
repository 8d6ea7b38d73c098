#pragma once
// The hydrodynamical time-step criterion, shared by the schemes: the signal-velocity Courant
// condition in SWIFT's form (S05 eq. 16 with the support H = gamma_K h) and SWIFT's limit on the
// change of the kernel volume per step, from dh/dt = h div v / D.
#include <cmath>
#include <limits>

#include "tasks/physics/kernel.hpp"

namespace sphtask::physics {

template <class K>
inline double timestep(double h, double v_sig, double div_v, double cfl, double max_volume_change) {
  const double dt_cfl = 2.0 * kernel_gamma<K> * cfl * h / v_sig;
  const double dt_volume = div_v != 0 ? std::fabs(std::log(max_volume_change) / div_v)
                                      : std::numeric_limits<double>::infinity();
  return std::min(dt_cfl, dt_volume);
}

}  // namespace sphtask::physics
