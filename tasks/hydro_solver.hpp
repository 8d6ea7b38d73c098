#pragma once
// The hydro solver: particles, cell grid and task graph for one dimension (a template parameter
// inside, chosen once from the IC), behind a dimension-free interface for the engine.
// It decides when to re-sort particles into cells and when the grid (and so the graph) must
// change; the engine decides the time step, outputs and everything about the run.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tasks/particles.hpp"
#include "tasks/physics/hydro.hpp"
#include "tasks/physics/potential.hpp"
#include "tasks/task_graph.hpp"

namespace sphtask::tasks {

// Numerical trouble at run time; the message names the step, the particle and the quantity.
struct PhysicsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class KernelType { cubic_spline, quintic_spline, wendland_c2 };
enum class ViscosityModel { constant, balsara, morris_monaghan };

struct HydroParams {
  int dimension = 3;
  std::array<double, 3> box{1, 1, 1};
  bool periodic = true;              // false: open boundaries (cells cover the particles)
  KernelType kernel = KernelType::cubic_spline;
  double gamma = 5.0 / 3.0;
  double eta = 1.2348;               // resolution_eta: h = eta (m / rho)^(1/D)
  double h_tolerance = 1e-4;
  int max_ghost_iterations = 30;
  double h_max = std::numeric_limits<double>::infinity();
  double cfl = 0.1;
  double max_volume_change = 1.4;    // per step, as SWIFT's SPH:max_volume_change
  // Viscosity: constant alpha; alpha times the Balsara factor (Gadget-2, the default); or a
  // per-particle alpha evolved by the Morris-Monaghan switch, times the Balsara factor.
  ViscosityModel viscosity = ViscosityModel::balsara;
  double alpha = 0.8;
  physics::ViscositySwitch alpha_switch;
  physics::ViscosityParams viscosity_params;
  double conduction_alpha = 0;       // artificial conduction (Price 2008); 0: off
  physics::ExternalPotential potential;
  // Time steps: individual power-of-two bins (default) or one shared bin; the limiter keeps
  // neighbours within max_bin_difference bins of each other (Saitoh & Makino 2009; < 0: off).
  double time_begin = 0;
  bool global_time_step = false;
  int max_bin_difference = 2;
  double dt_min = 0, dt_max = std::numeric_limits<double>::infinity();
  int block_particles = 256;         // target particles per block (task granularity)
  double cell_margin = 1.25;         // new cells are this much wider than the largest support
};

struct StepReport {
  double time = 0;                   // after the step
  double dt = 0;                     // the step's length (the time all active particles moved on)
  double dt_next = 0;                // the next step's length as the bins stand
  std::uint64_t updated = 0;         // particles whose step ended here
  bool synchronised = false;         // every particle's step ended here
  int min_bin = 0, max_bin = 0;      // time bins in use after the step
  std::int64_t dt_limiter_id = -1;   // particle with the shortest time step
  int ghost_iterations = 0;          // most density evaluations any particle needed
  std::uint64_t ghost_recomputed = 0;
  std::uint64_t h_capped = 0;        // particles held at the largest h the cells allow
  bool sorted = false, regridded = false;
  double h_max = 0;
};

struct GridInfo {
  std::array<int, 3> cells{1, 1, 1}, blocks{1, 1, 1};
  double cell_width = 0;
  std::size_t pair_tasks = 0;
  GraphCounts graph;
  std::size_t graph_nodes = 0;
  int graph_builds = 0;
};

// A solver's whole state as named byte strings (a checkpoint's content).
using SolverState = std::map<std::string, std::vector<std::byte>>;

class HydroSolver {
 public:
  virtual ~HydroSolver() = default;
  // Everything the next steps depend on: particles in their order, the cell grid and its ranges,
  // the time line and the blocks' summaries; restore_hydro_solver() continues bit for bit.
  virtual SolverState save() const = 0;
  // The first pass at dt = 0: rho^0, h^0, then A^0 from u (unless the IC gave entropies),
  // a^0, Adot^0 and dt^0. Call once, before step().
  virtual StepReport initialise(bool entropy_given) = 0;
  // Only the cell grid and the graph of the first pass (for a dry run); fires nothing.
  virtual void prepare() = 0;
  // One step: every particle whose time step ends first (or, if t_limit comes before that,
  // every particle, cut short to end exactly at t_limit) is kicked, drifted, and updated; the
  // others are drifted and predicted. `step` numbers it in diagnostics.
  virtual StepReport step(double t_limit, std::int64_t step, bool record_timeline) = 0;

  virtual const Particles& particles() const = 0;
  virtual double kernel_gamma() const = 0;  // H / h of the kernel in use
  virtual GridInfo grid_info() const = 0;
  virtual const std::vector<TaskRecord>& timeline() const = 0;
  virtual const std::vector<std::vector<std::size_t>>& graph_successors() const = 0;
  // Particles each node works on (its block, or the blocks its pair task touches), by node.
  virtual std::vector<std::size_t> node_particles() const = 0;
};

// Particles need x, v, m, h, id, and u (or A when entropy_given) stored in A.
std::unique_ptr<HydroSolver> make_hydro_solver(Particles particles, const HydroParams& params);

// A solver continuing from save(); params must be those it was saved with. Throws
// std::invalid_argument when the state is incomplete or does not fit the parameters.
std::unique_ptr<HydroSolver> restore_hydro_solver(const SolverState& state, const HydroParams& params);

}  // namespace sphtask::tasks
