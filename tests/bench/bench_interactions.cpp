// Interaction kernels alone: density and force sums of one cell with itself and with its
// neighbour, for cells as the solver makes them (~48 neighbours in 3D, cubic spline, cells about
// 1.25 kernel supports wide: k^3 particles per cell of a jittered lattice, k = 3 by default).
// Prints per loop: candidate pairs (all i, j the loop visits), interacting pairs (r below either
// support), ns per candidate and millions of interactions per second. Figures, not a test.
// A gain here need not carry over to a run: there the tree's leaf pairs give shorter rows (Sedov
// 3D 64^3: 10.5 candidates a row, 2.4 of them within reach, against 13 and 9.4 in the self loop
// here), so what a row costs besides its pairs weighs more.
//   bench_interactions [particles per cell side k (3)] [seconds per measurement (0.3)]
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "tasks/loops/density_interaction.hpp"
#include "tasks/loops/pair_loop.hpp"
#include "tasks/schemes/gadget2/scheme.hpp"

using namespace sphtask::tasks;
using K = sphtask::physics::CubicSpline<3>;
using Particles = gadget2::Store;

namespace {

// Two cells side by side along x: particles [0, k^3) in the first, [k^3, 2 k^3) in the second.
Particles two_cells(int k) {
  const std::size_t per_cell = static_cast<std::size_t>(k) * k * k;
  Particles p;
  p.resize(2 * per_cell);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2), dv(-0.1, 0.1);
  const double dx = 1.0;  // unit spacing and density: m = 1, h = eta dx
  std::size_t i = 0;
  for (int cell = 0; cell < 2; ++cell)
    for (int a = 0; a < k; ++a)
      for (int b = 0; b < k; ++b)
        for (int c = 0; c < k; ++c, ++i) {
          const int idx[3] = {cell * k + a, b, c};
          for (int d = 0; d < 3; ++d) {
            p.x[d][i] = (idx[d] + 0.5 + jitter(rng)) * dx;
            p.v_pred[d][i] = dv(rng);
          }
          p.m[i] = 1;
          p.h[i] = 1.2348 * dx * (1 + 0.05 * jitter(rng));
          p.rho[i] = 1, p.pterm[i] = 1, p.c[i] = 1, p.visc[i] = 0.5;
          p.active[i] = 1;
        }
  return p;
}

// Pairs the loop visits and pairs it evaluates (within either support) for cells ci, cj.
std::array<double, 2> count_pairs(const Particles& p, Range ci, Range cj, bool same) {
  const double g = sphtask::physics::kernel_gamma<K>;
  double candidates = 0, interacting = 0;
  for (std::uint32_t i = ci.begin; i < ci.end; ++i)
    for (std::uint32_t j = same ? i + 1 : cj.begin; j < cj.end; ++j) {
      double r2 = 0;
      for (int d = 0; d < 3; ++d) r2 += (p.x[d][i] - p.x[d][j]) * (p.x[d][i] - p.x[d][j]);
      const double H = g * std::max(p.h[i], p.h[j]);
      ++candidates;
      if (r2 < H * H) ++interacting;
    }
  return {candidates, interacting};
}

template <class Loop> double seconds_per_call(Loop&& loop, double budget) {
  using clock = std::chrono::steady_clock;
  long calls = 0;
  const auto t0 = clock::now();
  double elapsed = 0;
  do {
    for (int r = 0; r < 100; ++r) loop();
    calls += 100;
    elapsed = std::chrono::duration<double>(clock::now() - t0).count();
  } while (elapsed < budget);
  return elapsed / static_cast<double>(calls);
}

void report(const char* name, double seconds, std::array<double, 2> pairs) {
  std::printf("%-14s %9.0f %11.0f %12.2f %13.1f %12.3f\n", name, pairs[0], pairs[1], seconds / pairs[0] * 1e9,
              pairs[1] / seconds / 1e6, seconds * 1e6);
}

}  // namespace

int main(int argc, char** argv) {
  const int k = argc > 1 ? std::atoi(argv[1]) : 3;
  const double budget = argc > 2 ? std::atof(argv[2]) : 0.3;
  Particles p = two_cells(k);
  const auto n = static_cast<std::uint32_t>(k * k * k);
  const Range c0{0, n}, c1{n, 2 * n};
  const std::array<double, 3> no_shift{};
  // The instantiations the solver runs: with time bins (every particle active here), which also
  // serve a shared step, and with the limiter's bookkeeping in the force loop.
  const DensityInteraction<K, true, true, true> density(p);
  const gadget2::Force<K, true, false, true> force(p, p.Adot, LimiterParams{},
                                                      gadget2::ForceTerms<K, false>(p, sphtask::physics::ViscosityParams{}, 0));

  std::printf("cubic spline 3D, %u particles per cell (k = %d), eta 1.2348, cell width %.2f kernel supports\n", n, k,
              k / (sphtask::physics::kernel_gamma<K> * 1.2348));
  std::printf("%-14s %9s %11s %12s %13s %12s\n", "loop", "candidates", "interacting", "ns/candidate",
              "M inter./s", "us/call");
  const auto self = count_pairs(p, c0, c0, true), pair = count_pairs(p, c0, c1, false);
  report("density self", seconds_per_call([&] { pair_loop(density, c0, c0, no_shift, true); }, budget), self);
  report("density pair", seconds_per_call([&] { pair_loop(density, c0, c1, no_shift, false); }, budget), pair);
  report("force self", seconds_per_call([&] { pair_loop(force, c0, c0, no_shift, true); }, budget), self);
  report("force pair", seconds_per_call([&] { pair_loop(force, c0, c1, no_shift, false); }, budget), pair);
  // Keep the sums observable so the loops cannot be optimised away.
  double checksum = 0;
  for (std::size_t i = 0; i < p.size(); ++i) checksum += p.rho[i] + p.a[0][i];
  std::printf("checksum %.6g\n", checksum);
}
