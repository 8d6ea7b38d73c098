#pragma once
// The leapfrog's node bodies, per block (physics/integrator.hpp has the equations): kick1 opens
// steps, drift moves and predicts, kick2 closes steps, timestep chooses the next bins. They read
// the step's context (st.ctx, constant during a fire) and write only their block's particles and
// slot; the scheme's hooks do its thermal variable.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "tasks/cells/cell_bounds.hpp"
#include "tasks/loops/density_interaction.hpp"
#include "tasks/physics/integrator.hpp"
#include "tasks/physics/potential.hpp"
#include "tasks/solver/solver_state.hpp"

namespace sphtask::tasks {

// v += a dt/2 and the scheme's thermal variable.
template <class S> void kick_particle(SolverState<S>& st, std::uint32_t i, double dt) {
  for (int d = 0; d < SolverState<S>::D; ++d) st.p.v[d][i] = physics::half_kick(st.p.v[d][i], st.p.a[d][i], dt);
  st.scheme.kick(i, dt);
}

// Opens the steps that start now (a half kick over the new step) and shortens the opening kick
// of steps cut short this time (SWIFT's time-step limiter correction).
template <class S> void kick1(SolverState<S>& st, int b) {
  const StepContext& ctx = st.ctx;
  if (ctx.dt == 0 || !(ctx.block_starting[b] || ctx.block_active[b])) return;
  const ParticleStep step(ctx, st.clock, st.p);
  const Range r = st.block_range(b);
  for (std::uint32_t i = r.begin; i < r.end; ++i) {
    if (!ctx.bins) st.p.bin[i] = static_cast<std::int8_t>(ctx.global_bin);
    const bool starting = step.is_starting(i);
    const bool cut = step.is_cut(i);
    if (!starting && !cut) continue;
    // starting: half a kick over the step; cut: the opening half kick becomes half the cut step
    const double kick = starting ? step.length(i) : step.length(i) - step.full_step(i);
    kick_particle(st, i, kick);
  }
}

// Predicted state of block b's particles at time t (SWIFT's hydro_predict_extra): h and rho at the
// rate of the last density evaluation (physics::density_log_rate), the scheme's pressure terms
// from them. With h_only_if_active (the drift, where p.active is this fire's) an active particle
// gets only h, the h iteration's first guess: the density loop and the ghost compute its rho and
// pressure anew (an exp and a pow saved).
template <class S> void predict(SolverState<S>& st, int b, double t, double h_limit, bool h_only_if_active = false) {
  constexpr int D = SolverState<S>::D;
  BlockSlot& s = st.slots[b];
  const double dt = t - s.predicted_to;
  s.predicted_to = t;
  if (dt == 0) return;
  const Range r = st.block_range(b);
  auto& p = st.p;
  for (std::uint32_t i = r.begin; i < r.end; ++i) {
    const double rate = physics::density_log_rate(p.div_v[i], st.scheme.grad_h_factor(i));
    p.h[i] = std::min(physics::predict_h<D>(p.h[i], rate, dt), h_limit);
    if (h_only_if_active && p.active[i]) continue;
    p.rho[i] = physics::predict_rho(p.rho[i], rate, dt);
    st.scheme.predict_pressure(i);
  }
}

template <class S> void drift(SolverState<S>& st, int b) {
  using K = typename SolverState<S>::K;
  constexpr int D = K::dim;
  const StepContext& ctx = st.ctx;
  const Range r = st.block_range(b);
  auto& p = st.p;
  double v2_max = 0;
  for (std::uint32_t i = r.begin; i < r.end; ++i) {
    double v2 = 0;
    for (int d = 0; d < D; ++d) {
      p.x[d][i] = physics::drift(p.x[d][i], p.v[d][i], ctx.dt);
      v2 += p.v[d][i] * p.v[d][i];
    }
    v2_max = std::max(v2_max, v2);
  }
  st.slots[b].drift_since_sort += std::sqrt(v2_max) * ctx.dt;
  if (!ctx.block_needed[b]) return;  // no active particle near: predictions wait (predict() catches up)

  const ParticleStep step(ctx, st.clock, p);
  std::uint32_t active = 0;
  for (std::uint32_t i = r.begin; i < r.end; ++i) {
    const bool on = step.is_active(i);
    p.active[i] = on;
    active += on;
    // v~ and the thermal variable at the end of this step: from the step's middle, where the
    // last kick left them.
    const double to_end = ctx.t_end - (step.t_begin(i) + 0.5 * step.length(i));
    for (int d = 0; d < D; ++d) p.v_pred[d][i] = p.v[d][i] + p.a[d][i] * to_end;
    st.scheme.predict(i, to_end);
  }
  // h, rho and pressure of the inactive particles at the end of the step; h alone of the active ones.
  predict(st, b, ctx.t_end, ctx.h_cell_limit, true);
  const DensityInteraction<K, true, true, true> sums(p);
  for (std::uint32_t i = r.begin; i < r.end; ++i)
    if (p.active[i]) sums.clear(i);
  st.slots[b].active = active;
  for (int c = st.grid->block_first_cell(b); c < st.grid->block_first_cell(b + 1); ++c)
    bound_cell_tree<K>(p, *st.grid, c, st.bounds, true);
}

// Ends the force sums and closes the steps that end now: half a kick over the step just taken.
template <class S> void kick2(SolverState<S>& st, int b) {
  constexpr int D = SolverState<S>::D;
  const StepContext& ctx = st.ctx;
  if (!ctx.block_active[b]) return;
  const ParticleStep step(ctx, st.clock, st.p);
  const Range r = st.block_range(b);
  const physics::ExternalPotential& potential = st.prm.potential;
  auto& p = st.p;
  for (std::uint32_t i = r.begin; i < r.end; ++i) {
    if (!p.active[i]) continue;
    st.scheme.end_force(i);
    if (potential.type != physics::ExternalPotential::Type::none) {
      const double x[3] = {p.x[0][i], p.x[1][i], p.x[2][i]};
      const auto g = physics::external_acceleration<D>(potential, x);
      for (int d = 0; d < D; ++d) p.a[d][i] += g[d];
    }
    if (ctx.dt > 0) kick_particle(st, i, step.length(i));
  }
}

// What is not finite or not physical about particle i (its core fields, then the scheme's), or nullptr.
template <class S> const char* bad_value(const SolverState<S>& st, std::uint32_t i) {
  constexpr int D = SolverState<S>::D;
  const auto& p = st.p;
  double v2 = 0, a2 = 0;
  for (int d = 0; d < D; ++d) {
    v2 += p.v[d][i] * p.v[d][i];
    a2 += p.a[d][i] * p.a[d][i];
  }
  if (!std::isfinite(a2)) return "acceleration";
  if (!std::isfinite(v2)) return "velocity";
  if (!(p.rho[i] > 0)) return "density";
  if (const char* what = st.scheme.bad_value(i)) return what;
  if (!(p.h[i] > 0) || !std::isfinite(p.h[i])) return "smoothing length";
  if (!st.prm.periodic)
    for (int d = 0; d < D; ++d)
      if (!(p.x[d][i] >= 0 && p.x[d][i] < st.prm.box[d])) return "position (outside the box)";
  return nullptr;
}

// The block's largest h, |v| and |a| grow to cover particles r: they bound its kernel support
// and how far its particles move in a step, which decide at the step's start whether to re-sort.
template <class S> void raise_motion_bounds(const SolverState<S>& st, BlockSlot& s, Range r) {
  constexpr int D = SolverState<S>::D;
  const auto& p = st.p;
  for (std::uint32_t i = r.begin; i < r.end; ++i) {
    double v2 = 0, a2 = 0;
    for (int d = 0; d < D; ++d) {
      v2 += p.v[d][i] * p.v[d][i];
      a2 += p.a[d][i] * p.a[d][i];
    }
    s.h_max = std::max(s.h_max, p.h[i]);
    s.v_max = std::max(s.v_max, std::sqrt(v2));
    s.a_max = std::max(s.a_max, std::sqrt(a2));
  }
}

// A sleeping particle an active neighbour woke (Saitoh & Makino 2009; Durier & Dalla Vecchia
// 2012): its step, begun at tick `begin`, now ends at the first end after now of a step of the bin
// asked for (loops/limiter.hpp). It stays one leapfrog step, from `begin` to that end: the opening
// kick becomes half the shorter step, and the force at its end closes it with the other half.
// (SWIFT instead closes the step now with the old acceleration and opens a new one. Here that
// made the energy error grow with the number of wake-ups: on Sedov 3D 32^3 with 2 bins and the
// Courant clause at half the step, 1.2e-2 against 6.9e-4 this way.)
template <class S> void wake_up(SolverState<S>& st, std::uint32_t i) {
  auto& p = st.p;
  const int new_bin = p.wake[i] - 1;
  p.wake[i] = 0;
  if (new_bin >= p.bin[i]) return;
  const std::int64_t now = st.ctx.ti_end, begin = p.ti_begin[i], len = physics::bin_length(new_bin);
  const std::int64_t old_end = step_end(p, i), new_end = begin + ((now - begin) / len + 1) * len;
  p.bin[i] = static_cast<std::int8_t>(new_bin);  // what its neighbours' limiter compares with
  p.ti_end_woken[i] = std::min(old_end, new_end);
  if (new_end < old_end) kick_particle(st, i, static_cast<double>(new_end - old_end) * st.clock.tick);
}

// New time steps for the particles just updated, the woken ones' shortened steps; the block's
// summary for the next step.
template <class S> void timestep(SolverState<S>& st, int b) {
  constexpr int D = SolverState<S>::D;
  const StepContext& ctx = st.ctx;
  BlockSlot& s = st.slots[b];
  if (!ctx.block_needed[b]) return;  // nothing here changed
  const Range r = st.block_range(b);
  auto& p = st.p;
  if (ctx.block_active[b]) {
    s.h_max = s.v_max = s.a_max = 0;
    s.bad = s.slow = -1;
    const std::int64_t origin = ctx.sync ? 0 : ctx.ti_end;
    const BinLimits limits = st.bin_limits();
    for (std::uint32_t i = r.begin; i < r.end; ++i) {
      if (!p.active[i]) continue;
      double dt = st.scheme.timestep(i);
      if (st.prm.potential.type == physics::ExternalPotential::Type::point_mass) {
        const double x[3] = {p.x[0][i], p.x[1][i], p.x[2][i]};
        dt = std::min(dt, physics::external_timestep<D>(st.prm.potential, x));
      }
      const int bin = choose_bin(ctx, st.clock, limits, p.min_ngb_bin[i], dt, origin);
      if ((dt < st.prm.dt_min || bin < 0) && s.slow < 0) {
        s.slow = i;
        s.slow_dt = dt;
      }
      p.bin[i] = static_cast<std::int8_t>(std::max(bin, 0));
      p.ti_begin[i] = origin;
      p.ti_end_woken[i] = 0;
      p.wake[i] = 0;
      if (s.bad < 0 && bad_value(st, i)) s.bad = i;
    }
  }
  if (!ctx.sync)
    for (std::uint32_t i = r.begin; i < r.end; ++i)
      if (p.wake[i] && !p.active[i]) wake_up(st, i);
  summarise_bins(s, p, r.begin, r.end);
  raise_motion_bounds(st, s, r);
}

}  // namespace sphtask::tasks
