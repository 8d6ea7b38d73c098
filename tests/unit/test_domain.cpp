// The blocks' owners and halos across ranks (tasks/comm/domain.hpp), against the obvious
// definitions: every pair task and every ghost stencil of a rank's blocks reads only blocks the
// rank keeps; what one rank sends another is what that one expects; the partition covers every
// block and balances the weights as METIS promises.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "tasks/cells/cell_grid.hpp"
#include "tasks/comm/domain.hpp"

using namespace sphtask::tasks;

namespace {

std::vector<std::vector<int>> neighbours_of(const CellGrid<3>& grid) {
  std::vector<std::vector<int>> out;
  for (int b = 0; b < grid.num_blocks(); ++b) out.push_back(grid.block_neighbours(b));
  return out;
}

int block_of_cell(const CellGrid<3>& grid, int c) {
  int b = 0;
  while (grid.block_first_cell(b + 1) <= c) ++b;
  return b;
}

void check_partition(const CellGrid<3>& grid, const std::vector<double>& weights, int parts) {
  const auto neighbours = neighbours_of(grid);
  const std::vector<int> owner = partition_blocks(neighbours, weights, parts);
  REQUIRE(owner.size() == weights.size());
  std::vector<double> load(parts, 0);
  for (std::size_t b = 0; b < owner.size(); ++b) {
    REQUIRE(owner[b] >= 0);
    REQUIRE(owner[b] < parts);
    load[owner[b]] += weights[b];
  }
  // Balance: METIS's k-way partition allows 3% over the mean by default (ufactor 30), and no
  // partition can do better than the heaviest block allows; the runs of blocks of the build
  // without METIS are within one block of the mean.
  const double mean = std::accumulate(load.begin(), load.end(), 0.0) / parts;
  const double heaviest = *std::max_element(weights.begin(), weights.end());
  CHECK(*std::max_element(load.begin(), load.end()) <= 1.03 * mean + heaviest);
  CHECK(*std::min_element(load.begin(), load.end()) > 0);

  std::vector<Domain> d;
  for (int r = 0; r < parts; ++r) d.push_back(make_domain(owner, neighbours, r, parts));
  for (int r = 0; r < parts; ++r) {
    for (int q = 0; q < parts; ++q) CHECK(d[r].send[q] == d[q].recv[r]);  // the same blocks, the same order
    // Every pair task that touches a block of r's: r keeps every block it touches.
    for (const PairTask<3>& t : grid.pair_tasks()) {
      const bool mine = std::any_of(t.touched.begin(), t.touched.end(), [&](int b) { return owner[b] == r; });
      if (mine)
        for (int b : t.touched) CHECK(d[r].kept[b]);
    }
    // Every ghost gather of a cell of r's: its stencil's cells are in blocks r keeps.
    for (int c = 0; c < grid.num_cells(); ++c)
      if (owner[block_of_cell(grid, c)] == r)
        for (const auto& [n, shift] : grid.stencil(c)) CHECK(d[r].kept[block_of_cell(grid, n)]);
    // And nothing more: a kept block is r's or next to one of r's.
    for (int b = 0; b < grid.num_blocks(); ++b) {
      bool near = owner[b] == r;
      for (int n : neighbours[b]) near = near || owner[n] == r;
      CHECK(d[r].kept[b] == near);
      CHECK(std::binary_search(d[0].keepers[b].begin(), d[0].keepers[b].end(), r) == near);  // the same on every rank
      CHECK(d[r].mine[b] == (owner[b] == r));
    }
  }
}

}  // namespace

TEST_CASE("blocks over ranks: owners, halos and send lists agree with the pair tasks and stencils") {
  const CellGrid<3> grid(std::array<double, 3>{1, 1, 1}, 0.1, 40000, 300);  // 10^3 cells, a few hundred blocks
  REQUIRE(grid.num_blocks() > 8);
  INFO("partitioned by METIS: " << partitioned_by_metis() << ", blocks " << grid.num_blocks());
  const std::vector<double> uniform(grid.num_blocks(), 1.0);
  // A Sedov-like load: blocks near the centre 100 times heavier.
  std::vector<double> centred(grid.num_blocks());
  for (int b = 0; b < grid.num_blocks(); ++b) centred[b] = b % 7 == 3 ? 100.0 : 1.0;
  for (int parts : {1, 2, 3, 4, 7}) {
    CAPTURE(parts);
    check_partition(grid, uniform, parts);
    check_partition(grid, centred, parts);
  }
}

TEST_CASE("more ranks than blocks: one block each, the rest own nothing") {
  const CellGrid<3> grid(std::array<double, 3>{1, 1, 1}, 0.5, 64, 1000);
  const int nb = grid.num_blocks();
  const std::vector<int> owner = partition_blocks(neighbours_of(grid), std::vector<double>(nb, 1.0), nb + 2);
  for (int b = 0; b < nb; ++b) CHECK(owner[b] == b);
}
