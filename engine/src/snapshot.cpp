#include "snapshot.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "io/error.hpp"
#include "io/snapshot_writer.hpp"
#include "particle_setup.hpp"
#include "tasks/physics/eos.hpp"

namespace sphtask::detail {

namespace {

std::vector<io::Attribute> hydro_scheme(const Config& config, int dimension, double gamma_K) {
  const Config::SPH& c = config.sph;
  const double g = gamma_K;
  const double unit_ball = dimension == 1 ? 2.0 : dimension == 2 ? std::numbers::pi : 4.0 * std::numbers::pi / 3.0;
  return {
      {"Scheme", 0, "Gadget-2 version of SPH (Springel 2005)"},
      {"Kernel function", 0, c.kernel},
      {"Smoothing length convention", 0,
       "SWIFT (Dehnen & Aly 2012): kernel support H = gamma_K h, h = eta (m/rho)^(1/D)"},
      {"Kernel gamma", g, ""},
      {"Kernel eta", c.resolution_eta, ""},
      {"Kernel target N_ngb", unit_ball * std::pow(g * c.resolution_eta, dimension), ""},
      {"Smoothing length tolerance", c.h_tolerance, ""},
      {"Max ghost iterations", static_cast<double>(c.max_ghost_iterations), ""},
      {"Adiabatic index", config.eos.gamma, ""},
      {"Viscosity Model", 0,
       c.viscosity == "constant"    ? "Monaghan (1997) signal velocity, constant alpha"
       : c.viscosity == "balsara"   ? "Monaghan (1997) signal velocity with Balsara (1995) switch"
                                    : "Monaghan (1997) signal velocity, Morris & Monaghan (1997) alpha, Balsara (1995)"},
      {"Alpha viscosity", c.viscosity_alpha, ""},
      {"Beta viscosity", c.viscosity_beta, ""},
      {"Conduction alpha", c.conduction_alpha, ""},
      {"CFL parameter", c.CFL_condition, ""},
      {"Volume max change time-step", c.max_volume_change, ""},
      {"Dimension", static_cast<double>(dimension), ""},
      {"Time integration", 0, "kick-drift-kick leapfrog, predicted v and A in the force, global time step"},
  };
}

std::vector<io::Attribute> parameters(const Config& c) {
  std::vector<io::Attribute> out;
  for (auto& [key, value] : parameter_values(Scene{c, {}, {}})) out.push_back({key, 0, value});
  return out;
}

}  // namespace

void write_snapshot(const std::string& path, const SnapshotState& s) {
  const tasks::Particles& p = s.particles;
  const std::size_t n = p.size();
  const double gamma = s.config.eos.gamma;

  // Positions wrapped into the box (drifts do not wrap between re-sorts), u and P from the
  // full-step entropy: computed a chunk at a time while writing, so no copy of n values is made.
  const bool wrap = s.config.initial_conditions.periodic;
  const std::array<double, 3> box = s.box;
  const int dim = s.dimension;
  auto positions = [&p, wrap, box, dim](std::size_t first, std::size_t count, double* out) {
    for (std::size_t i = 0; i < count; ++i)
      for (int d = 0; d < 3; ++d) {
        double x = p.x[d][first + i];
        if (wrap && d < dim) {
          x -= box[d] * std::floor(x / box[d]);
          if (x >= box[d]) x = 0;
        }
        out[3 * i + d] = x;
      }
  };
  auto internal_energy = [&p, gamma](std::size_t first, std::size_t count, double* out) {
    for (std::size_t i = 0; i < count; ++i)
      out[i] = physics::internal_energy_from_entropy(p.A[first + i], p.rho[first + i], gamma);
  };
  auto pressure = [&p, gamma](std::size_t first, std::size_t count, double* out) {
    for (std::size_t i = 0; i < count; ++i)
      out[i] = physics::pressure_from_entropy(p.A[first + i], p.rho[first + i], gamma);
  };

  using U = io::UnitExponents;
  auto vec = [&](std::string name, std::string desc, U units, const std::array<std::vector<double>, 3>& c) {
    return io::FieldView{std::move(name), std::move(desc), units, 3, {c[0].data(), c[1].data(), c[2].data()}, nullptr, n, {}};
  };
  auto col = [&](std::string name, std::string desc, U units, const std::vector<double>& c) {
    return io::FieldView{std::move(name), std::move(desc), units, 1, {c.data(), nullptr, nullptr}, nullptr, n, {}};
  };
  auto computed = [&](std::string name, std::string desc, U units, int ncomp, auto fill) {
    return io::FieldView{std::move(name), std::move(desc), units, ncomp, {}, nullptr, n, fill};
  };
  const std::vector<io::FieldView> fields = {
      computed("Coordinates", "Co-moving positions of the particles", {0, 1, 0, 0, 0}, 3, positions),
      vec("Velocities", "Peculiar velocities of the particles at the last full step", {0, 1, -1, 0, 0}, p.v),
      col("Masses", "Masses of the particles", {1, 0, 0, 0, 0}, p.m),
      col("SmoothingLengths", "Smoothing lengths h (kernel support gamma_K h)", {0, 1, 0, 0, 0}, p.h),
      col("Densities", "SPH densities of the particles", {1, -3, 0, 0, 0}, p.rho),
      computed("InternalEnergies", "Internal energies per unit mass from the full-step entropy", {0, 2, -2, 0, 0},
               1, internal_energy),
      computed("Pressures", "Pressures from the full-step entropy", {1, -1, -2, 0, 0}, 1, pressure),
      col("Entropies", "Entropic functions A = P / rho^gamma at the last full step",
          {static_cast<float>(1 - gamma), static_cast<float>(3 * gamma - 1), -2, 0, 0}, p.A),
      io::FieldView{"ParticleIDs", "Unique IDs of the particles", {}, 1, {}, p.id.data(), n, {}},
  };

  io::SnapshotHeader h;
  h.dimension = s.dimension;
  h.box = s.box;
  h.time = s.time;
  h.periodic = s.config.initial_conditions.periodic;
  h.n = n;
  h.code_version = std::string(version());
  h.hydro_scheme = hydro_scheme(s.config, s.dimension, s.kernel_gamma);
  h.parameters = parameters(s.config);
  try {
    io::write_snapshot(path, h, fields);
  } catch (const io::OutputError& e) {
    throw output_error(e.what());
  }
}

}  // namespace sphtask::detail
