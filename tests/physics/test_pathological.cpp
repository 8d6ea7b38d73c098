// Awkward particle sets: the engine either runs them or stops with one clear message, never
// crashes or hangs (each case is bounded by a step count).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include "scenes.hpp"

using namespace sphtask;

namespace {

ParticleArrays lattice(int n, double lo, double hi, double u = 1.5) {
  ParticleArrays a;
  const double dx = (hi - lo) / n;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        a.position.insert(a.position.end(), {lo + (i + 0.5) * dx, lo + (j + 0.5) * dx, lo + (k + 0.5) * dx});
        a.velocity.insert(a.velocity.end(), {0.0, 0.0, 0.0});
        a.mass.push_back(dx * dx * dx);
        a.internal_energy.push_back(u);
      }
  return a;
}

// Runs up to `steps` steps; returns "" or the error message.
std::string run(const ParticleArrays& a, int steps, Config c = {}) {
  c.scheduler.threads = 2;
  try {
    Engine e = Engine::from_arrays(a, c);
    for (int s = 0; s < steps; ++s) e.step();
    for (std::size_t i = 0; i < e.size(); ++i) {
      const double rho = e.field("rho").data[0][i], h = e.field("h").data[0][i];
      if (!(rho > 0) || !(h > 0) || !std::isfinite(rho) || !std::isfinite(h)) return "bad values";
    }
  } catch (const error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a near-vacuum region: a dense cube in a box 10^4 times less dense") {
  ParticleArrays a = lattice(10, 0.3, 0.7);
  ParticleArrays sparse = lattice(4, 0.0, 1.0);  // 64 particles of mass 1/64 over the whole box...
  for (std::size_t p = 0; p < sparse.mass.size(); ++p) {
    const double* x = &sparse.position[3 * p];
    if (x[0] > 0.3 && x[0] < 0.7 && x[1] > 0.3 && x[1] < 0.7 && x[2] > 0.3 && x[2] < 0.7) continue;
    a.position.insert(a.position.end(), x, x + 3);
    a.velocity.insert(a.velocity.end(), {0.0, 0.0, 0.0});
    a.mass.push_back(1e-4 / 64);  // ...at 1e-4 of the cube's density
    a.internal_energy.push_back(1.5);
  }
  const std::string r = run(a, 20);
  MESSAGE("near vacuum: ", r.empty() ? "ran 20 steps" : r);
  CHECK(r.empty());
}

TEST_CASE("particles piling up in a corner") {
  // Every particle falls towards the corner (0.05, 0.05, 0.05) at unit speed in a periodic box.
  ParticleArrays a = lattice(10, 0.0, 1.0, 1e-3);
  for (std::size_t p = 0; p < a.mass.size(); ++p) {
    double r2 = 0, dx[3];
    for (int d = 0; d < 3; ++d) {
      dx[d] = 0.05 - a.position[3 * p + d];
      r2 += dx[d] * dx[d];
    }
    for (int d = 0; d < 3; ++d) a.velocity[3 * p + d] = r2 > 0 ? dx[d] / std::sqrt(r2) : 0.0;
  }
  const std::string r = run(a, 60);
  MESSAGE("corner pile-up: ", r.empty() ? "ran 60 steps" : r);
  CHECK(r.empty());
}

TEST_CASE("one particle far from a clump reaches its neighbours with a support close to the box size") {
  ParticleArrays a = lattice(8, 0.1, 0.3);
  a.position.insert(a.position.end(), {0.8, 0.8, 0.8});  // alone: its h grows towards the clump
  a.velocity.insert(a.velocity.end(), {0.0, 0.0, 0.0});
  a.mass.push_back(a.mass.front());
  a.internal_energy.push_back(1.5);
  Config c;
  c.scheduler.threads = 2;
  Engine e = Engine::from_arrays(a, c);
  for (int s = 0; s < 10; ++s) e.step();
  const auto ids = e.ids();
  const std::size_t alone = std::find(ids.begin(), ids.end(), 513) - ids.begin();
  REQUIRE(alone < ids.size());
  const double h = e.field("h").data[0][alone], wcount = e.field("wcount").data[0][alone];
  const double neighbours = (4 * std::numbers::pi / 3) * std::pow(1.825742, 3) * wcount * h * h * h;
  MESSAGE("isolated particle after 10 steps: h ", h, ", ", neighbours, " neighbours");
  // The clump is ~0.5 away through the periodic images: the support (gamma_K h) reaches past it,
  // within the unit box (cells of one box across), and holds the target's 48 (eta 1.2348) to the
  // h iteration's tolerance 1e-4 (a relative error 3e-4 in the neighbour number).
  CHECK(1.825742 * h > 0.5);
  CHECK(1.825742 * h <= 1.0);
  CHECK(neighbours == doctest::Approx((4 * std::numbers::pi / 3) * std::pow(1.825742 * 1.2348, 3)).epsilon(1e-3));
}

TEST_CASE("all particles at one point stop with a message naming a particle") {
  ParticleArrays a;
  for (int p = 0; p < 50; ++p) {
    a.position.insert(a.position.end(), {0.5, 0.5, 0.5});
    a.velocity.insert(a.velocity.end(), {0.0, 0.0, 0.0});
    a.mass.push_back(1.0);
    a.internal_energy.push_back(1.0);
  }
  const std::string r = run(a, 1);
  MESSAGE("one point: ", r);
  CHECK(r.find("particle ID") != std::string::npos);
}

// The watchdog: the particles nearest a point mass fall in until their time step falls below
// dt_min; the run must stop naming the step, the particle, the quantity and its neighbours, and
// keep the last state.
TEST_CASE("a time-step collapse stops with a diagnostic and the last state on disk") {
  const ParticleArrays a = lattice(8, 0.0, 1.0);
  Config c;
  c.scheduler.threads = 2;
  c.external_potential.type = Potential::point_mass;
  c.external_potential.position = {0.5, 0.5, 0.5};
  c.external_potential.mass = 1;
  c.external_potential.softening = 1e-3;
  const double dt0 = Engine::from_arrays(a, c).step().dt;
  c.time_integration.dt_min = 0.5 * dt0;
  Engine e = Engine::from_arrays(a, c);
  RunPlan plan;
  plan.max_steps = 200;
  plan.output_dir = (std::filesystem::temp_directory_path() / "sphtask_watchdog").string();
  std::string message;
  try {
    e.run(plan);
  } catch (const physics_error& err) {
    message = err.what();
  }
  MESSAGE(message);
  CHECK(message.find("time step collapse") != std::string::npos);
  CHECK(message.find("step ") == 0);
  CHECK(message.find("particle ID") != std::string::npos);
  CHECK(message.find("neighbours inside its kernel support") != std::string::npos);
  const std::string last = plan.output_dir + "/snapshot_failed.hdf5";
  CHECK(message.find(last) != std::string::npos);
  CHECK(std::filesystem::exists(last));
  std::filesystem::remove_all(plan.output_dir);
}
