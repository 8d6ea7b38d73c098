#pragma once
// The solver for one scheme S = Scheme<K>: it declares the step's phases, builds the graph from
// them, fires it once per step, and between fires moves the time bins on, re-sorts or re-grids
// (grid_policy.hpp) and reports (diagnostics.hpp). The node bodies are integrator_nodes.hpp,
// ghost.hpp, the density interaction and the scheme's loops.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "tasks/graph/parallel_loop.hpp"
#include "tasks/graph/task_graph.hpp"
#include "tasks/loops/density_interaction.hpp"
#include "tasks/loops/pair_task_loop.hpp"
#include "tasks/physics/integer_time.hpp"
#include "tasks/solver/checkpoint.hpp"
#include "tasks/solver/diagnostics.hpp"
#include "tasks/solver/distribution.hpp"
#include "tasks/solver/ghost.hpp"
#include "tasks/solver/grid_policy.hpp"
#include "tasks/solver/integrator_nodes.hpp"
#include "tasks/solver/outputs.hpp"
#include "tasks/solver/redistribution.hpp"
#include "tasks/solver/whole_order.hpp"
#include "tasks/solver/solver_state.hpp"

namespace sphtask::tasks {

// The Fanout of the pair tasks: a deep self's rounds on the arena's threads (loops/pair_task_loop.hpp).
inline void share_pieces(std::size_t n, Piece body) {
  if (n == 1) body(0);
  else if (n > 1) parallel_pieces(n, [body](std::size_t k) { body(k); });
}

template <class S> class Solver final : public HydroSolver {
  using K = typename S::Kernel;
  static constexpr int D = K::dim;
  static constexpr double gamma_K = physics::kernel_gamma<K>;

 public:
  using Store = typename S::Store;

  Solver(Store particles, const HydroParams& params) : st_(std::move(particles), params) {
    st_.ctx.bins = !params.global_time_step;
    st_.clock.t0 = st_.clock.time = params.time_begin;
  }

  // The initial state's thermal variable, the fields not given, and the tick (make_solver()).
  void take_initial(Column thermal, bool entropy_given) {
    st_.scheme.take_initial(std::move(thermal), entropy_given);
    st_.p.allocate_missing(st_.p.size());
    st_.clock.tick = physics::tick_for(first_step_estimate());
  }

  // Across ranks, reading an IC file: this rank's share (after take_initial(); redistribution.hpp).
  void hold_share(std::size_t first, std::size_t total) {
    if (!st_.prm.comm.alone()) tasks::hold_share(st_, first, total);
  }

  // A checkpoint's state (restore_hydro_solver()).
  void restore(const Checkpoint& state) {
    restore_checkpoint(st_, state);
    st_.domain = partition(st_, block_weights(st_, block_sizes(st_)));
    if (!st_.domain.alone()) spread_out(st_);
    build_graph();
  }

  StepReport initialise() override {
    StepContext& ctx = st_.ctx;
    limit_initial_h(st_);
    double h_max = largest_h(st_);
    for (int attempt = 0;; ++attempt) {
      const double width = gamma_K * h_max * st_.prm.cell_margin;
      regrid(width);
      st_.clock.plan_to(ctx, st_.clock.time, /*sync=*/true);
      plan_blocks(ctx, st_.slots, st_.neighbours, st_.active_before);
      ctx.first_pass = true;
      st_.h_cell_limit = ctx.h_cell_limit = st_.grid->min_cell_width() / gamma_K;
      fire(false);
      // Some h may want more than the cells allow: start again with wider cells (the thermal
      // state is still the IC's), unless the cells already span a periodic box.
      if (report().h_capped == 0 || width >= widest_cells(st_)) {
        st_.scheme.end_first_pass();
        ctx.first_pass = false;
        end_fire();
        return report();
      }
      if (attempt == 8) {
        synchronise(true);  // (the message names the largest h of all)
        fail_capped(st_);
      }
      h_max = 0;
      for (const BlockSlot& s : st_.slots) h_max = std::max(h_max, s.h_max);
      h_max *= 2;
    }
  }

  void prepare() override {
    limit_initial_h(st_);
    regrid(gamma_K * largest_h(st_) * st_.prm.cell_margin);
  }

  StepReport step(double t_limit, std::int64_t step, bool record) override {
    StepContext& ctx = st_.ctx;
    ctx.step = step;
    hold_own();
    derived_.clear();  // views of derived fields last until the next step (the API's promise)
    st_.clock.plan(ctx, t_limit);
    const Motion m = motion(st_, ctx.dt);
    double drifted = m.drifted;
    bool sorted = false;
    if (!fits(st_, m.support, m.drifted + m.this_drift)) {
      sorted = true;
      refresh_changed_halo(st_);  // (the halo copies a rank keeps are current)
      // Particles change blocks: bring every block's predictions to now (each rank those it
      // keeps; a halo copy's are its owner's bits).
      parallel_loop(st_.grid->num_blocks(), 8, [&](std::size_t b) {
        if (st_.domain.kept[b]) predict(st_, static_cast<int>(b), st_.clock.time, st_.h_cell_limit);
      });
      const double width = std::min(st_.prm.cell_margin * m.support + 2 * m.this_drift, widest_cells(st_));
      const bool same_cells = st_.prm.periodic && width == st_.grid->requested_width();  // already spanning the box
      if (!same_cells && (!sort_would_last(st_, m.support, m.this_drift) ||
                          cells_could_halve(st_, m.support, m.this_drift) || !inside_region(st_)))
        regrid(width);
      else
        resort();
      drifted = 0;
    } else {
      refresh_changed_halo(st_);
    }
    plan_blocks(ctx, st_.slots, st_.neighbours, st_.active_before);
    st_.h_cell_limit = ctx.h_cell_limit = (st_.grid->min_cell_width() - 2 * (drifted + m.this_drift)) / gamma_K;
    if (!(ctx.h_cell_limit > 0)) fail_drift(st_, m.this_drift, m.v_max, ctx.dt, m.support);
    fire(record);
    // Particles capped at the cell limit keep fewer neighbours than the target for this one step
    // (reported); their h now fills the cells, so the next step re-grids.
    report();
    end_fire();
    StepReport rep = report();
    rep.dt = ctx.dt;
    rep.sorted = sorted;
    return rep;
  }

  Checkpoint save() const override {
    if (st_.spread && !local_) throw std::logic_error("a checkpoint across ranks needs synchronise() first");
    return save_checkpoint(st_, st_.spread ? &whole_ranges_ : nullptr);
  }

  SumTotals totals() const override {
    const double* u = tasks::field(st_, "u", derived_).data[0];
    if (!local_) return block_totals(st_, u, [this](int b) { return st_.block_range(b); });
    return block_totals(st_, u, [this](int b) {  // every particle is here (synchronise())
      return Range{whole_ranges_[st_.grid->block_first_cell(b)], whole_ranges_[st_.grid->block_first_cell(b + 1)]};
    });
  }

  // Across ranks: every particle, in the whole order, on rank 0 or on every rank, until the next
  // step (a rank's own store waits aside).
  void synchronise(bool everywhere) override {
    if (!st_.spread || gathered_ == Gathered::everywhere || (gathered_ == Gathered::root && !everywhere)) return;
    hold_own();
    Store whole{};
    if (gather_whole(st_, whole, whole_ranges_, everywhere)) {
      local_.emplace(std::move(st_.p));
      st_.p = std::move(whole);
    }
    gathered_ = everywhere ? Gathered::everywhere : Gathered::root;
  }

  std::size_t size() const override { return st_.total_particles; }
  std::span<const std::int64_t> ids() const override { return st_.p.id; }
  std::vector<std::string> field_names() const override { return tasks::field_names(st_); }
  FieldColumns field(std::string_view name) const override { return tasks::field(st_, name, derived_); }
  std::vector<OutputField> snapshot_fields() const override { return tasks::snapshot_fields(st_); }
  std::vector<SchemeAttribute> describe() const override { return tasks::describe(st_); }
  // What a rank holds while it steps (not the whole store of an output).
  std::size_t particle_bytes() const override { return local_ ? local_->bytes() : st_.p.bytes(); }

  GridInfo grid_info() const override { return tasks::grid_info(st_); }
  const TaskGraph& graph() const override { return *graph_; }
  std::vector<std::size_t> node_particles() const override { return tasks::node_particles(st_, *graph_); }

 private:
  // New cells. Before the first sort every rank sorts every particle it holds (every one, and then
  // keeps its own blocks and their halo); a spread rank sends its own where they are kept now.
  void regrid(double min_width) {
    graph_.reset();  // the old graph and cells go before the new ones are made (the run's peak of memory)
    if (st_.spread) {
      regrid_spread(st_, min_width);
    } else {
      new_grid(st_, min_width);
      sort_particles(st_);
      st_.work.clear();
      st_.domain = partition(st_, block_weights(st_, block_sizes(st_)));
      if (!st_.domain.alone()) spread_out(st_);
    }
    build_graph();
    settle_sort();
  }

  // The same cells (across ranks, partitioned again first if the blocks' work has become too unequal).
  void resort() {
    if (!st_.spread) sort_particles(st_);
    else if (resort_spread(st_)) localise_tasks();
    settle_sort();
  }

  // After a sort: this rank's blocks summarised, every block's slot on every rank.
  void settle_sort() {
    summarise_blocks(st_);
    share_slots(st_);
    st_.needed_before.assign(st_.grid->num_blocks(), 0);  // every kept block is current
  }

  // Back to this rank's own store after synchronise().
  void hold_own() {
    gathered_ = Gathered::none;
    if (!local_) return;
    st_.p = std::move(*local_);
    local_.reset();
    whole_ranges_ = {};
  }

  // One step as data: the integrator's phases around the scheme's loops.
  void build_graph() {
    using enum PhaseShape;
    st_.work.assign(st_.grid->num_blocks(), 0.0);
    localise_tasks();
    st_.needed_before.assign(st_.grid->num_blocks(), 0);  // (each rank holds the whole state it starts from)
    GraphDeclaration decl;
    decl.num_blocks = st_.grid->num_blocks();
    // Costs for the order of ready nodes: the particles a node updates (a pair of cells: both).
    const CellGrid<D>& grid = *st_.grid;
    auto cell_size = [&](std::uint32_t c) { return double(grid.cell_end(int(c)) - grid.cell_begin(int(c))); };
    for (int b = 0; b < decl.num_blocks; ++b) decl.block_weights.push_back(1.0 + grid.block_end(b) - grid.block_begin(b));
    for (const PairTask<D>& t : grid.pair_tasks()) {
      decl.pair_task_blocks.push_back(t.touched);
      double w = 1;
      for (const CellPair<D>& cp : t.pairs) w += cp.is_self() ? cell_size(cp.ci) : cell_size(cp.ci) + cell_size(cp.cj);
      decl.pair_task_weights.push_back(w);
    }
    // Across ranks, a rank drifts its halo too (the same bits as its owner gets) and runs every
    // pair task that touches a block of its own; the rest is its own blocks' (distribution.hpp).
    const Domain& dom = st_.domain;
    decl.phases.push_back({"kick1", per_block, [this](int b) { if (st_.domain.kept[b]) kick1(st_, b); }, {}});
    decl.phases.push_back({"drift", per_block, [this](int b) { if (st_.domain.kept[b]) drift(st_, b); }, {}});
    bool first_pairs = true;
    for (int k = 0; k < static_cast<int>(S::loops.size()); ++k) {
      const SchemeLoop& loop = S::loops[k];
      if (loop.shape == pairs && !first_pairs && !dom.alone())
        decl.phases.push_back({"halo", single, [this](int) { refresh_active_halo(st_); }, {}});
      if (loop.shape == pairs) first_pairs = false;
      std::function<void(int)> body;
      if (loop.body == SchemeLoop::Body::density)
        body = [this](int t) { density(t); };
      else if (loop.body == SchemeLoop::Body::ghost)
        body = [this](int b) { if (st_.domain.mine[b]) ghost(b); };
      else if (loop.shape == pairs)
        body = [this, k](int t) {
          if (task_active(t) && !pair_task(t).pairs.empty())
            st_.scheme.run_pairs(k, *st_.grid, st_.bounds, pair_task(t), st_.limiter(), share_pieces);
        };
      else if constexpr (requires(Range r) { st_.scheme.run_block(k, r); })
        body = [this, k](int b) {
          if (st_.ctx.block_active[b] && st_.domain.mine[b]) st_.scheme.run_block(k, st_.block_range(b));
        };
      decl.phases.push_back({std::string(loop.name), loop.shape, std::move(body), {}});
    }
    decl.phases.push_back({"kick2", per_block, [this](int b) { if (st_.domain.mine[b]) kick2(st_, b); }, {}});
    decl.phases.push_back({"timestep", per_block, [this](int b) { if (st_.domain.mine[b]) timestep(st_, b); }, {}});
    decl.phases.push_back({"collect", single, [this](int) {
      share_slots(st_);
      st_.clock.collect(st_.ctx, st_.slots);
    }, {}});
    graph_ = std::make_unique<TaskGraph>(std::move(decl));
    ++st_.graph_builds;
  }

  // A pair task as this rank runs it: across ranks, without its cell pairs that touch no cell of
  // this rank's blocks (they would only update halo copies; a task left without pairs is not
  // this rank's). A particle's terms keep their order.
  const PairTask<D>& pair_task(int t) const {
    return st_.domain.alone() ? st_.grid->pair_tasks()[t] : local_tasks_[t];
  }

  void localise_tasks() { local_tasks_ = local_pair_tasks(st_); }

  // One fire; across ranks, a block that reports a problem brings every particle to every rank,
  // so that the diagnostic names its values wherever it is written: its owner first turns the
  // particles it names into their places in the whole order.
  void fire(bool record) {
    graph_->fire(record);
    st_.needed_before = st_.ctx.block_needed;
    for (std::size_t b = 0; b < st_.slots.size(); ++b)
      if (st_.ctx.block_active[b]) st_.work[b] += st_.slots[b].active;
    if (!st_.spread) return;
    bool problem = false;
    for (std::size_t b = 0; b < st_.slots.size(); ++b) {
      BlockSlot& s = st_.slots[b];
      if (!st_.ctx.block_active[b] || (s.ghost.failed < 0 && s.bad < 0 && s.slow < 0)) continue;
      problem = true;
      if (!st_.domain.mine[b]) continue;
      for (auto* i : {&s.ghost.failed, &s.bad, &s.slow})
        if (*i >= 0) *i = static_cast<std::remove_reference_t<decltype(*i)>>(st_.place[*i]);
    }
    if (problem) {
      share_slots(st_);
      synchronise(true);
    }
  }

  bool task_active(int t) const {
    for (int b : st_.grid->pair_tasks()[t].touched)
      if (st_.ctx.block_active[b]) return true;
    return false;
  }

  void density(int t) {
    if (!task_active(t) || pair_task(t).pairs.empty()) return;
    const PairTask<D>& task = pair_task(t);
    // With one shared step every particle is active: the loops with time bins serve both (one
    // instantiation less of every loop, which halves their compile time).
    auto run = [&]<bool Curl>() {
      pair_task_loop(DensityInteraction<K, true, Curl, true>(st_.p), *st_.grid, st_.bounds, task, true, share_pieces);
    };
    st_.scheme.needs_curl() ? run.template operator()<true>() : run.template operator()<false>();
  }

  void ghost(int b) {
    if (!st_.ctx.block_active[b]) return;
    st_.slots[b].ghost = st_.scheme.needs_curl() ? ghost_block<true>(st_, b) : ghost_block<false>(st_, b);
  }

  // After a fire: the time bins move on; the blocks active in it open steps in the next.
  void end_fire() {
    st_.clock.advance(st_.ctx);
    st_.active_before = st_.ctx.block_active;
  }

  // An estimate of the first Courant step from the initial conditions, to place the tick (over
  // every rank's particles).
  double first_step_estimate() const {
    double dt = std::numeric_limits<double>::infinity();
    const double g = st_.prm.gamma;
    for (std::size_t i = 0; i < st_.p.size(); ++i) {
      const double c = std::sqrt(g * (g - 1) * st_.scheme.initial_internal_energy(i));
      double v = 0;
      for (int d = 0; d < D; ++d) v += st_.p.v[d][i] * st_.p.v[d][i];
      dt = std::min(dt, gamma_K * st_.prm.cfl * st_.p.h[i] / (c + std::sqrt(v) + 1e-300));
    }
    dt = st_.prm.comm.minimum({dt})[0];
    return std::isfinite(dt) ? dt : 1.0;
  }

  // The fire's outcome; stops the run (PhysicsError) on the first problem any block reported.
  StepReport report() const {
    const StepContext& ctx = st_.ctx;
    StepReport rep;
    rep.min_bin = physics::max_bin;
    for (int b = 0; b < static_cast<int>(st_.slots.size()); ++b) {
      const BlockSlot& s = st_.slots[b];
      if (!ctx.block_active[b]) continue;
      if (s.ghost.failed >= 0) fail_ghost(st_, s.ghost);
      if (s.bad >= 0) {
        const char* what = bad_value(st_, static_cast<std::uint32_t>(s.bad));
        fail_value(st_, s.bad, what ? what : "a value");
      }
      if (s.slow >= 0) fail_slow(st_, s.slow, s.slow_dt);
      rep.ghost_iterations = std::max(rep.ghost_iterations, s.ghost.max_iterations);
      rep.ghost_recomputed += s.ghost.recomputed;
      rep.ghost_extrapolated += s.ghost.extrapolated;
      rep.h_capped += s.ghost.capped;
      rep.updated += s.active;
    }
    for (const BlockSlot& s : st_.slots) {
      rep.min_bin = std::min(rep.min_bin, ctx.bins ? s.min_bin : st_.clock.global_bin);
      rep.max_bin = std::max(rep.max_bin, ctx.bins ? s.max_bin : st_.clock.global_bin);
    }
    rep.time = st_.clock.time;
    rep.synchronised = ctx.sync;
    rep.dt_next = st_.clock.next_end() - st_.clock.time;
    return rep;
  }

  SolverState<S> st_;
  std::vector<PairTask<D>> local_tasks_;  // across ranks: pair_task()
  std::optional<Store> local_;             // across ranks, after synchronise(): this rank's own store
  std::vector<std::uint32_t> whole_ranges_;  // and the whole order's cell ranges (CellGrid::ranges())
  enum class Gathered { none, root, everywhere } gathered_ = Gathered::none;  // by synchronise()
  std::unique_ptr<TaskGraph> graph_;
  mutable std::map<std::string, Column, std::less<>> derived_;  // storage behind field() of derived fields
};

}  // namespace sphtask::tasks
