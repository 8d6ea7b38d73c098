#pragma once
// The time-step limiter's share of a force interaction, for every scheme: each active particle
// learns its smallest neighbour bin, and sleeping neighbours whose bin is too far above an active
// particle's (or above what the pair's signal velocity allows them) are flagged to wake up
// (Saitoh & Makino 2009, sec. 3).
#include <algorithm>
#include <cstdint>

#include "tasks/particles/particles.hpp"
#include "tasks/physics/integer_time.hpp"

namespace sphtask::tasks {

struct LimiterParams {
  int max_bin_difference = -1;  // wake neighbours more bins above; < 0: off
  // The Courant step a sleeping neighbour j would take from this pair's signal velocity,
  // dt_j = courant h_j / v_sig_ij, in bins of `tick`.
  double courant = 0, tick = 1;
};

struct LimiterView {
  const double* h;
  const std::int8_t* bin;
  std::int8_t* min_ngb_bin;
  std::uint8_t* wake;

  explicit LimiterView(CoreFields& p) : h(p.h.data()), bin(p.bin.data()), min_ngb_bin(p.min_ngb_bin.data()), wake(p.wake.data()) {}

  // Particle i's side, carried through its row of the pair loop.
  struct Acc {
    int ngb_bin, bin;
  };
  Acc begin(std::uint32_t i) const { return {min_ngb_bin[i], bin[i]}; }
  void end(std::uint32_t i, const Acc& a) const { min_ngb_bin[i] = static_cast<std::int8_t>(a.ngb_bin); }

  template <bool Symmetric>
  [[gnu::always_inline]] void pair(Acc& a, std::uint32_t i, std::uint32_t j, bool active_i, bool active_j, double v_sig,
            const LimiterParams& lp) const {
    const int bin_j = bin[j];
    if (active_i) a.ngb_bin = std::min(a.ngb_bin, bin_j);
    if (Symmetric && active_j) min_ngb_bin[j] = static_cast<std::int8_t>(std::min<int>(min_ngb_bin[j], a.bin));
    if (lp.max_bin_difference >= 0) {
      // Wake a sleeping neighbour whose bin is too far above the active particle's, or above
      // what the pair's signal velocity allows it (a shock arriving from an active region).
      auto too_slow = [&](int bin_sleeper, int bin_awake, double h_sleeper) {
        const int courant_bin = physics::bin_for(lp.courant * h_sleeper / v_sig, lp.tick);
        return bin_sleeper > bin_awake + lp.max_bin_difference || bin_sleeper > courant_bin;
      };
      if (active_i && !active_j && too_slow(bin_j, a.bin, h[j])) wake[j] = 1;
      if (Symmetric && active_j && !active_i && too_slow(a.bin, bin_j, h[i])) wake[i] = 1;
    }
  }
};

}  // namespace sphtask::tasks
