#pragma once
// The watchdog's words: what went wrong, at which step, for which particle, and what its
// neighbourhood looks like. Each stops the run with a PhysicsError.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "tasks/physics/kernel.hpp"
#include "tasks/solver/solver_state.hpp"

namespace sphtask::tasks {

template <class S> std::string describe_particle(const SolverState<S>& st, std::int64_t i) {
  const auto& p = st.p;
  return fmt::format("particle ID {} at ({:.6g}, {:.6g}, {:.6g}) with h={:.6g} rho={:.6g} {}={:.6g}", p.id[i],
                     p.x[0][i], p.x[1][i], p.x[2][i], p.h[i], p.rho[i], S::thermal_name, st.scheme.thermal(i));
}

// The particles inside i's kernel support, summarised for a diagnostic: a direct O(N) scan,
// since it runs once, when the run stops, and must not trust the grid that may have gone wrong.
template <class S> std::string describe_neighbours(const SolverState<S>& st, std::int64_t i) {
  constexpr int D = SolverState<S>::D;
  const auto& p = st.p;
  const double support = physics::kernel_gamma<typename S::Kernel> * p.h[i];
  std::size_t count = 0;
  double r_min = INFINITY, rho_lo = INFINITY, rho_hi = -INFINITY, th_lo = INFINITY, th_hi = -INFINITY, dv_max = 0;
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (static_cast<std::int64_t>(j) == i) continue;
    double r2 = 0, dv2 = 0;
    for (int d = 0; d < D; ++d) {
      double dx = p.x[d][j] - p.x[d][i];
      if (st.prm.periodic) dx -= st.prm.box[d] * std::nearbyint(dx / st.prm.box[d]);
      r2 += dx * dx;
      dv2 += (p.v[d][j] - p.v[d][i]) * (p.v[d][j] - p.v[d][i]);
    }
    if (!(r2 < support * support)) continue;
    ++count;
    r_min = std::min(r_min, std::sqrt(r2));
    rho_lo = std::min(rho_lo, p.rho[j]), rho_hi = std::max(rho_hi, p.rho[j]);
    const double th = st.scheme.thermal(static_cast<std::uint32_t>(j));
    th_lo = std::min(th_lo, th), th_hi = std::max(th_hi, th);
    dv_max = std::max(dv_max, std::sqrt(dv2));
  }
  if (count == 0) return fmt::format("no neighbours inside its kernel support {:.6g}", support);
  return fmt::format("{} neighbours inside its kernel support {:.6g}: nearest at {:.6g}, rho {:.6g} to {:.6g}, "
                     "{} {:.6g} to {:.6g}, largest |v_j - v_i| {:.6g}",
                     count, support, r_min, rho_lo, rho_hi, S::thermal_name, th_lo, th_hi, dv_max);
}

template <class S> [[noreturn]] void fail_ghost(const SolverState<S>& st, const GhostReport& g) {
  constexpr int D = SolverState<S>::D;
  throw PhysicsError(fmt::format(
      "step {}: smoothing length iteration did not converge in {} iterations for {} (last h={:.6g}, "
      "neighbour number {:.6g}, target {:.6g}); {}",
      st.ctx.step, st.prm.max_ghost_iterations, describe_particle(st, g.failed), g.failed_h,
      g.failed_wcount * physics::ipow<D>(g.failed_h), physics::ipow<D>(st.prm.eta), describe_neighbours(st, g.failed)));
}

template <class S> [[noreturn]] void fail_value(const SolverState<S>& st, std::int64_t i, const char* what) {
  const auto& p = st.p;
  throw PhysicsError(fmt::format("step {}: {} of {} is not finite or not positive (|a|={:.6g}, v_sig={:.6g}); {}",
                                 st.ctx.step, what, describe_particle(st, i), std::hypot(p.a[0][i], p.a[1][i], p.a[2][i]),
                                 p.v_sig[i], describe_neighbours(st, i)));
}

template <class S> [[noreturn]] void fail_slow(const SolverState<S>& st, std::int64_t i, double dt) {
  throw PhysicsError(fmt::format("step {}: time step collapse: {} needs dt = {:.3e}, below TimeIntegration:dt_min "
                                 "= {:.3e} (v_sig={:.6g}); {}",
                                 st.ctx.step, describe_particle(st, i), dt, st.prm.dt_min, st.p.v_sig[i],
                                 describe_neighbours(st, i)));
}

// Particles can move farther in one step than the cells of a periodic box can allow for.
template <class S> [[noreturn]] void fail_drift(const SolverState<S>& st, double this_drift, double v_max, double dt,
                                                double support) {
  constexpr int D = SolverState<S>::D;
  throw PhysicsError(fmt::format(
      "step {}: particles can move {:.6g} in one step (|v| up to {:.6g}, dt {:.3e}), too far for the cells of this "
      "periodic box (size {:.6g}; the kernel support is {:.6g}): a flow this fast needs a shorter step "
      "(TimeIntegration:dt_max) or a larger box",
      st.ctx.step, this_drift, v_max, dt, *std::min_element(st.prm.box.begin(), st.prm.box.begin() + D), support));
}

template <class S> [[noreturn]] void fail_capped(const SolverState<S>& st) {
  throw PhysicsError(fmt::format(
      "step {}: smoothing lengths keep outgrowing the cells (largest h {:.6g}); too few neighbours in the box?",
      st.ctx.step, *std::max_element(st.p.h.begin(), st.p.h.end())));
}

}  // namespace sphtask::tasks
