// The public API: the same engine from a file or from arrays, exact end times, field views,
// engines side by side with different thread counts, and clear errors for bad arrays.
#include <sphtask/engine.hpp>

#include <doctest/doctest.h>

#include <filesystem>
#include <limits>
#include <numeric>

#include "../physics/scenes.hpp"
#include "io/snapshot_writer.hpp"

using namespace sphtask;

namespace {

Config small_config(int threads) {
  Config c;
  c.scheduler.threads = threads;
  c.scheduler.block_particles = 64;
  return c;
}

// The arrays as an IC file (SWIFT's plural names, which the reader accepts).
std::string write_ic(const ParticleArrays& a, const std::string& name) {
  const std::size_t n = a.mass.size();
  std::array<std::vector<double>, 3> x, v;
  for (int d = 0; d < 3; ++d)
    for (std::size_t i = 0; i < n; ++i) {
      x[d].push_back(a.position[3 * i + d]);
      v[d].push_back(a.velocity[3 * i + d]);
    }
  std::vector<std::int64_t> id(n);
  std::iota(id.begin(), id.end(), 1);
  const std::vector<io::FieldView> fields = {
      {"Coordinates", "", {}, 3, {x[0].data(), x[1].data(), x[2].data()}, nullptr, n},
      {"Velocities", "", {}, 3, {v[0].data(), v[1].data(), v[2].data()}, nullptr, n},
      {"Masses", "", {}, 1, {a.mass.data()}, nullptr, n},
      {"SmoothingLengths", "", {}, 1, {a.smoothing_length.data()}, nullptr, n},
      {"InternalEnergies", "", {}, 1, {a.internal_energy.data()}, nullptr, n},
      {"ParticleIDs", "", {}, 1, {}, id.data(), n},
  };
  io::SnapshotHeader header;
  header.box = a.box;
  header.n = n;
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  io::write_snapshot(path, header, fields);
  return path;
}

void require_same_state(const Engine& a, const Engine& b) {
  REQUIRE(a.size() == b.size());
  REQUIRE(a.time() == b.time());
  CHECK(std::equal(a.ids().begin(), a.ids().end(), b.ids().begin()));
  for (const std::string& name : a.field_names()) {
    const FieldView fa = a.field(name), fb = b.field(name);
    CAPTURE(name);
    for (int k = 0; k < fa.components; ++k)
      REQUIRE(std::equal(fa.data[k], fa.data[k] + fa.size, fb.data[k]));
  }
}

}  // namespace

TEST_CASE("from_arrays and from_file give identical results for the same particles") {
  ParticleArrays a = test::periodic_box(10, 0.3, false, 0.2);
  a.smoothing_length.assign(a.mass.size(), 0.12);
  Engine from_arrays = Engine::from_arrays(a, small_config(2));
  Engine from_file = Engine::from_file(write_ic(a, "sphtask_api_ic.hdf5"), small_config(2));
  require_same_state(from_arrays, from_file);
  for (int s = 0; s < 5; ++s) {
    from_arrays.step();
    from_file.step();
  }
  require_same_state(from_arrays, from_file);
}

TEST_CASE("run_until stops at exactly t, shortening the last step") {
  Engine e = Engine::from_arrays(test::periodic_box(8, 0.3, false), small_config(2));
  const double t_end = 0.0123456789;
  std::vector<StepInfo> steps;
  e.run_until(t_end, [&](const StepInfo& s) { steps.push_back(s); });
  CHECK(e.time() == t_end);
  REQUIRE(steps.size() >= 2);
  CHECK(steps.back().time == t_end);
  CHECK(steps.back().dt < steps[steps.size() - 2].dt);  // shortened to land on t_end
  for (std::size_t k = 0; k < steps.size(); ++k) CHECK(steps[k].step == static_cast<std::int64_t>(k + 1));
  e.run_until(t_end);  // already there: nothing to do
  CHECK(e.steps() == static_cast<std::int64_t>(steps.size()));
}

TEST_CASE("field views have the right sizes and values after a step") {
  const ParticleArrays a = test::periodic_box(8, 0.3, false);
  Engine e = Engine::from_arrays(a, small_config(1));
  e.step();
  const std::size_t n = a.mass.size();
  for (const std::string& name : e.field_names()) {
    const FieldView f = e.field(name);
    CAPTURE(name);
    CHECK(f.size == n);
    CHECK(f.name == name);
    for (int k = 0; k < f.components; ++k) CHECK(f.data[k] != nullptr);
  }
  const FieldView m = e.field("m"), rho = e.field("rho"), u = e.field("u"), P = e.field("P");
  CHECK(std::accumulate(m.data[0], m.data[0] + n, 0.0) == doctest::Approx(1.0));
  for (std::size_t i = 0; i < n; ++i) {
    CHECK(rho.data[0][i] == doctest::Approx(1.0).epsilon(0.1));
    CHECK(P.data[0][i] == doctest::Approx((5.0 / 3.0 - 1) * rho.data[0][i] * u.data[0][i]));
  }
  CHECK(e.ids().size() == n);
  CHECK_THROWS_AS(e.field("no such field"), error);
}

TEST_CASE("two engines with different thread counts, side by side in one process, agree bit for bit") {
  ThreadAllowance allow(3);
  const ParticleArrays a = test::periodic_box(12, 0.5, false, 0.3);
  Engine one = Engine::from_arrays(a, small_config(1));
  Engine three = Engine::from_arrays(a, small_config(3));
  for (int s = 0; s < 10; ++s) {  // interleaved: each engine runs in its own arena
    one.step();
    three.step();
  }
  require_same_state(one, three);
}

TEST_CASE("bad arrays throw input_error naming the field and the particle") {
  const ParticleArrays good = test::periodic_box(4, 0.1, false);
  auto message = [&](auto&& spoil) {
    ParticleArrays a = good;
    spoil(a);
    try {
      Engine::from_arrays(a, small_config(1));
    } catch (const input_error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  CHECK(message([](ParticleArrays& a) { a.velocity.pop_back(); }).find("velocity has 191 values, expected 192") !=
        std::string::npos);
  CHECK(message([](ParticleArrays& a) { a.internal_energy.resize(10); }).find("internal_energy") != std::string::npos);
  CHECK(message([](ParticleArrays& a) { a.position[3 * 7 + 1] = std::numeric_limits<double>::quiet_NaN(); })
            .find("position: particle 7 (ID 8) has component y = nan") != std::string::npos);
  CHECK(message([](ParticleArrays& a) { a.mass[5] = 0; }).find("mass: particle 5 (ID 6) has mass 0") !=
        std::string::npos);
  CHECK(message([](ParticleArrays& a) { a.position[0] = 1.5; }).find("outside") != std::string::npos);
  CHECK(message([](ParticleArrays& a) { a.mass.clear(); }).find("no particles") != std::string::npos);
}
