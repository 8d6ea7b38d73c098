#include "tasks/cells/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tasks/cells/neighbour_offsets.hpp"
#include "tasks/graph/parallel_loop.hpp"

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
  cell_start_.assign(num_cells() + 1, 0);
  root_.resize(num_cells() + 1);
  nodes_.clear();
  for (int c = 0; c <= num_cells(); ++c) {  // empty cells until the first sort
    root_[c] = static_cast<std::uint32_t>(nodes_.size());
    if (c < num_cells()) nodes_.push_back({0, 0, 0, 0});
  }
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

namespace {

// Bit k of q (k < 60 / D) moved to bit D k, the bits between left 0 ("magic numbers" spreading;
// the re-sort computes one path per particle, and the loop over 60 bits was most of its time).
template <int D> std::uint64_t spread_bits(std::uint64_t x) {
  if constexpr (D == 1) {
    return x;
  } else if constexpr (D == 2) {
    x &= 0xffffffffULL;
    x = (x | x << 16) & 0x0000ffff0000ffffULL;
    x = (x | x << 8) & 0x00ff00ff00ff00ffULL;
    x = (x | x << 4) & 0x0f0f0f0f0f0f0f0fULL;
    x = (x | x << 2) & 0x3333333333333333ULL;
    return (x | x << 1) & 0x5555555555555555ULL;
  } else {
    x &= 0x1fffffULL;
    x = (x | x << 32) & 0x1f00000000ffffULL;
    x = (x | x << 16) & 0x1f0000ff0000ffULL;
    x = (x | x << 8) & 0x100f00f00f00f00fULL;
    x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
    return (x | x << 2) & 0x1249249249249249ULL;
  }
}

}  // namespace

template <int D> std::pair<int, std::uint64_t> CellGrid<D>::locate(const std::array<double, 3>& x) const {
  constexpr int L = max_tree_depth<D>;
  constexpr double two_to_L = static_cast<double>(std::uint64_t{1} << L);  // a power of 2: the product is exact
  std::array<int, D> c;
  std::array<std::uint64_t, D> q;
  for (int d = 0; d < D; ++d) {
    const double f = (x[d] - region_.lo[d]) / width_[d];  // in cell widths; clamped below
    c[d] = static_cast<int>(std::clamp(f, 0.0, n_[d] - 1.0));
    // the position inside the cell on a 2^L grid (scaling by 2^L is exact, so the first digit
    // is the half-width sub-cell: f - c >= 0.5)
    const double g = std::clamp(f - c[d], 0.0, 1.0) * two_to_L;
    q[d] = std::min(static_cast<std::uint64_t>(g), (std::uint64_t{1} << L) - 1);
  }
  // Interleaved: bit `level` of q[d] goes to bit level * D + d (the coarsest level on top).
  std::uint64_t path = 0;
  for (int d = 0; d < D; ++d) path |= spread_bits<D>(q[d]) << d;
  return {cell_id(c), path};
}

template <int D> std::pair<int, std::uint64_t> CellGrid<D>::wrap_and_locate(Vector3& x, std::size_t i) const {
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
  return locate(xi);
}

template <int D> int CellGrid<D>::block_of_cell(int c) const {
  return static_cast<int>(std::upper_bound(block_first_cell_.begin(), block_first_cell_.end(), c) -
                          block_first_cell_.begin()) - 1;
}

template <int D> std::vector<std::uint32_t> CellGrid<D>::keep_cells(const std::vector<std::uint8_t>& keep) {
  std::vector<std::uint32_t> kept, start(cell_start_.size());
  for (int c = 0; c < num_cells(); ++c) {
    const std::uint32_t first = cell_start_[c], at = static_cast<std::uint32_t>(kept.size());
    start[c] = at;
    for (std::uint32_t k = root_[c]; k < root_[c + 1]; ++k) {
      TreeNode& t = nodes_[k];
      t.begin = keep[c] ? t.begin - first + at : at;
      t.end = keep[c] ? t.end - first + at : at;
    }
    if (keep[c])
      for (std::uint32_t i = first; i < cell_start_[c + 1]; ++i) kept.push_back(i);
  }
  start.back() = static_cast<std::uint32_t>(kept.size());
  cell_start_.swap(start);
  return kept;
}

template <int D> std::vector<std::uint32_t> CellGrid<D>::sort_order(Vector3& x) {
  const std::size_t n = x[0].size();
  const int cells = num_cells();
  std::vector<std::uint32_t> cell(n);
  std::vector<std::uint64_t> path(n);
  cell_start_.assign(cells + 1, 0);
  // Each particle on its own (in parallel: the same result for any thread count), then the counts.
  parallel_loop(n, 4096, [&](std::size_t i) {
    const auto [c, p] = wrap_and_locate(x, i);
    cell[i] = static_cast<std::uint32_t>(c);
    path[i] = p;
  });
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell[i] + 1];
  for (int c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  // Stable counting sort by cell, then each cell's tree sorts its particles further.
  std::vector<std::uint32_t> order(n), next(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order[next[cell[i]]++] = static_cast<std::uint32_t>(i);
  cell = {};  // before more is allocated: the sort's temporaries are a re-sort's peak of memory
  std::vector<std::uint64_t> sorted_path(n);
  for (std::size_t k = 0; k < n; ++k) sorted_path[k] = path[order[k]];
  path = {};
  nodes_.clear();
  std::vector<std::uint64_t> path_tmp;
  std::vector<std::uint32_t> order_tmp;
  for (int c = 0; c < cells; ++c) {
    root_[c] = static_cast<std::uint32_t>(nodes_.size());
    build_cell_tree<D>(cell_start_[c], cell_start_[c + 1], sorted_path.data(), order.data(), nodes_, path_tmp, order_tmp);
  }
  root_[cells] = static_cast<std::uint32_t>(nodes_.size());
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

// Saved as: cell_start (cells + 1), root (cells + 1), then begin, end, first_child, children of
// every node.
template <int D> std::vector<std::uint32_t> CellGrid<D>::ranges() const {
  std::vector<std::uint32_t> out(cell_start_);
  out.insert(out.end(), root_.begin(), root_.end());
  for (const TreeNode& t : nodes_) out.insert(out.end(), {t.begin, t.end, t.first_child, t.children});
  return out;
}

template <int D> void CellGrid<D>::restore_ranges(const std::vector<std::uint32_t>& r) {
  auto fail = [] {
    throw std::invalid_argument(
        "checkpoint: the cells' particle ranges do not make a tree of each cell over the particles in order (damaged?)");
  };
  const std::size_t cells = static_cast<std::size_t>(num_cells());
  if (r.size() < 2 * (cells + 1) || (r.size() - 2 * (cells + 1)) % 4 != 0) fail();
  std::vector<std::uint32_t> start(r.begin(), r.begin() + cells + 1), root(r.begin() + cells + 1, r.begin() + 2 * (cells + 1));
  std::vector<TreeNode> nodes((r.size() - 2 * (cells + 1)) / 4);
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const std::uint32_t* t = r.data() + 2 * (cells + 1) + 4 * k;
    nodes[k] = {t[0], t[1], t[2], t[3]};
  }
  if (start.front() != 0 || start.back() != n_particles_ || !std::is_sorted(start.begin(), start.end())) fail();
  if (root.front() != 0 || root.back() != nodes.size()) fail();
  // Every cell: a root over the cell's particles, then nodes inside it whose children are
  // consecutive nodes after them, in the cell, partitioning their particles in order; leaves as
  // the sort writes them (first_child 0).
  for (std::size_t c = 0; c < cells; ++c) {
    if (!(root[c] < root[c + 1])) fail();
    if (nodes[root[c]].begin != start[c] || nodes[root[c]].end != start[c + 1]) fail();
    for (std::uint32_t k = root[c]; k < root[c + 1]; ++k) {
      const TreeNode& t = nodes[k];
      if (t.begin > t.end || t.begin < start[c] || t.end > start[c + 1]) fail();
      if (t.leaf()) {
        if (t.first_child != 0) fail();
        continue;
      }
      if (t.first_child <= k || t.first_child >= root[c + 1] || t.children > root[c + 1] - t.first_child) fail();
      std::uint32_t at = t.begin;
      for (std::uint32_t ch = t.first_child; ch < t.first_child + t.children; ++ch) {
        if (nodes[ch].begin != at) fail();
        at = nodes[ch].end;
      }
      if (at != t.end) fail();
    }
  }
  cell_start_ = std::move(start);
  root_ = std::move(root);
  nodes_ = std::move(nodes);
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
