#pragma once
// Gadget-2 entropy SPH: the force half of the scheme as pure functions on values (SWIFT's
// hydro_iact.h contract, without its particle structs): the force preparation, the pairwise force
// and the end of the entropy rate. The density half is physics/density.hpp.
// References: Springel & Hernquist 2002 (SH02, MNRAS 333, 649), Springel 2005 (S05, MNRAS 364,
// 1105), Balsara 1995, Monaghan 1997 (signal-velocity viscosity), Price 2008 (conduction).
// Conventions: dx = x_i - x_j, dv = v_i - v_j, r = |dx|.
#include <cmath>

#include "tasks/physics/density.hpp"
#include "tasks/physics/eos.hpp"
#include "tasks/physics/kernel.hpp"
#include "tasks/physics/viscosity.hpp"

namespace sphtask::tasks::gadget2 {

using namespace sphtask::physics;

// Force preparation (in the ghost, SWIFT's hydro_prepare_force).
struct ForceInputs {
  double pterm;  // f_i P_i / rho_i^2 with the grad-h factor f_i (SH02 eq. 8)
  double c;      // sound speed
  double P;      // pressure
  double visc;   // viscosity coefficient alpha_i B_i (B_i = 1 without the Balsara switch)
  double f;      // the grad-h factor itself
};

template <int D>
inline ForceInputs prepare_force(const DensitySums<D>& s, double A, double h, double gamma, double alpha,
                                 bool balsara) {
  const double rho = s.rho;
  const double P = pressure_from_entropy(A, rho, gamma);
  const double c = sound_speed(P, rho, gamma);
  const double f = grad_h_factor<D>(s, h);
  const double visc = viscosity_coefficient<D>(s, c, h, alpha, balsara);
  return {f * P / (rho * rho), c, P, visc, f};
}

// The pairwise force: pressure with grad-h terms (SH02 eq. 7; S05 eq. 7) plus the
// signal-velocity artificial viscosity (Monaghan 1997; S05 eqs. 9-10) with the mean of the two
// viscosity coefficients, the viscous entropy production (S05 eq. 11) and, optionally,
// artificial conduction of internal energy (Price 2008, eq. 28, with v_sig^u = sqrt(|dP|/rho)).

struct ForceSide {
  double h_inv, rho, pterm, c, visc;
  double u = 0, P = 0;  // read only with conduction
};

struct ForceTerm {
  double acc;    // a_i -= m_j acc dx,  a_j += m_i acc dx
  double adot;   // viscous heating:  Adot_i += m_j adot, Adot_j += m_i adot (before end_force)
  double cond;   // conduction: Adot_i += 2 m_j cond, Adot_j -= 2 m_i cond (end_force halves it)
  double v_sig;  // signal velocity of the pair
};

template <class K, bool Conduction = false>
inline ForceTerm force_term(double r, double r_inv, double dvdx, const ForceSide& i, const ForceSide& j,
                            const ViscosityParams& visc, double conduction_alpha = 0) {
  constexpr int D = K::dim;
  const double wi_dr = ipow<D + 1>(i.h_inv) * kernel<K>(r * i.h_inv).dw_du;
  const double wj_dr = ipow<D + 1>(j.h_inv) * kernel<K>(r * j.h_inv).dw_du;

  const double mu = std::min(dvdx, 0.0) * r_inv;  // <= 0 for approaching particles
  const double rho_ij = 0.5 * (i.rho + j.rho);
  const PairViscosity v = monaghan_viscosity(mu, i.c, j.c, i.visc, j.visc, rho_ij, visc);

  const double visc_term = 0.5 * v.Pi * (wi_dr + wj_dr) * r_inv;
  const double sph_term = (i.pterm * wi_dr + j.pterm * wj_dr) * r_inv;
  double cond = 0;
  if constexpr (Conduction) {
    const double v_u = std::sqrt(std::fabs(i.P - j.P) / rho_ij);
    cond = conduction_alpha * v_u * (i.u - j.u) / rho_ij * 0.5 * (wi_dr + wj_dr);
  }
  return {visc_term + sph_term, visc_term * dvdx, cond, v.v_sig};
}

// dA_i/dt = (gamma-1) / (2 rho_i^(gamma-1)) * sum_j m_j Pi_ij v_ij . grad W_bar (S05 eq. 11);
// conduction's du/dt enters doubled, so the same factor turns it into (gamma-1)/rho^(gamma-1) du/dt.
inline double end_force_entropy_rate(double adot_sum, double rho, double gamma) {
  return 0.5 * (gamma - 1.0) * adot_sum / std::pow(rho, gamma - 1.0);
}

}  // namespace sphtask::tasks::gadget2
