#pragma once
// The solver across ranks (comm/domain.hpp): each rank keeps every particle, in the same order on
// every rank, and keeps current its own blocks and its halo. Particles are never split: ranks share
// the sorting, the grid and every decision between fires, which read only data all ranks hold (the
// blocks' slots) or come after a gather of everything. A rank's particles get exactly the sums they
// get on one rank, since its pair tasks are the same tasks, chained in the same order, over the
// same inputs: the results are the same bits for any number of ranks.
//
// What moves, and when (tasks/README.md, "Across ranks"), always every field of a particle:
//   before a fire      the halo particles the last fire updated or woke
//   after the ghost    the active halo particles (h, rho, the force inputs)
//   before collect     every block's slot (the next step's end, the reports), to every rank
//   before a sort      the above, and every position to every rank (all ranks sort alike); after
//                      it, the particles a rank keeps now and did not keep before, from their owner
//   before an output, a checkpoint or a diagnostic: every owned block to every rank
#include <algorithm>
#include <cmath>
#include <numeric>
#include <cstring>
#include <span>
#include <vector>

#include "tasks/cells/cell_bounds.hpp"
#include "tasks/comm/comm.hpp"
#include "tasks/comm/domain.hpp"
#include "tasks/solver/solver_state.hpp"

namespace sphtask::tasks {

// Bytes per particle of every allocated field (the same on every rank).
template <class S> std::size_t particle_record_bytes(SolverState<S>& st) {
  std::size_t bytes = 8 * st.p.columns().size();
  st.p.for_each_integer_field([&](std::string_view, auto& col) { bytes += sizeof(col[0]); });
  return bytes;
}

// The given columns (and the integer fields, if asked) of the particles of `blocks`, block after block.
template <class S>
Bytes pack_blocks(SolverState<S>& st, std::span<const int> blocks, const std::vector<Column*>& columns, bool integers) {
  Bytes out;
  auto put = [&](const auto& col, Range r) {
    const auto* from = reinterpret_cast<const std::byte*>(col.data() + r.begin);
    out.insert(out.end(), from, from + (r.end - r.begin) * sizeof(col[0]));
  };
  for (int b : blocks) {
    const Range r = st.block_range(b);
    for (const Column* c : columns) put(*c, r);
    if (integers) st.p.for_each_integer_field([&](std::string_view, const auto& col) { put(col, r); });
  }
  return out;
}

template <class S>
void unpack_blocks(SolverState<S>& st, std::span<const int> blocks, const std::vector<Column*>& columns, bool integers,
                   const Bytes& in) {
  const std::byte* at = in.data();
  auto get = [&](auto& col, Range r) {
    const std::size_t bytes = (r.end - r.begin) * sizeof(col[0]);
    std::memcpy(col.data() + r.begin, at, bytes);
    at += bytes;
  };
  for (int b : blocks) {
    const Range r = st.block_range(b);
    for (Column* c : columns) get(*c, r);
    if (integers) st.p.for_each_integer_field([&](std::string_view, auto& col) { get(col, r); });
  }
}

// The given columns of every rank's own blocks on every rank.
template <class S> void gather_blocks(SolverState<S>& st, const std::vector<Column*>& columns, bool integers) {
  const Domain& d = st.domain;
  const std::vector<Bytes> all = st.prm.comm.allgather(pack_blocks(st, d.owned[d.rank], columns, integers));
  for (int q = 0; q < d.ranks; ++q)
    if (q != d.rank) unpack_blocks(st, d.owned[q], columns, integers, all[q]);
}

// Every field of the particles `which` (ascending), column after column, appended to out.
template <class S> void pack_records(SolverState<S>& st, std::span<const std::uint32_t> which, Bytes& out) {
  std::size_t at = out.size();
  out.resize(at + which.size() * particle_record_bytes(st));
  auto put = [&](const auto& col) {
    for (std::uint32_t k : which) {
      std::memcpy(out.data() + at, &col[k], sizeof(col[k]));
      at += sizeof(col[k]);
    }
  };
  for (const Column* c : st.p.columns()) put(*c);
  st.p.for_each_integer_field([&](std::string_view, const auto& col) { put(col); });
}

// The inverse of pack_records, from in at offset `at`; returns the offset after.
template <class S>
std::size_t unpack_records(SolverState<S>& st, std::span<const std::uint32_t> which, const Bytes& in, std::size_t at) {
  auto get = [&](auto& col) {
    for (std::uint32_t k : which) {
      std::memcpy(&col[k], in.data() + at, sizeof(col[k]));
      at += sizeof(col[k]);
    }
  };
  for (Column* c : st.p.columns()) get(*c);
  st.p.for_each_integer_field([&](std::string_view, auto& col) { get(col); });
  return at;
}

// After the ghost: the particles it changed in the halo, the active ones of active blocks (h, rho,
// the force inputs). Both sides know which they are: a halo copy's drift marks the same ones active.
// Their blocks' tree supports then follow the new h (the force loop prunes with them).
template <class S> void refresh_active_halo(SolverState<S>& st) {
  const Domain& d = st.domain;
  if (d.alone()) return;
  auto active_in = [&](const std::vector<int>& blocks) {
    std::vector<std::uint32_t> out;
    for (int b : blocks)
      if (st.ctx.block_active[b])
        for (std::uint32_t i = st.grid->block_begin(b); i < st.grid->block_end(b); ++i)
          if (st.p.active[i]) out.push_back(i);
    return out;
  };
  std::vector<Bytes> send(d.ranks), recv(d.ranks);
  std::vector<std::vector<std::uint32_t>> incoming(d.ranks);
  for (int q = 0; q < d.ranks; ++q) {
    if (q == d.rank) continue;
    pack_records(st, active_in(d.send[q]), send[q]);
    incoming[q] = active_in(d.recv[q]);
    recv[q].resize(incoming[q].size() * particle_record_bytes(st));
  }
  st.prm.comm.exchange(send, recv);
  for (int q = 0; q < d.ranks; ++q) {
    if (q == d.rank) continue;
    unpack_records(st, incoming[q], recv[q], 0);
    for (int b : d.recv[q])
      if (st.ctx.block_active[b])
        for (int c = st.grid->block_first_cell(b); c < st.grid->block_first_cell(b + 1); ++c)
          support_cell_tree<typename S::Kernel>(st.p, *st.grid, c, st.bounds);
  }
}

// Before a fire: what the last fire changed in the halo beyond what a halo copy repeats itself
// (the opening kick, the drift and the predictions): in the blocks it needed, the particles it
// updated and those it woke (a woken step keeps ti_end_woken until its end: a few more than the
// last fire woke). Only the owner knows the woken ones, so each block's message starts with its
// particles' marks, one byte each.
template <class S> void refresh_changed_halo(SolverState<S>& st) {
  const Domain& d = st.domain;
  if (d.alone()) return;
  const auto& p = st.p;
  std::vector<Bytes> send(d.ranks), recv(d.ranks);
  std::vector<std::uint8_t> to(d.ranks, 0), from(d.ranks, 0);
  for (int q = 0; q < d.ranks; ++q) {
    if (q == d.rank) continue;
    std::vector<std::uint32_t> marked;
    for (int b : d.send[q]) {
      if (!st.needed_before[b]) continue;
      to[q] = 1;
      for (std::uint32_t i = st.grid->block_begin(b); i < st.grid->block_end(b); ++i) {
        const bool changed = p.active[i] || p.ti_end_woken[i] != 0;
        send[q].push_back(std::byte{changed});
        if (changed) marked.push_back(i);
      }
    }
    pack_records(st, marked, send[q]);
    for (int b : d.recv[q]) from[q] = from[q] || st.needed_before[b];
  }
  st.prm.comm.exchange_unsized(send, recv, to, from);
  for (int q = 0; q < d.ranks; ++q) {
    if (!from[q]) continue;
    std::vector<std::uint32_t> marked;
    std::size_t at = 0;
    for (int b : d.recv[q]) {
      if (!st.needed_before[b]) continue;
      for (std::uint32_t i = st.grid->block_begin(b); i < st.grid->block_end(b); ++i)
        if (recv[q][at++] != std::byte{0}) marked.push_back(i);
    }
    unpack_records(st, marked, recv[q], at);
  }
  std::fill(st.needed_before.begin(), st.needed_before.end(), 0);  // every halo copy is current
}

// Every rank's owned blocks on every rank: afterwards each rank holds the whole current state.
template <class S> void gather_everything(SolverState<S>& st) {
  if (st.domain.alone()) return;
  gather_blocks(st, st.p.columns(), true);
  st.needed_before.assign(st.slots.size(), 0);  // every halo copy is current
}

// The positions of every rank's own blocks on every rank: all a sort reads (every rank sorts every
// particle alike). 8 D bytes a particle, against the whole record's ~240.
template <class S> void gather_positions(SolverState<S>& st) {
  if (st.domain.alone()) return;
  std::vector<Column*> x;
  for (int k = 0; k < SolverState<S>::D; ++k) x.push_back(&st.p.x[k]);
  gather_blocks(st, x, false);
}

// Where the particles were before a sort: each one's block, each block's owner and keepers.
struct BeforeSort {
  std::vector<std::uint32_t> block;   // per particle
  std::vector<int> owner;             // per block
  std::vector<std::vector<int>> keepers;
  bool empty() const { return block.empty(); }
};

template <class S> BeforeSort before_sort(const SolverState<S>& st) {
  BeforeSort w;
  if (st.domain.alone()) return w;
  w.block.resize(st.p.size());
  for (int b = 0; b < st.grid->num_blocks(); ++b)
    for (std::uint32_t i = st.grid->block_begin(b); i < st.grid->block_end(b); ++i) w.block[i] = static_cast<std::uint32_t>(b);
  w.owner = st.domain.owner;
  w.keepers = st.domain.keepers;
  return w;
}

// After a sort with permutation `order` (new position k holds old position order[k]), or a new
// partition: every rank's kept blocks (its own and its halo) made current. Before the sort every
// rank kept its blocks current (refresh_changed_halo() and the same predictions), and every rank
// has every position; so a particle goes from its owner to the ranks that keep its block now and
// did not keep its block before. Both sides list them in ascending order: no indices are sent.
template <class S> void take_over(SolverState<S>& st, const BeforeSort& was, const std::vector<std::uint32_t>& order) {
  const Domain& d = st.domain;
  if (d.alone()) return;
  std::vector<std::vector<std::uint32_t>> out(d.ranks), in(d.ranks);
  for (int b = 0; b < st.grid->num_blocks(); ++b) {
    const std::vector<int>& now = d.keepers[b];
    for (std::uint32_t k = st.grid->block_begin(b); k < st.grid->block_end(b); ++k) {
      const std::uint32_t old_block = was.block[order[k]];
      const int from = was.owner[old_block];
      const std::vector<int>& before = was.keepers[old_block];
      for (int q : now) {
        if (q == from || std::binary_search(before.begin(), before.end(), q)) continue;
        if (from == d.rank) out[q].push_back(k);
        if (q == d.rank) in[from].push_back(k);
      }
    }
  }
  std::vector<Bytes> send(d.ranks), recv(d.ranks);
  for (int q = 0; q < d.ranks; ++q) {
    if (q == d.rank) continue;
    pack_records(st, out[q], send[q]);
    recv[q].resize(in[q].size() * particle_record_bytes(st));
  }
  st.prm.comm.exchange(send, recv);
  for (int q = 0; q < d.ranks; ++q)
    if (q != d.rank) unpack_records(st, in[q], recv[q], 0);
}

// The busiest rank's work over the mean, minus one (0: balanced).
template <class S> double imbalance(const SolverState<S>& st) {
  const Domain& d = st.domain;
  std::vector<double> load(d.ranks, 0.0);
  for (std::size_t b = 0; b < st.work.size(); ++b) load[d.owner[b]] += st.work[b];
  const double total = std::accumulate(load.begin(), load.end(), 0.0);
  return total > 0 ? *std::max_element(load.begin(), load.end()) / (total / d.ranks) - 1 : 0;
}

// A rank's pair tasks: each without its cell pairs that touch no cell of the rank's blocks.
template <class S> std::vector<PairTask<SolverState<S>::D>> local_pair_tasks(const SolverState<S>& st) {
  constexpr int D = SolverState<S>::D;
  std::vector<PairTask<D>> out;
  if (st.domain.alone()) return out;
  std::vector<std::uint8_t> mine_cell(st.grid->num_cells(), 0);
  for (int b = 0; b < st.grid->num_blocks(); ++b)
    if (st.domain.mine[b])
      for (int c = st.grid->block_first_cell(b); c < st.grid->block_first_cell(b + 1); ++c) mine_cell[c] = 1;
  for (const PairTask<D>& t : st.grid->pair_tasks()) {
    PairTask<D>& local = out.emplace_back(PairTask<D>{t.owner, t.touched, {}});
    for (const CellPair<D>& cp : t.pairs)
      if (mine_cell[cp.ci] || mine_cell[cp.cj]) local.pairs.push_back(cp);
  }
  return out;
}

// The conserved totals, summed block by block in block order (u: every particle's internal
// energy): the same bits for any number of ranks, from one allgather of each rank's blocks' sums.
template <class S> SumTotals block_totals(const SolverState<S>& st, const double* u) {
  constexpr int D = SolverState<S>::D;
  constexpr int fields = 7;  // mass, 3 momenta, kinetic, thermal, sum m|v|
  const Domain& dom = st.domain;
  const std::vector<int>& mine = dom.owned[dom.rank];
  std::vector<double> sums(fields * mine.size(), 0.0);
  for (std::size_t k = 0; k < mine.size(); ++k) {
    const Range r = st.block_range(mine[k]);
    double* t = &sums[fields * k];
    for (std::uint32_t i = r.begin; i < r.end; ++i) {
      const double m = st.p.m[i];
      double v2 = 0;
      for (int d = 0; d < D; ++d) {
        t[1 + d] += m * st.p.v[d][i];
        v2 += st.p.v[d][i] * st.p.v[d][i];
      }
      t[0] += m;
      t[4] += 0.5 * m * v2;
      t[5] += m * u[i];
      t[6] += m * std::sqrt(v2);
    }
  }
  Bytes bytes(sums.size() * sizeof(double));
  std::memcpy(bytes.data(), sums.data(), bytes.size());
  const std::vector<Bytes> all = st.prm.comm.allgather(bytes);
  std::vector<double> by_block(fields * st.slots.size());
  for (int q = 0; q < dom.ranks; ++q)
    for (std::size_t k = 0; k < dom.owned[q].size(); ++k)
      std::memcpy(&by_block[fields * dom.owned[q][k]], all[q].data() + fields * sizeof(double) * k,
                  fields * sizeof(double));
  SumTotals out;
  for (std::size_t b = 0; b < st.slots.size(); ++b) {
    const double* t = &by_block[fields * b];
    out.mass += t[0];
    for (int k = 0; k < 3; ++k) out.momentum[k] += t[1 + k];
    out.kinetic += t[4];
    out.thermal += t[5];
    out.momentum_scale += t[6];
  }
  return out;
}

// Every block's slot from its owner (the collect node and the host read them all).
template <class S> void share_slots(SolverState<S>& st) {
  const Domain& d = st.domain;
  if (d.alone()) return;
  const std::vector<int>& mine = d.owned[d.rank];
  Bytes out(mine.size() * sizeof(BlockSlot));
  for (std::size_t k = 0; k < mine.size(); ++k) std::memcpy(out.data() + k * sizeof(BlockSlot), &st.slots[mine[k]], sizeof(BlockSlot));
  const std::vector<Bytes> all = st.prm.comm.allgather(out);
  for (int q = 0; q < d.ranks; ++q)
    if (q != d.rank)
      for (std::size_t k = 0; k < d.owned[q].size(); ++k)
        std::memcpy(&st.slots[d.owned[q][k]], all[q].data() + k * sizeof(BlockSlot), sizeof(BlockSlot));
}

// The blocks' owners: rank 0 partitions, every rank takes it. A block weighs its particle updates
// since the last partition (the cost of its tasks, counted rather than timed, so the partition
// is the same on every run), or on a new grid its particles.
template <class S> Domain partition(const SolverState<S>& st) {
  const Comm& comm = st.prm.comm;
  const int nb = st.grid->num_blocks();
  std::vector<int> owner(nb, 0);
  if (!comm.alone()) {
    Bytes bytes;
    if (comm.rank() == 0) {
      const bool measured = st.work.size() == static_cast<std::size_t>(nb) &&
                            std::any_of(st.work.begin(), st.work.end(), [](double w) { return w > 0; });
      std::vector<double> w(nb);
      for (int b = 0; b < nb; ++b) w[b] = 1.0 + (measured ? st.work[b] : st.grid->block_end(b) - st.grid->block_begin(b));
      owner = partition_blocks(st.neighbours, w, comm.size());
      bytes.resize(nb * sizeof(int));
      std::memcpy(bytes.data(), owner.data(), bytes.size());
    }
    comm.broadcast(bytes, 0);
    std::memcpy(owner.data(), bytes.data(), bytes.size());
  }
  return make_domain(std::move(owner), st.neighbours, comm.rank(), comm.size());
}

}  // namespace sphtask::tasks
