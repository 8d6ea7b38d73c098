#pragma once
// The one place where neighbours on a D-dimensional grid of cells (or blocks) are found: the 3^D
// offsets {-1, 0, 1}^D in a fixed order, and the neighbour they lead to, wrapped into a periodic
// grid with the image it comes from. The order fixes the order of pairs in a task and of
// sub-cells in a gather, and so the order of every sum.
#include <array>

namespace sphtask::tasks {

template <int D> constexpr int neighbour_count() {
  int n = 1;
  for (int d = 0; d < D; ++d) n *= 3;
  return n;
}

// All 3^D offsets, lexicographic with the last dimension fastest: (-1,-1,-1), (-1,-1,0), ...
template <int D> constexpr std::array<std::array<int, D>, neighbour_count<D>()> neighbour_offsets() {
  std::array<std::array<int, D>, neighbour_count<D>()> out{};
  for (int k = 0; k < neighbour_count<D>(); ++k) {
    int r = k;
    for (int d = D - 1; d >= 0; --d) {
      out[k][d] = r % 3 - 1;
      r /= 3;
    }
  }
  return out;
}

template <int D> struct Neighbour {
  std::array<int, D> at;     // grid coordinates, wrapped into [0, n)
  std::array<int, D> image;  // -1, 0 or +1 per dimension: at + image n is the unwrapped neighbour
  bool wrapped = false;      // some image component is non-zero (outside a non-periodic grid)
};

// The neighbour of cell c at offset o on a grid of n cells per dimension.
template <int D>
constexpr Neighbour<D> neighbour_of(const std::array<int, D>& c, const std::array<int, D>& o,
                                    const std::array<int, D>& n) {
  Neighbour<D> nb{};
  for (int d = 0; d < D; ++d) {
    nb.at[d] = c[d] + o[d];
    if (nb.at[d] >= n[d]) {
      nb.at[d] -= n[d];
      nb.image[d] = 1;
      nb.wrapped = true;
    } else if (nb.at[d] < 0) {
      nb.at[d] += n[d];
      nb.image[d] = -1;
      nb.wrapped = true;
    }
  }
  return nb;
}

// The shift that moves the neighbour's particles next to c: image * size per dimension.
template <int D> std::array<double, D> image_shift(const Neighbour<D>& nb, const std::array<double, 3>& size) {
  std::array<double, D> shift{};
  for (int d = 0; d < D; ++d)
    if (nb.image[d] != 0) shift[d] = nb.image[d] > 0 ? size[d] : -size[d];
  return shift;
}

}  // namespace sphtask::tasks
