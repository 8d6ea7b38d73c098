#pragma once
// Kick-drift-kick leapfrog with predicted velocity and entropy for the force (S05 sec. 4):
//   kick1:  v^{n+1/2} = v^n + a^n dt/2,          A^{n+1/2} = A^n + Adot^n dt/2
//   drift:  x^{n+1}   = x^n + v^{n+1/2} dt
//           v~        = v^{n+1/2} + a^n dt/2,     A~ = A^{n+1/2} + Adot^n dt/2
//   force:  a^{n+1}, Adot^{n+1} from (x^{n+1}, v~, rho^{n+1}, A~)
//   kick2:  v^{n+1}   = v^{n+1/2} + a^{n+1} dt/2,  A^{n+1} = A^{n+1/2} + Adot^{n+1} dt/2
// kick2 of one step and kick1 of the next together make v^{n+3/2} = v^{n+1/2} + a^{n+1} dt.
#include <cmath>

namespace sphtask::physics {

// One half kick of a value q with rate q_dot over a full step dt.
inline double half_kick(double q, double q_dot, double dt) { return q + q_dot * (0.5 * dt); }

inline double drift(double x, double v, double dt) { return x + v * dt; }

// The smoothing length predicted to the end of the drift from dh/dt = h div v / D, a better start
// for the iteration than the old h (SWIFT's hydro_predict_extra).
template <int D> inline double predict_h(double h, double div_v, double dt) {
  return h * std::exp(div_v * dt / D);
}

}  // namespace sphtask::physics
