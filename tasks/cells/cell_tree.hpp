#pragma once
// Inside every cell, a tree of its particles (an octree in 3D, a quadtree in 2D, a binary tree in
// 1D), so that a cell holding a dense region costs what its neighbours cost and no cell needs
// O(n^2) candidate tests (SWIFT splits its cells the same way; Gonnet et al. 2013). A node with
// more than leaf_particles is split into its 2^D half-width children, down to max_tree_depth; a
// cell of up to leaf_particles is one leaf (splitting it anyway made leaves of ~3 particles on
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
// pruning tests of a finer split would (measured on Sedov 3D and the clump: 16-64 give times
// within a few per cent).
inline constexpr std::uint32_t leaf_particles = 32;

// Levels of the tree below a cell: enough for a density contrast of 10^15 in 3D; only particles
// at one point fill a leaf past leaf_particles.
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
