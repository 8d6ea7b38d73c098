#pragma once
// The one neighbour loop. Every interaction (the density sums, a scheme's force, the ghost's
// gather of a single particle) is this skeleton with an interaction plugged in; the interactions
// hold no loops, and every formula they evaluate is a pure function (physics/, schemes/*/).
//
// Accumulation order is fixed: particle i's sums are loaded, extended in j order and stored, so a
// symmetric loop gives the same bits as the two one-sided loops it replaces (tested), and a task
// gives the same bits whichever thread runs it.
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#if defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512VL__)
#include <immintrin.h>
#endif

#include "tasks/cells/cell_bounds.hpp"
#include "tasks/cells/cell_grid.hpp"

namespace sphtask::tasks {

// The pairs whose terms are evaluated together (a structure of arrays in each interaction), and
// the candidates (or rows) whose reach is tested together: a whole 3D leaf's (cells/cell_tree.hpp)
// in one block, which made the 10^5 clump 7% faster than blocks of 64 (the box and Sedov 0-1%).
inline constexpr std::uint32_t pair_batch = 256;
inline constexpr std::uint32_t test_block = 128;

struct Range {
  std::uint32_t begin, end;
};

// r^-1 with r = 0 (two particles at one point) mapped to 0: the kernel gradient vanishes there.
inline double safe_inverse(double r) { return r > 0 ? 1.0 / r : 0.0; }

// An interaction I provides:
//   dim, symmetric        both particles of a pair are updated (each unordered pair evaluated once)
//   j_support             a pair is within reach if r < H_i or r < H_j (else r < H_i only)
//   support2              (H / h)^2 of the kernel
//   x[d][i], h[i]         positions and smoothing lengths
//   active(i)             whether i's sums are updated in this fire (individual time steps)
//   Batch                 pair_batch pairs' terms, a structure of arrays
//   term(batch, f, i, j, dx, r2)   what pair f contributes to i and j, into batch: pure, it reads
//                         only fields the loop does not write
//   begin(i) -> Acc       i's accumulators (loaded)
//   apply(acc, i, j, dx, r2, Hi2, Hj2, active_i, active_j, batch, f)   adds pair f's terms
//   end(i, acc)           stores i's accumulators

// Pairs in reach, in the order they are added: rows of i, each in j order. Their terms are
// evaluated together in one loop without a branch or a store to particles, which the compiler
// runs in SIMD lanes (a row alone has 3-5 pairs in reach: too few to fill the lanes), then added
// row by row in that order, so every sum keeps the bits of one pair at a time.
struct PairList {
  std::uint32_t n = 0;
  std::uint32_t i[pair_batch], j[pair_batch];
};

// Particle i's position seen from the image of the other cell (x_i - shift).
template <class I> std::array<double, I::dim> shifted(const I& it, std::uint32_t i, const std::array<double, I::dim>& shift) {
  std::array<double, I::dim> xi;
  for (int d = 0; d < I::dim; ++d) xi[d] = it.x[d][i] - shift[d];
  return xi;
}

// dx and r2 of pair (i, j), rounded as the candidate test rounds them.
template <class I>
std::array<double, I::dim> separation(const I& it, std::uint32_t i, std::uint32_t j,
                                      const std::array<double, I::dim>& shift, double& r2) {
  std::array<double, I::dim> dx = shifted(it, i, shift);
  r2 = 0;
  for (int d = 0; d < I::dim; ++d) {
    dx[d] -= it.x[d][j];
    r2 += dx[d] * dx[d];
  }
  return dx;
}

// Evaluates and adds the listed pairs (x_j seen + shift), then empties the list.
template <class I> void run_pairs(const I& it, PairList& list, const std::array<double, I::dim>& shift) {
  constexpr double g2 = I::support2;
  const std::uint32_t n = list.n;
  typename I::Batch terms;  // (a local: its stores provably miss the particles' fields)
  for (std::uint32_t f = 0; f < n; ++f) {
    double r2;
    const auto dx = separation(it, list.i[f], list.j[f], shift, r2);
    it.term(terms, f, list.i[f], list.j[f], dx, r2);
  }
  // (dx and r2 are computed again rather than kept: storing them per pair cost more than the
  // arithmetic when the candidate test kept them, 8% on the 10^5 clump.)
  for (std::uint32_t f = 0; f < n;) {
    const std::uint32_t i = list.i[f];
    const bool active_i = it.active(i);
    const double Hi2 = g2 * it.h[i] * it.h[i];
    auto acc = it.begin(i);
    for (; f < n && list.i[f] == i; ++f) {
      const std::uint32_t j = list.j[f];
      double r2;
      const auto dx = separation(it, i, j, shift, r2);
      const double Hj2 = I::j_support ? g2 * it.h[j] * it.h[j] : 0.0;
      it.apply(acc, i, j, dx, r2, Hi2, Hj2, active_i, it.active(j), terms, f);
    }
    if (active_i) it.end(i, acc);
  }
  list.n = 0;
}

// Writes j0 + k for each k < n with keep[k] set to out, in order, and returns how many; out[0, n)
// may all be written. With AVX-512 sixteen flags at a time are compressed into their indices (the
// scalar pack alone made the 10^5 clump 9% and the box 4% slower); the scalar loop is the portable
// path and takes the remainder.
inline std::uint32_t pack_kept(const std::uint8_t* keep, std::uint32_t n, std::uint32_t j0, std::uint32_t* out) {
  std::uint32_t found = 0, k = 0;
#if defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512VL__)
  const __m512i lanes = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  for (; k + 16 <= n; k += 16) {
    const __m128i flags = _mm_loadu_si128(reinterpret_cast<const __m128i*>(keep + k));
    const __mmask16 kept = _mm_test_epi8_mask(flags, flags);
    const __m512i j = _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(j0 + k)), lanes);
    _mm512_storeu_si512(out + found, _mm512_maskz_compress_epi32(kept, j));  // found <= k: inside out[0, n)
    found += static_cast<std::uint32_t>(__builtin_popcount(kept));
  }
#endif
  for (; k < n; ++k) {
    out[found] = j0 + k;
    found += keep[k];  // the next candidate overwrites this one unless it is kept
  }
  return found;
}

// Particle i (at xi = x_i - shift, with support^2 Hi2) against particles [j0, j_end): the inner
// loop of every neighbour loop. Candidates are tested a block at a time without a branch (in a
// run about three in four are out of reach, an unpredictable branch each) and those in reach are
// listed; a full list is run first. (A row without pairs never loads i's sums: a quarter of all
// rows on Sedov 3D and the 10^5 clump, 5% on the box; 10-21 candidates a row, 22-24% of them in
// reach.)
template <class I>
[[gnu::always_inline]] inline void pair_row(const I& it, std::uint32_t i, const std::array<double, I::dim>& xi,
                                            double Hi2, bool active_i, std::uint32_t j0, std::uint32_t j_end,
                                            bool same_cell, PairList& list, const std::array<double, I::dim>& shift) {
  constexpr int D = I::dim;
  constexpr double g2 = I::support2;
  constexpr std::uint32_t block = test_block;
  static_assert(block <= pair_batch);
  for (std::uint32_t jb = j0; jb < j_end; jb += block) {
    if (list.n + block > pair_batch) run_pairs(it, list, shift);
    const std::uint32_t stop = std::min(j_end, jb + block);
    // The tests in SIMD lanes, then the kept candidates packed.
    std::uint8_t keep[block];
    for (std::uint32_t j = jb; j < stop; ++j) {
      double r2 = 0;
      for (int d = 0; d < D; ++d) {
        const double dx = xi[d] - it.x[d][j];
        r2 += dx * dx;
      }
      // (A one-sided gather never reads j's h: a neighbouring ghost may be writing it.)
      bool k = r2 < Hi2;
      if constexpr (I::j_support) k |= r2 < g2 * it.h[j] * it.h[j];
      // (a symmetric row starts after i; an active row meets every j, so the test needs no flag)
      if constexpr (!I::symmetric) k &= !(same_cell && j == i);
      k &= active_i || it.active(j);
      keep[j - jb] = k;
    }
    const std::uint32_t found = pack_kept(keep, stop - jb, jb, list.j + list.n);
    // i written eight at a time, past found up to a multiple of eight: one vector store each
    // (block divides by eight, and the list has room for a whole block).
    static_assert(block % 8 == 0);
    for (std::uint32_t k = 0; k < found; k += 8)
      for (std::uint32_t l = 0; l < 8; ++l) list.i[list.n + k + l] = i;
    list.n += found;
  }
}

// Whether particle i at xi can reach anything in the box far (with its own support or, if the
// interaction counts them, the box's supports).
template <class I> [[gnu::always_inline]] inline bool out_of_reach(const std::array<double, I::dim>& xi, double Hi2,
                                                                   const Bounds<I::dim>& far) {
  const double s = far.support;  // squared in double: the float's square could round below it
  return gap2<I::dim>(xi, far) >= std::max(Hi2, I::j_support ? s * s : 0.0);
}

// The same for an inactive particle, which meets only far's active particles (time bins).
template <class I>
[[gnu::always_inline]] inline bool out_of_active_reach(const std::array<double, I::dim>& xi, double Hi2,
                                                       const Bounds<I::dim>& far) {
  const double s = far.active_support;
  const double s2 = I::j_support ? s * s : 0.0;
  return gap2<I::dim>(xi, far.active_lo, far.active_hi) >= std::max(Hi2, s2);
}

// The rows of pair_loop, listed (and run whenever the list fills).
template <class I>
void pair_rows(const I& it, Range ci, Range cj, const std::array<double, I::dim>& shift, bool same_cell,
               const Bounds<I::dim>* far, PairList& list) {
  constexpr std::uint32_t block = test_block;
  for (std::uint32_t ib = ci.begin; ib < ci.end; ib += block) {
    const std::uint32_t stop = std::min(ci.end, ib + block);
    // Which rows can meet cj at all, tested in SIMD lanes before any row runs.
    std::uint8_t needed[block];
    for (std::uint32_t i = ib; i < stop; ++i) needed[i - ib] = I::symmetric || it.active(i);
    if (far)
      for (std::uint32_t i = ib; i < stop; ++i) {
        const std::array<double, I::dim> xi = shifted(it, i, shift);
        const double Hi2 = I::support2 * it.h[i] * it.h[i];
        const bool reach = !out_of_reach<I>(xi, Hi2, *far);
        const bool active_reach = !out_of_active_reach<I>(xi, Hi2, *far);
        needed[i - ib] &= reach & (it.active(i) | active_reach);
      }
    for (std::uint32_t i = ib; i < stop; ++i) {
      if (!needed[i - ib]) continue;
      const std::array<double, I::dim> xi = shifted(it, i, shift);
      const double Hi2 = I::support2 * it.h[i] * it.h[i];
      pair_row(it, i, xi, Hi2, it.active(i), (same_cell && I::symmetric) ? i + 1 : cj.begin, cj.end, same_cell,
               list, shift);
    }
  }
}

// pair_loop visits (i in ci, j in cj) with x_j + shift. With same_cell (ci == cj, zero shift) each
// pair is visited once when symmetric and i never meets itself. With far, the bounds of cj,
// particles i out of reach of all of cj are skipped.
template <class I>
void pair_loop(const I& it, Range ci, Range cj, const std::array<double, I::dim>& shift, bool same_cell,
               const Bounds<I::dim>* far = nullptr) {
  PairList list;
  pair_rows(it, ci, cj, shift, same_cell, far, list);
  run_pairs(it, list, shift);
}

// A neighbouring cell seen from a particle: its tree's root and the shift of its periodic image.
template <int D> struct NeighbourCell {
  std::uint32_t root;
  std::array<double, D> shift;
};

// The 3^D cells around cell c (the ghost's gather reach), non-empty ones only, in stencil order.
template <int D> void stencil_cells(const CellGrid<D>& grid, int c, std::vector<NeighbourCell<D>>& out) {
  out.clear();
  for (const auto& [cn, shift] : grid.stencil(c))
    if (grid.cell_begin(cn) < grid.cell_end(cn)) out.push_back({grid.root(cn), shift});
}

// Particle i at xi against the leaves of node k within its reach, in tree order.
template <class I>
void gather_node(const I& it, std::uint32_t i, const std::array<double, I::dim>& xi, double Hi2, PairList& list,
                 const std::array<double, I::dim>& shift, const CellGrid<I::dim>& grid,
                 const std::vector<Bounds<I::dim>>& bounds, std::uint32_t k, bool same_cell) {
  if (out_of_reach<I>(xi, Hi2, bounds[k])) return;
  const TreeNode& t = grid.node(k);
  if (t.leaf()) {
    pair_row(it, i, xi, Hi2, true, t.begin, t.end, same_cell, list, shift);
    return;
  }
  for (std::uint32_t ch = t.first_child; ch < t.first_child + t.children; ++ch)
    gather_node(it, i, xi, Hi2, list, shift, grid, bounds, ch, same_cell);
}

// One active particle against its stencil's cells with a one-sided interaction (the ghost's
// gather): the same pairs, in the same order, as pair_loop over each leaf in reach in turn.
// (i's sums are stored and loaded again between cells: the same values.)
template <class I>
void gather_loop(const I& it, std::uint32_t i, const CellGrid<I::dim>& grid, const std::vector<Bounds<I::dim>>& bounds,
                 const std::vector<NeighbourCell<I::dim>>& cells) {
  static_assert(!I::symmetric, "a gather updates one particle");
  const double Hi2 = I::support2 * it.h[i] * it.h[i];
  PairList list;
  for (const NeighbourCell<I::dim>& nb : cells) {
    gather_node(it, i, shifted(it, i, nb.shift), Hi2, list, nb.shift, grid, bounds, nb.root,
                nb.shift == std::array<double, I::dim>{});
    run_pairs(it, list, nb.shift);
  }
}

// The leaf pairs of two cells' trees within reach, as a task body runs them (SWIFT's recursion
// into sub-cell pairs): node pairs whose boxes are farther apart than the larger of their kernel
// supports are skipped whole, and so, with time bins, are node pairs without an active particle.
// The first node is split down to its leaves, then the second: a fixed order, and where the trees
// are one level deep the order of the sub-cell pairs the grid had before.
template <int D, class F> class LeafPairs {
 public:
  LeafPairs(const CellGrid<D>& grid, const std::vector<Bounds<D>>& bounds, bool bins, F& f)
      : grid_(grid), bounds_(bounds), bins_(bins), f_(f) {}

  void run(const CellPair<D>& cp) {
    if (cp.is_self()) self(grid_.root(cp.ci));
    else pair(grid_.root(cp.ci), grid_.root(cp.cj), cp.shift);
  }

  // The pairs within node k, and between nodes ka and kb (x_kb + shift).
  void self(std::uint32_t k) {
    if (bins_ && bounds_[k].active == 0) return;
    const TreeNode& t = grid_.node(k);
    if (t.leaf()) {
      if (t.begin < t.end) f_(Range{t.begin, t.end}, Range{t.begin, t.end}, true, nullptr);
      return;
    }
    const std::uint32_t end = t.first_child + t.children;
    for (std::uint32_t a = t.first_child; a < end; ++a) {
      self(a);
      for (std::uint32_t b = a + 1; b < end; ++b) pair(a, b, {});
    }
  }

  void pair(std::uint32_t ka, std::uint32_t kb, const std::array<double, D>& shift) {
    const Bounds<D>& ba = bounds_[ka];
    const Bounds<D>& bb = bounds_[kb];
    if (bins_ && ba.active == 0 && bb.active == 0) return;
    const double reach = std::max(ba.support, bb.support);
    if (gap2<D>(ba, bb, shift) >= reach * reach) return;
    // With one side inactive, only its pairs with the other side's active particles count.
    if (bins_ && ba.active == 0) {
      const double r = std::max(ba.support, bb.active_support);
      if (gap2<D>(ba.lo, ba.hi, bb.active_lo, bb.active_hi, shift) >= r * r) return;
    } else if (bins_ && bb.active == 0) {
      const double r = std::max(ba.active_support, bb.support);
      if (gap2<D>(ba.active_lo, ba.active_hi, bb.lo, bb.hi, shift) >= r * r) return;
    }
    const TreeNode& ta = grid_.node(ka);
    const TreeNode& tb = grid_.node(kb);
    if (!ta.leaf()) {
      for (std::uint32_t ch = ta.first_child; ch < ta.first_child + ta.children; ++ch) pair(ch, kb, shift);
    } else if (!tb.leaf()) {
      for (std::uint32_t ch = tb.first_child; ch < tb.first_child + tb.children; ++ch) pair(ka, ch, shift);
    } else {
      f_(Range{ta.begin, ta.end}, Range{tb.begin, tb.end}, false, &bb);
    }
  }

 private:
  const CellGrid<D>& grid_;
  const std::vector<Bounds<D>>& bounds_;
  bool bins_;
  F& f_;
};

}  // namespace sphtask::tasks
