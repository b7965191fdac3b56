#include "solver/scene/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "solver/common/error.hpp"
#include "solver/rwm/solute_domain.hpp"
#include "solver/scene/module_plan.hpp"

namespace rwmi::scene {

namespace {

double rate(double count, double seconds) {
  return seconds > 0 ? count / seconds : 0.0;
}

std::string body_text(const BodyTotals& p, double dem_wall_s) {
  char line[512];
  std::snprintf(line, sizeof line,
                "bodies (dem): %zu bodies, %lld DEM steps (%.1f steps/s, %.3g contacts/s), "
                "approximate solves %zu, failed %zu, max overlap %.3f R_s\n",
                p.bodies, p.dem_steps, rate(p.dem_steps, dem_wall_s), rate(p.contacts, dem_wall_s),
                p.approximate, p.failed, p.max_overlap_ratio);
  std::string out = line;
  std::snprintf(line, sizeof line, "bodies at the end: kinetic energy %.4g J, max overlap %.3g R_s",
                p.kinetic_energy_j, p.final_overlap_ratio);
  out += line;
  if (std::isfinite(p.packing_fraction)) {
    std::snprintf(line, sizeof line, ", bed height %.4g m, packing fraction %.3f", p.bed_height_m,
                  p.packing_fraction);
    out += line;
  }
  return out + "\n";
}

nlohmann::json body_json(const BodyTotals& p, double dem_wall_s) {
  return {
      {"bodies", p.bodies},
      {"dem_steps", p.dem_steps},
      {"dem_steps_per_s", rate(p.dem_steps, dem_wall_s)},
      {"contacts_per_s", rate(p.contacts, dem_wall_s)},
      {"approximate_solves", p.approximate},
      {"failed_solves", p.failed},
      {"max_overlap_ratio", p.max_overlap_ratio},
      {"final_overlap_ratio", p.final_overlap_ratio},
      {"kinetic_energy_J", p.kinetic_energy_j},
      {"bed_height_m", p.bed_height_m},
      {"packing_fraction", std::isfinite(p.packing_fraction) ? nlohmann::json(p.packing_fraction)
                                                             : nlohmann::json(nullptr)}};
}

nlohmann::json ledger_json(const SoluteLedger& ledger) {
  nlohmann::json left = nlohmann::json::object();
  for (int f = 0; f < 6; ++f) left[face_name(f)] = ledger.left[f];
  return {{"injected", ledger.injected},
          {"present", ledger.present},
          {"left", left},
          {"removed", ledger.removed},
          {"balanced", ledger.balanced()}};
}

std::string solute_body_text(const coupling::SoluteBodyStats& s) {
  char line[512];
  std::snprintf(line, sizeof line,
                "solute at bodies: type II (refilled) %llu, type III %llu, type IV (reflected) "
                "%llu, returned to start %llu, removed at start %llu, bisections mean %.2f max "
                "%d\n",
                static_cast<unsigned long long>(s.inside_inside),
                static_cast<unsigned long long>(s.inside_outside),
                static_cast<unsigned long long>(s.outside_inside),
                static_cast<unsigned long long>(s.returned_to_start),
                static_cast<unsigned long long>(s.removed_at_start), s.mean_bisections(),
                s.bisection_max);
  return line;
}

nlohmann::json solute_body_json(const coupling::SoluteBodyStats& s) {
  return {{"type_II_refilled", s.inside_inside},
          {"type_III", s.inside_outside},
          {"type_IV_reflected", s.outside_inside},
          {"returned_to_start", s.returned_to_start},
          {"removed_at_start", s.removed_at_start},
          {"refill_fallbacks", s.refill_fallbacks},
          {"left_after_reflection", s.left},
          {"bisection_iterations_mean", s.mean_bisections()},
          {"bisection_iterations_max", s.bisection_max}};
}

std::string fluid_body_text(const FluidBodyTotals& f) {
  char line[512];
  const double drift = f.fluid_mass_start > 0 ? f.fluid_mass_end / f.fluid_mass_start - 1.0 : 0.0;
  std::snprintf(line, sizeof line,
                "fluid at bodies (%s bounce-back): %llu links, %llu solid nodes; %llu nodes "
                "covered, %llu refilled (%llu populations by Eq. 26, %llu by Eq. 27); fluid mass "
                "drift %.3e (refill minus covered %.3e lattice units, at most %.3e in one "
                "step)\n",
                f.bounce_back.c_str(), static_cast<unsigned long long>(f.links),
                static_cast<unsigned long long>(f.solid_nodes),
                static_cast<unsigned long long>(f.covered),
                static_cast<unsigned long long>(f.uncovered),
                static_cast<unsigned long long>(f.refill_bounce),
                static_cast<unsigned long long>(f.refill_equilibrium), drift, f.mass_exchanged,
                f.max_step_mass_change);
  return line;
}

nlohmann::json fluid_body_json(const FluidBodyTotals& f) {
  return {{"bounce_back", f.bounce_back},
          {"links", f.links},
          {"solid_nodes", f.solid_nodes},
          {"nodes_covered", f.covered},
          {"nodes_refilled", f.uncovered},
          {"populations_refilled_eq26", f.refill_bounce},
          {"populations_refilled_eq27", f.refill_equilibrium},
          {"mass_exchanged_lattice", f.mass_exchanged},
          {"max_step_mass_change_lattice", f.max_step_mass_change},
          {"fluid_mass_start_lattice", f.fluid_mass_start},
          {"fluid_mass_end_lattice", f.fluid_mass_end}};
}

}  // namespace

void FluidBodyTotals::add(const coupling::MappingStats& s) {
  links = s.links;
  solid_nodes = s.solid_nodes;
  covered += s.covered;
  uncovered += s.uncovered;
  refill_bounce += s.refill_bounce;
  refill_equilibrium += s.refill_equilibrium;
  mass_exchanged += s.mass_change();
  max_step_mass_change = std::max(max_step_mass_change, std::abs(s.mass_change()));
}

double RunSummary::solute_steps_per_s() const {
  return rate(solute_steps, stages.seconds("solute"));
}

std::string RunSummary::text() const {
  char line[512];
  std::snprintf(line, sizeof line,
                "summary: %lld steps, t = %s s, wall time %.3f s, %.1f steps/s, %.2f M solute "
                "particle-steps/s on %d thread(s) x %d rank(s), %lld output steps\n",
                steps, format_number(simulated_time_s).c_str(), wall_s, steps_per_s(),
                solute_steps_per_s() / 1e6, threads, ranks, outputs);
  std::string out = line + stages.text(wall_s);
  if (ranks > 1) {
    std::snprintf(line, sizeof line,
                  "distributed: %d ranks, %d x %d x %d blocks; halo exchange %.3f s (slowest rank, "
                  "in the fluid stage), %s sent; solute hand-over %.3f s, %.0f particles\n",
                  ranks, blocks[0], blocks[1], blocks[2], halo_exchange_s,
                  format_bytes(halo_bytes).c_str(), migration_s, migrated);
    out += line;
  }
  std::snprintf(line, sizeof line, "memory: peak resident %s, estimate %s\n",
                format_bytes(peak_resident_bytes).c_str(),
                format_bytes(memory_estimate_bytes).c_str());
  out += line;
  if (bodies) out += body_text(*bodies, stages.seconds("dem"));
  if (solute_bodies) out += solute_body_text(*solute_bodies);
  if (fluid_bodies) out += fluid_body_text(*fluid_bodies);
  out += observer_text;
  if (frames > 0) {
    std::snprintf(line, sizeof line, "snapshots: %lld frame(s)%s%s\n", frames,
                  movie.empty() ? "" : ", movie ", movie.c_str());
    out += line;
  }
  return out + "solute ledger: " + ledger.summary() + "\n";
}

nlohmann::json RunSummary::to_json() const {
  nlohmann::json out = {
      {"steps", steps},
      {"simulated_time_s", simulated_time_s},
      {"wall_time_s", wall_s},
      {"stages", stages.to_json(wall_s)},
      {"snapshots", frames},
      {"movie", movie},
      {"solute_particle_steps", solute_steps},
      {"solute_particle_steps_per_s", solute_steps_per_s()},
      {"steps_per_s", steps_per_s()},
      {"threads", threads},
      {"ranks", ranks},
      {"blocks", blocks},
      {"distributed",
       {{"halo_exchange_s", halo_exchange_s},
        {"halo_exchanges", halo_exchanges},
        {"halo_bytes", halo_bytes},
        {"solute_migration_s", migration_s},
        {"solute_migrated", migrated}}},
      {"memory",
       {{"estimate_bytes", memory_estimate_bytes},
        {"peak_resident_bytes", peak_resident_bytes},
        {"peak_over_estimate",
         memory_estimate_bytes > 0 ? peak_resident_bytes / memory_estimate_bytes : 0.0}}},
      {"output_steps", outputs},
      {"ledger", ledger_json(ledger)}};
  if (bodies) out["bodies"] = body_json(*bodies, stages.seconds("dem"));
  if (solute_bodies) out["solute_bodies"] = solute_body_json(*solute_bodies);
  if (fluid_bodies) out["fluid_bodies"] = fluid_body_json(*fluid_bodies);
  for (const auto& [key, value] : observer_json.items()) out[key] = value;
  return out;
}

}  // namespace rwmi::scene
