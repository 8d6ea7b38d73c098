#include "particle_setup.hpp"

#include <fmt/format.h>

#include <cmath>

#include "io/error.hpp"

namespace sphtask::detail {

io::InitialConditions ic_from_arrays(const ParticleArrays& a) {
  const std::size_t n = a.mass.size();
  auto need = [&](std::string_view field, std::size_t have, std::size_t want) {
    if (have != want)
      throw input_error(fmt::format("arrays: {} has {} values, expected {} for {} particles", field, have, want, n));
  };
  if (n == 0) throw input_error("arrays: no particles (mass is empty)");
  need("position", a.position.size(), 3 * n);
  need("velocity", a.velocity.size(), 3 * n);
  need("internal_energy", a.internal_energy.size(), n);
  if (!a.smoothing_length.empty()) need("smoothing_length", a.smoothing_length.size(), n);
  if (!a.id.empty()) need("id", a.id.size(), n);

  io::InitialConditions ic;
  ic.path = "arrays";
  ic.dimension = a.dimension;
  ic.box = a.box;
  ic.time = a.time;
  ic.n = n;
  for (int d = 0; d < 3; ++d) {
    ic.x[d].resize(n);
    ic.v[d].resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      ic.x[d][i] = a.position[3 * i + d];
      ic.v[d][i] = a.velocity[3 * i + d];
    }
  }
  ic.m = a.mass;
  ic.u = a.internal_energy;
  ic.id = a.id;
  if (ic.id.empty())
    for (std::size_t i = 0; i < n; ++i) ic.id.push_back(static_cast<std::int64_t>(i + 1));
  ic.h = a.smoothing_length;
  if (ic.h.empty()) {
    // A first guess, eta times the mean spacing; the density pass iterates from there.
    double volume = 1;
    for (int d = 0; d < a.dimension; ++d) volume *= a.box[d];
    ic.h.assign(n, Config{}.resolution_eta * std::pow(volume / static_cast<double>(n), 1.0 / a.dimension));
  }
  try {
    io::validate(ic, io::array_field_names);
  } catch (const io::InputError& e) {
    throw input_error(e.what());
  }
  return ic;
}

tasks::Particles particles_from_ic(io::InitialConditions ic) {
  tasks::Particles p;
  p.resize(ic.n);
  for (int d = 0; d < 3; ++d) {
    p.x[d] = std::move(ic.x[d]);
    p.v[d] = std::move(ic.v[d]);
    p.v_pred[d] = p.v[d];
  }
  p.m = std::move(ic.m);
  p.h = std::move(ic.h);
  p.A = std::move(ic.u);
  p.A_pred = p.A;
  p.id = std::move(ic.id);
  return p;
}

tasks::HydroParams hydro_params(const Config& c, int dimension, const std::array<double, 3>& box) {
  auto check = [](bool ok, std::string_view key, double value, std::string_view rule) {
    if (!ok) throw input_error(fmt::format("setting {} = {} must be {}", key, value, rule));
  };
  check(c.gamma > 1, "SPH:gamma", c.gamma, "> 1");
  check(c.resolution_eta > 0, "SPH:resolution_eta", c.resolution_eta, "> 0");
  check(c.h_tolerance > 0 && c.h_tolerance < 0.1, "SPH:h_tolerance", c.h_tolerance, "in (0, 0.1)");
  check(c.max_ghost_iterations >= 1, "SPH:max_ghost_iterations", c.max_ghost_iterations, ">= 1");
  check(c.h_max > 0, "SPH:h_max", c.h_max, "> 0");
  check(c.viscosity_alpha >= 0, "SPH:viscosity_alpha", c.viscosity_alpha, ">= 0");
  check(c.viscosity_beta >= 0, "SPH:viscosity_beta", c.viscosity_beta, ">= 0");
  check(c.CFL_condition > 0 && c.CFL_condition <= 1, "SPH:CFL_condition", c.CFL_condition, "in (0, 1]");
  check(c.max_volume_change > 1, "SPH:max_volume_change", c.max_volume_change, "> 1");
  check(c.dt_min >= 0, "TimeIntegration:dt_min", c.dt_min, ">= 0");
  check(c.dt_max > 0, "TimeIntegration:dt_max", c.dt_max, "> 0");
  check(c.dt_max >= c.dt_min, "TimeIntegration:dt_max", c.dt_max, ">= dt_min");
  check(c.threads >= 0, "Scheduler:threads", c.threads, ">= 0 (0: all cores)");
  check(c.block_particles >= 1, "Scheduler:block_particles", c.block_particles, ">= 1");

  tasks::HydroParams p;
  p.dimension = dimension;
  p.box = box;
  p.gamma = c.gamma;
  p.eta = c.resolution_eta;
  p.h_tolerance = c.h_tolerance;
  p.max_ghost_iterations = c.max_ghost_iterations;
  p.h_max = c.h_max;
  p.cfl = c.CFL_condition;
  p.max_volume_change = c.max_volume_change;
  p.viscosity = {c.viscosity_alpha, c.viscosity_beta};
  p.block_particles = c.block_particles;
  return p;
}

}  // namespace sphtask::detail
