#pragma once
// Artificial viscosity shared by the schemes, as pure functions on values: Monaghan's (1997)
// signal-velocity form with the mean of the pair's coefficients (S05 eqs. 9-10), the Balsara
// (1995) switch and the Morris & Monaghan (1997) time-dependent alpha.
#include <algorithm>
#include <cmath>

#include "tasks/physics/density.hpp"

namespace sphtask::physics {

struct ViscosityParams {
  double beta = 3.0;
};

// Balsara (1995) switch: 1 in compression, ~0 in pure shear.
inline double balsara_factor(double abs_div, double abs_curl, double c, double h) {
  return abs_div / (abs_div + abs_curl + 1e-4 * c / h);
}

// A particle's viscosity coefficient: alpha, times the Balsara factor when the switch is on.
template <int D>
inline double viscosity_coefficient(const DensitySums<D>& s, double c, double h, double alpha, bool balsara) {
  double visc = alpha;
  if (balsara) {
    double curl2 = 0;
    for (double w : s.curl_v) curl2 += w * w;
    visc *= balsara_factor(std::fabs(s.div_v), std::sqrt(curl2), c, h);
  }
  return visc;
}

// Time-dependent viscosity (Morris & Monaghan 1997, with Rosswog et al. 2000's source):
// d alpha/dt = -(alpha - alpha_min) / tau + max(-div v, 0) (alpha_max - alpha), tau = h / (l c).
struct ViscositySwitch {
  double alpha_min = 0.1, alpha_max = 2.0, decay_length = 0.2;
};

inline double alpha_rate(double alpha, double div_v, double h, double c, const ViscositySwitch& sw) {
  return -(alpha - sw.alpha_min) * sw.decay_length * c / h + std::max(-div_v, 0.0) * (sw.alpha_max - alpha);
}

struct PairViscosity {
  double v_sig;  // signal velocity c_i + c_j - beta mu_ij
  double Pi;     // Pi_ij = -(alpha_bar / 2) v_sig mu_ij / rho_bar
};

// mu = min(dv.dx, 0) / r (<= 0 for approaching particles); visc_i = alpha_i B_i.
inline PairViscosity monaghan_viscosity(double mu, double c_i, double c_j, double visc_i, double visc_j,
                                        double rho_ij, const ViscosityParams& p) {
  const double v_sig = c_i + c_j - p.beta * mu;
  return {v_sig, -0.25 * v_sig * mu * (visc_i + visc_j) / rho_ij};
}

}  // namespace sphtask::physics
