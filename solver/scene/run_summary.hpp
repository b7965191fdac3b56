#pragma once
// What a run reports at its end: counts, the solute ledger, the body totals and the wall time of
// every stage of the time step (one table). Printed by `rwmi run` and written as summary.json.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "solver/coupling/fluid_particle.hpp"
#include "solver/coupling/solute_particle.hpp"
#include "solver/rwm/solute_ledger.hpp"
#include "solver/scene/stage_table.hpp"

namespace rwmi::scene {

// Metaball bodies of a run (scenes with a particles section).
struct BodyTotals {
  std::size_t bodies = 0;
  long long dem_steps = 0;
  double contacts = 0.0;  // summed over DEM steps
  std::size_t approximate = 0, failed = 0;
  double max_overlap_ratio = 0.0;    // max over the run of delta / R_s
  double final_overlap_ratio = 0.0;  // max delta / R_s at the end
  double kinetic_energy_j = 0.0;     // at the end
  double packing_fraction = 0.0;     // of the settled bed (NaN without axis-aligned gravity)
  double bed_height_m = 0.0;
};

// Fluid-particle coupling totals (scenes with lbm and bodies; paper §2.4.3). Mass in lattice
// units (one node at rest density = 1).
struct FluidBodyTotals {
  std::string bounce_back;                                  // numerics.bounce_back
  std::uint64_t links = 0, solid_nodes = 0;                 // at the end
  std::uint64_t covered = 0, uncovered = 0;                 // node transitions over the run
  std::uint64_t refill_bounce = 0, refill_equilibrium = 0;  // populations (Eqs. 26, 27)
  double mass_exchanged = 0.0;        // refilled minus covered mass, summed over the updates
  double max_step_mass_change = 0.0;  // the largest |refilled - covered| of one update
  double fluid_mass_start = 0.0, fluid_mass_end = 0.0;
  void add(const coupling::MappingStats& s);
};

struct RunSummary {
  long long steps = 0;
  double simulated_time_s = 0.0;
  double wall_s = 0.0;        // whole run, including setup
  StageTable stages;          // wall time per stage of the time step (and per observer)
  double solute_steps = 0.0;  // sum over steps of the solute particles moved
  long long outputs = 0;      // output steps written (VTK series)
  long long frames = 0;       // snapshots written by observers
  std::string movie;          // the movie file, when an observer encoded one
  int threads = 1;
  int ranks = 1;                          // MPI ranks of a distributed run
  std::array<int, 3> blocks = {1, 1, 1};  // its blocks per axis
  // Its halo exchanges and solute hand-overs: the slowest rank's seconds, all ranks' bytes and
  // particles (zero on one rank).
  double halo_exchange_s = 0.0, halo_bytes = 0.0, migration_s = 0.0, migrated = 0.0;
  long long halo_exchanges = 0;
  // rwmi check's memory estimate (module_plan.hpp) and the measured peak resident size [bytes].
  double memory_estimate_bytes = 0.0;
  double peak_resident_bytes = 0.0;
  SoluteLedger ledger;
  std::optional<BodyTotals> bodies;
  // Solute-body interaction counts (scenes with solute and bodies; paper Fig. 2 cases).
  std::optional<coupling::SoluteBodyStats> solute_bodies;
  std::optional<FluidBodyTotals> fluid_bodies;
  // Sections that observers add in finish() (e.g. "boundary_height"): lines for text() and
  // one summary.json key each.
  std::string observer_text;
  nlohmann::json observer_json = nlohmann::json::object();

  double solute_steps_per_s() const;  // per second of the solute stage
  double steps_per_s() const { return wall_s > 0 ? steps / wall_s : 0; }
  std::string text() const;  // the final summary lines
  nlohmann::json to_json() const;
};

}  // namespace rwmi::scene
