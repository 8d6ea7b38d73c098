#pragma once
// The time bins of individual time steps (as in SWIFT and Gadget) on the integer time line of
// physics/integer_time.hpp: where the next step ends, which blocks and particles it updates, how
// long each particle's step is, and which bin it takes next. One shared bin is the special case
// of --global-dt. Kicks are of half a particle's own step, so every particle runs the same KDK
// leapfrog as with a global step.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "tasks/particles/particles.hpp"
#include "tasks/physics/integer_time.hpp"
#include "tasks/solver/step_context.hpp"

namespace sphtask::tasks {

// The time line's state: time = t0 + ticks * tick, restarting at zero at every synchronisation.
struct TimeBins {
  double t0 = 0, tick = 1, time = 0;
  std::int64_t ti_cur = 0;   // now, in ticks
  std::int64_t ti_next = 0;  // where the next step ends (written by the collect node)
  int global_bin = 0;        // the shared bin without individual time steps

  // The next step ends when the first particle's step does, or at t_limit if that comes first:
  // then every step is cut to end there and all particles synchronise.
  void plan(StepContext& ctx, double t_limit) const {
    const double t_natural = t0 + static_cast<double>(ti_next) * tick;
    const bool sync = t_limit <= t_natural + 1e-14 * std::fabs(t_natural);
    plan_to(ctx, sync ? t_limit : t_natural, sync);
  }
  // A step ending at t_end (sync: every particle's step ends there).
  void plan_to(StepContext& ctx, double t_end, bool sync) const {
    ctx.sync = sync;
    ctx.t_end = t_end;
    ctx.dt = t_end - time;
    ctx.ti_cur = ti_cur;
    ctx.ti_end = sync ? std::numeric_limits<std::int64_t>::max() : ti_next;
    ctx.ti_sync = (t_end - t0) / tick;
    ctx.global_bin = global_bin;
  }

  // After a fire: the time line moves on; at a synchronisation it restarts from zero there.
  void advance(const StepContext& ctx) {
    time = ctx.t_end;
    if (ctx.sync) {
      t0 = ctx.t_end;
      ti_cur = 0;
    } else {
      ti_cur = ctx.ti_end;
    }
  }

  // The collect node: the end of the next step is the earliest end of any particle's step; with
  // one shared step every particle takes the smallest bin, aligned where it starts.
  void collect(const StepContext& ctx, std::span<const BlockSlot> slots) {
    std::int64_t next = std::numeric_limits<std::int64_t>::max();
    int min_bin = physics::max_bin;
    for (const BlockSlot& s : slots) {
      next = std::min(next, s.next_end);
      min_bin = std::min(min_bin, s.min_bin);
    }
    const std::int64_t origin = ctx.sync ? 0 : ctx.ti_end;
    if (!ctx.bins) {
      global_bin = std::min(min_bin, physics::aligned_bin_limit(origin));
      next = origin + physics::bin_length(global_bin);
    }
    ti_next = next;
  }

  double next_end() const { return t0 + static_cast<double>(ti_next) * tick; }
};

// Which blocks the step updates (active), which open new steps (starting: those active in the
// previous step, or all after a sort) and which must be drifted, predicted and bounded because an
// active block is next to them (needed).
inline void plan_blocks(StepContext& ctx, std::span<const BlockSlot> slots, const std::vector<std::vector<int>>& neighbours,
                        std::vector<std::uint8_t>& active_before) {
  const std::size_t nb = slots.size();
  ctx.block_active.assign(nb, 0);
  ctx.block_needed.assign(nb, 0);
  for (std::size_t b = 0; b < nb; ++b)
    ctx.block_active[b] = ctx.sync || !ctx.bins || slots[b].next_end == ctx.ti_end;
  for (std::size_t b = 0; b < nb; ++b)
    if (ctx.block_active[b])
      for (int n : neighbours[b]) ctx.block_needed[n] = 1;
  ctx.block_starting.swap(active_before);
  if (ctx.block_starting.size() != nb) ctx.block_starting.assign(nb, 1);
}

// The tick at which particle i's current step ends: 2^bin after its start, unless a wake-up
// shortened it.
inline std::int64_t step_end(const CoreFields& p, std::uint32_t i) {
  return p.ti_end_woken[i] ? p.ti_end_woken[i] : p.ti_begin[i] + physics::bin_length(p.bin[i]);
}

// A particle's step in the fire of ctx.
class ParticleStep {
 public:
  ParticleStep(const StepContext& ctx, const TimeBins& clock, const CoreFields& p) : ctx_(ctx), clock_(clock), p_(p) {}

  double t_begin(std::uint32_t i) const { return clock_.t0 + static_cast<double>(p_.ti_begin[i]) * clock_.tick; }
  std::int64_t ti_end(std::uint32_t i) const { return step_end(p_, i); }
  double full_step(std::uint32_t i) const { return static_cast<double>(ti_end(i) - p_.ti_begin[i]) * clock_.tick; }
  // A step cut short to end with this one, synchronised at t_limit.
  bool is_cut(std::uint32_t i) const { return ctx_.sync && static_cast<double>(ti_end(i)) > ctx_.ti_sync + 0.5; }
  // The length of the particle's current step: as planned, or up to the end of this step if cut.
  double length(std::uint32_t i) const { return is_cut(i) ? ctx_.t_end - t_begin(i) : full_step(i); }
  bool is_active(std::uint32_t i) const { return ctx_.sync || ti_end(i) == ctx_.ti_end; }
  bool is_starting(std::uint32_t i) const { return p_.ti_begin[i] == ctx_.ti_cur; }

 private:
  const StepContext& ctx_;
  const TimeBins& clock_;
  const CoreFields& p_;
};

struct BinLimits {
  double dt_max;
  int max_bin_difference;  // the limiter; < 0: off
};

// The bin a particle takes for the step starting at tick `origin`: its time step's bin, no
// longer than dt_max, within max_bin_difference of its smallest neighbour bin, and aligned.
inline int choose_bin(const StepContext& ctx, const TimeBins& clock, const BinLimits& lim, int min_ngb_bin, double dt,
                      std::int64_t origin) {
  int b = physics::bin_for(std::min(dt, lim.dt_max), clock.tick);
  // (In the first pass the neighbours' bins are not set yet; the limiter corrects any mismatch.)
  if (ctx.bins && !ctx.first_pass && lim.max_bin_difference >= 0 && min_ngb_bin != std::numeric_limits<std::int8_t>::max())
    b = std::min(b, min_ngb_bin + lim.max_bin_difference);
  return std::min(b, physics::aligned_bin_limit(origin));
}

// The block's bins and the earliest end of its particles' steps, for the next plan.
inline void summarise_bins(BlockSlot& s, const CoreFields& p, std::uint32_t begin, std::uint32_t end) {
  s.next_end = std::numeric_limits<std::int64_t>::max();
  s.min_bin = physics::max_bin;
  s.max_bin = 0;
  for (std::uint32_t i = begin; i < end; ++i) {
    s.next_end = std::min(s.next_end, step_end(p, i));
    s.min_bin = std::min<int>(s.min_bin, p.bin[i]);
    s.max_bin = std::max<int>(s.max_bin, p.bin[i]);
  }
}

}  // namespace sphtask::tasks
