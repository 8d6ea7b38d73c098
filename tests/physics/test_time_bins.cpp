// Individual time steps: a single-bin scene is bitwise the global-step path, mixed bins stay
// bitwise reproducible across thread counts, and the bins really are mixed and nested.
#include <doctest/doctest.h>

#include <cmath>
#include <set>

#include "scenes.hpp"

using namespace sphtask;

namespace {

Config config(int threads, bool global) {
  Config c;
  c.scheduler.threads = threads;
  c.scheduler.block_particles = 64;
  c.time_integration.global_time_step = global;
  return c;
}

void require_same_state(const Engine& a, const Engine& b) {
  REQUIRE(a.time() == b.time());
  CHECK(std::equal(a.ids().begin(), a.ids().end(), b.ids().begin()));
  for (const char* name : {"x", "v", "A", "h", "rho", "a", "Adot"}) {
    const FieldView fa = a.field(name), fb = b.field(name);
    CAPTURE(name);
    for (int k = 0; k < fa.components; ++k) REQUIRE(std::equal(fa.data[k], fa.data[k] + fa.size, fb.data[k]));
  }
}

// A hot spot in a cold box: a wide spread of time bins.
ParticleArrays hot_spot(int n) {
  ParticleArrays a = test::periodic_box(n, 0.0, false, 0.2, 1e-3);
  for (std::size_t p = 0; p < a.mass.size(); ++p) {
    double r2 = 0;
    for (int d = 0; d < 3; ++d) r2 += std::pow(a.position[3 * p + d] - 0.5, 2);
    if (r2 < 0.15 * 0.15) a.internal_energy[p] *= 1e4;
  }
  return a;
}

}  // namespace

TEST_CASE("a scene with one time bin gives the global-step path's bits") {
  // A lattice moving as a whole: every particle has the same time step, hence the same bin.
  ParticleArrays a = test::periodic_box(10, 0.0, false, 0.0);
  for (std::size_t p = 0; p < a.mass.size(); ++p) a.velocity[3 * p] = 0.3;
  Engine individual = Engine::from_arrays(a, config(2, false));
  Engine global = Engine::from_arrays(a, config(2, true));
  for (int s = 0; s < 12; ++s) {
    const StepInfo si = individual.step();
    const StepInfo sg = global.step();
    REQUIRE(si.min_bin == si.max_bin);
    CHECK(si.updates == a.mass.size());
    CHECK(si.dt == sg.dt);
  }
  require_same_state(individual, global);
}

TEST_CASE("mixed bins: -t 1 and -t 4 agree bit for bit, and only the active particles are updated") {
  ThreadAllowance allow(4);
  const ParticleArrays a = hot_spot(12);
  Engine one = Engine::from_arrays(a, config(1, false));
  Engine four = Engine::from_arrays(a, config(4, false));
  std::set<int> bins_seen;
  std::uint64_t updates = 0, steps = 0;
  bool partial = false;
  for (int s = 0; s < 40; ++s) {
    const StepInfo s1 = one.step(), s4 = four.step();
    REQUIRE(s1.updates == s4.updates);
    REQUIRE(s1.time == s4.time);
    updates += s1.updates;
    ++steps;
    partial |= s1.updates < a.mass.size();
    for (int b = s1.min_bin; b <= s1.max_bin; ++b) bins_seen.insert(b);
  }
  require_same_state(one, four);
  MESSAGE("hot spot: bins ", *bins_seen.begin(), "-", *bins_seen.rbegin(), ", ", updates, " particle updates in ",
          steps, " steps (", static_cast<double>(updates) / (steps * a.mass.size()), " of N x steps)");
  CHECK(partial);                    // some steps updated only part of the particles
  CHECK(bins_seen.size() >= 3);      // the hot spot and the cold gas are in different bins
  CHECK(updates < steps * a.mass.size() / 2);
}

TEST_CASE("momentum with mixed bins is conserved to the integration error, and to round-off with one step") {
  auto momentum_error = [](bool global, double cfl) {
    Config c = config(2, global);
    c.sph.CFL_condition = cfl;
    Engine e = Engine::from_arrays(hot_spot(10), c);
    const Totals t0 = e.totals();
    e.run_until(0.01);
    const Totals t1 = e.totals();
    const double dp = std::hypot(t1.momentum[0] - t0.momentum[0], t1.momentum[1] - t0.momentum[1],
                                 t1.momentum[2] - t0.momentum[2]);
    return dp / t1.momentum_scale;
  };
  const double shared = momentum_error(true, 0.1);
  const double mixed = momentum_error(false, 0.1), mixed_half = momentum_error(false, 0.05),
               mixed_eighth = momentum_error(false, 0.0125);
  MESSAGE("|dP| / sum m|v| to t = 0.01: one shared step ", shared, "; individual steps ", mixed, " (CFL 0.1), ",
          mixed_half, " (CFL 0.05), ", mixed_eighth, " (CFL 0.0125)");
  CHECK(shared < 1e-13);
  // A particle and its slower neighbour are kicked over different steps, and a woken particle
  // drifted with the velocity of the longer step it was given until the wake-up shortened it (the
  // limiter's correction is exact only to first order in the cut): the error falls at least as dt,
  // checked over a factor 4 in dt (from CFL 0.05: at 0.1 few particles are woken, so 0.1 and 0.05
  // need not be ordered).
  CHECK(mixed < 1e-2);
  CHECK(mixed_eighth < 0.25 * mixed_half);
}
