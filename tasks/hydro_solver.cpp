#include "tasks/hydro_solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "tasks/cell_grid.hpp"
#include "tasks/ghost.hpp"
#include "tasks/interactions.hpp"
#include "tasks/physics/integrator.hpp"

namespace sphtask::tasks {

namespace {

// What each block node reports; one writer per field per fire, padded against false sharing.
struct alignas(64) BlockSlot {
  double drift_since_sort = 0;  // bound on any particle's displacement since the last sort
  GhostReport ghost;
  double dt_min = 0;
  std::uint32_t dt_particle = 0;
  double h_max = 0, v_max = 0, a_max = 0;
  std::int64_t bad = -1;        // first particle with a non-finite or unphysical value
  const char* bad_what = "";
};

template <class K> class Solver final : public HydroSolver {
  static constexpr int D = K::dim;

 public:
  Solver(Particles particles, const HydroParams& params)
      : prm_(params), p_(std::move(particles)), curl_(params.viscosity != ViscosityModel::constant),
        conduction_(params.conduction_alpha > 0) {
    // Only the fields this scheme uses are allocated.
    if (prm_.viscosity == ViscosityModel::morris_monaghan) p_.allocate_optional("alpha", prm_.alpha_switch.alpha_min);
    if (conduction_) {
      p_.allocate_optional("u_pred");
      p_.allocate_optional("P");
    }
    force_params_ = {prm_.viscosity_params, prm_.conduction_alpha};
  }

  StepReport initialise(bool entropy_given) override {
    double h_max = *std::max_element(p_.h.begin(), p_.h.end());
    for (int attempt = 0;; ++attempt) {
      regrid(physics::kernel_gamma<K> * h_max * prm_.cell_margin);
      dt_ = 0;
      entropy_from_u_ = !entropy_given;
      h_cell_limit_ = grid_->min_cell_width() / physics::kernel_gamma<K>;
      graph_->fire(false);
      StepReport rep = report();
      if (rep.h_capped == 0) {
        if (entropy_from_u_) p_.A = p_.A_pred;
        entropy_from_u_ = false;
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

  StepReport step(double dt, std::int64_t step, bool record) override {
    using physics::kernel_gamma;
    step_ = step;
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
      if (!fits(this_drift) || cells_could_halve(support, this_drift) || !inside_region()) {
        regrid(prm_.cell_margin * support + 2 * this_drift);
        regridded = true;
      } else {
        sort();
      }
      drifted = 0;
    }
    dt_ = dt;
    h_cell_limit_ = (grid_->min_cell_width() - 2 * (drifted + this_drift)) / kernel_gamma<K>;
    graph_->fire(record);
    // Particles capped at h_cell_limit_ keep fewer neighbours than the target for this one step
    // (reported); their h now fills the cells, so the next step re-grids.
    StepReport rep = report();
    rep.sorted = sorted;
    rep.regridded = regridded;
    return rep;
  }

  const Particles& particles() const override { return p_; }
  double kernel_gamma() const override { return physics::kernel_gamma<K>; }
  const std::vector<TaskRecord>& timeline() const override { return graph_->records(); }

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
    sort();
    build_graph();
  }

  void sort() {
    grid_->sort(p_);
    for (BlockSlot& s : slots_) s.drift_since_sort = 0;
  }

  Range block_range(int b) const { return {grid_->block_begin(b), grid_->block_end(b)}; }

  void build_graph() {
    GraphTopology topo;
    topo.num_blocks = grid_->num_blocks();
    for (const PairTask<D>& t : grid_->pair_tasks()) topo.pair_task_blocks.push_back(t.touched);
    GraphBodies bodies;
    bodies.kick1 = [this](int b) { kick(b); };
    bodies.drift = [this](int b) { drift(b); };
    bodies.density = [this](int t) { density(t); };
    bodies.ghost = [this](int b) { ghost(b); };
    bodies.force = [this](int t) { force(t); };
    bodies.kick2 = [this](int b) { end_force_and_kick(b); };
    bodies.timestep = [this](int b) { timestep(b); };
    bodies.collect = [this] { collect(); };
    graph_ = std::make_unique<TaskGraph>(topo, std::move(bodies));
    ++graph_builds_;
  }

  // ---- node bodies --------------------------------------------------------------------------

  void kick(int b) {
    if (dt_ == 0) return;
    const Range r = block_range(b);
    for (int d = 0; d < D; ++d)
      for (std::uint32_t i = r.begin; i < r.end; ++i) p_.v[d][i] = physics::half_kick(p_.v[d][i], p_.a[d][i], dt_);
    for (std::uint32_t i = r.begin; i < r.end; ++i) {
      // Conduction can cool: never lose more than half the entropy in a half step (as SWIFT).
      const double dA = conduction_ ? std::max(p_.Adot[i] * 0.5 * dt_, -0.5 * p_.A[i]) : p_.Adot[i] * 0.5 * dt_;
      p_.A[i] += dA;
    }
    if (!p_.alpha.empty()) {
      const physics::ViscositySwitch& sw = prm_.alpha_switch;
      for (std::uint32_t i = r.begin; i < r.end; ++i) {
        const double rate = physics::alpha_rate(p_.alpha[i], p_.div_v[i], p_.h[i], p_.c[i], sw);
        p_.alpha[i] = std::clamp(physics::half_kick(p_.alpha[i], rate, dt_), sw.alpha_min, sw.alpha_max);
      }
    }
  }

  void drift(int b) {
    const Range r = block_range(b);
    const DensityView<D> dv(p_);
    double v2_max = 0;
    for (std::uint32_t i = r.begin; i < r.end; ++i) {
      double v2 = 0;
      for (int d = 0; d < D; ++d) {
        p_.x[d][i] = physics::drift(p_.x[d][i], p_.v[d][i], dt_);
        p_.v_pred[d][i] = physics::half_kick(p_.v[d][i], p_.a[d][i], dt_);
        v2 += p_.v[d][i] * p_.v[d][i];
      }
      v2_max = std::max(v2_max, v2);
      p_.A_pred[i] = std::max(physics::half_kick(p_.A[i], p_.Adot[i], dt_), 0.5 * p_.A[i]);
      p_.h[i] = std::min(physics::predict_h<D>(p_.h[i], p_.div_v[i], dt_), h_cell_limit_);
      dv.clear(i);
    }
    slots_[b].drift_since_sort += std::sqrt(v2_max) * dt_;
    for (int c = grid_->block_first_cell(b); c < grid_->block_first_cell(b + 1); ++c)
      for (int sub = 0; sub < CellGrid<D>::subcells; ++sub)
        bounds_[c * CellGrid<D>::subcells + sub] =
            bounds_of<K>(p_, grid_->subcell_begin(c, sub), grid_->subcell_end(c, sub));
  }

  void density(int t) {
    const DensityView<D> dv(p_);
    const PairTask<D>& task = grid_->pair_tasks()[t];
    curl_ ? density_pair_task<K, true>(*grid_, bounds_, dv, task) : density_pair_task<K, false>(*grid_, bounds_, dv, task);
  }

  void ghost(int b) {
    const GhostParams gp{prm_.eta,
                         prm_.h_tolerance,
                         prm_.gamma,
                         prm_.h_max,
                         h_cell_limit_,
                         prm_.max_ghost_iterations,
                         entropy_from_u_,
                         prm_.alpha,
                         curl_,
                         conduction_};
    slots_[b].ghost = curl_ ? ghost_block<K, true>(*grid_, bounds_, p_, b, gp)
                            : ghost_block<K, false>(*grid_, bounds_, p_, b, gp);
  }

  void force(int t) {
    const ForceView<D> fv(p_);
    const PairTask<D>& task = grid_->pair_tasks()[t];
    conduction_ ? force_pair_task<K, true>(*grid_, bounds_, fv, task, force_params_)
                : force_pair_task<K, false>(*grid_, bounds_, fv, task, force_params_);
  }

  void end_force_and_kick(int b) {
    const Range r = block_range(b);
    for (std::uint32_t i = r.begin; i < r.end; ++i)
      p_.Adot[i] = physics::end_force_entropy_rate(p_.Adot[i], p_.rho[i], prm_.gamma);
    if (prm_.potential.type != physics::ExternalPotential::Type::none)
      for (std::uint32_t i = r.begin; i < r.end; ++i) {
        const double x[3] = {p_.x[0][i], p_.x[1][i], p_.x[2][i]};
        const auto g = physics::external_acceleration<D>(prm_.potential, x);
        for (int d = 0; d < D; ++d) p_.a[d][i] += g[d];
      }
    kick(b);
  }

  void timestep(int b) {
    const Range r = block_range(b);
    BlockSlot& s = slots_[b];
    s.dt_min = std::numeric_limits<double>::infinity();
    s.h_max = s.v_max = s.a_max = 0;
    s.bad = -1;
    for (std::uint32_t i = r.begin; i < r.end; ++i) {
      double dt = physics::timestep<K>(p_.h[i], p_.v_sig[i], p_.div_v[i], prm_.cfl, prm_.max_volume_change);
      if (prm_.potential.type == physics::ExternalPotential::Type::point_mass) {
        const double x[3] = {p_.x[0][i], p_.x[1][i], p_.x[2][i]};
        dt = std::min(dt, physics::external_timestep<D>(prm_.potential, x));
      }
      if (dt < s.dt_min) {
        s.dt_min = dt;
        s.dt_particle = i;
      }
      double v2 = 0, a2 = 0;
      for (int d = 0; d < D; ++d) {
        v2 += p_.v[d][i] * p_.v[d][i];
        a2 += p_.a[d][i] * p_.a[d][i];
      }
      s.h_max = std::max(s.h_max, p_.h[i]);
      s.v_max = std::max(s.v_max, v2);
      s.a_max = std::max(s.a_max, a2);
      if (s.bad < 0) {
        const char* what = !std::isfinite(a2)              ? "acceleration"
                           : !std::isfinite(v2)            ? "velocity"
                           : !(p_.rho[i] > 0)              ? "density"
                           : !(p_.A[i] > 0) || !std::isfinite(p_.A[i]) ? "entropy"
                           : !std::isfinite(p_.Adot[i])    ? "entropy rate"
                           : !(p_.h[i] > 0) || !std::isfinite(p_.h[i]) ? "smoothing length"
                                                           : nullptr;
        if (what) {
          s.bad = i;
          s.bad_what = what;
        }
      }
    }
    s.v_max = std::sqrt(s.v_max);
    s.a_max = std::sqrt(s.a_max);
  }

  // The global time step for the next fire: the smallest over the blocks (a min does not depend on
  // the order, but the loop is in block order anyway).
  void collect() {
    dt_next_ = std::numeric_limits<double>::infinity();
    for (const BlockSlot& s : slots_)
      if (s.dt_min < dt_next_) {
        dt_next_ = s.dt_min;
        dt_limiter_ = s.dt_particle;
      }
  }

  // ---- after a fire ---------------------------------------------------------------------------

  StepReport report() const {
    StepReport rep;
    for (const BlockSlot& s : slots_) {
      if (s.ghost.failed >= 0) fail_ghost(s.ghost);
      if (s.bad >= 0) fail_value(s.bad, s.bad_what);
      rep.ghost_iterations = std::max(rep.ghost_iterations, s.ghost.max_iterations);
      rep.ghost_recomputed += s.ghost.recomputed;
      rep.h_capped += s.ghost.capped;
      rep.h_max = std::max(rep.h_max, s.h_max);
    }
    rep.dt_next = dt_next_;
    rep.dt_limiter_id = p_.id[dt_limiter_];
    return rep;
  }

  std::string describe(std::int64_t i) const {
    return fmt::format("particle ID {} at ({:.6g}, {:.6g}, {:.6g}) with h={:.6g} rho={:.6g} A={:.6g}", p_.id[i],
                       p_.x[0][i], p_.x[1][i], p_.x[2][i], p_.h[i], p_.rho[i], p_.A_pred[i]);
  }

  [[noreturn]] void fail_ghost(const GhostReport& g) const {
    throw PhysicsError(fmt::format(
        "step {}: smoothing length iteration did not converge in {} iterations for {} (last h={:.6g}, "
        "neighbour number {:.6g}, target {:.6g})",
        step_, prm_.max_ghost_iterations, describe(g.failed), g.failed_h,
        g.failed_wcount * physics::ipow<D>(g.failed_h), physics::ipow<D>(prm_.eta)));
  }

  [[noreturn]] void fail_value(std::int64_t i, const char* what) const {
    throw PhysicsError(fmt::format("step {}: {} of {} is not finite or not positive (|a|={:.6g}, v_sig={:.6g})",
                                   step_, what, describe(i), std::hypot(p_.a[0][i], p_.a[1][i], p_.a[2][i]),
                                   p_.v_sig[i]));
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
  // inputs of the current fire, read by the node bodies
  double dt_ = 0;
  double h_cell_limit_ = 0;
  bool entropy_from_u_ = false;
  // written by the collect node
  double dt_next_ = 0;
  std::uint32_t dt_limiter_ = 0;
};

}  // namespace

std::unique_ptr<HydroSolver> make_hydro_solver(Particles particles, const HydroParams& params) {
  using physics::CubicSpline, physics::QuinticSpline, physics::WendlandC2;
  auto make = [&]<class K>() -> std::unique_ptr<HydroSolver> {
    return std::make_unique<Solver<K>>(std::move(particles), params);
  };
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

}  // namespace sphtask::tasks
