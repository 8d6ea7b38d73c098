#pragma once
// The integer time line of individual time steps (as in SWIFT and Gadget): time = t0 + ti * tick,
// and a particle in bin b takes steps of 2^b ticks that start at multiples of 2^b, so every step
// of a smaller bin nests inside one of a larger bin and particles synchronise at bin boundaries.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace sphtask::physics {

inline constexpr int max_bin = 62;  // 2^62 ticks still fit a signed 64-bit tick count

inline constexpr std::int64_t bin_length(int bin) { return std::int64_t{1} << bin; }

// The largest bin whose step is not longer than dt; -1 if dt is shorter than one tick.
inline int bin_for(double dt, double tick) {
  if (!(dt >= tick)) return -1;
  return std::min(std::ilogb(dt / tick), max_bin);
}

// The largest bin of a step starting at tick ti: ti must be a multiple of the step's length.
inline int aligned_bin_limit(std::int64_t ti) {
  return ti == 0 ? max_bin : std::min(std::countr_zero(static_cast<std::uint64_t>(ti)), max_bin);
}

// A tick well below any step the run will take: 2^32 times shorter than the power of two below an
// estimate of the first Courant step (steps from 2^-32 to 2^30 times that estimate fit the line).
inline double tick_for(double dt_estimate) { return std::ldexp(1.0, std::ilogb(dt_estimate) - 32); }

}  // namespace sphtask::physics
