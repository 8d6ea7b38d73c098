// The solver's first pass through the task graph: lattice densities, the h iteration's target,
// and density and force equal to the O(N^2) reference at the converged h.
#include <doctest/doctest.h>

#include <algorithm>

#include "../support/brute_force.hpp"
#include "../support/random_particles.hpp"
#include "tasks/solver/hydro_solver.hpp"

using namespace sphtask;

namespace {

template <int D> tasks::HydroParams params(double box_side) {
  tasks::HydroParams p;
  p.dimension = D;
  p.box = {box_side, box_side, box_side};
  p.block_particles = 64;  // several blocks even for small tests
  return p;
}

// The h iteration takes its last Newton step without summing again when the step is small
// (physics::extrapolation_limit), so the sums are the kernel sums at h to second order in that
// step. At this tolerance the step is below 2.5e-7 and its second-order error below 1e-12: the
// tests that compare the sums with a direct kernel sum to round-off use it.
constexpr double exact_sums_tolerance = 1e-12;

// The density of a lattice particle from the kernel summed over lattice offsets directly, with
// no cells and no tasks: the exact SPH answer for that h.
template <int D> double lattice_kernel_sum(double h, double dx) {
  const int reach = static_cast<int>(physics::kernel_gamma<physics::CubicSpline<D>> * h / dx) + 1;
  const int width = 2 * reach + 1;
  double sum = 0;
  for (int k = 0; k < static_cast<int>(std::pow(width, D)); ++k) {
    double r2 = 0;
    for (int d = 0, q = k; d < D; ++d, q /= width) r2 += std::pow((q % width - reach) * dx, 2);
    sum += physics::kernel<physics::CubicSpline<D>>(std::sqrt(r2) / h).w / physics::ipow<D>(h);
  }
  return sum;
}

// Returns the largest |rho / rho_lattice - 1|, after checking rho against the direct kernel sum.
template <int D> double lattice_density(int n_side, double eta) {
  tasks::HydroParams prm = params<D>(1.0);
  prm.eta = eta;
  prm.h_tolerance = exact_sums_tolerance;
  auto solver = tasks::make_hydro_solver(test::initial(test::lattice<D>(n_side, 1.0, 1.3)), prm);  // a poor guess of h
  solver->initialise();
  const test::Store q = test::particles_of(*solver);
  const double rho_lattice = std::pow(n_side, D);  // unit masses in a unit box
  double worst = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    REQUIRE(q.rho[i] == doctest::Approx(lattice_kernel_sum<D>(q.h[i], 1.0 / n_side)).epsilon(1e-12));
    worst = std::max(worst, std::fabs(q.rho[i] / rho_lattice - 1));
  }
  return worst;
}

// Newton's step |f / f'| at the converged h, with the sums recomputed by brute force.
template <int D> void h_reaches_target() {
  const std::array<double, 3> box{1, 1, 1};
  tasks::HydroParams prm = params<D>(1.0);
  auto solver = tasks::make_hydro_solver(test::initial(test::random_particles<D>(D == 3 ? 3000 : 800, box, 11, 1.0)), prm);
  const tasks::StepReport rep = solver->initialise();
  CHECK(rep.ghost_recomputed > 0);  // the iteration really iterated
  const test::Store q = test::particles_of(*solver);
  const auto sums = test::density_brute<physics::CubicSpline<D>>(q, box);
  double worst = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const auto s = physics::end_density<physics::CubicSpline<D>>(sums[i], q.m[i], q.h[i]);
    const double hd = physics::ipow<D>(q.h[i]);
    const double f = s.wcount * hd - physics::ipow<D>(prm.eta);
    const double fp = s.wcount_dh * hd + D * s.wcount * hd / q.h[i];
    worst = std::max(worst, std::fabs(f / fp) / q.h[i]);
  }
  INFO("D=", D, " largest remaining Newton step / h ", worst);
  CHECK(worst <= prm.h_tolerance);
}

// At the default tolerance the last Newton step is mostly taken with the sums extrapolated: rho is
// then the direct kernel sum at h to within the extrapolation's second-order error, and that
// error really is second order in the step (halving the step quarters it).
template <int D> void extrapolated_sums_are_second_order() {
  using K = physics::CubicSpline<D>;
  const std::array<double, 3> box{1, 1, 1};
  const tasks::HydroParams prm = params<D>(1.0);
  auto solver = tasks::make_hydro_solver(test::initial(test::random_particles<D>(D == 3 ? 3000 : 800, box, 11, 1.0)), prm);
  const tasks::StepReport rep = solver->initialise();
  CHECK(rep.ghost_extrapolated > 0);
  test::Store q = test::particles_of(*solver);
  const auto at_h = test::density_brute<K>(q, box);
  // what physics::extrapolation_limit is chosen to guarantee: an error below half the tolerance
  const double limit = physics::extrapolation_limit(prm.h_tolerance);
  const double bound = 0.5 * prm.h_tolerance;
  double worst = 0;
  for (std::size_t i = 0; i < q.size(); ++i)
    worst = std::max(worst, std::fabs(q.rho[i] / physics::end_density<K>(at_h[i], q.m[i], q.h[i]).rho - 1));
  INFO("D=", D, " largest |rho / kernel sum at h - 1| ", worst, ", bound ", bound);
  CHECK(worst <= bound);

  auto extrapolation_error = [&](double delta) {
    test::Store moved = q;
    for (double& h : moved.h) h *= 1 + delta;
    const auto at_moved = test::density_brute<K>(moved, box);
    double sum = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
      const auto from = physics::end_density<K>(at_h[i], q.m[i], q.h[i]);
      const double exact = physics::end_density<K>(at_moved[i], q.m[i], moved.h[i]).rho;
      sum += std::fabs(physics::extrapolate_density<D>(from, moved.h[i] - q.h[i]).rho / exact - 1);
    }
    return sum;
  };
  const double ratio = extrapolation_error(2 * limit) / extrapolation_error(limit);
  INFO("D=", D, " error ratio for a step twice as long ", ratio);
  CHECK(ratio == doctest::Approx(4).epsilon(0.25));
}

template <int D> void graph_equals_brute_force() {
  const std::array<double, 3> box{1, 1, 1};
  tasks::HydroParams prm = params<D>(1.0);
  prm.h_tolerance = exact_sums_tolerance;
  auto solver = tasks::make_hydro_solver(test::initial(test::random_particles<D>(D == 3 ? 4000 : 1000, box, 5)), prm);
  solver->initialise();
  const test::Store q = test::particles_of(*solver);
  using K = physics::CubicSpline<D>;
  const auto sums = test::density_brute<K>(q, box);
  const auto force = test::force_brute<K>(q, box, prm.viscosity_params.beta);
  for (std::size_t i = 0; i < q.size(); ++i) {
    const auto s = physics::end_density<K>(sums[i], q.m[i], q.h[i]);
    REQUIRE(q.rho[i] == doctest::Approx(s.rho).epsilon(1e-11));
    double scale = 0;
    for (int d = 0; d < D; ++d) scale = std::max(scale, std::fabs(force[i].a[d]));
    for (int d = 0; d < D; ++d) REQUIRE(std::fabs(q.a[d][i] - force[i].a[d]) <= 1e-10 * scale);
    REQUIRE(q.v_sig[i] == doctest::Approx(std::max(force[i].v_sig, q.c[i])).epsilon(1e-12));
  }
}

}  // namespace

TEST_CASE("the density of a uniform lattice: the exact kernel sum, and the lattice density to 1e-3") {
  // With ~60 neighbours (eta 1.33) the cubic spline's lattice sum is within 1.5e-4 of the lattice
  // density in 1D, 2D and 3D.
  CHECK(lattice_density<1>(64, 1.2348) < 1e-3);
  CHECK(lattice_density<2>(32, 1.33) < 1e-3);
  CHECK(lattice_density<3>(16, 1.33) < 1e-3);
  // At the default 48 neighbours the exact lattice sum itself is off by 0.19% (2D) and 0.40% (3D):
  // a property of the cubic spline on a cubic lattice, which the engine reproduces exactly.
  CHECK(lattice_density<2>(32, 1.2348) == doctest::Approx(0.00186).epsilon(0.01));
  CHECK(lattice_density<3>(16, 1.2348) == doctest::Approx(0.00402).epsilon(0.01));
}

TEST_CASE("the h iteration reaches the target neighbour number to its tolerance") {
  h_reaches_target<1>();
  h_reaches_target<2>();
  h_reaches_target<3>();
}

TEST_CASE("extrapolated density sums: within their second-order bound of the kernel sums at h") {
  extrapolated_sums_are_second_order<1>();
  extrapolated_sums_are_second_order<2>();
  extrapolated_sums_are_second_order<3>();
}

TEST_CASE("density and force from the task graph equal the O(N^2) sums at the converged h") {
  graph_equals_brute_force<1>();
  graph_equals_brute_force<2>();
  graph_equals_brute_force<3>();
}
