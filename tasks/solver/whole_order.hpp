#pragma once
// Across ranks, what one rank holding every particle would hold, for an output, a checkpoint or a
// diagnostic (distribution.hpp): every particle in the whole order and the cells' trees as that
// rank would have sorted them, gathered to rank 0 or to every rank.
#include <cstdint>
#include <cstring>
#include <vector>

#include "tasks/solver/distribution.hpp"

namespace sphtask::tasks {

// Every rank's buffer, in rank order, on rank 0 (and empty elsewhere) or on every rank. To rank 0
// one message from each rank (an MPI_Gatherv would have to fit every rank's in one count).
inline std::vector<Bytes> collect(const Comm& comm, Bytes mine, bool everywhere) {
  if (everywhere) return comm.allgather(mine);
  const int R = comm.size();
  std::vector<Bytes> send(R), recv(R);
  std::vector<std::uint8_t> to(R, 0), from(R, comm.rank() == 0);
  from[0] = 0;
  if (comm.rank() != 0) {
    send[0] = std::move(mine);
    to[0] = 1;
  }
  comm.exchange_unsized(send, recv, to, from);
  if (comm.rank() == 0) recv[0] = std::move(mine);
  return recv;
}

// What one rank holding every particle would hold: every particle, block after block from its
// owner, in `whole` (a store with the fields of st.p); and its cells' particle ranges and trees
// as CellGrid::ranges() gives them (a checkpoint saves them). On rank 0, or on every rank if
// `everywhere` (collective); returns whether this rank got them.
template <class S>
bool gather_whole(SolverState<S>& st, typename S::Store& whole, std::vector<std::uint32_t>& ranges, bool everywhere) {
  const Domain& d = st.domain;
  const CellGrid<SolverState<S>::D>& grid = *st.grid;
  // Each cell of an own block: its particles' count, its nodes' count, then its nodes relative to
  // the cell (particles from its first, children from its root).
  std::vector<std::uint32_t> trees;
  Bytes records;
  for (int b : d.owned[d.rank]) {
    pack_records(st, index_range(grid.block_begin(b), grid.block_end(b)), records);
    for (int c = grid.block_first_cell(b); c < grid.block_first_cell(b + 1); ++c) {
      const std::uint32_t first = grid.cell_begin(c), root = grid.root(c), nodes = grid.root(c + 1) - root;
      trees.insert(trees.end(), {grid.cell_end(c) - first, nodes});
      for (std::uint32_t k = root; k < root + nodes; ++k) {
        const TreeNode& t = grid.node(k);
        trees.insert(trees.end(),
                     {t.begin - first, t.end - first, t.children ? t.first_child - root : t.first_child, t.children});
      }
    }
  }
  Bytes tree_bytes(trees.size() * sizeof(std::uint32_t));
  std::memcpy(tree_bytes.data(), trees.data(), tree_bytes.size());
  const std::vector<Bytes> all_trees = collect(st.prm.comm, std::move(tree_bytes), everywhere);
  const std::vector<Bytes> all_records = collect(st.prm.comm, std::move(records), everywhere);
  if (!everywhere && d.rank != 0) return false;
  // The trees, block after block, give every cell's and block's place in the whole order.
  const int cells = grid.num_cells();
  std::vector<std::uint32_t> start(cells + 1, 0), root(cells + 1, 0), nodes;
  std::vector<std::size_t> cursor(d.ranks, 0);
  auto next = [&](int q) {
    std::uint32_t v;
    std::memcpy(&v, all_trees[q].data() + sizeof(v) * cursor[q]++, sizeof(v));
    return v;
  };
  std::vector<std::uint32_t> block_first(grid.num_blocks() + 1, 0);
  for (int b = 0; b < grid.num_blocks(); ++b) {
    const int q = d.owner[b];
    block_first[b] = start[grid.block_first_cell(b)];
    for (int c = grid.block_first_cell(b); c < grid.block_first_cell(b + 1); ++c) {
      const std::uint32_t count = next(q), n_nodes = next(q);
      root[c] = static_cast<std::uint32_t>(nodes.size() / 4);
      for (std::uint32_t k = 0; k < n_nodes; ++k) {
        const std::uint32_t begin = next(q), end = next(q), child = next(q), children = next(q);
        nodes.insert(nodes.end(), {begin + start[c], end + start[c], children ? child + root[c] : child, children});
      }
      start[c + 1] = start[c] + count;
    }
  }
  block_first.back() = start.back();
  root.back() = static_cast<std::uint32_t>(nodes.size() / 4);
  ranges = start;
  ranges.insert(ranges.end(), root.begin(), root.end());
  ranges.insert(ranges.end(), nodes.begin(), nodes.end());
  // The particles: each rank's blocks in the order it packed them.
  renew_held(whole, st.held, start.back());
  const std::vector<Column*> columns = held_columns(whole, st.held);
  std::vector<std::size_t> at(d.ranks, 0);
  for (int b = 0; b < grid.num_blocks(); ++b) {
    const int q = d.owner[b];
    at[q] = unpack_records(whole, columns, index_range(block_first[b], block_first[b + 1]), all_records[q], at[q]);
  }
  return true;
}

}  // namespace sphtask::tasks
