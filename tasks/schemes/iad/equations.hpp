#pragma once
// IAD SPH as pure functions on values: density-energy SPH whose kernel gradients are replaced by
// integral-approach (IAD) gradients, exact for linear fields, and whose viscosity acts on
// slope-limited reconstructions of v at the pair's midpoint.
//
// Gradients (García-Senz, Cabezón & Escartín 2012, eqs. 8-10; Rosswog 2015, eqs. 5-7): with
// C_i = sum_j V_j (x_j - x_i)(x_j - x_i)^T W_ij(h_i), V_j = m_j / rho_j, the pair's gradient
//   G_i(ij) = C_i^-1 (x_j - x_i) W_ij(h_i)             (in place of grad_i W_ij(h_i))
// gives grad f_i = sum_j V_j (f_j - f_i) G_i(ij) exactly for a linear f. W's factor h^-D appears
// in C and in G alike and cancels, so both use w_hat alone (kernel.hpp).
// Momentum and energy (Rosswog 2015, eqs. 16 and 19, the "IAD_0" form, without grad-h terms), with
// G_i, G_j as gradients at i (dx = x_i - x_j: G_i = -C_i^-1 dx w_i, G_j = -C_j^-1 dx w_j):
//   a_i     = -sum_j m_j (P_i / rho_i^2 G_i + P_j / rho_j^2 G_j + Pi_ij (G_i + G_j) / 2)
//   du_i/dt =  sum_j m_j (P_i / rho_i^2 v_ij . G_i + 1/2 Pi_ij v_ij . (G_i + G_j) / 2) + conduction
// Each term is antisymmetric in (i, j), so momentum is conserved to round-off, and each pair's
// work on the velocities returns to the two particles' u, so total energy is conserved to the
// accuracy of the time integration. In shocks, which the switch marks, G blends towards the
// kernel's own gradient (pair_gradient below).
// Dissipation (Rosswog 2020, MAGMA2, eqs. 21-24, after Frontiere, Raskin & Owen 2017): v_ij in
// the viscosity's mu is the difference of v_i and v_j reconstructed to the midpoint along their
// IAD gradients, limited by van Leer's slope limiter; for a linear velocity field it vanishes. In
// shocks it is turned down by the pair's pressure jump (reconstruction_weight).
// Conduction (Price 2008, eq. 28), where asked, is limited by the viscosity (Borrow et al. 2022).
// (Reconstructing u for it as well was measured: the square test's pressure error went from
// 0.035 to 0.054 at res 64, since a contact's u jump is what conduction must smooth.)
// Conventions: dx = x_i - x_j, dv = v_i - v_j, r = |dx|.
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>

#include "tasks/physics/density.hpp"
#include "tasks/physics/kernel.hpp"
#include "tasks/physics/viscosity.hpp"

namespace sphtask::tasks::iad {

template <int D> using Matrix = Eigen::Matrix<double, D, D>;
template <int D> using Vector = Eigen::Matrix<double, D, 1>;

// C's smallest eigenvalue is kept at least this fraction of its largest: a particle whose
// neighbours lie nearly on a line or a plane (a thin filament or sheet, a handful of neighbours
// at an expanding free surface) gets a gradient that still points the right way instead of an
// inverse that blows up. C is the moment about the particle itself, so a neighbourhood cut in
// half by a free surface keeps a ratio near 1 and is not touched.
inline constexpr double condition_floor = 1e-3;

// C^-1 of a symmetric positive semi-definite moment matrix, regularised as above. A matrix of
// zeros (a particle alone) gives zeros: no gradient.
template <int D> inline void invert_moments(const Matrix<D>& C, Matrix<D>& inverse) {
  if constexpr (D == 1) {
    inverse(0, 0) = C(0, 0) > 0 ? 1.0 / C(0, 0) : 0.0;
  } else {
    Eigen::SelfAdjointEigenSolver<Matrix<D>> eig;
    eig.computeDirect(C);
    Vector<D> lambda = eig.eigenvalues();
    const double top = lambda.maxCoeff();
    if (!(top > 0)) {
      inverse.setZero();
      return;
    }
    const double floor = condition_floor * top;
    for (int k = 0; k < D; ++k) lambda[k] = 1.0 / std::max(lambda[k], floor);
    inverse = eig.eigenvectors() * lambda.asDiagonal() * eig.eigenvectors().transpose();
  }
}

// Van Leer's slope limiter in the form of Frontiere et al. (2017, eq. 19): the ratio A of the two
// particles' projected slopes gives 1 where they agree (smooth flow) and 0 where they differ in
// sign or by far (a discontinuity). Symmetric: A and 1 / A give the same value.
inline double van_leer(double slope_i, double slope_j) {
  const double A = slope_i / slope_j;  // (evaluated in any case, then selected: no branch)
  const double phi = std::clamp(4 * A / ((1 + A) * (1 + A)), 0.0, 1.0);
  return slope_i * slope_j > 0 ? phi : 0.0;
}

// ---- the switch: Cullen & Dehnen (2010) ----
// Their shear limiter xi (eq. 18 with R = 0): ~1 in compression, ~0 in shear; from the IAD
// velocity gradient's divergence and its traceless symmetric part S.
template <int D> inline double shear_limiter(const Matrix<D>& grad_v) {
  const double div = grad_v.trace();
  const Matrix<D> S = 0.5 * (grad_v + grad_v.transpose()) - (div / D) * Matrix<D>::Identity();
  const double d2 = 4 * div * div, s2 = (S * S.transpose()).trace();
  return d2 + s2 > 0 ? d2 / (d2 + s2) : 0.0;
}

struct SwitchParams {
  double alpha_min, alpha_max, decay_length;
};

// The new alpha (eqs. 13-14): the local target alpha_loc = alpha_max H^2 A / (c^2 + H^2 A), with
// A = xi max(-d(div v)/dt, 0) and H the kernel's support, is taken at once where it is above
// alpha; elsewhere alpha decays towards it over tau = h / (l c) (the decay time of the
// Morris-Monaghan switch, physics/viscosity.hpp). dt = 0 (the first pass): no rate, no decay.
inline double switch_alpha(double alpha, double div_v, double div_prev, double dt, double xi, double h, double H,
                           double c, const SwitchParams& sw) {
  if (!(dt > 0)) return alpha;
  const double A = xi * std::max(-(div_v - div_prev) / dt, 0.0) * H * H;
  const double target = std::max(sw.alpha_max * A / (c * c + A), sw.alpha_min);
  if (target >= alpha) return target;
  return target + (alpha - target) * std::exp(-dt * sw.decay_length * c / h);
}

// ---- the force ----
// One particle's inputs to the force loop.
template <int D> struct ForceSide {
  double h_inv, rho, pterm, c, alpha, u, P;  // pterm = P / rho^2
  double f;                                  // the grad-h factor of the kernel gradient
  double shock;                              // 0 .. 1: the switch's alpha, scaled (pair_gradient)
  Matrix<D> cinv, grad_v;
};

template <int D> struct ForceTerm {
  Vector<D> F;        // a_i -= m_j F,  a_j += m_i F
  double du_i, du_j;  // du_i/dt += m_j du_i,  du_j/dt += m_i du_j
  double v_sig;       // signal velocity of the pair (unreconstructed: the time step's)
};

struct DissipationParams {
  double beta, conduction_alpha, alpha_max;  // alpha_max: the viscosity's, which limits conduction
};

// Particle s's gradient for pair (i, j), as a gradient at i: the IAD one, -C_s^-1 dx w_s, blended
// towards the kernel's own with its grad-h term, f_s dx dW_s/dr / r (Springel & Hernquist 2002,
// eq. 7; Price 2012, eq. 103), by the pair's shock indicator (the larger of the two particles',
// interactions.hpp: alpha above alpha_min, full at half its range). In a shock the IAD
// gradient's longer reach (w(q) q against -w'(q)) pushes the cold gas ahead of the front, and
// without grad-h terms the shell is too thin: Sedov 2D res 64, L1 rho 0.204 with IAD alone (the
// front of the density 9% beyond the exact shock), 0.157 blended with grad-h terms, 0.125 with
// the indicator full at half of alpha's range (Gadget-2's scheme: 0.119). Either
// gradient is odd in dx and the indicator is the pair's, so each pair's terms stay antisymmetric
// and conservation exact; where the flow is smooth (shock = 0) the gradient is exact for linear
// fields.
// (Always inlined, as force_term: a call in the force loop's batch of pairs keeps it from being
// vectorised, one pair per lane; loops/pair_loop.hpp.)
template <class K>
[[gnu::always_inline]] inline Vector<K::dim> pair_gradient(const Vector<K::dim>& dx, double r, double r_inv,
                                                           const ForceSide<K::dim>& s, double shock) {
  constexpr int D = K::dim;
  const physics::KernelValue w = physics::kernel<K>(r * s.h_inv);
  const Vector<D> iad = -(s.cinv * dx) * w.w;
  const Vector<D> sph = dx * (s.f * physics::ipow<D + 1>(s.h_inv) * w.dw_du * r_inv);
  const Vector<D> blend = (1 - shock) * iad + shock * sph;
  Vector<D> out;  // (selected per component: a select of whole vectors is a copy the loop cannot vectorise)
  for (int d = 0; d < D; ++d) out[d] = shock > 0 ? blend[d] : iad[d];
  return out;
}

// How much of the reconstruction a pair keeps: 1 - shock |P_i - P_j| / (P_i + P_j + rho_ij |v_ij|^2).
// Behind a shock the limiter alone leaves the viscosity too weak to damp the post-shock noise; a
// pair across the front, where P jumps by a factor of many, reconstructs less. The pair's ram
// pressure in the denominator keeps a cold converging flow (Noh's inflow, where P ~ 0 and the
// switch fires on the rising compression) reconstructed: there the jump is small against it.
// Measured (L1 rho, as landed before -> with it; the Gadget-2 scheme in brackets): Sedov 2D res 64
// 0.125 -> 0.115 (0.119), res 128 0.112 -> 0.093 (0.097); Sedov 3D res 24 0.113 -> 0.107 (0.116),
// res 32 0.111 -> 0.115 (0.118); Noh 2D res 64 1.117 -> 1.085 (1.18); Noh 3D res 8 16.5 -> 14.5
// (11.5); Gresho and the square at res 64, Sod 1D-3D and Noh 3D res 12 within 1%, the square at
// res 128 0.0160 -> 0.0165, KH at res 128 0.840 -> 0.833 of linear. Tried: without the ram term
// (the jump against P_i + P_j alone), Noh 2D res 64 1.19, Sedov 2D 0.112 / 0.086, Sedov 3D res 32
// 0.117; the weight at 1 - shock already where the jump is a quarter of the scale (min(4 x, 1)),
// Noh 2D 1.27, Sedov 3D 0.117. This weight is ours, not MAGMA2's. Symmetric in (i, j), so the
// pair's terms stay antisymmetric.
inline double reconstruction_weight(double P_i, double P_j, double ram, double shock) {
  const double scale = P_i + P_j + ram;
  return scale > 0 ? 1.0 - shock * std::fabs(P_i - P_j) / scale : 1.0;
}

template <class K>
[[gnu::always_inline]] inline ForceTerm<K::dim> force_term(const Vector<K::dim>& dx, double r,
                                                          const Vector<K::dim>& dv, const ForceSide<K::dim>& i,
                                                          const ForceSide<K::dim>& j, const DissipationParams& prm) {
  constexpr int D = K::dim;
  const double r_inv = r > 0 ? 1.0 / r : 0.0;
  const double shock = std::max(i.shock, j.shock);
  const Vector<D> Gi = pair_gradient<K>(dx, r, r_inv, i, shock), Gj = pair_gradient<K>(dx, r, r_inv, j, shock);
  const Vector<D> G = 0.5 * (Gi + Gj);
  const double rho_ij = 0.5 * (i.rho + j.rho);
  // v_i and v_j reconstructed to the midpoint: v_i - Phi/2 grad v_i dx, v_j + Phi/2 grad v_j dx,
  // turned down in a shock by the pair's pressure jump (reconstruction_weight)
  const Vector<D> slope_i = i.grad_v * dx, slope_j = j.grad_v * dx;
  const double phi_v = van_leer(dx.dot(slope_i), dx.dot(slope_j)) *
                       reconstruction_weight(i.P, j.P, rho_ij * dv.squaredNorm(), shock);
  const Vector<D> dv_rec = dv - 0.5 * phi_v * (slope_i + slope_j);
  const double mu = std::min(dv_rec.dot(dx), 0.0) * r_inv;
  const physics::PairViscosity visc =
      physics::monaghan_viscosity(mu, i.c, j.c, i.alpha, j.alpha, rho_ij, physics::ViscosityParams{prm.beta});
  const double heat = 0.5 * visc.Pi * dv.dot(G);
  // Price (2008) eq. 28 with e_ij . grad W_bar -> e_ij . G (< 0: heat flows from hot to cold),
  // off where the viscosity is at its full strength: a shock is left to the viscosity (the
  // limiter of Borrow et al. 2022, sec. 2.4, on the pair's mean alpha). prm's fields are read
  // outside the branch: a load inside it would be a masked gather, which keeps the batch's loop
  // from being vectorised; arithmetic alone the vectoriser converts, and a scalar build skips it.
  const double alpha_max = prm.alpha_max, conduction_alpha = prm.conduction_alpha;
  double cond = 0;
  if (conduction_alpha > 0) {
    const double limit = std::max(1.0 - 0.5 * (i.alpha + j.alpha) / alpha_max, 0.0);
    const double v_u = std::sqrt(std::fabs(i.P - j.P) / rho_ij);
    cond = conduction_alpha * limit * v_u * (i.u - j.u) / rho_ij * G.dot(dx) * r_inv;
  }
  const double v_sig = i.c + j.c - prm.beta * std::min(dv.dot(dx), 0.0) * r_inv;
  return {i.pterm * Gi + j.pterm * Gj + visc.Pi * G, i.pterm * dv.dot(Gi) + heat + cond,
          j.pterm * dv.dot(Gj) + heat - cond, v_sig};
}

}  // namespace sphtask::tasks::iad
