#pragma once
// A pair task's body: every cell pair of the task through pair_loop.hpp's leaf pairs, and the
// rounds a deep self task is split into so that threads can share it.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "tasks/cells/cell_bounds.hpp"
#include "tasks/cells/cell_grid.hpp"
#include "tasks/cells/cell_tree.hpp"
#include "tasks/loops/pair_loop.hpp"

namespace sphtask::tasks {

// The pieces of one task body, run by a Fanout fan(n, body): body(k) for every k < n, in any order
// and possibly at once (no two pieces of one call touch the same particle). The graph's own
// fanout runs them on the arena's threads (graph/parallel_loop.hpp); in_turn, one after another.
struct Piece {
  const void* body;
  void (*call)(const void*, std::size_t);
  void operator()(std::size_t k) const { call(body, k); }
};
template <class F> Piece piece(const F& f) {
  return {&f, [](const void* b, std::size_t k) { (*static_cast<const F*>(b))(k); }};
}
using Fanout = void (*)(std::size_t n, Piece body);
inline void in_turn(std::size_t n, Piece body) {
  for (std::size_t k = 0; k < n; ++k) body(k);
}

// Round r < tournament_rounds(n) of a round-robin tournament of n players (the circle method):
// the games (a < b) played in it, into games; returns how many. Over all rounds every two players
// meet once, and no player plays twice in a round.
inline int tournament_rounds(int n) { return n % 2 ? n : n - 1; }
template <std::size_t N> int tournament_round(int n, int r, std::array<std::array<int, 2>, N>& games) {
  const int m = n + n % 2;  // with n odd, player m - 1 is a bye
  int g = 0;
  auto game = [&](int a, int b) {
    if (std::max(a, b) < n) games[g++] = {std::min(a, b), std::max(a, b)};
  };
  game(m - 1, r);
  for (int k = 1; k < m / 2; ++k) game((r + k) % (m - 1), (r - k + m - 1) % (m - 1));
  return g;
}

// A self task whose tree is deeper than one split can hold more pairs than the rest of a fire
// (the 10^5 clump's one cell holds 70% of its particles: one thread ran its 50 ms density task
// while the other waited). Its pairs are run in rounds that threads share: each child's own pairs,
// then the children's pairs, a tournament in which no child plays twice in a round. A particle's
// sums take their terms in round order, so the bits are the same whoever runs the pieces. (The
// 10^5 clump's steps on 2 threads: 17% shorter.)
template <int D> bool self_in_rounds(const CellGrid<D>& grid, std::uint32_t k) {
  const TreeNode& t = grid.node(k);
  return !t.leaf() && t.size() > (1u << D) * leaf_particles<D>;
}
// Where fewer particles than this are in play, one thread runs the rounds (the same bits): most
// of Sedov's steps update a few hundred particles, too little to pay for starting pieces.
inline constexpr std::uint32_t shared_rounds_particles = 2048;

template <class I>
void self_rounds(const I& it, const CellGrid<I::dim>& grid, const std::vector<Bounds<I::dim>>& bounds,
                 std::uint32_t k, bool bins, Fanout fan) {
  constexpr int D = I::dim;
  const TreeNode& t = grid.node(k);
  if (bins && bounds[k].active == 0) return;
  if ((bins ? static_cast<std::uint32_t>(bounds[k].active) : t.size()) < shared_rounds_particles) fan = in_turn;
  const std::array<double, D> zero{};
  auto run_piece = [&](auto visit) {  // each piece with its own list, run before it ends
    PairList list;
    auto f = [&](Range ra, Range rb, bool same, const Bounds<D>* far) { pair_rows(it, ra, rb, zero, same, far, list); };
    LeafPairs<D, decltype(f)> leaf_pairs(grid, bounds, bins, f);
    visit(leaf_pairs);
    run_pairs(it, list, zero);
  };
  const auto own = [&](std::size_t a) {
    const std::uint32_t child = t.first_child + static_cast<std::uint32_t>(a);
    if (self_in_rounds(grid, child)) self_rounds(it, grid, bounds, child, bins, fan);
    else run_piece([&](auto& lp) { lp.self(child); });
  };
  fan(t.children, piece(own));
  const int n = static_cast<int>(t.children);
  for (int r = 0; r < tournament_rounds(n); ++r) {
    std::array<std::array<int, 2>, (1 << D) / 2> games;
    const int count = tournament_round(n, r, games);
    const auto play = [&](std::size_t g) {
      run_piece([&](auto& lp) { lp.pair(t.first_child + games[g][0], t.first_child + games[g][1], zero); });
    };
    fan(static_cast<std::size_t>(count), piece(play));
  }
}

// Every cell pair of a pair task through a symmetric interaction: pair_loop over each leaf pair in
// turn, with one list for consecutive leaf pairs of one periodic shift (fuller SIMD lanes); a deep
// self in rounds that fan may share out.
template <class I>
void pair_task_loop(const I& it, const CellGrid<I::dim>& grid, const std::vector<Bounds<I::dim>>& bounds,
                    const PairTask<I::dim>& task, bool bins, Fanout fan = in_turn) {
  constexpr int D = I::dim;
  static_assert(I::symmetric, "a pair task updates both cells of each pair once");
  PairList list;
  std::array<double, D> list_shift{};
  for (const CellPair<D>& cp : task.pairs) {
    if (cp.is_self() && self_in_rounds(grid, grid.root(cp.ci))) {
      run_pairs(it, list, list_shift);  // the pairs before it first: each particle's order stays
      self_rounds(it, grid, bounds, grid.root(cp.ci), bins, fan);
      continue;
    }
    auto f = [&](Range ra, Range rb, bool same, const Bounds<D>* far) {
      const std::array<double, D> shift = same ? std::array<double, D>{} : cp.shift;
      if (shift != list_shift) run_pairs(it, list, list_shift);
      list_shift = shift;
      pair_rows(it, ra, rb, shift, same, far, list);
    };
    LeafPairs<D, decltype(f)>(grid, bounds, bins, f).run(cp);
  }
  run_pairs(it, list, list_shift);
}

}  // namespace sphtask::tasks
