#pragma once
// What the engine sees of a solver's particles: fields by name (stored or derived by the scheme),
// the snapshot's datasets (the core ones around the scheme's), and the /HydroScheme attributes.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "tasks/graph/parallel_loop.hpp"
#include "tasks/graph/task_graph.hpp"
#include "tasks/schemes/scheme.hpp"
#include "tasks/solver/solver_state.hpp"

namespace sphtask::tasks {

template <class S> std::vector<std::string> field_names(const SolverState<S>& st) {
  std::vector<std::string> names;
  st.p.for_each_field([&](const FieldInfo& info, std::span<const Column* const> cols) {
    if (!cols[0]->empty()) names.emplace_back(info.name);  // optional fields this run does not use
  });
  for (std::string_view d : S::derived_fields) names.emplace_back(d);
  return names;
}

// derived: where derived fields are computed into (valid until the next call for that name).
template <class S>
FieldColumns field(const SolverState<S>& st, std::string_view name, std::map<std::string, Column, std::less<>>& derived) {
  const std::size_t n = st.p.size();
  for (std::string_view d : S::derived_fields)
    if (d == name) {
      Column& out = derived[std::string(name)];
      out.resize(n);
      // In chunks over the caller's arena: u and P cost a pow per particle, and the run's
      // statistics ask for u every hundredth of the run.
      constexpr std::size_t chunk = 1 << 14;
      parallel_loop((n + chunk - 1) / chunk, 1, [&](std::size_t k) {
        const std::size_t first = k * chunk;
        st.scheme.derive(name, first, std::min(chunk, n - first), out.data() + first);
      });
      return {d, 1, {out.data(), nullptr, nullptr}, n};
    }
  FieldColumns view;
  bool unused = false;
  st.p.for_each_field([&](const FieldInfo& info, std::span<const Column* const> cols) {
    if (info.name != name) return;
    unused = cols[0]->empty();
    view = {info.name, info.ncomp, {}, n};
    for (int k = 0; k < info.ncomp; ++k) view.data[k] = cols[k]->data();
  });
  if (unused) throw std::invalid_argument(fmt::format("field '{}' is not used by this scene's scheme", name));
  if (!view.data[0]) throw std::invalid_argument(fmt::format("no field named '{}'", name));
  return view;
}

template <class S> std::vector<OutputField> snapshot_fields(const SolverState<S>& st) {
  const auto& p = st.p;
  // Positions wrapped into the box (drifts do not wrap between re-sorts), a chunk at a time.
  const bool wrap = st.prm.periodic;
  const std::array<double, 3> box = st.prm.box;
  constexpr int dim = SolverState<S>::D;
  auto positions = [&p, wrap, box](std::size_t first, std::size_t count, double* out) {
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
  auto vec = [](std::string name, std::string desc, std::array<float, 5> u, const Vector3& c) {
    return OutputField{std::move(name), std::move(desc), u, 3, {c[0].data(), c[1].data(), c[2].data()}, nullptr, {}};
  };
  std::vector<OutputField> out = {
      {"Coordinates", "Co-moving positions of the particles", {0, 1, 0, 0, 0}, 3, {}, nullptr, positions},
      vec("Velocities", "Peculiar velocities of the particles at the last full step", {0, 1, -1, 0, 0}, p.v),
      column_output("Masses", "Masses of the particles", {1, 0, 0, 0, 0}, p.m),
      column_output("SmoothingLengths", "Smoothing lengths h (kernel support gamma_K h)", {0, 1, 0, 0, 0}, p.h),
      column_output("Densities", "SPH densities of the particles", units::density, p.rho),
  };
  for (OutputField& f : st.scheme.snapshot_fields()) out.push_back(std::move(f));
  out.push_back({"ParticleIDs", "Unique IDs of the particles", {}, 1, {}, p.id.data(), {}});
  return out;
}

template <class S> GridInfo grid_info(const SolverState<S>& st) {
  GridInfo g;
  for (int d = 0; d < SolverState<S>::D; ++d) {
    g.cells[d] = st.grid->cells_per_dim()[d];
    g.blocks[d] = st.grid->blocks_per_dim()[d];
  }
  g.cell_width = st.grid->min_cell_width();
  g.pair_tasks = st.grid->pair_tasks().size();
  g.graph_builds = st.graph_builds;
  g.repartitions = st.repartitions;
  return g;
}

// The particles each node of the graph updates (a pair task: those of the blocks it touches).
template <class S> std::vector<std::size_t> node_particles(const SolverState<S>& st, const TaskGraph& graph) {
  std::vector<std::size_t> out;
  for (const GraphNode& n : graph.nodes()) {
    std::size_t count = 0;
    if (n.index >= 0 && graph.shapes()[n.kind] == PhaseShape::pairs) {
      for (int b : st.grid->pair_tasks()[n.index].touched) count += st.grid->block_end(b) - st.grid->block_begin(b);
    } else if (n.index >= 0) {
      count = st.grid->block_end(n.index) - st.grid->block_begin(n.index);
    }
    out.push_back(count);
  }
  return out;
}

template <class S> std::vector<SchemeAttribute> describe(const SolverState<S>& st) {
  using K = typename S::Kernel;
  const HydroParams& prm = st.prm;
  const double g = physics::kernel_gamma<K>;
  const int D = SolverState<S>::D;
  std::vector<SchemeAttribute> out;
  st.scheme.describe(out);
  const std::vector<SchemeAttribute> common = {
      {"Kernel function", 0, std::string(K::name)},
      {"Smoothing length convention", 0,
       "SWIFT (Dehnen & Aly 2012): kernel support H = gamma_K h, h = eta (m/rho)^(1/D)"},
      {"Kernel gamma", g, ""},
      {"Kernel eta", prm.eta, ""},
      {"Kernel target N_ngb", physics::target_neighbours<K>(prm.eta), ""},
      {"Smoothing length tolerance", prm.h_tolerance, ""},
      {"Max ghost iterations", static_cast<double>(prm.max_ghost_iterations), ""},
      {"Adiabatic index", prm.gamma, ""},
      {"CFL parameter", prm.cfl, ""},
      {"Volume max change time-step", prm.max_volume_change, ""},
      {"Dimension", static_cast<double>(D), ""},
      {"Time integration", 0,
       prm.global_time_step
           ? std::string("kick-drift-kick leapfrog, predicted velocity and thermal state in the force, one global time step")
           : fmt::format("kick-drift-kick leapfrog, predicted velocity and thermal state in the force, individual "
                         "time steps in power-of-two bins (limiter: {} bins between neighbours)",
                         prm.max_bin_difference)},
  };
  out.insert(out.end(), common.begin(), common.end());
  return out;
}

}  // namespace sphtask::tasks
