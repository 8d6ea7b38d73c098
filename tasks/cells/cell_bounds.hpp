#pragma once
// Where the particles of a tree node really are and how far their kernels reach: the pair loops
// skip node pairs, and particles, that are out of each other's reach.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "tasks/cells/cell_grid.hpp"
#include "tasks/particles/particles.hpp"
#include "tasks/physics/kernel.hpp"

namespace sphtask::tasks {

// Single precision, rounded outwards (boxes and supports only grow): bounds decide only what the
// loops may skip, and larger ones skip less, never a pair in reach, so the sums keep their bits.
// 60 bytes a node instead of 120.
template <int D> struct Bounds {
  std::array<float, D> lo, hi;  // bounding box of the positions (lo > hi when empty)
  float support = 0;            // largest kernel support gamma_K h
  int active = 0;               // particles active in this fire (individual time steps)
  // The same of the active particles alone (with time bins): an inactive particle meets only
  // active ones, so a node without active particles needs only this much of the other.
  std::array<float, D> active_lo, active_hi;
  float active_support = 0;
};

inline float rounded_down(double x) {
  const float f = static_cast<float>(x);
  return f > x ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}
inline float rounded_up(double x) {
  const float f = static_cast<float>(x);
  return f < x ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

template <int D, class T> void make_empty(std::array<T, D>& lo, std::array<T, D>& hi) {
  lo.fill(std::numeric_limits<T>::infinity());
  hi.fill(-std::numeric_limits<T>::infinity());
}

template <int D> void extend(std::array<float, D>& lo, std::array<float, D>& hi, const std::array<float, D>& olo,
                             const std::array<float, D>& ohi) {
  for (int d = 0; d < D; ++d) {
    lo[d] = std::min(lo[d], olo[d]);
    hi[d] = std::max(hi[d], ohi[d]);
  }
}

// The box and largest h of particles [begin, end) (active_only: of the flagged ones), in one pass,
// and how many there are.
template <int D> struct Extent {
  std::array<double, D> lo, hi;  // lo > hi when empty
  double h_max = 0;
  int count = 0;
  Extent() { make_empty<D>(lo, hi); }
};
template <int D> Extent<D> extent_of(const CoreFields& p, std::uint32_t begin, std::uint32_t end, bool active_only) {
  Extent<D> e;
  for (std::uint32_t i = begin; i < end; ++i) {
    if (active_only && !p.active[i]) continue;
    ++e.count;
    for (int d = 0; d < D; ++d) {
      e.lo[d] = std::min(e.lo[d], p.x[d][i]);
      e.hi[d] = std::max(e.hi[d], p.x[d][i]);
    }
    e.h_max = std::max(e.h_max, p.h[i]);
  }
  return e;
}

// An extent's box rounded out (an empty one stays empty) and its kernel support rounded up.
template <class K>
void round_out(const Extent<K::dim>& e, std::array<float, K::dim>& lo, std::array<float, K::dim>& hi, float& support) {
  for (int d = 0; d < K::dim; ++d) {
    lo[d] = rounded_down(e.lo[d]);
    hi[d] = rounded_up(e.hi[d]);
  }
  support = rounded_up(physics::kernel_gamma<K> * e.h_max);
}

// The largest kernel support of particles [begin, end) (active_only: of the flagged ones), rounded up.
template <class K> float support_of(const CoreFields& p, std::uint32_t begin, std::uint32_t end, bool active_only) {
  double h_max = 0;
  for (std::uint32_t i = begin; i < end; ++i)
    if (!active_only || p.active[i]) h_max = std::max(h_max, p.h[i]);
  return rounded_up(physics::kernel_gamma<K> * h_max);
}

// The bounds of cell c's tree nodes: leaves from their particles, parents from their children
// (a reverse pass meets children first). Active: also the count, box and support of the particles
// flagged active.
template <class K>
void bound_cell_tree(const CoreFields& p, const CellGrid<K::dim>& grid, int c, std::vector<Bounds<K::dim>>& bounds,
                     bool active) {
  constexpr int D = K::dim;
  for (std::uint32_t k = grid.root(c + 1); k-- > grid.root(c);) {
    const TreeNode& t = grid.node(k);
    Bounds<D>& b = bounds[k];
    if (t.leaf()) {
      round_out<K>(extent_of<D>(p, t.begin, t.end, false), b.lo, b.hi, b.support);
      const Extent<D> a = active ? extent_of<D>(p, t.begin, t.end, true) : Extent<D>{};  // none without bins
      round_out<K>(a, b.active_lo, b.active_hi, b.active_support);
      b.active = a.count;
      continue;
    }
    b = bounds[t.first_child];
    for (std::uint32_t ch = t.first_child + 1; ch < t.first_child + t.children; ++ch) {
      const Bounds<D>& o = bounds[ch];
      extend<D>(b.lo, b.hi, o.lo, o.hi);
      extend<D>(b.active_lo, b.active_hi, o.active_lo, o.active_hi);
      b.support = std::max(b.support, o.support);
      b.active_support = std::max(b.active_support, o.active_support);
      b.active += o.active;
    }
  }
}

// Only the supports of cell c's nodes, after the ghost changed h (neighbouring ghosts may be
// reading the boxes).
template <class K>
void support_cell_tree(const CoreFields& p, const CellGrid<K::dim>& grid, int c, std::vector<Bounds<K::dim>>& bounds) {
  for (std::uint32_t k = grid.root(c + 1); k-- > grid.root(c);) {
    const TreeNode& t = grid.node(k);
    float support = 0, active_support = 0;
    if (t.leaf()) {
      support = support_of<K>(p, t.begin, t.end, false);
      if (bounds[k].active > 0) active_support = support_of<K>(p, t.begin, t.end, true);
    }
    for (std::uint32_t ch = t.first_child; ch < t.first_child + t.children; ++ch) {
      support = std::max(support, bounds[ch].support);
      active_support = std::max(active_support, bounds[ch].active_support);
    }
    bounds[k].support = support;
    bounds[k].active_support = active_support;
  }
}

// Squared distance from point x to box b (called per particle and sub-cell pair: kept branch-free).
template <int D>
[[gnu::always_inline]] inline double gap2(const std::array<double, D>& x, const std::array<float, D>& lo,
                                          const std::array<float, D>& hi) {
  double g = 0;
  for (int d = 0; d < D; ++d) {
    const double out = std::max(std::max(double{lo[d]} - x[d], x[d] - double{hi[d]}), 0.0);
    g += out * out;
  }
  return g;
}

template <int D> [[gnu::always_inline]] inline double gap2(const std::array<double, D>& x, const Bounds<D>& b) {
  return gap2<D>(x, b.lo, b.hi);
}

// Squared distance between box a and box b moved by shift.
template <int D>
[[gnu::always_inline]] inline double gap2(const std::array<float, D>& alo, const std::array<float, D>& ahi,
                                          const std::array<float, D>& blo, const std::array<float, D>& bhi,
                                          const std::array<double, D>& shift) {
  double g = 0;
  for (int d = 0; d < D; ++d) {
    const double out =
        std::max(std::max(double{blo[d]} + shift[d] - double{ahi[d]}, double{alo[d]} - double{bhi[d]} - shift[d]), 0.0);
    g += out * out;
  }
  return g;
}

template <int D>
[[gnu::always_inline]] inline double gap2(const Bounds<D>& a, const Bounds<D>& b, const std::array<double, D>& shift) {
  return gap2<D>(a.lo, a.hi, b.lo, b.hi, shift);
}

}  // namespace sphtask::tasks
