#include "tasks/cells/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tasks/cells/neighbour_offsets.hpp"

namespace sphtask::tasks {

namespace {

// Offsets o in {-1,0,1}^D whose first non-zero component is positive: one of each +-o pair, after
// the zero offset (the cell with itself).
template <int D> std::vector<std::array<int, D>> self_and_half_shell() {
  std::vector<std::array<int, D>> out;
  for (const auto& o : neighbour_offsets<D>())
    for (int d = 0; d < D; ++d) {
      if (o[d] == 0) continue;
      if (o[d] > 0) out.push_back(o);
      break;
    }
  out.insert(out.begin(), std::array<int, D>{});
  return out;
}

}  // namespace

template <int D>
CellGrid<D>::CellGrid(const GridRegion& region, double min_width, std::size_t n, int particles_per_block)
    : region_(region), requested_width_(min_width), particles_per_block_(particles_per_block), n_particles_(n) {
  // No more cells than max_cells(n): an h far too small (a poor first guess, a clump in a large
  // box) must not ask for billions; the cells are then wider than needed, which is only slower.
  auto count = [&](double w) {
    double c = 1;
    for (int d = 0; d < D; ++d) c *= std::max(1.0, std::floor(region.size[d] / w));
    return c;
  };
  const double limit = static_cast<double>(max_cells(n));
  double width = min_width;
  if (!(count(width) <= limit)) {
    double volume = 1;
    for (int d = 0; d < D; ++d) volume *= region.size[d];
    width = std::max(min_width, std::pow(volume / limit, 1.0 / D));
    while (count(width) > limit) width *= 1.01;
  }
  for (int d = 0; d < D; ++d) {
    const double cells = std::floor(region.size[d] / width);
    if (cells < 1 && region.periodic)
      throw std::invalid_argument("box size " + std::to_string(region.size[d]) + " in dimension " +
                                  std::to_string(d) + " is smaller than the kernel support plus drift margin " +
                                  std::to_string(width) + "; the box must hold at least one cell");
    n_[d] = static_cast<int>(std::max(cells, 1.0));
    width_[d] = std::max(region.size[d] / n_[d], width);
  }
  int cells = 1;
  for (int d = 0; d < D; ++d) cells *= n_[d];
  const double per_cell = std::max(1.0, static_cast<double>(n) / cells);
  const int edge = std::max(1, static_cast<int>(std::lround(std::pow(particles_per_block / per_cell, 1.0 / D))));
  for (int d = 0; d < D; ++d) {
    edge_[d] = std::min(edge, n_[d]);
    nb_[d] = (n_[d] + edge_[d] - 1) / edge_[d];
  }
  build_numbering();
  build_pair_tasks();
  sub_start_.assign(num_cells() * subcells + 1, 0);
}

template <int D> double CellGrid<D>::min_cell_width() const {
  return *std::min_element(width_.begin(), width_.end());
}

template <int D> void CellGrid<D>::build_numbering() {
  int cells = 1, blocks = 1;
  for (int d = 0; d < D; ++d) {
    cells *= n_[d];
    blocks *= nb_[d];
  }
  coord_.clear();
  coord_.reserve(cells);
  id_of_lex_.assign(cells, -1);
  block_first_cell_.clear();
  // Blocks in lexicographic order, cells inside each block in lexicographic order.
  std::array<int, D> b{};
  for (int bl = 0; bl < blocks; ++bl) {
    int r = bl;
    for (int d = D - 1; d >= 0; --d) {
      b[d] = r % nb_[d];
      r /= nb_[d];
    }
    block_first_cell_.push_back(static_cast<int>(coord_.size()));
    std::array<int, D> lo, hi;
    int local = 1;
    for (int d = 0; d < D; ++d) {
      lo[d] = b[d] * edge_[d];
      hi[d] = std::min(n_[d], lo[d] + edge_[d]);
      local *= hi[d] - lo[d];
    }
    for (int k = 0; k < local; ++k) {
      std::array<int, D> c;
      int q = k;
      for (int d = D - 1; d >= 0; --d) {
        const int extent = hi[d] - lo[d];
        c[d] = lo[d] + q % extent;
        q /= extent;
      }
      int lex = 0;
      for (int d = 0; d < D; ++d) lex = lex * n_[d] + c[d];
      id_of_lex_[lex] = static_cast<int>(coord_.size());
      coord_.push_back(c);
    }
  }
  block_first_cell_.push_back(static_cast<int>(coord_.size()));
}

template <int D> int CellGrid<D>::cell_id(const std::array<int, D>& c) const {
  int lex = 0;
  for (int d = 0; d < D; ++d) lex = lex * n_[d] + c[d];
  return id_of_lex_[lex];
}

template <int D> void CellGrid<D>::build_pair_tasks() {
  auto block_of = [&](const std::array<int, D>& c) {
    int b = 0;
    for (int d = 0; d < D; ++d) b = b * nb_[d] + c[d] / edge_[d];
    return b;
  };
  const int blocks = num_blocks();
  std::vector<PairTask<D>> by_owner(blocks);
  for (int b = 0; b < blocks; ++b) by_owner[b].owner = b;

  const std::vector<std::array<int, D>> offsets = self_and_half_shell<D>();
  for (int ci = 0; ci < num_cells(); ++ci) {
    const std::array<int, D>& a = coord_[ci];
    for (const auto& o : offsets) {
      const Neighbour<D> nb = neighbour_of<D>(a, o, n_);
      if (nb.wrapped && !region_.periodic) continue;
      std::array<int, D> corner;  // the lower corner of the two cells, wrapped
      for (int d = 0; d < D; ++d) {
        corner[d] = a[d] + std::min(o[d], 0);
        if (corner[d] < 0) corner[d] += n_[d];
      }
      const int cj = cell_id(nb.at);
      PairTask<D>& t = by_owner[block_of(corner)];
      t.pairs.push_back({static_cast<std::uint32_t>(ci), static_cast<std::uint32_t>(cj), image_shift<D>(nb, region_.size)});
      for (int blk : {block_of(a), block_of(nb.at)})
        if (std::find(t.touched.begin(), t.touched.end(), blk) == t.touched.end()) t.touched.push_back(blk);
    }
  }
  // Fixed global order: by colour (parity of the owner's block coordinates), then by owner.
  auto colour = [&](int b) {
    int col = 0;
    for (int d = D - 1; d >= 0; --d) {
      col |= ((b % nb_[d]) & 1) << d;
      b /= nb_[d];
    }
    return col;
  };
  tasks_.clear();
  for (int col = 0; col < (1 << D); ++col)
    for (int b = 0; b < blocks; ++b)
      if (colour(b) == col && !by_owner[b].pairs.empty()) {
        std::sort(by_owner[b].touched.begin(), by_owner[b].touched.end());
        tasks_.push_back(std::move(by_owner[b]));
      }
}

template <int D> int CellGrid<D>::subcell_of(const std::array<double, 3>& x) const {
  std::array<int, D> c;
  int sub = 0;
  for (int d = 0; d < D; ++d) {
    const double f = (x[d] - region_.lo[d]) / width_[d];  // in cell widths; clamped below
    c[d] = static_cast<int>(std::clamp(f, 0.0, n_[d] - 1.0));
    if (std::clamp(f - c[d], 0.0, 1.0) >= 0.5) sub |= 1 << d;
  }
  return cell_id(c) * subcells + sub;
}

template <int D> std::vector<std::uint32_t> CellGrid<D>::sort_order(Vector3& x) {
  const std::size_t n = x[0].size();
  const int keys = num_cells() * subcells;
  std::vector<std::uint32_t> key(n);
  std::vector<std::uint32_t> count(keys + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::array<double, 3> xi{x[0][i], x[1][i], x[2][i]};
    if (region_.periodic)
      for (int d = 0; d < D; ++d) {
        // Drifts do not wrap (a particle stays with its cell until the next sort); wrap here.
        const double L = region_.size[d];
        double& xd = x[d][i];
        xd -= L * std::floor(xd / L);
        if (xd >= L) xd = 0;  // x slightly below 0 can round up to exactly the box size
        xi[d] = xd;
      }
    key[i] = static_cast<std::uint32_t>(subcell_of(xi));
    ++count[key[i] + 1];
  }
  for (int k = 0; k < keys; ++k) count[k + 1] += count[k];
  sub_start_ = count;
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[count[key[i]]++] = static_cast<std::uint32_t>(i);
  return order;
}

template <int D> std::vector<std::pair<int, std::array<double, D>>> CellGrid<D>::stencil(int cell) const {
  std::vector<std::pair<int, std::array<double, D>>> out;
  for (const auto& o : neighbour_offsets<D>()) {
    const Neighbour<D> nb = neighbour_of<D>(coord_[cell], o, n_);
    if (!nb.wrapped || region_.periodic) out.emplace_back(cell_id(nb.at), image_shift<D>(nb, region_.size));
  }
  return out;
}

template <int D> void CellGrid<D>::restore_ranges(std::vector<std::uint32_t> ranges) {
  if (ranges.size() != sub_start_.size())
    throw std::invalid_argument("checkpoint: the cell ranges do not fit the cell grid");
  sub_start_ = std::move(ranges);
}

template <int D> std::vector<int> CellGrid<D>::block_neighbours(int b) const {
  std::array<int, D> c;
  for (int d = D - 1, r = b; d >= 0; --d) {
    c[d] = r % nb_[d];
    r /= nb_[d];
  }
  std::vector<int> out;
  for (const auto& o : neighbour_offsets<D>()) {
    const Neighbour<D> nb = neighbour_of<D>(c, o, nb_);
    if (nb.wrapped && !region_.periodic) continue;
    int id = 0;
    for (int d = 0; d < D; ++d) id = id * nb_[d] + nb.at[d];
    if (std::find(out.begin(), out.end(), id) == out.end()) out.push_back(id);
  }
  return out;
}

template class CellGrid<1>;
template class CellGrid<2>;
template class CellGrid<3>;

}  // namespace sphtask::tasks
