#pragma once
// What one fire of the graph reads and writes besides the particles: the step's context, made
// by the host before the fire and constant during it, and one slot per block that the block's
// nodes write (one writer per field per fire, padded against false sharing).
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

namespace sphtask::tasks {

struct StepContext {
  std::int64_t step = 0;         // numbers the step in diagnostics
  double t_end = 0, dt = 0;      // the step ends at t_end, dt after it began
  bool sync = false;             // every particle's step ends here (cut short at an output time)
  bool bins = true;              // individual time steps (else one shared bin)
  bool first_pass = false;       // the pass at dt = 0 that makes rho^0, a^0, Adot^0 and dt^0
  std::int64_t ti_cur = 0;       // the step's start in ticks
  std::int64_t ti_end = 0;       // its end in ticks (the largest tick when sync)
  double ti_sync = 0;            // its end in ticks, fractional when it ends at an output time
  int global_bin = 0;            // the shared bin (without individual time steps)
  double h_cell_limit = 0;       // the largest h the cells can serve this step
  // Per block: has particles to update (active), opens new steps (starting), or must be drifted,
  // predicted and bounded because an active block is next to it (needed).
  std::vector<std::uint8_t> block_active, block_needed, block_starting;
};

struct GhostReport {
  int max_iterations = 0;         // most density evaluations any particle of the block needed
  std::uint32_t recomputed = 0;   // particle-evaluations done by the gather
  std::uint32_t capped = 0;       // particles whose h was held at the cell limit
  std::uint32_t extrapolated = 0; // particles whose last Newton step was taken without one
  std::int64_t failed = -1;       // first particle that did not converge (index), or -1
  double failed_h = 0, failed_wcount = 0;
};

// (A checkpoint saves each field as an array over the blocks: checkpoint.hpp's for_each_slot_field
// lists them all.)
struct alignas(64) BlockSlot {
  double drift_since_sort = 0;  // bound on any particle's displacement since the last sort
  double predicted_to = 0;      // time the block's h, rho and pressure terms were predicted to
  GhostReport ghost;
  std::int64_t next_end = 0;    // earliest tick at which a particle's step ends
  int min_bin = 0, max_bin = 0; // bins in the block (valid where next_end is)
  std::uint32_t active = 0;     // particles updated in this step
  double h_max = 0, v_max = 0, a_max = 0;
  std::int64_t bad = -1;        // first particle with a non-finite or unphysical value
  std::int64_t slow = -1;       // first particle whose time step fell below dt_min
  double slow_dt = 0;
};
static_assert(std::is_trivially_copyable_v<BlockSlot>, "the host copies block slots");

}  // namespace sphtask::tasks
