#include "tasks/hydro_solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>

#include "tasks/cell_grid.hpp"
#include "tasks/ghost.hpp"
#include "tasks/interactions.hpp"
#include "tasks/physics/integrator.hpp"
#include "tasks/time_bins.hpp"

namespace sphtask::tasks {

namespace {

// What each block node reports; one writer per field per fire, padded against false sharing.
struct alignas(64) BlockSlot {
  double drift_since_sort = 0;  // bound on any particle's displacement since the last sort
  double predicted_to = 0;      // time the block's h, rho and pressure terms were predicted to
  GhostReport ghost;
  double dt_min = 0;            // shortest time step wanted by a particle updated in the last step
  std::uint32_t dt_particle = 0;
  std::int64_t next_end = 0;    // earliest tick at which a particle's step ends
  int min_bin = 0, max_bin = 0; // bins in the block (valid where next_end is)
  int woken = 0;                // particles the limiter woke up: their steps end at the next step
  std::uint32_t active = 0;     // particles updated in this step
  double h_max = 0, v_max = 0, a_max = 0;
  std::int64_t bad = -1;        // first particle with a non-finite or unphysical value
  int bad_what = 0;             // which value: an index into bad_value_names
  std::int64_t slow = -1;       // first particle whose time step fell below dt_min
  double slow_dt = 0;
};
static_assert(std::is_trivially_copyable_v<BlockSlot>, "block slots are saved byte for byte");

constexpr const char* bad_value_names[] = {"acceleration", "velocity", "density", "entropy", "entropy rate",
                                           "smoothing length", "position (outside the box)"};

// The time line and the rest of a solver's scalar state, saved byte for byte.
struct TimelineState {
  double t0, tick, time;
  std::int64_t ti_cur, ti_next;
  int global_bin;
  double dt_next;
  std::uint32_t dt_limiter;
  double h_cell_limit;  // the largest h the cells allow: the predictions before a sort use it
  int graph_builds;
  // the cell grid
  std::array<double, 3> region_lo, region_size;
  bool periodic;
  double cell_width;
  int block_particles;
  std::uint64_t particles;
};

template <class T> std::vector<std::byte> bytes_of(const T* data, std::size_t n) {
  const auto* b = reinterpret_cast<const std::byte*>(data);
  return {b, b + n * sizeof(T)};
}

template <class T> void restore_from(std::vector<T>& out, const SolverState& s, const std::string& name) {
  const auto it = s.find(name);
  if (it == s.end() || it->second.size() % sizeof(T) != 0)
    throw std::invalid_argument("checkpoint: missing or malformed " + name);
  out.resize(it->second.size() / sizeof(T));
  if (!out.empty()) std::memcpy(out.data(), it->second.data(), it->second.size());  // empty: data() may be null
}

template <class K> class Solver final : public HydroSolver {
  static constexpr int D = K::dim;

 public:
  Solver(Particles particles, const HydroParams& params)
      : prm_(params), p_(std::move(particles)), curl_(params.viscosity != ViscosityModel::constant),
        conduction_(params.conduction_alpha > 0), bins_(!params.global_time_step), t0_(params.time_begin),
        time_(params.time_begin) {
    // Only the fields this scheme uses are allocated.
    if (prm_.viscosity == ViscosityModel::morris_monaghan) p_.allocate_optional("alpha", prm_.alpha_switch.alpha_min);
    if (conduction_) {
      p_.allocate_optional("u_pred");
      p_.allocate_optional("P");
    }
    tick_ = tick_for(first_step_estimate());
    force_params_ = {prm_.viscosity_params, prm_.conduction_alpha, bins_ ? prm_.max_bin_difference : -1,
                     2 * physics::kernel_gamma<K> * prm_.cfl, tick_};
  }

  StepReport initialise(bool entropy_given) override {
    double h_max = *std::max_element(p_.h.begin(), p_.h.end());
    for (int attempt = 0;; ++attempt) {
      regrid(physics::kernel_gamma<K> * h_max * prm_.cell_margin);
      begin_fire(time_, /*sync=*/true);
      initial_ = true;
      entropy_from_u_ = !entropy_given;
      h_cell_limit_ = grid_->min_cell_width() / physics::kernel_gamma<K>;
      graph_->fire(false);
      StepReport rep = report();
      if (rep.h_capped == 0) {
        if (entropy_from_u_) p_.A = p_.A_pred;
        entropy_from_u_ = initial_ = false;
        end_fire();
        rep = report();
        rep.regridded = true;
        return rep;
      }
      // Some h wanted more than the cells allow: start again with wider cells (A still holds u).
      if (attempt == 8) fail_capped();
      h_max = rep.h_max * 2;
    }
  }

  void prepare() override {
    regrid(physics::kernel_gamma<K> * *std::max_element(p_.h.begin(), p_.h.end()) * prm_.cell_margin);
  }

  StepReport step(double t_limit, std::int64_t step, bool record) override {
    using physics::kernel_gamma;
    step_ = step;
    // The step ends when the first particle's time step does, or at t_limit if that comes first:
    // then every step is cut to end there and all particles synchronise.
    const double t_natural = t0_ + static_cast<double>(ti_next_) * tick_;
    const bool sync = t_limit <= t_natural + 1e-14 * std::fabs(t_natural);
    const double t_end = sync ? t_limit : t_natural;
    const double dt = t_end - time_;

    double drifted = 0, h_max = 0, v_max = 0, a_max = 0;
    for (const BlockSlot& s : slots_) {
      drifted = std::max(drifted, s.drift_since_sort);
      h_max = std::max(h_max, s.h_max);
      v_max = std::max(v_max, s.v_max);
      a_max = std::max(a_max, s.a_max);
    }
    const double this_drift = (v_max + 0.5 * a_max * dt) * dt;
    const double support = kernel_gamma<K> * h_max;
    // Room for h to grow 10% in the ghost before the cells would be too small.
    auto fits = [&](double moved) { return 1.1 * support + 2 * moved <= grid_->min_cell_width(); };
    bool sorted = false, regridded = false;
    if (!fits(drifted + this_drift)) {
      sorted = true;
      predict_all();  // particles change blocks: bring every block's predictions to now
      if (!fits(this_drift) || cells_could_halve(support, this_drift) || !inside_region()) {
        regrid(prm_.cell_margin * support + 2 * this_drift);
        regridded = true;
      } else {
        sort();
      }
      drifted = 0;
    }
    begin_fire(t_end, sync);
    h_cell_limit_ = (grid_->min_cell_width() - 2 * (drifted + this_drift)) / kernel_gamma<K>;
    graph_->fire(record);
    // Particles capped at h_cell_limit_ keep fewer neighbours than the target for this one step
    // (reported); their h now fills the cells, so the next step re-grids.
    StepReport rep = report();
    end_fire();
    rep = report();
    rep.dt = dt;
    rep.sorted = sorted;
    rep.regridded = regridded;
    return rep;
  }

  SolverState save() const override {
    SolverState out;
    p_.for_each_field([&](const FieldInfo& info, std::span<const Particles::Column* const> cols) {
      for (std::size_t k = 0; k < cols.size(); ++k)
        out[fmt::format("particles/{}/{}", info.name, k)] = bytes_of(cols[k]->data(), cols[k]->size());
    });
    p_.for_each_integer_field([&](std::string_view name, const auto& col) {
      out[fmt::format("particles/{}", name)] = bytes_of(col.data(), col.size());
    });
    const GridRegion& r = grid_->region();
    const TimelineState t{t0_,         tick_,    time_,        ti_cur_,      ti_next_,
                          global_bin_, dt_next_, dt_limiter_,  h_cell_limit_, graph_builds_, r.lo,
                          r.size,      r.periodic, grid_->requested_width(), grid_->particles_per_block(),
                          grid_->particle_count()};
    out["solver/timeline"] = bytes_of(&t, 1);
    out["solver/cell_ranges"] = bytes_of(grid_->ranges().data(), grid_->ranges().size());
    out["solver/blocks"] = bytes_of(slots_.data(), slots_.size());
    out["solver/blocks_starting"] = bytes_of(block_active_prev_.data(), block_active_prev_.size());
    return out;
  }

  void restore(const SolverState& s) {
    const std::size_t n = p_.size();
    p_.for_each_field([&](const FieldInfo& info, std::span<Particles::Column* const> cols) {
      for (std::size_t k = 0; k < cols.size(); ++k)
        restore_from(*cols[k], s, fmt::format("particles/{}/{}", info.name, k));
    });
    p_.for_each_integer_field([&](std::string_view name, auto& col) {
      restore_from(col, s, fmt::format("particles/{}", name));
    });
    std::vector<TimelineState> t;
    restore_from(t, s, "solver/timeline");
    if (t.size() != 1 || p_.size() != n || t[0].particles != p_.size())
      throw std::invalid_argument("checkpoint: the saved particles do not match its time line");
    const TimelineState& tl = t[0];
    t0_ = tl.t0;
    tick_ = tl.tick;
    time_ = tl.time;
    ti_cur_ = tl.ti_cur;
    ti_next_ = tl.ti_next;
    global_bin_ = tl.global_bin;
    dt_next_ = tl.dt_next;
    dt_limiter_ = tl.dt_limiter;
    h_cell_limit_ = tl.h_cell_limit;
    graph_builds_ = tl.graph_builds - 1;  // build_graph() counts the rebuild below
    force_params_.tick = tick_;
    grid_ = std::make_unique<CellGrid<D>>(GridRegion{tl.region_lo, tl.region_size, tl.periodic}, tl.cell_width,
                                          tl.particles, tl.block_particles);
    std::vector<std::uint32_t> ranges;
    restore_from(ranges, s, "solver/cell_ranges");
    grid_->restore_ranges(std::move(ranges));
    restore_from(slots_, s, "solver/blocks");
    restore_from(block_active_prev_, s, "solver/blocks_starting");
    if (slots_.size() != static_cast<std::size_t>(grid_->num_blocks()) || block_active_prev_.size() != slots_.size())
      throw std::invalid_argument("checkpoint: the saved blocks do not fit the cell grid");
    bounds_.assign(grid_->num_cells() * CellGrid<D>::subcells, Bounds<D>{});
    neighbours_.clear();
    for (int b = 0; b < grid_->num_blocks(); ++b) neighbours_.push_back(grid_->block_neighbours(b));
    build_graph();
  }

  const Particles& particles() const override { return p_; }
  double kernel_gamma() const override { return physics::kernel_gamma<K>; }
  const std::vector<TaskRecord>& timeline() const override { return graph_->records(); }
  const std::vector<std::vector<std::size_t>>& graph_successors() const override { return graph_->successors(); }

  std::vector<std::size_t> node_particles() const override {
    std::vector<std::size_t> out;
    for (const TaskRecord& r : graph_->records()) {
      std::size_t n = 0;
      if (r.kind == TaskKind::density || r.kind == TaskKind::force) {
        for (int b : grid_->pair_tasks()[r.a].touched) n += grid_->block_end(b) - grid_->block_begin(b);
      } else if (r.a >= 0) {
        n = grid_->block_end(r.a) - grid_->block_begin(r.a);
      }
      out.push_back(n);
    }
    return out;
  }

  GridInfo grid_info() const override {
    GridInfo g;
    for (int d = 0; d < D; ++d) {
      g.cells[d] = grid_->cells_per_dim()[d];
      g.blocks[d] = grid_->blocks_per_dim()[d];
    }
    g.cell_width = grid_->min_cell_width();
    g.pair_tasks = grid_->pair_tasks().size();
    g.graph = graph_->counts();
    g.graph_nodes = graph_->num_nodes();
    g.graph_builds = graph_builds_;
    return g;
  }

 private:
  bool cells_could_halve(double support, double moved) const {
    const double w = prm_.cell_margin * support + 2 * moved;
    for (int d = 0; d < D; ++d)
      if (std::floor(grid_->region().size[d] / w) < 2 * grid_->cells_per_dim()[d]) return false;
    return true;
  }

  // Periodic: the box. Open: the particles' bounding box with a margin for them to move into.
  GridRegion region(double min_width) const {
    if (prm_.periodic) return {{}, prm_.box, true};
    GridRegion r{{}, {}, false};
    for (int d = 0; d < D; ++d) {
      const auto [lo, hi] = std::minmax_element(p_.x[d].begin(), p_.x[d].end());
      const double margin = std::max(0.05 * (*hi - *lo), min_width);
      r.lo[d] = *lo - margin;
      r.size[d] = *hi - *lo + 2 * margin;
    }
    return r;
  }

  // Open boundaries: particles that left the grid's region sort into its edge cells, which is
  // correct but slow; re-grid when that happens.
  bool inside_region() const {
    if (prm_.periodic) return true;
    const GridRegion& r = grid_->region();
    for (int d = 0; d < D; ++d) {
      const auto [lo, hi] = std::minmax_element(p_.x[d].begin(), p_.x[d].end());
      if (*lo < r.lo[d] || *hi > r.lo[d] + r.size[d]) return false;
    }
    return true;
  }

  void regrid(double min_width) {
    try {
      grid_ = std::make_unique<CellGrid<D>>(region(min_width), min_width, p_.size(), prm_.block_particles);
    } catch (const std::invalid_argument& e) {
      const auto widest = std::max_element(p_.h.begin(), p_.h.end()) - p_.h.begin();
      throw PhysicsError(fmt::format("step {}: {}: {} has the largest smoothing length", step_, e.what(),
                                     describe(widest)));
    }
    slots_.assign(grid_->num_blocks(), BlockSlot{});
    bounds_.assign(grid_->num_cells() * CellGrid<D>::subcells, Bounds<D>{});
    neighbours_.clear();
    for (int b = 0; b < grid_->num_blocks(); ++b) neighbours_.push_back(grid_->block_neighbours(b));
    sort();
    build_graph();
  }

  // After a sort particles are in other blocks: the blocks' time-step summaries are redone.
  void sort() {
    grid_->sort(p_);
    block_active_prev_.assign(grid_->num_blocks(), 1);  // which blocks hold starting steps is unknown now
    for (int b = 0; b < grid_->num_blocks(); ++b) {
      BlockSlot& s = slots_[b];
      s.drift_since_sort = 0;
      s.predicted_to = time_;
      summarise_bins(b);
      s.h_max = s.v_max = s.a_max = 0;
      raise_motion_bounds(s, block_range(b));
    }
  }

  // The block's largest h, |v| and |a| grow to cover particles r: they bound its kernel support
  // and how far its particles move in a step, which decide at the step's start whether to re-sort.
  void raise_motion_bounds(BlockSlot& s, Range r) const {
    for (std::uint32_t i = r.begin; i < r.end; ++i) {
      double v2 = 0, a2 = 0;
      for (int d = 0; d < D; ++d) {
        v2 += p_.v[d][i] * p_.v[d][i];
        a2 += p_.a[d][i] * p_.a[d][i];
      }
      s.h_max = std::max(s.h_max, p_.h[i]);
      s.v_max = std::max(s.v_max, std::sqrt(v2));
      s.a_max = std::max(s.a_max, std::sqrt(a2));
    }
  }

  Range block_range(int b) const { return {grid_->block_begin(b), grid_->block_end(b)}; }

  void build_graph() {
    GraphTopology topo;
    topo.num_blocks = grid_->num_blocks();
    for (const PairTask<D>& t : grid_->pair_tasks()) topo.pair_task_blocks.push_back(t.touched);
    GraphBodies bodies;
    bodies.kick1 = [this](int b) { kick1(b); };
    bodies.drift = [this](int b) { drift(b); };
    bodies.density = [this](int t) { density(t); };
    bodies.ghost = [this](int b) { ghost(b); };
    bodies.force = [this](int t) { force(t); };
    bodies.kick2 = [this](int b) { kick2(b); };
    bodies.timestep = [this](int b) { timestep(b); };
    bodies.collect = [this] { collect(); };
    graph_ = std::make_unique<TaskGraph>(topo, std::move(bodies));
    ++graph_builds_;
  }

  // ---- the time line ---------------------------------------------------------------------------

  // An estimate of the first Courant step from the initial conditions, to place the tick.
  double first_step_estimate() const {
    double dt = std::numeric_limits<double>::infinity();
    const double g = prm_.gamma;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const double c = std::sqrt(g * (g - 1) * p_.A[i]);  // A holds u before the first pass
      double v = 0;
      for (int d = 0; d < D; ++d) v += p_.v[d][i] * p_.v[d][i];
      dt = std::min(dt, physics::kernel_gamma<K> * prm_.cfl * p_.h[i] / (c + std::sqrt(v) + 1e-300));
    }
    return std::isfinite(dt) ? dt : 1.0;
  }

  double t_begin(std::uint32_t i) const { return t0_ + static_cast<double>(p_.ti_begin[i]) * tick_; }

  double full_step(std::uint32_t i) const { return static_cast<double>(bin_length(p_.bin[i])) * tick_; }

  // A step cut short to end with this one: woken by the limiter, or synchronised at t_limit.
  bool is_cut(std::uint32_t i) const {
    return p_.wake[i] || (sync_ && static_cast<double>(p_.ti_begin[i] + bin_length(p_.bin[i])) > ti_sync_ + 0.5);
  }

  // The length of particle i's current step: 2^bin ticks, or up to the end of this step if cut.
  double step_length(std::uint32_t i) const { return is_cut(i) ? t_end_ - t_begin(i) : full_step(i); }

  bool is_active(std::uint32_t i) const {
    return sync_ || p_.wake[i] || p_.ti_begin[i] + bin_length(p_.bin[i]) == ti_end_;
  }

  // Before a fire: which blocks have particles to update (active), to open a new step (starting),
  // and which must be drifted, predicted and bounded because an active block is next to them.
  void begin_fire(double t_end, bool sync) {
    sync_ = sync;
    t_end_ = t_end;
    dt_ = t_end - time_;
    ti_end_ = sync ? std::numeric_limits<std::int64_t>::max() : ti_next_;
    ti_sync_ = (t_end - t0_) / tick_;
    const int nb = grid_->num_blocks();
    block_active_.assign(nb, 0);
    block_needed_.assign(nb, 0);
    for (int b = 0; b < nb; ++b)
      block_active_[b] = sync || !bins_ || slots_[b].next_end == ti_end_ || slots_[b].woken > 0;
    for (int b = 0; b < nb; ++b)
      if (block_active_[b])
        for (int n : neighbours_[b]) block_needed_[n] = 1;
    block_starting_.swap(block_active_prev_);
    if (block_starting_.size() != static_cast<std::size_t>(nb)) block_starting_.assign(nb, 1);
  }

  // After a fire: the time line moves on; at a synchronisation it restarts from zero there.
  void end_fire() {
    time_ = t_end_;
    if (sync_) {
      t0_ = t_end_;
      ti_cur_ = 0;
    } else {
      ti_cur_ = ti_end_;
    }
    block_active_prev_ = block_active_;
  }

  // Brings every block's predicted h, rho and pressure terms to the current time (before a sort).
  void predict_all() {
    for (int b = 0; b < grid_->num_blocks(); ++b) predict(b, time_);
  }

  // Predicted state of the inactive particles of block b at time t (SWIFT's hydro_predict_extra):
  // h and rho from the last velocity divergence, the pressure terms from the predicted entropy.
  void predict(int b, double t) {
    BlockSlot& s = slots_[b];
    const double dt = t - s.predicted_to;
    s.predicted_to = t;
    if (dt == 0) return;
    const Range r = block_range(b);
    const double g = prm_.gamma;
    for (std::uint32_t i = r.begin; i < r.end; ++i) {
      p_.h[i] = std::min(physics::predict_h<D>(p_.h[i], p_.div_v[i], dt), h_cell_limit_);
      p_.rho[i] *= std::exp(-p_.div_v[i] * dt);
      const double P = physics::pressure_from_entropy(p_.A_pred[i], p_.rho[i], g);
      p_.pterm[i] = p_.f[i] * P / (p_.rho[i] * p_.rho[i]);
      p_.c[i] = physics::sound_speed(P, p_.rho[i], g);
      if (conduction_) {
        p_.P[i] = P;
        p_.u_pred[i] = P / ((g - 1) * p_.rho[i]);
      }
    }
  }

  // The bins a particle may take for the step starting at tick `origin`: its Courant bin, no
  // longer than dt_max, within max_bin_difference of its smallest neighbour bin, and aligned.
  int choose_bin(std::uint32_t i, double dt, std::int64_t origin) const {
    int b = bin_for(std::min(dt, prm_.dt_max), tick_);
    // (In the first pass the neighbours' bins are not set yet; wake-ups correct any mismatch.)
    if (bins_ && !initial_ && prm_.max_bin_difference >= 0 &&
        p_.min_ngb_bin[i] != std::numeric_limits<std::int8_t>::max())
      b = std::min(b, p_.min_ngb_bin[i] + prm_.max_bin_difference);
    return std::min(b, aligned_bin_limit(origin));
  }

  void summarise_bins(int b) {
    BlockSlot& s = slots_[b];
    const Range r = block_range(b);
    s.next_end = std::numeric_limits<std::int64_t>::max();
    s.woken = 0;
    s.min_bin = max_bin;
    s.max_bin = 0;
    for (std::uint32_t i = r.begin; i < r.end; ++i) {
      s.next_end = std::min(s.next_end, p_.ti_begin[i] + bin_length(p_.bin[i]));
      s.woken += p_.wake[i];
      s.min_bin = std::min<int>(s.min_bin, p_.bin[i]);
      s.max_bin = std::max<int>(s.max_bin, p_.bin[i]);
    }
  }

  // ---- node bodies --------------------------------------------------------------------------

  // Opens the steps that start now (a half kick over the new step) and shortens the opening kick
  // of steps cut short this time (SWIFT's time-step limiter correction).
  void kick1(int b) {
    if (dt_ == 0 || !(block_starting_[b] || block_active_[b])) return;
    const Range r = block_range(b);
    for (std::uint32_t i = r.begin; i < r.end; ++i) {
      if (!bins_) p_.bin[i] = static_cast<std::int8_t>(global_bin_);
      const bool starting = p_.ti_begin[i] == ti_cur_;
      const bool cut = is_cut(i);
      if (!starting && !cut) continue;
      // starting: half a kick over the step; cut: the opening half kick becomes half the cut step
      const double kick = starting ? step_length(i) : step_length(i) - full_step(i);
      kick_particle(i, kick);
    }
  }

  // v += a dt/2, A += Adot dt/2 (and the viscosity switch's alpha).
  void kick_particle(std::uint32_t i, double dt) {
    for (int d = 0; d < D; ++d) p_.v[d][i] = physics::half_kick(p_.v[d][i], p_.a[d][i], dt);
    // Conduction can cool: never lose more than half the entropy in a half step (as SWIFT).
    const double dA = conduction_ ? std::max(p_.Adot[i] * 0.5 * dt, -0.5 * p_.A[i]) : p_.Adot[i] * 0.5 * dt;
    p_.A[i] += dA;
    if (!p_.alpha.empty()) {
      const physics::ViscositySwitch& sw = prm_.alpha_switch;
      const double rate = physics::alpha_rate(p_.alpha[i], p_.div_v[i], p_.h[i], p_.c[i], sw);
      p_.alpha[i] = std::clamp(physics::half_kick(p_.alpha[i], rate, dt), sw.alpha_min, sw.alpha_max);
    }
  }

  void drift(int b) {
    const Range r = block_range(b);
    double v2_max = 0;
    for (std::uint32_t i = r.begin; i < r.end; ++i) {
      double v2 = 0;
      for (int d = 0; d < D; ++d) {
        p_.x[d][i] = physics::drift(p_.x[d][i], p_.v[d][i], dt_);
        v2 += p_.v[d][i] * p_.v[d][i];
      }
      v2_max = std::max(v2_max, v2);
    }
    slots_[b].drift_since_sort += std::sqrt(v2_max) * dt_;
    if (!block_needed_[b]) return;  // no active particle near: predictions wait (predict() catches up)

    const DensityView<D> dv(p_);
    std::uint32_t active = 0;
    for (std::uint32_t i = r.begin; i < r.end; ++i) {
      const bool on = is_active(i);
      p_.active[i] = on;
      active += on;
      // v~ and A~ at the end of this step: from the step's middle, where the last kick left them.
      const double to_end = t_end_ - (t_begin(i) + 0.5 * step_length(i));
      for (int d = 0; d < D; ++d) p_.v_pred[d][i] = p_.v[d][i] + p_.a[d][i] * to_end;
      p_.A_pred[i] = std::max(p_.A[i] + p_.Adot[i] * to_end, 0.5 * p_.A[i]);
    }
    // h, rho and pressure of the inactive particles at the end of the step; the active ones get
    // their density anew (their predicted h is the iteration's first guess).
    predict(b, t_end_);
    for (std::uint32_t i = r.begin; i < r.end; ++i)
      if (p_.active[i]) dv.clear(i);
    slots_[b].active = active;
    for (int c = grid_->block_first_cell(b); c < grid_->block_first_cell(b + 1); ++c)
      for (int sub = 0; sub < CellGrid<D>::subcells; ++sub) {
        const std::uint32_t i0 = grid_->subcell_begin(c, sub), i1 = grid_->subcell_end(c, sub);
        Bounds<D>& bb = bounds_[c * CellGrid<D>::subcells + sub];
        bb = bounds_of<K>(p_, i0, i1);
        for (std::uint32_t i = i0; i < i1; ++i) bb.active += p_.active[i];
      }
  }

  bool task_active(int t) const {
    for (int b : grid_->pair_tasks()[t].touched)
      if (block_active_[b]) return true;
    return false;
  }

  void density(int t) {
    if (!task_active(t)) return;
    const DensityView<D> dv(p_);
    const PairTask<D>& task = grid_->pair_tasks()[t];
    if (bins_)
      curl_ ? density_pair_task<K, true, true>(*grid_, bounds_, dv, task)
            : density_pair_task<K, false, true>(*grid_, bounds_, dv, task);
    else
      curl_ ? density_pair_task<K, true>(*grid_, bounds_, dv, task) : density_pair_task<K, false>(*grid_, bounds_, dv, task);
  }

  void ghost(int b) {
    if (!block_active_[b]) return;
    const GhostParams gp{prm_.eta,
                         prm_.h_tolerance,
                         prm_.gamma,
                         prm_.h_max,
                         h_cell_limit_,
                         prm_.max_ghost_iterations,
                         entropy_from_u_,
                         prm_.alpha,
                         curl_,
                         conduction_,
                         bins_};
    slots_[b].ghost = curl_ ? ghost_block<K, true>(*grid_, bounds_, p_, b, gp)
                            : ghost_block<K, false>(*grid_, bounds_, p_, b, gp);
  }

  void force(int t) {
    if (!task_active(t)) return;
    const ForceView<D> fv(p_);
    const PairTask<D>& task = grid_->pair_tasks()[t];
    if (bins_)
      conduction_ ? force_pair_task<K, true, true>(*grid_, bounds_, fv, task, force_params_)
                  : force_pair_task<K, false, true>(*grid_, bounds_, fv, task, force_params_);
    else
      conduction_ ? force_pair_task<K, true>(*grid_, bounds_, fv, task, force_params_)
                  : force_pair_task<K, false>(*grid_, bounds_, fv, task, force_params_);
  }

  // Ends the force sums and closes the steps that end now: half a kick over the step just taken.
  void kick2(int b) {
    if (!block_active_[b]) return;
    const Range r = block_range(b);
    const bool potential = prm_.potential.type != physics::ExternalPotential::Type::none;
    for (std::uint32_t i = r.begin; i < r.end; ++i) {
      if (!p_.active[i]) continue;
      p_.Adot[i] = physics::end_force_entropy_rate(p_.Adot[i], p_.rho[i], prm_.gamma);
      if (potential) {
        const double x[3] = {p_.x[0][i], p_.x[1][i], p_.x[2][i]};
        const auto g = physics::external_acceleration<D>(prm_.potential, x);
        for (int d = 0; d < D; ++d) p_.a[d][i] += g[d];
      }
      if (dt_ > 0) kick_particle(i, step_length(i));
    }
  }

  // New time steps for the particles just updated; the block's summary for the next step.
  void timestep(int b) {
    BlockSlot& s = slots_[b];
    if (!block_needed_[b]) return;  // nothing here changed
    const Range r = block_range(b);
    if (block_active_[b]) {
      s.dt_min = std::numeric_limits<double>::infinity();
      s.h_max = s.v_max = s.a_max = 0;
      s.bad = s.slow = -1;
      const std::int64_t origin = sync_ ? 0 : ti_end_;
      for (std::uint32_t i = r.begin; i < r.end; ++i) {
        if (!p_.active[i]) continue;
        double dt = physics::timestep<K>(p_.h[i], p_.v_sig[i], p_.div_v[i], prm_.cfl, prm_.max_volume_change);
        if (prm_.potential.type == physics::ExternalPotential::Type::point_mass) {
          const double x[3] = {p_.x[0][i], p_.x[1][i], p_.x[2][i]};
          dt = std::min(dt, physics::external_timestep<D>(prm_.potential, x));
        }
        if (dt < s.dt_min) {
          s.dt_min = dt;
          s.dt_particle = i;
        }
        const int bin = choose_bin(i, dt, origin);
        if ((dt < prm_.dt_min || bin < 0) && s.slow < 0) {
          s.slow = i;
          s.slow_dt = dt;
        }
        p_.bin[i] = static_cast<std::int8_t>(std::max(bin, 0));
        p_.ti_begin[i] = origin;
        p_.wake[i] = 0;
        check_values(s, i);
      }
    }
    summarise_bins(b);
    raise_motion_bounds(s, r);
  }

  void check_values(BlockSlot& s, std::uint32_t i) {
    if (s.bad >= 0) return;
    double v2 = 0, a2 = 0;
    for (int d = 0; d < D; ++d) {
      v2 += p_.v[d][i] * p_.v[d][i];
      a2 += p_.a[d][i] * p_.a[d][i];
    }
    bool outside = false;
    if (!prm_.periodic)
      for (int d = 0; d < D; ++d) outside |= !(p_.x[d][i] >= 0 && p_.x[d][i] < prm_.box[d]);
    const int what = !std::isfinite(a2)                          ? 0
                     : !std::isfinite(v2)                        ? 1
                     : !(p_.rho[i] > 0)                          ? 2
                     : !(p_.A[i] > 0) || !std::isfinite(p_.A[i])   ? 3
                     : !std::isfinite(p_.Adot[i])                ? 4
                     : !(p_.h[i] > 0) || !std::isfinite(p_.h[i])   ? 5
                     : outside                                   ? 6
                                                                 : -1;
    if (what >= 0) {
      s.bad = i;
      s.bad_what = what;
    }
  }

  // The end of the next step: the earliest end of any particle's step (woken ones end then too).
  // With one shared time step every particle takes the smallest bin, aligned where it starts.
  void collect() {
    dt_next_ = std::numeric_limits<double>::infinity();
    std::int64_t next = std::numeric_limits<std::int64_t>::max();
    int min_bin = max_bin;
    for (const BlockSlot& s : slots_) {
      next = std::min(next, s.next_end);
      min_bin = std::min(min_bin, s.min_bin);
      if (s.dt_min < dt_next_) {
        dt_next_ = s.dt_min;
        dt_limiter_ = s.dt_particle;
      }
    }
    const std::int64_t origin = sync_ ? 0 : ti_end_;
    if (!bins_) {
      global_bin_ = std::min(min_bin, aligned_bin_limit(origin));
      next = origin + bin_length(global_bin_);
    }
    ti_next_ = next;
  }

  // ---- after a fire ---------------------------------------------------------------------------

  StepReport report() const {
    StepReport rep;
    rep.min_bin = max_bin;
    for (int b = 0; b < static_cast<int>(slots_.size()); ++b) {
      const BlockSlot& s = slots_[b];
      if (!block_active_[b]) continue;
      if (s.ghost.failed >= 0) fail_ghost(s.ghost);
      if (s.bad >= 0) fail_value(s.bad, bad_value_names[s.bad_what]);
      if (s.slow >= 0) fail_slow(s.slow, s.slow_dt);
      rep.ghost_iterations = std::max(rep.ghost_iterations, s.ghost.max_iterations);
      rep.ghost_recomputed += s.ghost.recomputed;
      rep.h_capped += s.ghost.capped;
      rep.updated += s.active;
    }
    for (const BlockSlot& s : slots_) {
      rep.h_max = std::max(rep.h_max, s.h_max);
      rep.min_bin = std::min(rep.min_bin, bins_ ? s.min_bin : global_bin_);
      rep.max_bin = std::max(rep.max_bin, bins_ ? s.max_bin : global_bin_);
    }
    rep.time = time_;
    rep.synchronised = sync_;
    rep.dt_next = t0_ + static_cast<double>(ti_next_) * tick_ - time_;
    rep.dt_limiter_id = p_.id[dt_limiter_];
    return rep;
  }

  std::string describe(std::int64_t i) const {
    return fmt::format("particle ID {} at ({:.6g}, {:.6g}, {:.6g}) with h={:.6g} rho={:.6g} A={:.6g}", p_.id[i],
                       p_.x[0][i], p_.x[1][i], p_.x[2][i], p_.h[i], p_.rho[i], p_.A_pred[i]);
  }

  // The particles inside i's kernel support, summarised for a diagnostic: a direct O(N) scan,
  // since it runs once, when the run stops, and must not trust the grid that may have gone wrong.
  std::string neighbours(std::int64_t i) const {
    const double support = physics::kernel_gamma<K> * p_.h[i];
    std::size_t count = 0;
    double r_min = INFINITY, rho_lo = INFINITY, rho_hi = -INFINITY, A_lo = INFINITY, A_hi = -INFINITY,
           dv_max = 0;
    for (std::size_t j = 0; j < p_.size(); ++j) {
      if (static_cast<std::int64_t>(j) == i) continue;
      double r2 = 0, dv2 = 0;
      for (int d = 0; d < D; ++d) {
        double dx = p_.x[d][j] - p_.x[d][i];
        if (prm_.periodic) dx -= prm_.box[d] * std::nearbyint(dx / prm_.box[d]);
        r2 += dx * dx;
        dv2 += (p_.v[d][j] - p_.v[d][i]) * (p_.v[d][j] - p_.v[d][i]);
      }
      if (!(r2 < support * support)) continue;
      ++count;
      r_min = std::min(r_min, std::sqrt(r2));
      rho_lo = std::min(rho_lo, p_.rho[j]), rho_hi = std::max(rho_hi, p_.rho[j]);
      A_lo = std::min(A_lo, p_.A_pred[j]), A_hi = std::max(A_hi, p_.A_pred[j]);
      dv_max = std::max(dv_max, std::sqrt(dv2));
    }
    if (count == 0) return fmt::format("no neighbours inside its kernel support {:.6g}", support);
    return fmt::format("{} neighbours inside its kernel support {:.6g}: nearest at {:.6g}, rho {:.6g} to {:.6g}, "
                       "A {:.6g} to {:.6g}, largest |v_j - v_i| {:.6g}",
                       count, support, r_min, rho_lo, rho_hi, A_lo, A_hi, dv_max);
  }

  [[noreturn]] void fail_ghost(const GhostReport& g) const {
    throw PhysicsError(fmt::format(
        "step {}: smoothing length iteration did not converge in {} iterations for {} (last h={:.6g}, "
        "neighbour number {:.6g}, target {:.6g}); {}",
        step_, prm_.max_ghost_iterations, describe(g.failed), g.failed_h,
        g.failed_wcount * physics::ipow<D>(g.failed_h), physics::ipow<D>(prm_.eta), neighbours(g.failed)));
  }

  [[noreturn]] void fail_value(std::int64_t i, const char* what) const {
    throw PhysicsError(fmt::format("step {}: {} of {} is not finite or not positive (|a|={:.6g}, v_sig={:.6g}); {}",
                                   step_, what, describe(i), std::hypot(p_.a[0][i], p_.a[1][i], p_.a[2][i]),
                                   p_.v_sig[i], neighbours(i)));
  }

  [[noreturn]] void fail_slow(std::int64_t i, double dt) const {
    throw PhysicsError(fmt::format("step {}: time step collapse: {} needs dt = {:.3e}, below TimeIntegration:dt_min "
                                   "= {:.3e} (v_sig={:.6g}); {}",
                                   step_, describe(i), dt, prm_.dt_min, p_.v_sig[i], neighbours(i)));
  }

  [[noreturn]] void fail_capped() const {
    throw PhysicsError(fmt::format(
        "step {}: smoothing lengths keep outgrowing the cells (largest h {:.6g}); too few neighbours in the box?",
        step_, *std::max_element(p_.h.begin(), p_.h.end())));
  }

  HydroParams prm_;
  Particles p_;
  bool curl_;        // the Balsara switch needs the velocity curl
  bool conduction_;
  ForceParams force_params_;
  std::unique_ptr<CellGrid<D>> grid_;
  std::unique_ptr<TaskGraph> graph_;
  std::vector<BlockSlot> slots_;
  std::vector<Bounds<D>> bounds_;  // per sub-cell: written by drift (boxes) and ghost (supports)
  int graph_builds_ = 0;
  std::int64_t step_ = 0;
  std::vector<std::vector<int>> neighbours_;  // blocks within one block of each block
  bool bins_;        // individual time steps (else one shared bin)
  // the time line: time = t0_ + ticks * tick_; restarts at zero at every synchronisation
  double t0_, tick_ = 1;
  double time_;
  std::int64_t ti_cur_ = 0;
  // inputs of the current fire, read by the node bodies
  bool sync_ = false;
  double t_end_ = 0, dt_ = 0;
  std::int64_t ti_end_ = 0;
  double ti_sync_ = 0;   // this step's end in ticks (fractional when it ends at an output time)
  bool initial_ = false; // the first pass, at dt = 0
  std::vector<std::uint8_t> block_active_, block_needed_, block_starting_, block_active_prev_;
  double h_cell_limit_ = 0;
  bool entropy_from_u_ = false;
  // written by the collect node
  std::int64_t ti_next_ = 0;
  int global_bin_ = 0;
  double dt_next_ = 0;
  std::uint32_t dt_limiter_ = 0;
};

}  // namespace

namespace {
template <class Make> std::unique_ptr<HydroSolver> dispatch(const HydroParams& params, Make&& make) {
  using physics::CubicSpline, physics::QuinticSpline, physics::WendlandC2;
  const int d = params.dimension;
  if (d < 1 || d > 3) throw std::invalid_argument(fmt::format("dimension {} is not 1, 2 or 3", d));
  switch (params.kernel) {
    case KernelType::cubic_spline:
      return d == 1 ? make.template operator()<CubicSpline<1>>()
             : d == 2 ? make.template operator()<CubicSpline<2>>()
                      : make.template operator()<CubicSpline<3>>();
    case KernelType::quintic_spline:
      return d == 1 ? make.template operator()<QuinticSpline<1>>()
             : d == 2 ? make.template operator()<QuinticSpline<2>>()
                      : make.template operator()<QuinticSpline<3>>();
    case KernelType::wendland_c2:
      if (d == 1) throw std::invalid_argument("the Wendland C2 kernel is available in 2D and 3D only");
      return d == 2 ? make.template operator()<WendlandC2<2>>() : make.template operator()<WendlandC2<3>>();
  }
  throw std::invalid_argument("unknown kernel");
}
}  // namespace

std::unique_ptr<HydroSolver> make_hydro_solver(Particles particles, const HydroParams& params) {
  return dispatch(params, [&]<class K>() -> std::unique_ptr<HydroSolver> {
    return std::make_unique<Solver<K>>(std::move(particles), params);
  });
}

std::unique_ptr<HydroSolver> restore_hydro_solver(const SolverState& state, const HydroParams& params) {
  return dispatch(params, [&]<class K>() -> std::unique_ptr<HydroSolver> {
    // A particle store of the saved size (its values are restored below).
    std::vector<double> m;
    restore_from(m, state, "particles/m/0");
    Particles p;
    p.resize(m.size());
    p.A.assign(m.size(), 1.0);
    p.h.assign(m.size(), 1.0);
    auto solver = std::make_unique<Solver<K>>(std::move(p), params);
    solver->restore(state);
    return solver;
  });
}

}  // namespace sphtask::tasks
