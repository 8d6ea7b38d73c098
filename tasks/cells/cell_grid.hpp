#pragma once
// A uniform grid of cells no narrower than the largest kernel support (plus room for drift),
// grouped into blocks of cells: a block is the unit of work of one task node. Periodic: the grid
// covers the box and pairs wrap around it. Open: it covers a given region (the particles' bounding
// box with a margin), nothing wraps, and particles beyond it sort into the edge cells (still
// correct, since clamping keeps neighbours in neighbouring cells; only slower).
//
// Cells are numbered block-major (all cells of block 0, then block 1, ...), and particles are
// sorted by cell and, inside a cell, by the nodes of its tree (cell_tree.hpp), so every node,
// cell and block is one contiguous particle range. The trees let pair loops skip the parts of two
// neighbouring cells that are out of reach (cells are sized by the largest h in the box, so a
// dense region sits in a few cells).
//
// Interactions: every pair of neighbouring cells (and every cell with itself) is listed once, with
// the periodic shift of its second cell. A pair belongs to the block holding the pair's lower
// corner cell (component-wise minimum of the two cells' coordinates), so each pair task touches
// only the blocks owner + {0,1}^D: at most 2^D blocks, and each block is touched by at most 2^D
// pair tasks. Tasks are ordered by colour (owner block parity), so tasks of one colour touch
// disjoint blocks when the block counts are even; that order is the fixed chain order.
#include <array>
#include <cstdint>
#include <vector>

#include "tasks/cells/cell_tree.hpp"
#include "tasks/particles/particles.hpp"

namespace sphtask::tasks {

template <int D> struct CellPair {
  std::uint32_t ci, cj;
  std::array<double, D> shift;  // x_j + shift is the image of cell cj next to cell ci
  bool is_self() const { return ci == cj && shift == std::array<double, D>{}; }
};

template <int D> struct PairTask {
  int owner;                       // block of the lower corner of every pair in the task
  std::vector<int> touched;        // distinct blocks whose particles the task reads and writes
  std::vector<CellPair<D>> pairs;
};

struct GridRegion {
  std::array<double, 3> lo{}, size{};  // covered region; periodic: [0, box)
  bool periodic = true;
};

// Cell-grid geometry. Dimensions beyond D are not gridded.
template <int D> class CellGrid {
 public:
  // Cells at least min_width wide, at most max_cells(n) of them; blocks of about
  // particles_per_block particles for n particles. Throws std::invalid_argument if a periodic
  // box is narrower than the cell width in some dimension.
  CellGrid(const GridRegion& region, double min_width, std::size_t n, int particles_per_block);
  CellGrid(const std::array<double, 3>& box, double min_width, std::size_t n, int particles_per_block)
      : CellGrid(GridRegion{{}, box, true}, min_width, n, particles_per_block) {}

  // A grid holds at most one cell per particle (and at least 64): 20 times as many as a uniform
  // gas needs (~22 particles per cell in 3D) and a bounded memory (~1 KiB per cell in 3D).
  static constexpr std::size_t max_cells(std::size_t n) { return n > 64 ? n : 64; }

  const GridRegion& region() const { return region_; }
  double requested_width() const { return requested_width_; }
  int particles_per_block() const { return particles_per_block_; }
  std::size_t particle_count() const { return n_particles_; }
  // The cells' particle ranges and trees of the last sort, to save with a checkpoint and restore
  // without sorting; restore_ranges() throws std::invalid_argument unless they make a valid tree
  // of every cell over the particles in order.
  std::vector<std::uint32_t> ranges() const;
  void restore_ranges(const std::vector<std::uint32_t>& ranges);

  const std::array<int, D>& cells_per_dim() const { return n_; }
  const std::array<int, D>& blocks_per_dim() const { return nb_; }
  const std::array<int, D>& block_edge() const { return edge_; }
  double min_cell_width() const;
  int num_cells() const { return static_cast<int>(coord_.size()); }
  int num_blocks() const { return static_cast<int>(block_first_cell_.size()) - 1; }

  // Sorts particles by cell (stable counting sort), wrapping positions into a periodic box first.
  template <class Store> void sort(Store& p) { p.permute(sort_order(p.x)); }
  // The sort's permutation (new position k holds old position order[k]), after wrapping x.
  std::vector<std::uint32_t> sort_order(Vector3& x);

  // Particle ranges and trees from the last sort. The nodes of cell c are root(c) .. root(c + 1) - 1,
  // the root first; the nodes of a block are those of its cells.
  std::uint32_t cell_begin(int c) const { return cell_start_[c]; }
  std::uint32_t cell_end(int c) const { return cell_start_[c + 1]; }
  const std::vector<TreeNode>& nodes() const { return nodes_; }
  const TreeNode& node(std::uint32_t k) const { return nodes_[k]; }
  std::uint32_t root(int c) const { return root_[c]; }
  std::size_t node_count() const { return nodes_.size(); }
  std::uint32_t block_begin(int b) const { return cell_begin(block_first_cell_[b]); }
  std::uint32_t block_end(int b) const { return cell_begin(block_first_cell_[b + 1]); }
  int block_first_cell(int b) const { return block_first_cell_[b]; }

  // All 3^D neighbour cells of c (itself included), with shifts; repeated cells with different
  // shifts are distinct periodic images.
  std::vector<std::pair<int, std::array<double, D>>> stencil(int c) const;

  // The blocks within one block of b (b itself included), each once.
  std::vector<int> block_neighbours(int b) const;

  // Pair tasks in their fixed global (chain) order.
  const std::vector<PairTask<D>>& pair_tasks() const { return tasks_; }

  // The cell of a position inside the box, and its Morton path inside the cell (cell_tree.hpp).
  std::pair<int, std::uint64_t> locate(const std::array<double, 3>& x) const;
  // The same for particle i, wrapped into a periodic box first (as sort_order() wraps it).
  std::pair<int, std::uint64_t> wrap_and_locate(Vector3& x, std::size_t i) const;
  int block_of_cell(int c) const;

  // Across ranks, after a sort of every particle: only the particles of the cells with keep[c]
  // stay (the others' ranges and tree nodes become empty; the nodes keep their numbers, so their
  // bounds stay valid). Returns the positions kept, in order, for the store's permute().
  std::vector<std::uint32_t> keep_cells(const std::vector<std::uint8_t>& keep);

 private:
  int cell_id(const std::array<int, D>& c) const;
  void build_numbering();
  void build_pair_tasks();

  GridRegion region_;
  double requested_width_;
  int particles_per_block_;
  std::size_t n_particles_;
  std::array<int, D> n_{}, nb_{}, edge_{};
  std::array<double, D> width_{};
  std::vector<std::array<int, D>> coord_;  // cell id -> coordinates
  std::vector<int> id_of_lex_;             // lexicographic cell index -> cell id
  std::vector<int> block_first_cell_;      // block b holds cells [first[b], first[b+1])
  std::vector<std::uint32_t> cell_start_;  // cell c holds particles [start[c], start[c+1])
  std::vector<std::uint32_t> root_;        // cell c's nodes are [root[c], root[c+1])
  std::vector<TreeNode> nodes_;
  std::vector<PairTask<D>> tasks_;
};

}  // namespace sphtask::tasks
