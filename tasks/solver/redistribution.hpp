#pragma once
// Across ranks, the sorts (distribution.hpp): before the first, every rank holds every particle,
// sorts them all as one rank would and keeps its own blocks and their halo (spread_out). At every
// later sort a rank sends each of its own particles to the ranks that keep the particle's new
// block (move_to_keepers) and sorts what it holds then. Ordered by their places in the last sort
// first, the particles of every cell reach the stable sort in the order one rank holding every
// particle would give them, so each cell's order and tree are that rank's.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "tasks/graph/parallel_loop.hpp"
#include "tasks/solver/distribution.hpp"
#include "tasks/solver/grid_policy.hpp"

namespace sphtask::tasks {

// Where the particles a rank holds were before a sort: each one's block, whether it is the
// rank's own, and which ranks kept each block.
struct BeforeSort {
  std::vector<std::uint32_t> block;
  std::vector<std::uint8_t> own;
  std::vector<std::vector<int>> keepers;
};

template <class S> BeforeSort before_sort(const SolverState<S>& st) {
  BeforeSort w;
  w.block.resize(st.p.size());
  w.own.resize(st.p.size());
  if (!st.grid) {  // a share of the IC: all the rank's own, kept by no other rank
    std::fill(w.own.begin(), w.own.end(), 1);
    w.keepers.resize(1);
    return w;
  }
  for (int b = 0; b < st.grid->num_blocks(); ++b)
    for (std::uint32_t i = st.grid->block_begin(b); i < st.grid->block_end(b); ++i) {
      w.block[i] = static_cast<std::uint32_t>(b);
      w.own[i] = st.domain.mine[b];
    }
  w.keepers = st.domain.keepers;
  return w;
}

// The block of st.grid each particle sorts into, its position wrapped into a periodic box as the
// sort wraps it (a rank's halo copies are current, and wrap alike).
template <class S> std::vector<std::int32_t> destinations(SolverState<S>& st) {
  std::vector<std::int32_t> to(st.p.size());
  parallel_loop(st.p.size(), 4096, [&](std::size_t i) {
    to[i] = st.grid->block_of_cell(st.grid->wrap_and_locate(st.p.x, i).first);
  });
  return to;
}

// Every block's particles over the ranks, from the destinations of each rank's own.
template <class S>
std::vector<double> destination_counts(const SolverState<S>& st, const std::vector<std::int32_t>& to, const BeforeSort& was) {
  std::vector<std::int64_t> n(st.grid->num_blocks(), 0);
  for (std::size_t i = 0; i < to.size(); ++i)
    if (was.own[i]) ++n[to[i]];
  n = st.prm.comm.sum(std::move(n));
  return {n.begin(), n.end()};
}

// Each particle's place in the order one rank holding every particle gives it: its block's first
// place plus its place in the block. Checks that every kept block holds what its owner holds.
template <class S> void number_particles(SolverState<S>& st) {
  const int nb = st.grid->num_blocks();
  std::vector<std::int64_t> n(nb, 0);
  for (int b : st.domain.owned[st.domain.rank]) n[b] = st.grid->block_end(b) - st.grid->block_begin(b);
  n = st.prm.comm.sum(std::move(n));
  std::uint64_t first = 0;
  st.place.assign(st.p.size(), 0);
  for (int b = 0; b < nb; ++b) {
    const std::uint32_t begin = st.grid->block_begin(b), end = st.grid->block_end(b);
    if (st.domain.kept[b]) {
      if (end - begin != static_cast<std::uint64_t>(n[b]))
        throw std::logic_error("across ranks: a kept block does not hold its owner's particles");
      for (std::uint32_t i = begin; i < end; ++i) st.place[i] = first + (i - begin);
    }
    first += static_cast<std::uint64_t>(n[b]);
  }
}

// After the sort of every particle: this rank keeps its blocks and their halo (st.domain's).
template <class S> void spread_out(SolverState<S>& st) {
  std::vector<std::uint8_t> keep(st.grid->num_cells(), 0);
  for (int b = 0; b < st.grid->num_blocks(); ++b)
    if (st.domain.kept[b]) std::fill(keep.begin() + st.grid->block_first_cell(b), keep.begin() + st.grid->block_first_cell(b + 1), 1);
  st.held = allocated_columns(st.p);
  const std::vector<std::uint32_t> kept = st.grid->keep_cells(keep);
  st.p.permute(kept);
  fit_held(st.p, st.held);
  st.spread = true;
  number_particles(st);
}

// After a sort into new blocks (to[i]: particle i's) or a new partition (st.domain): a rank keeps
// the particles it holds whose new blocks it keeps, and gets from their owners those it did not
// hold (whose old blocks it did not keep), all current (refresh_changed_halo() before the sort).
// It then holds them ordered by place.
template <class S>
void move_to_keepers(SolverState<S>& st, const std::vector<std::int32_t>& to, const BeforeSort& was) {
  const Domain& d = st.domain;
  const int R = d.ranks;
  std::vector<std::vector<std::uint32_t>> out(R);  // out[rank]: what stays
  for (std::size_t i = 0; i < to.size(); ++i) {
    const auto k = static_cast<std::uint32_t>(i);
    if (d.kept[to[i]]) out[d.rank].push_back(k);
    if (!was.own[i]) continue;
    const std::vector<int>& before = was.keepers[was.block[i]];
    for (int q : d.keepers[to[i]])
      if (q != d.rank && !std::binary_search(before.begin(), before.end(), q)) out[q].push_back(k);
  }
  std::vector<std::int64_t> counts(static_cast<std::size_t>(R) * R, 0);  // row r: what rank r sends each rank
  for (int q = 0; q < R; ++q) counts[static_cast<std::size_t>(d.rank) * R + q] = static_cast<std::int64_t>(out[q].size());
  counts = st.prm.comm.sum(std::move(counts));
  std::vector<std::size_t> incoming(R);
  for (int q = 0; q < R; ++q) incoming[q] = static_cast<std::size_t>(counts[static_cast<std::size_t>(q) * R + d.rank]);
  const std::size_t record = particle_record_bytes(st);
  auto [send, recv] = st.buffers();
  for (int q = 0; q < R; ++q) {
    if (q == d.rank) continue;  // (what stays here is copied from the store directly)
    pack_records(st, out[q], send[q]);
    const std::size_t at = send[q].size();
    send[q].resize(at + out[q].size() * sizeof(std::uint64_t));
    for (std::size_t k = 0; k < out[q].size(); ++k)
      std::memcpy(send[q].data() + at + k * sizeof(std::uint64_t), &st.place[out[q][k]], sizeof(std::uint64_t));
    recv[q].resize(incoming[q] * (record + sizeof(std::uint64_t)));
  }
  st.prm.comm.exchange(send, recv);
  // Every particle this rank holds next, by place: from the store (from == R) or from a message.
  struct Item {
    std::uint64_t place;
    std::uint32_t from, index;
  };
  // Each source's are in place order already (a store is, and a message keeps its order): runs
  // to merge (a sort of them all took 10 ms a re-sort of Sedov 64^3's at 2 ranks).
  std::vector<Item> items;
  auto by_place = [](const Item& a, const Item& b) { return a.place < b.place; };
  for (std::uint32_t i : out[d.rank]) items.push_back({st.place[i], static_cast<std::uint32_t>(R), i});
  for (int q = 0; q < R; ++q)
    if (q != d.rank) {
      const std::size_t run = items.size();
      for (std::size_t j = 0; j < incoming[q]; ++j) {
        std::uint64_t place;
        std::memcpy(&place, recv[q].data() + incoming[q] * record + j * sizeof(place), sizeof(place));
        items.push_back({place, static_cast<std::uint32_t>(q), static_cast<std::uint32_t>(j)});
      }
      std::inplace_merge(items.begin(), items.begin() + static_cast<std::ptrdiff_t>(run), items.end(), by_place);
    }
  const std::size_t n = items.size();
  // Column by column into a scratch column that then takes the column's place (a record is
  // column after column in its message: pack_records()).
  std::vector<std::size_t> offset(R, 0);
  auto gather = [&](auto& col, auto& scratch) {
    using T = std::remove_cvref_t<decltype(col[0])>;
    if (scratch.capacity() < n) scratch.reserve(n + n / 8);  // room for the next sort's few more
    scratch.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const Item& it = items[k];
      if (it.from == static_cast<std::uint32_t>(R)) scratch[k] = col[it.index];
      else std::memcpy(&scratch[k], recv[it.from].data() + offset[it.from] + it.index * sizeof(T), sizeof(T));
    }
    for (int q = 0; q < R; ++q) offset[q] += incoming[q] * sizeof(T);
    col.swap(scratch);
  };
  for (Column* c : held_columns(st.p, st.held)) gather(*c, st.sort_scratch);
  st.p.for_each_integer_field([&](std::string_view, auto& col) {
    std::remove_reference_t<decltype(col)> scratch;
    gather(col, scratch);
  });
  st.place.resize(n);
  for (std::size_t k = 0; k < n; ++k) st.place[k] = items[k].place;
}

// A sort of spread particles into st.grid's cells (the same cells or new ones) and st.domain's
// blocks: the moves, then the stable sort of what a rank holds, then the places.
template <class S> void move_and_sort(SolverState<S>& st, const std::vector<std::int32_t>& to, const BeforeSort& was) {
  move_to_keepers(st, to, was);
  sort_particles(st);
  number_particles(st);
}

// New cells at least min_width wide for spread particles (or a share of the IC), partitioned by
// the particles their blocks get; the caller builds the graph.
template <class S> void regrid_spread(SolverState<S>& st, double min_width) {
  if (st.grid) refresh_changed_halo(st);  // (the halo copies a rank keeps are current)
  const BeforeSort was = before_sort(st);
  new_grid(st, min_width);
  const std::vector<std::int32_t> to = destinations(st);
  st.work.clear();
  st.domain = partition(st, block_weights(st, destination_counts(st, to, was)));
  move_and_sort(st, to, was);
}

// The same cells for spread particles, the blocks partitioned again first if their work has
// become too unequal (DomainDecomposition:trigger); returns whether they were.
template <class S> bool resort_spread(SolverState<S>& st) {
  const BeforeSort was = before_sort(st);
  const std::vector<std::int32_t> to = destinations(st);
  const bool repartition = imbalance(st) > st.prm.repartition_trigger;
  if (repartition) {
    st.domain = partition(st, block_weights(st, destination_counts(st, to, was)));
    st.work.assign(st.grid->num_blocks(), 0.0);
    ++st.repartitions;
  }
  move_and_sort(st, to, was);
  return repartition;
}

// Reading an IC file across ranks: this rank holds particles first .. first + size - 1 of total
// (its share, all its own) until the first sort gives each rank its blocks.
template <class S> void hold_share(SolverState<S>& st, std::size_t first, std::size_t total) {
  st.total_particles = total;
  // The columns any rank allocated (one whose share is empty cannot tell).
  std::vector<std::int64_t> held;
  for (std::uint8_t h : allocated_columns(st.p)) held.push_back(h);
  held = st.prm.comm.sum(std::move(held));
  st.held.clear();
  for (std::int64_t h : held) st.held.push_back(h > 0);
  st.place.resize(st.p.size());
  std::iota(st.place.begin(), st.place.end(), std::uint64_t{first});
  st.spread = true;
}

}  // namespace sphtask::tasks
