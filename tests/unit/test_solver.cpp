// The solver's first pass through the task graph: lattice densities, the h iteration's target,
// density and force equal to the O(N^2) reference at the converged h, and the density predicted
// from it against the sums after the particles move.
#include <doctest/doctest.h>

#include <algorithm>

#include "../support/brute_force.hpp"
#include "../support/random_particles.hpp"
#include "tasks/physics/integrator.hpp"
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

// The density predicted for a particle dt ahead (physics::predict_rho at density_log_rate) against
// its density sum after the particles moved by v dt and h was solved again: the prediction is the
// sum's own first-order change, so its error is second order in dt (halving dt quarters it), and
// without the grad-h factor f the rate is off by 1 - f, a first-order error.
template <int D> void predicted_density_is_second_order() {
  const std::array<double, 3> box{1, 1, 1};
  tasks::HydroParams prm = params<D>(1.0);
  prm.h_tolerance = exact_sums_tolerance;
  test::Store start = test::random_particles<D>(D == 3 ? 3000 : 800, box, 17, 1.0);
  // A smooth periodic flow that compresses and shears: div v ~ 2 pi 0.3 of either sign. Equal
  // masses: h keeps the neighbour number (h^D wcount) fixed, and f is the factor of the mass
  // density's sums, which is the same constraint only when the masses are equal.
  constexpr double two_pi = 6.283185307179586;
  for (std::size_t i = 0; i < start.size(); ++i) {
    start.m[i] = 1;
    for (int d = 0; d < D; ++d)
      start.v[d][i] = 0.3 * std::sin(two_pi * start.x[d][i]) + 0.2 * std::sin(two_pi * start.x[(d + 1) % D][i]);
  }
  auto solve = [&](const test::Store& p) {
    auto solver = tasks::make_hydro_solver(test::initial(p), prm);
    solver->initialise();
    test::Store q = test::particles_of(*solver);
    std::vector<std::size_t> by_id(q.size());  // ids are 1..n
    for (std::size_t k = 0; k < q.size(); ++k) by_id[q.id[k] - 1] = k;
    return std::pair{q, by_id};
  };
  const auto [q0, at0] = solve(start);
  // mean |predicted / summed - 1| after dt, with the factor f or without it
  auto errors = [&](double dt) {
    test::Store moved = start;
    for (std::size_t i = 0; i < moved.size(); ++i)
      for (int d = 0; d < D; ++d) moved.x[d][i] = std::fmod(moved.x[d][i] + moved.v[d][i] * dt + 1.0, 1.0);
    const auto [q1, at1] = solve(moved);
    double with_f = 0, without_f = 0;
    for (std::size_t i = 0; i < start.size(); ++i) {
      const std::size_t k0 = at0[i], k1 = at1[i];
      const double rate = physics::density_log_rate(q0.div_v[k0], q0.f[k0]);
      with_f += std::fabs(physics::predict_rho(q0.rho[k0], rate, dt) / q1.rho[k1] - 1);
      without_f += std::fabs(physics::predict_rho(q0.rho[k0], -q0.div_v[k0], dt) / q1.rho[k1] - 1);
    }
    const double n = static_cast<double>(start.size());
    return std::pair{with_f / n, without_f / n};
  };
  const double dt = 0.01;  // density changes of ~2%, moves of ~0.05 spacing
  const auto [f1, nof1] = errors(dt);
  const auto [f2, nof2] = errors(dt / 2);
  INFO("D=", D, " mean error with f ", f1, " -> ", f2, " at dt/2; without f ", nof1, " -> ", nof2);
  CHECK(f1 / f2 == doctest::Approx(4).epsilon(0.25));
  CHECK(nof1 / nof2 == doctest::Approx(2).epsilon(0.25));
  CHECK(f1 < nof1);
}

}  // namespace

TEST_CASE("the predicted density: second order in dt with the grad-h factor, first order without") {
  predicted_density_is_second_order<1>();
  predicted_density_is_second_order<2>();
  predicted_density_is_second_order<3>();
}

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
