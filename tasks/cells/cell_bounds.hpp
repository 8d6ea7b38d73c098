#pragma once
// Where the particles of a tree node really are and how far their kernels reach: the pair loops
// skip node pairs, and particles, that are out of each other's reach.
#include <algorithm>
#include <array>
#include <limits>

#include "tasks/cells/cell_grid.hpp"
#include "tasks/particles/particles.hpp"
#include "tasks/physics/kernel.hpp"

namespace sphtask::tasks {

template <int D> struct Bounds {
  std::array<double, D> lo, hi;  // bounding box of the positions (lo > hi when empty)
  double support = 0;            // largest kernel support gamma_K h
  int active = 0;                // particles active in this fire (individual time steps)
};

// Bounding box of particles [begin, end); support from their h.
template <class K> Bounds<K::dim> bounds_of(const CoreFields& p, std::uint32_t begin, std::uint32_t end) {
  constexpr int D = K::dim;
  Bounds<D> b;
  b.lo.fill(std::numeric_limits<double>::infinity());
  b.hi.fill(-std::numeric_limits<double>::infinity());
  double h_max = 0;
  for (std::uint32_t i = begin; i < end; ++i) {
    for (int d = 0; d < D; ++d) {
      b.lo[d] = std::min(b.lo[d], p.x[d][i]);
      b.hi[d] = std::max(b.hi[d], p.x[d][i]);
    }
    h_max = std::max(h_max, p.h[i]);
  }
  b.support = physics::kernel_gamma<K> * h_max;
  return b;
}

template <class K> double support_of(const CoreFields& p, std::uint32_t begin, std::uint32_t end) {
  double h_max = 0;
  for (std::uint32_t i = begin; i < end; ++i) h_max = std::max(h_max, p.h[i]);
  return physics::kernel_gamma<K> * h_max;
}

// The bounds of cell c's tree nodes: leaves from their particles, parents from their children
// (a reverse pass meets children first). Active: also count the particles flagged active.
template <class K>
void bound_cell_tree(const CoreFields& p, const CellGrid<K::dim>& grid, int c, std::vector<Bounds<K::dim>>& bounds,
                     bool active) {
  constexpr int D = K::dim;
  for (std::uint32_t k = grid.root(c + 1); k-- > grid.root(c);) {
    const TreeNode& t = grid.node(k);
    Bounds<D>& b = bounds[k];
    if (t.leaf()) {
      b = bounds_of<K>(p, t.begin, t.end);
      if (active)
        for (std::uint32_t i = t.begin; i < t.end; ++i) b.active += p.active[i];
      continue;
    }
    b = bounds[t.first_child];
    for (std::uint32_t ch = t.first_child + 1; ch < t.first_child + t.children; ++ch) {
      const Bounds<D>& o = bounds[ch];
      for (int d = 0; d < D; ++d) {
        b.lo[d] = std::min(b.lo[d], o.lo[d]);
        b.hi[d] = std::max(b.hi[d], o.hi[d]);
      }
      b.support = std::max(b.support, o.support);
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
    double support = 0;
    if (t.leaf()) support = support_of<K>(p, t.begin, t.end);
    for (std::uint32_t ch = t.first_child; ch < t.first_child + t.children; ++ch)
      support = std::max(support, bounds[ch].support);
    bounds[k].support = support;
  }
}

// Squared distance from point x to box b (called per particle and sub-cell pair: kept branch-free).
template <int D> [[gnu::always_inline]] inline double gap2(const std::array<double, D>& x, const Bounds<D>& b) {
  double g = 0;
  for (int d = 0; d < D; ++d) {
    const double below = b.lo[d] - x[d], above = x[d] - b.hi[d];
    const double out = std::max(std::max(below, above), 0.0);
    g += out * out;
  }
  return g;
}

// Squared distance between box a and box b moved by shift.
template <int D>
[[gnu::always_inline]] inline double gap2(const Bounds<D>& a, const Bounds<D>& b, const std::array<double, D>& shift) {
  double g = 0;
  for (int d = 0; d < D; ++d) {
    const double out = std::max(std::max(b.lo[d] + shift[d] - a.hi[d], a.lo[d] - b.hi[d] - shift[d]), 0.0);
    g += out * out;
  }
  return g;
}

}  // namespace sphtask::tasks
