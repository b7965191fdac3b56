#include "solver/scene/run.hpp"

#include <memory>
#include <optional>

#include "solver/common/error.hpp"
#include "solver/common/log.hpp"
#include "solver/common/memory.hpp"
#include "solver/common/parallel.hpp"
#include "solver/common/progress.hpp"
#include "solver/common/timer.hpp"
#include "solver/io/atomic_file.hpp"
#include "solver/scene/body_output.hpp"
#include "solver/scene/body_series.hpp"
#include "solver/scene/boundary_observer.hpp"
#include "solver/scene/dispersion_observer.hpp"
#include "solver/scene/gathered_step.hpp"
#include "solver/scene/module_plan.hpp"
#include "solver/scene/particle_system.hpp"
#include "solver/scene/run_checkpoint.hpp"
#include "solver/scene/scene_output.hpp"
#include "solver/scene/simulation.hpp"

namespace rwmi::scene {

namespace fs = std::filesystem;

namespace {

// Stage 6 of the time step: the solver's VTK series on scheduled steps, then the observers on
// the steps they ask for; each timed into the simulation's stage table.
class RunOutputs {
 public:
  // `resume`: the "outputs" section of a checkpoint to continue from (null: a new run).
  RunOutputs(Simulation& sim, const ModulePlan& plan, const fs::path& dir,
             const std::vector<Observer*>& observers, StateReader* resume = nullptr)
      : sim_(sim),
        plan_(plan),
        output_(sim.scene(), dir, sim.grid(), sim.sampler(), sim.distribution()),
        observers_(observers),
        output_stage_(sim.stages().add("output")) {
    const OutputConfig& out = sim.scene().output;
    if (sim.dem() && needs_shape_meshes()) meshes_ = shape_meshes(sim.scene(), out.surface_cells);
    // The bodies are replicated on every rank of a distributed run: rank 0 writes them.
    const bool root = !sim.distribution() || sim.distribution()->layout.rank == 0;
    if (sim.dem() && out.bodies_enabled && root) {
      bodies_ = std::make_unique<BodyOutput>(dir, output_.step_digits(),
                                             out.body_surfaces ? &meshes_ : nullptr);
      body_series_ =
          resume ? std::make_unique<BodySeries>(dir, *resume) : std::make_unique<BodySeries>(dir);
      if (out.bodies_every_steps > 0)
        body_schedule_.emplace(sim.scene().numerics.steps, sim.scene().numerics.dt,
                               out.bodies_every_steps, 0.0);
    }
    for (Observer* o : observers_) observer_stages_.push_back(sim.stages().add(o->stage_name()));
    // A distributed run: rank 0 alone holds observers; every rank gathers its part for them.
    if (const Distribution* d = sim.distribution()) {
      double any = observers_.empty() ? 0.0 : 1.0;
      d->comm->max(&any, 1);
      gathering_ = any > 0;
    }
    if (resume) {
      restore(*resume);
      return;
    }
    with_view([&](const StepView& view) {
      for (Observer* o : observers_) o->start(view);
    });
  }

  // Checkpoints: the .pvd lists, bodies.csv's length, the output count and each observer's
  // state (with its name, checked on restoring).
  void save_state(StateWriter& out) const {
    if (body_series_) body_series_->save_state(out);  // first: read by the constructor
    output_.save_state(out);
    if (bodies_) bodies_->save_state(out);
    out.put<std::int64_t>(outputs_);
    out.put<std::uint64_t>(observers_.size());
    for (const Observer* o : observers_) {
      StateWriter part;
      o->save_state(part);
      out.put(std::string(o->stage_name()));
      out.put_vector(part.bytes());
    }
  }

  // Everything due at the simulation's current step (step 0 always writes the VTK series).
  void at_step() {
    const long long step = sim_.step();
    const bool series_due = step == 0 || plan_.schedule.writes_at(step);
    if (series_due) write_series();
    if (body_series_ && (body_schedule_ ? body_schedule_->writes_at(step) : series_due)) {
      StageClock clock(sim_.stages(), output_stage_);
      body_series_->write(step, sim_.time(), sim_.dem()->bodies());
    }
    if (gathering_) {  // rank 0 says whether an observer is due, then every rank gathers
      double due = 0.0;
      for (const Observer* o : observers_) due = std::max(due, o->due(step) ? 1.0 : 0.0);
      sim_.distribution()->comm->max(&due, 1);
      if (due == 0.0) return;
    }
    with_view([&](const StepView& view) {
      for (std::size_t k = 0; k < observers_.size(); ++k) {
        if (!observers_[k]->due(step)) continue;
        StageClock clock(sim_.stages(), observer_stages_[k]);
        observers_[k]->observe(view);
      }
    });
  }

  void finish(RunSummary& summary) {
    for (std::size_t k = 0; k < observers_.size(); ++k) {
      Stopwatch clock;
      observers_[k]->finish(summary);
      sim_.stages().add_seconds(observer_stages_[k], clock.seconds());
    }
    summary.outputs = outputs_;
  }

 private:
  void restore(StateReader& in) {
    output_.restore_state(in);
    if (bodies_) bodies_->restore_state(in);
    outputs_ = in.get<std::int64_t>();
    in.expect(in.get<std::uint64_t>(), observers_.size(), "the number of observers");
    with_view([&](const StepView& view) {
      for (Observer* o : observers_) {
        if (in.get_string() != o->stage_name())
          in.fail(std::string("holds the state of another observer than \"") + o->stage_name() +
                  "\"");
        const std::vector<std::uint8_t> part = in.get_vector<std::uint8_t>();
        StateReader state(part.data(), part.size(), std::string("observer ") + o->stage_name());
        o->resume(view, state);
        state.expect_end();
      }
    });
  }

  // Calls `use` with the view of the current step: the simulation's own, or on a distributed
  // run with observers the step gathered on rank 0 (a collective: every rank comes here).
  template <class Use>
  void with_view(Use&& use) {
    if (!gathering_) {
      if (observers_.empty() && sim_.distribution()) return;
      use(StepView(sim_, meshes_));
      return;
    }
    const Stopwatch clock;
    const GatheredStep gathered = gather_step(sim_, *sim_.distribution());
    sim_.stages().add_seconds(output_stage_, clock.seconds());
    if (!observers_.empty()) use(StepView(sim_.scene(), gathered, meshes_));
  }

  bool needs_shape_meshes() const {
    const OutputConfig& out = sim_.scene().output;
    bool needed = out.bodies_enabled && out.body_surfaces;
    for (const Observer* o : observers_) needed = needed || o->needs_shape_meshes();
    return needed;
  }

  void write_series() {
    StageClock clock(sim_.stages(), output_stage_);
    sim_.check_state();
    static const std::vector<double> kNoField;
    const auto& c = plan_.bin_concentration ? sim_.concentration() : kNoField;
    output_.write(sim_.step(), sim_.time(), sim_.solutes(), c, sim_.fluid_fields());
    if (bodies_) bodies_->write(sim_.step(), sim_.time(), *sim_.dem());
    ++outputs_;
  }

  Simulation& sim_;
  const ModulePlan& plan_;
  SceneOutput output_;
  std::vector<ShapeMesh> meshes_;
  std::unique_ptr<BodyOutput> bodies_;
  std::unique_ptr<BodySeries> body_series_;      // bodies.csv
  std::optional<OutputSchedule> body_schedule_;  // output.bodies.every_steps; else the series'
  std::vector<Observer*> observers_;
  int output_stage_;
  std::vector<int> observer_stages_;
  long long outputs_ = 0;
  bool gathering_ = false;  // a distributed run whose rank 0 has observers
};

// The state's sections; "run" holds the wall time of the run so far (the summary's).
std::vector<io::CheckpointSection> checkpoint_sections(const Simulation& sim,
                                                       const RunOutputs& outputs, double wall_s) {
  StateWriter simulation, output, run;
  sim.save_state(simulation);
  outputs.save_state(output);
  run.put(wall_s);
  std::vector<io::CheckpointSection> sections;
  sections.push_back(io::checkpoint_section("simulation", std::move(simulation)));
  sections.push_back(io::checkpoint_section("outputs", std::move(output)));
  sections.push_back(io::checkpoint_section("run", std::move(run)));
  return sections;
}

// --restart: the newest checkpoint in options.restart_dir restored into `sim` (and the wall
// time of the run before it); none without a restart.
std::optional<io::Checkpoint> restore_simulation(Simulation& sim, const RunOptions& options,
                                                 const fs::path& dir, double& wall_before) {
  if (!options.restart_dir) return std::nullopt;
  // A distributed run: each rank its own state, of the newest step every rank completed.
  const bool distributed = sim.distribution() != nullptr;
  io::Checkpoint restart = distributed
                               ? load_restart(sim.scene(), *options.restart_dir, *options.comm)
                               : load_restart(sim.scene(), *options.restart_dir);
  read_section(restart, "simulation", [&](StateReader& in) { sim.restore_state(in); });
  read_section(restart, "run", [&](StateReader& in) { wall_before = in.get<double>(); });
  // Every rank writes its pieces under its own temporary names: rank 0 clears the folder's
  // stale ones before any rank writes again (the first step's exchange orders them).
  if (!distributed || sim.distribution()->layout.rank == 0) remove_stale_temporaries(dir);
  if (options.log)
    std::fprintf(options.log, "restart: continuing from %s (step %lld)\n",
                 restart.folder.string().c_str(), restart.step);
  return restart;
}

// The solute per rank at the start: a split given by numerics.blocks, or a source the chosen
// split can only estimate (a sphere), can leave one rank with more than its share (the paper's
// section 4 band lies in one z-layer: a cut across z leaves it all to one rank).
void report_solute_balance(const Simulation& sim, Communicator& comm, std::FILE* log) {
  double most = static_cast<double>(sim.solutes().size());
  const double total = sum_over_ranks(most, comm);
  comm.max(&most, 1);
  if (total == 0) return;
  const double ratio = most / (total / comm.size());
  if (log)
    std::fprintf(log, "solute per rank: at most %.0f of %.0f (%.2f x the mean)\n", most, total,
                 ratio);
  if (ratio > 1.5 && comm.rank() == 0)
    log_warning("the solute is unevenly spread over the ranks (the busiest holds " +
                format_number(ratio) +
                " x the mean): set numerics.blocks to split the axes the solute fills (for a "
                "band across z, x or y)");
}

std::optional<BodyTotals> final_body_totals(const Simulation& sim) {
  if (!sim.dem()) return std::nullopt;
  BodyTotals totals = sim.body_totals();
  totals.kinetic_energy_j = dem::total_kinetic_energy(sim.dem()->bodies());
  totals.final_overlap_ratio = sim.dem()->stats().max_overlap_ratio;
  const BedReport bed = bed_packing(*sim.dem(), sim.scene());
  totals.packing_fraction = bed.packing_fraction;
  totals.bed_height_m = bed.bed_height;
  return totals;
}

}  // namespace

fs::path run_output_dir(const Scene& scene, const RunOptions& options) {
  return options.out_dir ? *options.out_dir : scene.output.dir;
}

RunSummary run_scene(const Scene& scene, const RunOptions& options,
                     const std::vector<Observer*>& observers) {
  Stopwatch total;
  const ScopedThreadCount threads(options.threads ? *options.threads : scene.numerics.threads);
  const ModulePlan plan = make_plan(scene);
  check_memory_fits(plan);
  const fs::path dir = run_output_dir(scene, options);
  if (options.log) std::fprintf(options.log, "%s", describe_plan(scene, plan).c_str());

  std::optional<Distribution> distribution;
  if (options.comm && options.comm->size() > 1)
    distribution = make_distribution(scene, *options.comm);
  const bool root = !distribution || distribution->layout.rank == 0;
  if (options.log && distribution) {
    const std::array<int, 3>& b = distribution->layout.blocks;
    std::fprintf(options.log, "distributed: %s on %d x %d x %d blocks\n",
                 options.comm->describe().c_str(), b[0], b[1], b[2]);
  }
  Simulation sim(scene, distribution ? &*distribution : nullptr);
  if (distribution) report_solute_balance(sim, *options.comm, options.log);
  double wall_before = 0.0;  // of the checkpointed run [s]
  const std::optional<io::Checkpoint> restart = restore_simulation(sim, options, dir, wall_before);
  // The solver's own measurements observe the run like vis/'s snapshots, after them.
  // On a distributed run they observe the step gathered on rank 0, as vis/'s observers do.
  const std::unique_ptr<Observer> boundary = root ? make_boundary_observer(scene, dir) : nullptr;
  const std::unique_ptr<Observer> dispersion =
      root ? make_dispersion_observer(scene, dir) : nullptr;
  std::vector<Observer*> all_observers = observers;
  for (Observer* o : {boundary.get(), dispersion.get()})
    if (o) all_observers.push_back(o);
  std::optional<RunOutputs> outputs_holder;
  if (restart)
    read_section(*restart, "outputs", [&](StateReader& in) {
      outputs_holder.emplace(sim, plan, dir, all_observers, &in);
    });
  else
    outputs_holder.emplace(sim, plan, dir, all_observers);
  RunOutputs& outputs = *outputs_holder;
  RunCheckpoints checkpoints(scene, dir, sim.stages(), distribution ? options.comm : nullptr);
  if (root) io::write_text_atomically(dir / "scene.json", scene.source.dump(2) + "\n");
  if (!restart) {
    // An earlier run's: they would not match the new files.
    if (root) io::remove_checkpoints(dir);
    if (distribution) io::remove_checkpoints(rank_folder(dir, distribution->layout.rank));
    outputs.at_step();
  }
  ProgressReporter progress(scene.numerics.steps, scene.numerics.dt,
                            options.log ? options.log : stderr, options.progress_interval_s);
  for (long long step = sim.step() + 1; step <= scene.numerics.steps; ++step) {
    sim.advance();
    outputs.at_step();
    if (checkpoints.due(step))
      checkpoints.write(
          step, [&] { return checkpoint_sections(sim, outputs, wall_before + total.seconds()); });
    if (options.log) progress.update(step);
  }
  if (options.log) progress.finish();

  RunSummary summary;
  outputs.finish(summary);
  summary.steps = scene.numerics.steps;
  summary.simulated_time_s = sim.time();
  summary.threads = thread_count();
  summary.solute_steps = sim.solute_steps();
  summary.ledger = sim.ledger();
  if (distribution) {
    summary.ranks = options.comm->size();
    summary.blocks = distribution->layout.blocks;
    summary.ledger = summed_ledger(sim.ledger(), *options.comm);
    summary.solute_steps = sum_over_ranks(summary.solute_steps, *options.comm);
    const DistributionStats& d = sim.distribution_stats();
    double slowest[2] = {d.halo_exchange_s, d.migration_s};
    options.comm->max(slowest, 2);
    summary.halo_exchange_s = slowest[0];
    summary.migration_s = slowest[1];
    summary.halo_bytes = sum_over_ranks(d.halo_bytes, *options.comm);
    summary.migrated = sum_over_ranks(d.migrated, *options.comm);
    summary.halo_exchanges = d.halo_exchanges;
  }
  summary.bodies = final_body_totals(sim);
  if (const auto* s = sim.solute_body_stats())
    summary.solute_bodies = distribution ? summed_solute_body_stats(*s, *options.comm) : *s;
  if (sim.fluid_bodies()) summary.fluid_bodies = sim.fluid_body_totals();
  summary.stages = sim.stages();
  summary.wall_s = wall_before + total.seconds();
  summary.memory_estimate_bytes = plan.memory_bytes;
  summary.peak_resident_bytes = peak_resident_bytes();
  if (!root) return summary;
  io::write_text_atomically(dir / "summary.json", summary.to_json().dump(2) + "\n");
  if (options.log) std::fprintf(options.log, "%s", summary.text().c_str());
  return summary;
}

}  // namespace rwmi::scene
