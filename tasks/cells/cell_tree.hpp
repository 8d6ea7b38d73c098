#pragma once
// Inside every cell, a tree of its particles (an octree in 3D, a quadtree in 2D, a binary tree in
// 1D), so that a cell holding a dense region costs what its neighbours cost and no cell needs
// O(n^2) candidate tests (SWIFT splits its cells the same way; Gonnet et al. 2013). A node with
// more than leaf_particles<D> is split into its 2^D half-width children, down to max_tree_depth; a
// cell of up to leaf_particles<D> is one leaf (splitting it anyway made leaves of ~3 particles on
// Sedov and the uniform box: 9 nodes per cell, and the box 1.26x slower). Each node is one
// contiguous particle range (the particles are sorted by cell, then by the node path), and the
// children of a node are consecutive nodes after it, so a reverse pass over a cell's nodes meets
// children before parents. Particles keep their relative order inside a leaf (the sort is stable
// at every level).
#include <cstdint>
#include <vector>

namespace sphtask::tasks {

struct TreeNode {
  std::uint32_t begin, end;   // particles
  std::uint32_t first_child;  // children: first_child .. first_child + children - 1
  std::uint32_t children;     // 0: a leaf
  bool leaf() const { return children == 0; }
  std::uint32_t size() const { return end - begin; }
};

// A leaf is small enough that testing all its pairs against another leaf costs about what the
// pruning tests of a finer split would. Since candidate tests and pair terms run in SIMD lanes, a
// 3D leaf pair is cheap against the node-pair and row tests that find it: leaves of up to 128
// made Sedov 3D 64^3 1.19x and the clumps 1.15-1.3x faster than leaves of 32 (the 48^3 box, whose
// cells hold ~23 particles, 1.01x); 64 was 1-7% slower than 128, 256 made the 10^3 clump 1.3x
// slower. In 2D, 64 made the 128^2 Sedov blast 3% faster than 32 and 128 5% slower; 1D cells hold
// a few particles and seldom split.
template <int D> inline constexpr std::uint32_t leaf_particles = D == 3 ? 128 : (D == 2 ? 64 : 32);

// Levels of the tree below a cell: enough for a density contrast of 10^15 in 3D; only particles
// at one point fill a leaf past leaf_particles<D>.
template <int D> inline constexpr int max_tree_depth = 60 / D;

// Splits the particles at positions [begin, end) (one cell) into the nodes of its tree, appended
// to nodes (the root first). path[k] is the Morton path inside its cell of the particle at
// position k (the first level's digit in the top D of max_tree_depth<D> * D bits) and order[k]
// the particle there; both are permuted in place, stably, as the nodes are split.
template <int D>
void build_cell_tree(std::uint32_t begin, std::uint32_t end, std::uint64_t* path, std::uint32_t* order,
                     std::vector<TreeNode>& nodes, std::vector<std::uint64_t>& path_tmp,
                     std::vector<std::uint32_t>& order_tmp);

}  // namespace sphtask::tasks
