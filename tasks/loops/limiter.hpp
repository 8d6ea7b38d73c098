#pragma once
// The time-step limiter's share of a force interaction, for every scheme: each active particle
// learns its smallest neighbour bin, and sleeping neighbours whose step is too long for an active
// neighbour are flagged to wake up, remembering the smallest bin asked of them (Saitoh & Makino
// 2009; Durier & Dalla Vecchia 2012; SWIFT's limiter). The solver's timestep node then shortens
// their steps (solver/integrator_nodes.hpp, wake_up).
#include <algorithm>
#include <cstdint>

#include "tasks/particles/particles.hpp"
#include "tasks/physics/integer_time.hpp"

namespace sphtask::tasks {

struct LimiterParams {
  int max_bin_difference = -1;  // wake neighbours more bins above; < 0: off
  double courant = 0;           // gamma_K C_CFL: a sleeper's step may not exceed courant h / v_sig
  double tick = 1;
};

// The wake flag: 0, or one more than the smallest bin asked of the particle by an active neighbour.
inline std::int8_t woken_to(std::int8_t flag, int bin) {
  const int asked = bin + 1;
  return static_cast<std::int8_t>(flag == 0 ? asked : std::min<int>(flag, asked));
}

struct LimiterView {
  const std::int8_t* bin;
  const double* h;
  std::int8_t* min_ngb_bin;
  std::int8_t* wake;

  explicit LimiterView(CoreFields& p)
      : bin(p.bin.data()), h(p.h.data()), min_ngb_bin(p.min_ngb_bin.data()), wake(p.wake.data()) {}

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
      if (active_i && !active_j) wake_if_due(j, bin_j, a.bin, v_sig, lp);
      if (Symmetric && active_j && !active_i) wake_if_due(i, a.bin, bin_j, v_sig, lp);
    }
  }

  // A sleeper's step may be at most max_bin_difference bins above an active neighbour's, and no
  // longer than half the Courant step of the pair's signal velocity (a shock arriving from the
  // active side, which the sleeper's own criterion has not seen yet): half, since a woken step
  // ends up to one new step after the one in which the flag is raised. On Sedov 3D 64^3 with 2
  // bins the whole Courant step gave an energy error of 1.71e-3, half of it 3.7e-4 (one shared
  // step: 3.6e-4).
  [[gnu::always_inline]] void wake_if_due(std::uint32_t s, int bin_s, int bin_awake, double v_sig,
                                          const LimiterParams& lp) const {
    int wanted = bin_awake + lp.max_bin_difference;
    const double allowed = lp.courant * h[s];
    if (v_sig * static_cast<double>(physics::bin_length(bin_s)) * lp.tick > allowed)
      wanted = std::min(wanted, std::max(physics::bin_for(allowed / v_sig, lp.tick), 0));
    if (bin_s > wanted) wake[s] = woken_to(wake[s], wanted);
  }
};

}  // namespace sphtask::tasks
