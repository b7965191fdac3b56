#pragma once
// What a run reports at its end: counts, the solute ledger, the body totals and the wall time of
// every stage of the time step (one table). Printed by `rwmi run` and written as summary.json.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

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
  SoluteLedger ledger;
  std::optional<BodyTotals> bodies;
  // Solute-body interaction counts (scenes with solute and bodies; paper Fig. 2 cases).
  std::optional<coupling::SoluteBodyStats> solute_bodies;

  double solute_steps_per_s() const;  // per second of the solute stage
  double steps_per_s() const { return wall_s > 0 ? steps / wall_s : 0; }
  std::string text() const;  // the final summary lines
  nlohmann::json to_json() const;
};

}  // namespace rwmi::scene
