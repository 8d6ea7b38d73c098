// The IAD scheme's pair-level pure functions (tasks/schemes/iad/equations.hpp): the slope limiter
// and the reconstruction's weight in shocks, against the states they are built for.
#include <doctest/doctest.h>

#include <cmath>

#include "tasks/schemes/iad/equations.hpp"

using sphtask::tasks::iad::reconstruction_weight;
using sphtask::tasks::iad::van_leer;

TEST_CASE("van Leer's limiter: 1 where the two slopes agree, 0 where they differ in sign, symmetric") {
  CHECK(van_leer(0.3, 0.3) == 1.0);
  CHECK(van_leer(0.3, -0.3) == 0.0);
  CHECK(van_leer(0.0, 0.3) == 0.0);
  CHECK(van_leer(0.2, 0.7) == doctest::Approx(van_leer(0.7, 0.2)).epsilon(1e-15));
  CHECK(van_leer(1.0, 100.0) < 0.04);  // 4 A / (1 + A)^2 at A = 100: a kink, not a smooth slope
}

TEST_CASE("the reconstruction's weight: whole in smooth flow, turned down across a shock, kept in a cold inflow") {
  // Where the switch is off, or the pair has one pressure, the reconstruction is whole.
  CHECK(reconstruction_weight(1.0, 1e-6, 0.0, 0.0) == 1.0);
  CHECK(reconstruction_weight(2.5, 2.5, 0.3, 1.0) == 1.0);
  // Symmetric in (i, j), so the pair's terms stay antisymmetric; never below 1 - shock.
  CHECK(reconstruction_weight(3.0, 0.1, 0.2, 0.7) == reconstruction_weight(0.1, 3.0, 0.2, 0.7));
  CHECK(reconstruction_weight(1.0, 0.0, 0.0, 0.7) == doctest::Approx(0.3));
  // No state of zero pressure and ram pressure divides by zero.
  CHECK(reconstruction_weight(0.0, 0.0, 0.0, 1.0) == 1.0);

  // A strong shock (gamma = 5/3) into gas at rest with rho_0 = 1 and P_0 ~ 0, at speed v_s:
  // Rankine-Hugoniot gives rho_1 = 4, v_1 = 3/4 v_s, P_1 = 3/4 rho_0 v_s^2. A pair across it
  // (rho_ij = 5/2, |v_ij| = 3/4 v_s) keeps 1 - P_1 / (P_1 + rho_ij v_1^2) = 1 - 1 / 2.875.
  const double vs = 2.0, P1 = 0.75 * vs * vs, dv = 0.75 * vs;
  CHECK(reconstruction_weight(P1, 1e-6, 2.5 * dv * dv, 1.0) == doctest::Approx(1 - 1 / 2.875).epsilon(1e-6));
  // Noh's cold inflow (P_0 = 1e-6 compressed to rho = 4, |v| = 1): neighbours a spacing of 1/64
  // apart at r = 0.3 differ by |v| dr / r ~ 0.05 in velocity and by 1% in pressure; the ram
  // pressure of that difference (~1e-2) dwarfs the pressure jump (~1e-7), and the pair keeps its
  // reconstruction but for ~1e-5 of it. (Against P_i + P_j alone it would keep 99.5% here, and
  // less where the viscosity heats the inflow unevenly: Noh 2D res 64's L1 rho went from 1.09 to
  // 1.19 without the ram term.)
  const double P_in = 1e-6 * std::pow(4.0, 5.0 / 3.0), dv_in = 1.0 / 64 / 0.3;
  CHECK(reconstruction_weight(P_in, 1.01 * P_in, 4.0 * dv_in * dv_in, 1.0) > 1 - 1e-4);
}
