#pragma once
// Which rank owns each block of the cell grid, and what that makes each rank keep current: its
// own blocks, and the halo, the other ranks' blocks within one block of its own (every pair task
// and every ghost gather of an owned block reads only blocks within one block of it,
// cells/cell_grid.hpp). The partition changes only the work each rank does, never a result.
#include <cstdint>
#include <vector>

namespace sphtask::tasks {

// Blocks over `parts` ranks: METIS's k-way partition of the block graph (Karypis & Kumar 1998)
// where the build has METIS, weighted as SWIFT weights its cells: a block by its particles, an
// edge by the pair work across it; otherwise contiguous runs of blocks of equal weight.
// neighbours[b]: the blocks within one block of b (b itself included). Deterministic.
std::vector<int> partition_blocks(const std::vector<std::vector<int>>& neighbours, const std::vector<double>& weights,
                                  int parts);
bool partitioned_by_metis();

struct Domain {
  int rank = 0, ranks = 1;
  std::vector<int> owner;                // per block
  std::vector<std::uint8_t> mine, kept;  // per block: owned here; owned or in the halo
  std::vector<std::vector<int>> owned;   // per rank: the blocks it owns, in order
  std::vector<std::vector<int>> send;    // per rank q: blocks owned here in q's halo, in order
  std::vector<std::vector<int>> recv;    // per rank q: blocks of q in this rank's halo, in order
  std::vector<std::vector<int>> keepers; // per block: the ranks that keep it (own it or a block next to it), ascending
  std::uint64_t halo_blocks = 0;         // blocks in this rank's halo

  bool alone() const { return ranks == 1; }
};

Domain make_domain(std::vector<int> owner, const std::vector<std::vector<int>>& neighbours, int rank, int ranks);

}  // namespace sphtask::tasks
