#pragma once
// The module plan of a scene (DESIGN.md, "One time step"): which parts run, how many steps,
// when output is written, the unit conversion and an estimate of the memory needed. `rwmi
// check` prints it; `rwmi run` prints it at the start.
#include <string>
#include <utility>
#include <vector>

#include "solver/scene/output_schedule.hpp"
#include "solver/scene/scene.hpp"

namespace rwmi::scene {

struct ModulePlan {
  // A prescribed flow (zero, constant, analytic) skips lbm; no particles skips dem and both
  // couplings; no solute skips rwm. dem and the couplings arrive later.
  bool lbm = false;
  bool dem = false;
  bool fluid_particle_coupling = false;
  bool solute_particle_coupling = false;
  bool rwm = false;
  // Binning happens only on output steps, and only when concentration is written.
  bool bin_concentration = false;
  OutputSchedule schedule{1, 1.0, 1, 0.0};
  // (what, bytes) per item of the memory estimate, and the total.
  std::vector<std::pair<std::string, double>> memory;
  double memory_bytes = 0.0;
};

ModulePlan make_plan(const Scene& scene);

// Multi-line, human-readable plan: units, modules, lattice, solute, output schedule, memory.
std::string describe_plan(const Scene& scene, const ModulePlan& plan);
// Throws InputError naming the estimate when plan.memory_bytes exceeds the memory this
// process may use (solver/common/memory.hpp): `rwmi run` refuses before writing anything.
void check_memory_fits(const ModulePlan& plan);

// "1.5 GiB", "12.0 MiB", ...
std::string format_bytes(double bytes);

}  // namespace rwmi::scene
