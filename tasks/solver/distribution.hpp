#pragma once
// The solver across ranks (comm/domain.hpp). Before its first sort every rank holds every
// particle; from then on ("spread", redistribution.hpp) a rank holds only its own blocks and their
// halo, block after block in the order one rank holding everything would hold them, and keeps
// them current. Ranks share the grid and every decision between fires, which read only data all
// ranks hold (the blocks' slots) or values reduced over the ranks. A rank's particles get exactly
// the sums they get on one rank, since its pair tasks are the same tasks, chained in the same
// order, over the same inputs: the results are the same bits for any number of ranks.
//
// What moves, and when (tasks/README.md, "Across ranks"), always every field of a particle:
//   before a fire      the halo particles the last fire updated or woke
//   after the ghost    the active halo particles (h, rho, the force inputs)
//   before collect     every block's slot (the next step's end, the reports), to every rank
//   at a sort          each rank's own particles, to the ranks that keep their new blocks and
//                      did not hold them (redistribution.hpp)
//   for an output, a checkpoint or a diagnostic: every particle to rank 0 or to every rank
//                      (whole_order.hpp)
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

// The double columns a record carries: across ranks those allocated when the particles were
// spread (held), since a rank left without particles cannot tell them from the optional fields
// this run does not use.
template <class Store> std::vector<Column*> held_columns(Store& p, const std::vector<std::uint8_t>& held) {
  if (held.empty()) return p.columns();
  std::vector<Column*> out;
  std::size_t k = 0;
  p.for_each_field([&](const FieldInfo&, std::span<Column* const> cols) {
    for (Column* c : cols)
      if (held[k++]) out.push_back(c);
  });
  return out;
}

// Which double columns are allocated, to fix the records' layout before a rank may run empty.
template <class Store> std::vector<std::uint8_t> allocated_columns(const Store& p) {
  std::vector<std::uint8_t> held;
  p.for_each_field([&](const FieldInfo&, std::span<const Column* const> cols) {
    for (const Column* c : cols) held.push_back(!c->empty());
  });
  return held;
}

// Bytes per particle of the given columns and every integer field.
template <class Store> std::size_t record_bytes(Store& p, const std::vector<Column*>& columns) {
  std::size_t bytes = 8 * columns.size();
  p.for_each_integer_field([&](std::string_view, auto& col) { bytes += sizeof(col[0]); });
  return bytes;
}

// Bytes per particle of every held field (the same on every rank).
template <class S> std::size_t particle_record_bytes(SolverState<S>& st) {
  return record_bytes(st.p, held_columns(st.p, st.held));
}

// Every field of the particles `which` (ascending) of store p, column after column, appended to out.
template <class Store>
void pack_records(Store& p, const std::vector<Column*>& columns, std::span<const std::uint32_t> which, Bytes& out) {
  std::size_t at = out.size();
  out.resize(at + which.size() * record_bytes(p, columns));
  auto put = [&](const auto& col) {
    for (std::uint32_t k : which) {
      std::memcpy(out.data() + at, &col[k], sizeof(col[k]));
      at += sizeof(col[k]);
    }
  };
  for (const Column* c : columns) put(*c);
  p.for_each_integer_field([&](std::string_view, const auto& col) { put(col); });
}
template <class S> void pack_records(SolverState<S>& st, std::span<const std::uint32_t> which, Bytes& out) {
  pack_records(st.p, held_columns(st.p, st.held), which, out);
}

// The inverse of pack_records, from in at offset `at`; returns the offset after.
template <class Store>
std::size_t unpack_records(Store& p, const std::vector<Column*>& columns, std::span<const std::uint32_t> which,
                           const Bytes& in, std::size_t at) {
  auto get = [&](auto& col) {
    for (std::uint32_t k : which) {
      std::memcpy(&col[k], in.data() + at, sizeof(col[k]));
      at += sizeof(col[k]);
    }
  };
  for (Column* c : columns) get(*c);
  p.for_each_integer_field([&](std::string_view, auto& col) { get(col); });
  return at;
}
template <class S>
std::size_t unpack_records(SolverState<S>& st, std::span<const std::uint32_t> which, const Bytes& in, std::size_t at) {
  return unpack_records(st.p, held_columns(st.p, st.held), which, in, at);
}

// Every held field of store p made n long, its values to be overwritten (fresh storage: a rank's
// store shrinks when its blocks do).
template <class Store> void renew_held(Store& p, const std::vector<std::uint8_t>& held, std::size_t n) {
  for (Column* c : held_columns(p, held)) Column(n).swap(*c);
  p.for_each_integer_field([&](std::string_view, auto& col) { std::remove_reference_t<decltype(col)>(n).swap(col); });
}

// Storage no larger than the fields (after a permutation that kept some particles).
template <class Store> void fit_held(Store& p, const std::vector<std::uint8_t>& held) {
  for (Column* c : held_columns(p, held)) c->shrink_to_fit();
  p.for_each_integer_field([&](std::string_view, auto& col) { col.shrink_to_fit(); });
}

inline std::vector<std::uint32_t> index_range(std::size_t begin, std::size_t end) {
  std::vector<std::uint32_t> out(end - begin);
  std::iota(out.begin(), out.end(), static_cast<std::uint32_t>(begin));
  return out;
}

// Each block's particles where a rank holds every particle (before the particles are spread).
template <class S> std::vector<double> block_sizes(const SolverState<S>& st) {
  std::vector<double> n;
  for (int b = 0; b < st.grid->num_blocks(); ++b) n.push_back(st.grid->block_end(b) - st.grid->block_begin(b));
  return n;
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
  auto [send, recv] = st.buffers();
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
  auto [send, recv] = st.buffers();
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

// One block's terms of the conserved totals, added to t: mass, 3 momenta, kinetic, thermal, sum m|v|.
inline constexpr int total_fields = 7;
template <int D, class Store>
void add_block_totals(const Store& p, const double* u, std::uint32_t begin, std::uint32_t end, double* t) {
  for (std::uint32_t i = begin; i < end; ++i) {
    const double m = p.m[i];
    double v2 = 0;
    for (int d = 0; d < D; ++d) {
      t[1 + d] += m * p.v[d][i];
      v2 += p.v[d][i] * p.v[d][i];
    }
    t[0] += m;
    t[4] += 0.5 * m * v2;
    t[5] += m * u[i];
    t[6] += m * std::sqrt(v2);
  }
}

// The blocks' terms summed in block order: the same bits wherever each block's were computed.
inline SumTotals sum_block_totals(const std::vector<double>& by_block) {
  SumTotals out;
  for (std::size_t b = 0; b < by_block.size() / total_fields; ++b) {
    const double* t = &by_block[total_fields * b];
    out.mass += t[0];
    for (int k = 0; k < 3; ++k) out.momentum[k] += t[1 + k];
    out.kinetic += t[4];
    out.thermal += t[5];
    out.momentum_scale += t[6];
  }
  return out;
}

// The conserved totals, summed block by block in block order (u: every held particle's internal
// energy; range_of(b): block b's particles in st.p): the same bits for any number of ranks, from
// one allgather of each rank's blocks' sums.
template <class S, class RangeOf> SumTotals block_totals(const SolverState<S>& st, const double* u, RangeOf range_of) {
  constexpr int D = SolverState<S>::D;
  const Domain& dom = st.domain;
  const std::vector<int>& mine = dom.owned[dom.rank];
  std::vector<double> sums(total_fields * mine.size(), 0.0);
  for (std::size_t k = 0; k < mine.size(); ++k) {
    const Range r = range_of(mine[k]);
    add_block_totals<D>(st.p, u, r.begin, r.end, &sums[total_fields * k]);
  }
  Bytes bytes(sums.size() * sizeof(double));
  std::memcpy(bytes.data(), sums.data(), bytes.size());
  const std::vector<Bytes> all = st.prm.comm.allgather(bytes);
  std::vector<double> by_block(total_fields * st.slots.size());
  for (int q = 0; q < dom.ranks; ++q)
    for (std::size_t k = 0; k < dom.owned[q].size(); ++k)
      std::memcpy(&by_block[total_fields * dom.owned[q][k]], all[q].data() + total_fields * sizeof(double) * k,
                  total_fields * sizeof(double));
  return sum_block_totals(by_block);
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

// The blocks' weights for a partition: a block's particle updates since the last partition (the
// cost of its tasks, counted rather than timed, so the partition is the same on every run), or
// on a new grid its particles (counts: every rank's together).
template <class S> std::vector<double> block_weights(const SolverState<S>& st, const std::vector<double>& counts) {
  const std::size_t nb = counts.size();
  const bool measured =
      st.work.size() == nb && std::any_of(st.work.begin(), st.work.end(), [](double w) { return w > 0; });
  std::vector<double> w(nb);
  for (std::size_t b = 0; b < nb; ++b) w[b] = 1.0 + (measured ? st.work[b] : counts[b]);
  return w;
}

// The blocks' owners: rank 0 partitions, every rank takes it.
template <class S> Domain partition(const SolverState<S>& st, const std::vector<double>& weights) {
  const Comm& comm = st.prm.comm;
  const int nb = st.grid->num_blocks();
  std::vector<int> owner(nb, 0);
  if (!comm.alone()) {
    Bytes bytes;
    if (comm.rank() == 0) {
      owner = partition_blocks(st.neighbours, weights, comm.size());
      bytes.resize(nb * sizeof(int));
      std::memcpy(bytes.data(), owner.data(), bytes.size());
    }
    comm.broadcast(bytes, 0);
    std::memcpy(owner.data(), bytes.data(), bytes.size());
  }
  return make_domain(std::move(owner), st.neighbours, comm.rank(), comm.size());
}

}  // namespace sphtask::tasks
