// The neighbour loops: a symmetric pair equals its two one-sided halves bit for bit, and the
// cell-grid pair tasks sum exactly the pairs the O(N^2) reference finds (testSymmetry /
// test27cells in SWIFT's test suite, SPH-EXA's brute-force neighbour check).
#include <doctest/doctest.h>

#include <algorithm>
#include <random>

#include "../support/brute_force.hpp"
#include "../support/random_particles.hpp"
#include "tasks/cells/cell_grid.hpp"
#include "tasks/cells/cell_tree.hpp"
#include "tasks/loops/density_interaction.hpp"
#include "tasks/loops/pair_task_loop.hpp"
#include "tasks/schemes/gadget2/scheme.hpp"

using namespace sphtask;
using tasks::Range;
using test::clear_force_outputs;
using test::Store;

namespace {

// The density and Gadget-2 force interactions, symmetric or one-sided, without time bins.
template <class K, bool Symmetric> tasks::DensityInteraction<K, Symmetric, true, false> density(Store& p) {
  return tasks::DensityInteraction<K, Symmetric, true, false>(p);
}
template <class K, bool Symmetric, bool Conduction>
tasks::gadget2::Force<K, Symmetric, Conduction, false> force(Store& p, double conduction_alpha) {
  const tasks::gadget2::ForceTerms<K, Conduction> terms(p, physics::ViscosityParams{3.0}, conduction_alpha);
  return {p, p.Adot, tasks::LimiterParams{}, terms};
}


template <int D> void clear_density_sums(Store& p) {
  const tasks::DensityInteraction<physics::CubicSpline<D>, true, true, false> sums(p);
  for (std::size_t i = 0; i < p.size(); ++i) sums.clear(i);
}

// Equal to round-off: |a - b| <= 1e-11 (scale + max(|a|, |b|)); zeros compare equal.
bool close(double a, double b, double scale = 0) {
  return std::fabs(a - b) <= 1e-11 * (scale + std::max(std::fabs(a), std::fabs(b)));
}

// The density sums, then the force outputs, of two stores are identical bit for bit.
void require_same_density(const Store& a, const Store& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    REQUIRE(a.rho[i] == b.rho[i]);
    REQUIRE(a.rho_dh[i] == b.rho_dh[i]);
    REQUIRE(a.wcount[i] == b.wcount[i]);
    REQUIRE(a.wcount_dh()[i] == b.wcount_dh()[i]);
    REQUIRE(a.div_v[i] == b.div_v[i]);
    for (int d = 0; d < 3; ++d) REQUIRE(a.curl_v()[d][i] == b.curl_v()[d][i]);
  }
}
void require_same_force(const Store& a, const Store& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int d = 0; d < 3; ++d) REQUIRE(a.a[d][i] == b.a[d][i]);
    REQUIRE(a.Adot[i] == b.Adot[i]);
    REQUIRE(a.v_sig[i] == b.v_sig[i]);
  }
}

// Conduction needs the predicted u and P of every particle.
void add_conduction_inputs(Store& p) {
  p.allocate_optional("u_pred");
  p.allocate_optional("P");
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.u_pred[i] = 1 + std::fmod(0.37 * static_cast<double>(i), 1.0);
    p.P[i] = 0.5 + std::fmod(0.61 * static_cast<double>(i), 1.0);
  }
}

template <class K, bool Conduction> void symmetric_equals_two_one_sided() {
  constexpr int D = K::dim;
  // Two cells' worth of particles in a small box so that most pairs interact.
  Store sym = test::random_particles<D>(120, {1, 1, 1}, 7, 0.8);
  for (std::size_t i = 0; i < sym.size(); ++i) sym.h[i] *= 1.5;
  if (Conduction) add_conduction_inputs(sym);
  clear_density_sums<D>(sym);
  Store one = sym;
  const Range ci{0, 70}, cj{70, 120};
  const std::array<double, D> zero{};

  // A pair of cells, then a cell with itself on top of the pair sums.
  tasks::pair_loop(density<K, true>(sym), ci, cj, zero, false);
  tasks::pair_loop(density<K, false>(one), ci, cj, zero, false);
  tasks::pair_loop(density<K, false>(one), cj, ci, zero, false);
  require_same_density(sym, one);
  tasks::pair_loop(density<K, true>(sym), ci, ci, zero, true);
  tasks::pair_loop(density<K, false>(one), ci, ci, zero, true);
  require_same_density(sym, one);

  clear_force_outputs(sym);
  clear_force_outputs(one);
  tasks::pair_loop(force<K, true, Conduction>(sym, 1.0), ci, cj, zero, false);
  tasks::pair_loop(force<K, false, Conduction>(one, 1.0), ci, cj, zero, false);
  tasks::pair_loop(force<K, false, Conduction>(one, 1.0), cj, ci, zero, false);
  require_same_force(sym, one);
  tasks::pair_loop(force<K, true, Conduction>(sym, 1.0), ci, ci, zero, true);
  tasks::pair_loop(force<K, false, Conduction>(one, 1.0), ci, ci, zero, true);
  require_same_force(sym, one);

  // Not a vacuous comparison: most particles have neighbours.
  std::size_t with_neighbours = 0;
  for (std::size_t i = 0; i < sym.size(); ++i) with_neighbours += sym.wcount[i] > 0;
  CHECK(with_neighbours > sym.size() * 9 / 10);
}

// Runs every pair task of the grid in chain order, like one fire of the graph's density and force
// phases, and compares with the brute-force sums.
// open: the grid covers only the middle of the box (particles outside it sort into the edge
// cells), and nothing wraps.
template <class K, bool Conduction = false>
void grid_equals_brute_force(std::size_t n, std::array<double, 3> box, unsigned seed, bool open = false) {
  constexpr int D = K::dim;
  Store p = test::random_particles<D>(n, box, seed);
  if (Conduction) add_conduction_inputs(p);
  clear_density_sums<D>(p);
  const double h_max = *std::max_element(p.h.begin(), p.h.end());
  tasks::GridRegion region{{}, box, true};
  if (open) {
    region = {{}, {}, false};
    for (int d = 0; d < D; ++d) {
      region.lo[d] = 0.2 * box[d];
      region.size[d] = 0.6 * box[d];
    }
  }
  tasks::CellGrid<D> grid(region, physics::kernel_gamma<K> * h_max, n, 64);
  grid.sort(p);
  const double conduction_alpha = Conduction ? 1.0 : 0.0;
  // What a step does: boxes and supports per tree node, then all density tasks, the ghost's
  // clearing of the force outputs, then (the force reads rho) all force tasks.
  std::vector<tasks::Bounds<D>> bounds(grid.node_count());
  for (int c = 0; c < grid.num_cells(); ++c) tasks::bound_cell_tree<K>(p, grid, c, bounds, false);
  for (const auto& task : grid.pair_tasks()) tasks::pair_task_loop(density<K, true>(p), grid, bounds, task, false);
  const std::array<double, 3> images = open ? std::array<double, 3>{} : box;
  const auto rho = test::density_brute<K>(p, images);
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < n; ++i) {
    REQUIRE(close(p.rho[i], rho[i].rho));
    REQUIRE(close(p.wcount[i], rho[i].wcount));
    REQUIRE(close(p.wcount_dh()[i], rho[i].wcount_dh, D * rho[i].wcount));
    REQUIRE(close(p.rho_dh[i], rho[i].rho_dh, D * rho[i].rho));  // terms of both signs
    REQUIRE(close(p.div_v[i], rho[i].div_v, rho[i].rho));
    for (int k = 0; k < physics::curl_components<D>; ++k)
      REQUIRE(close(p.curl_v()[D == 2 ? 2 : k][i], rho[i].curl_v[k], rho[i].rho));
    pairs += p.wcount[i] > 0;
  }
  clear_force_outputs(p);
  for (const auto& task : grid.pair_tasks())
    tasks::pair_task_loop(force<K, true, Conduction>(p, conduction_alpha), grid, bounds, task, false);
  const auto force = test::force_brute<K, Conduction>(p, images, 3.0, conduction_alpha);
  for (std::size_t i = 0; i < n; ++i) {
    double a_scale = 0;
    for (int d = 0; d < D; ++d) a_scale = std::max(a_scale, std::fabs(force[i].a[d]));
    for (int d = 0; d < D; ++d) REQUIRE(close(p.a[d][i], force[i].a[d], a_scale));
    REQUIRE(close(p.Adot[i], force[i].adot));
    REQUIRE(close(p.v_sig[i], force[i].v_sig));
  }
  CHECK(pairs > n / 2);
}

// With time bins the loops skip whatever cannot reach an active particle (node pairs, leaves and
// rows, by the active particles' own boxes and supports): the active particles' sums must be
// those of the loop over all particles, bit for bit, and the inactive ones' left as they were.
// Half the particles sit in a clump a tenth across, with h a tenth as large, so the cells (sized
// for the largest h) hold trees several levels deep; the active ones are dense on one side.
template <class K> void bins_equal_all_active(std::size_t n, unsigned seed) {
  constexpr int D = K::dim;
  const std::array<double, 3> box{1, 1, 1};
  Store base = test::clumped_particles<D>(n, n / 2, seed);
  clear_density_sums<D>(base);
  const double h_max = *std::max_element(base.h.begin(), base.h.end());
  tasks::CellGrid<D> grid(tasks::GridRegion{{}, box, true}, physics::kernel_gamma<K> * h_max, n, 64);
  grid.sort(base);
  std::uint32_t most = 0;
  for (int c = 0; c < grid.num_cells(); ++c) most = std::max(most, grid.cell_end(c) - grid.cell_begin(c));
  CHECK(most > (1u << D) * tasks::leaf_particles<D>);  // a tree deeper than the one split every cell gets
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::size_t active = 0;
  for (std::size_t i = 0; i < n; ++i) {
    base.active[i] = uni(rng) < (base.x[0][i] < 0.5 ? 0.3 : 0.02);
    active += base.active[i];
  }
  REQUIRE(active > n / 20);
  REQUIRE(active < n / 2);

  auto bounds_of = [&](const Store& p, bool bins) {
    std::vector<tasks::Bounds<D>> b(grid.node_count());
    for (int c = 0; c < grid.num_cells(); ++c) tasks::bound_cell_tree<K>(p, grid, c, b, bins);
    return b;
  };
  auto same_density = [](const Store& a, const Store& b, std::size_t i) {
    bool same = a.rho[i] == b.rho[i] && a.rho_dh[i] == b.rho_dh[i] && a.wcount[i] == b.wcount[i] &&
                a.wcount_dh()[i] == b.wcount_dh()[i] && a.div_v[i] == b.div_v[i];
    for (int d = 0; d < 3; ++d) same = same && a.curl_v()[d][i] == b.curl_v()[d][i];
    return same;
  };
  auto same_force = [](const Store& a, const Store& b, std::size_t i) {
    bool same = a.Adot[i] == b.Adot[i] && a.v_sig[i] == b.v_sig[i];
    for (int d = 0; d < 3; ++d) same = same && a.a[d][i] == b.a[d][i];
    return same;
  };

  // Density: all particles, then with bins.
  Store all = base, bins = base;
  const auto all_bounds = bounds_of(all, false);
  for (const auto& task : grid.pair_tasks()) tasks::pair_task_loop(density<K, true>(all), grid, all_bounds, task, false);
  const auto bin_bounds = bounds_of(bins, true);
  for (const auto& task : grid.pair_tasks())
    tasks::pair_task_loop(tasks::DensityInteraction<K, true, true, true>(bins), grid, bin_bounds, task, true);
  std::size_t with_neighbours = 0;
  for (std::size_t i = 0; i < n; ++i) {
    REQUIRE(same_density(bins, base.active[i] ? all : base, i));
    with_neighbours += base.active[i] && all.wcount[i] > 0;
  }
  CHECK(with_neighbours > active / 2);

  // Force, from the same density results, its outputs cleared as the ghost does.
  Store forces = all;
  clear_force_outputs(forces);
  Store all_f = forces, bins_f = forces;
  for (const auto& task : grid.pair_tasks())
    tasks::pair_task_loop(force<K, true, false>(all_f, 0.0), grid, all_bounds, task, false);
  const tasks::gadget2::ForceTerms<K, false> terms(bins_f, physics::ViscosityParams{3.0}, 0.0);
  const tasks::gadget2::Force<K, true, false, true> bin_force{bins_f, bins_f.Adot, tasks::LimiterParams{}, terms};
  for (const auto& task : grid.pair_tasks()) tasks::pair_task_loop(bin_force, grid, bin_bounds, task, true);
  for (std::size_t i = 0; i < n; ++i) REQUIRE(same_force(bins_f, base.active[i] ? all_f : forces, i));
}

}  // namespace

TEST_CASE("with time bins the active particles' sums are those of the loop over all, bit for bit") {
  using namespace physics;
  SUBCASE("2D") { bins_equal_all_active<CubicSpline<2>>(3000, 11); }
  SUBCASE("3D") { bins_equal_all_active<CubicSpline<3>>(6000, 12); }
}

TEST_CASE("a symmetric interaction equals two one-sided ones, bit for bit") {
  using namespace physics;
  symmetric_equals_two_one_sided<CubicSpline<1>, false>();
  symmetric_equals_two_one_sided<CubicSpline<2>, false>();
  symmetric_equals_two_one_sided<CubicSpline<3>, false>();
  symmetric_equals_two_one_sided<QuinticSpline<3>, false>();
  symmetric_equals_two_one_sided<WendlandC2<2>, true>();
  symmetric_equals_two_one_sided<CubicSpline<3>, true>();
}

TEST_CASE("cell-grid pair tasks equal the O(N^2) sums, periodic, particles on the faces") {
  using namespace physics;
  SUBCASE("1D") { grid_equals_brute_force<CubicSpline<1>>(400, {1, 1, 1}, 1); }
  SUBCASE("2D") { grid_equals_brute_force<CubicSpline<2>>(1500, {1, 0.6, 1}, 2); }
  SUBCASE("3D, non-cubic box with 2 cells across one side") {
    grid_equals_brute_force<CubicSpline<3>>(3000, {1, 0.7, 0.4}, 3);
  }
  SUBCASE("3D, a single cell across one side") { grid_equals_brute_force<CubicSpline<3>>(2000, {1, 1, 0.2}, 4); }
  SUBCASE("2D Wendland C2 with conduction") { grid_equals_brute_force<WendlandC2<2>, true>(1500, {1, 1, 1}, 5); }
  SUBCASE("3D quintic spline") { grid_equals_brute_force<QuinticSpline<3>>(2500, {1, 1, 1}, 6); }
  SUBCASE("open boundaries, particles beyond the grid's region") {
    grid_equals_brute_force<CubicSpline<1>>(300, {1, 1, 1}, 7, true);
    grid_equals_brute_force<CubicSpline<2>>(1200, {1, 1, 1}, 8, true);
    grid_equals_brute_force<CubicSpline<3>>(2500, {1, 0.8, 1}, 9, true);
  }
}

TEST_CASE("the pair list covers every neighbouring cell pair once and tasks touch at most 2^D blocks") {
  const std::array<double, 3> box{1, 1, 1};
  tasks::CellGrid<3> grid(box, 0.1, 20000, 200);
  const int cells = grid.num_cells();
  std::size_t pairs = 0, self = 0;
  for (const auto& t : grid.pair_tasks()) {
    CHECK(t.touched.size() <= 8);
    for (const auto& cp : t.pairs) {
      ++pairs;
      self += cp.is_self();
    }
  }
  CHECK(self == static_cast<std::size_t>(cells));
  CHECK(pairs == static_cast<std::size_t>(cells) * 14);
  // every block is touched by at most 2^D tasks (the chain length)
  std::vector<int> touched(grid.num_blocks(), 0);
  for (const auto& t : grid.pair_tasks())
    for (int b : t.touched) ++touched[b];
  CHECK(*std::max_element(touched.begin(), touched.end()) <= 8);
}

// The candidate pack (SIMD compress with AVX-512, a scalar loop otherwise) against a plain filter,
// for every count a test block can hold: full chunks of 16 and every remainder.
TEST_CASE("the pack of kept candidates lists exactly the kept ones, in order") {
  constexpr std::uint32_t block = tasks::test_block;
  std::mt19937 rng(5);
  for (std::uint32_t n = 0; n <= block; ++n)
    for (unsigned every : {1u, 2u, 3u, 17u}) {
      std::uint8_t keep[block];
      std::vector<std::uint32_t> want;
      for (std::uint32_t k = 0; k < n; ++k) {
        keep[k] = rng() % every == 0;
        if (keep[k]) want.push_back(1000 + k);
      }
      std::uint32_t out[block];
      const std::uint32_t found = tasks::pack_kept(keep, n, 1000, out);
      REQUIRE(found == want.size());
      CHECK(std::equal(want.begin(), want.end(), out));
    }
}
