#pragma once
// Everything a solver holds, for one scheme S (a Scheme<K> of schemes/<name>/scheme.hpp): the
// particles, the scheme, the time bins, the cell grid with its tree nodes' bounds, the blocks'
// slots, and the context of the fire in progress. The solver's parts (node bodies, grid policy,
// diagnostics, checkpoints) are functions of it.
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "tasks/cells/cell_bounds.hpp"
#include "tasks/cells/cell_grid.hpp"
#include "tasks/comm/comm.hpp"
#include "tasks/comm/domain.hpp"
#include "tasks/loops/limiter.hpp"
#include "tasks/loops/pair_loop.hpp"
#include "tasks/physics/kernel.hpp"
#include "tasks/solver/hydro_solver.hpp"
#include "tasks/solver/step_context.hpp"
#include "tasks/solver/time_bins.hpp"

namespace sphtask::tasks {

template <class S> struct SolverState {
  using K = typename S::Kernel;
  static constexpr int D = K::dim;
  using Store = typename S::Store;

  SolverState(Store particles, const HydroParams& params)
      : prm(params), p(std::move(particles)), scheme(p, prm), total_particles(p.size()) {}
  SolverState(const SolverState&) = delete;  // the scheme refers to p

  HydroParams prm;
  Store p;
  S scheme;
  TimeBins clock;
  std::unique_ptr<CellGrid<D>> grid;
  std::vector<Bounds<D>> bounds;             // per tree node: written by drift (boxes) and ghost (supports)
  std::vector<BlockSlot> slots;
  std::vector<std::vector<int>> neighbours;  // the blocks within one block of each block
  std::vector<std::uint8_t> active_before;   // blocks active in the last step (they open new steps)
  double h_cell_limit = 0;                   // the largest h the cells allow (the predictions use it)
  int graph_builds = 0;
  StepContext ctx;                           // of the fire in progress: constant during it
  Domain domain;                             // which blocks this rank updates (solver/distribution.hpp)
  std::vector<std::uint8_t> needed_before;   // blocks the last fire needed (their halo copies are stale)
  std::vector<double> work;                  // per block: particle updates since the last partition
  int repartitions = 0;
  // Across ranks, once spread (distribution.hpp): a rank holds its blocks and their halo, and
  // each particle's place in the order one rank holding every particle would give it.
  std::size_t total_particles;
  bool spread = false;
  std::vector<std::uint64_t> place;
  std::vector<std::uint8_t> held;            // which double columns a particle's record carries
  // The exchanges' buffers, one per rank, kept from one exchange to the next: on this machine a
  // fresh page costs a fault at its first touch (new buffers made the 48^3 box's steps at 4 ranks
  // 1.6x as long).
  std::vector<Bytes> send_buffers, recv_buffers;
  Column sort_scratch;                       // (redistribution.hpp's, kept for the same reason)
  std::pair<std::vector<Bytes>&, std::vector<Bytes>&> buffers() {
    send_buffers.resize(domain.ranks);
    recv_buffers.resize(domain.ranks);
    for (Bytes& b : send_buffers) b.clear();
    for (Bytes& b : recv_buffers) b.clear();
    return {send_buffers, recv_buffers};
  }

  Range block_range(int b) const { return {grid->block_begin(b), grid->block_end(b)}; }
  LimiterParams limiter() const {
    return {!prm.global_time_step ? prm.max_bin_difference : -1, physics::kernel_gamma<K> * prm.cfl, clock.tick};
  }
  BinLimits bin_limits() const { return {prm.dt_max, prm.max_bin_difference}; }
};

}  // namespace sphtask::tasks
