#pragma once
// The coupled part of `rwmi study stability` (issue 15): the driven-sphere stability map
// (driven_sphere_stability.hpp) over tau, collision operator and bounce-back rule, and its
// files:
//   stability_coupled.csv        tau,collision,bounce_back,max_stable_u,particle_re,
//                                first_unstable_u,drag_ratio,runs,wall_s,radius,distance,
//                                min_steps,u_low,u_high,resolution,note,failure
//   stability_coupled_<rule>.png one heat map per bounce-back rule: tau (rows) x operator
//                                (columns), the largest stable u printed in each cell
//   stability.md                 the map as a Markdown table (docs/stability.md)
// All written to a temporary name and renamed.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "pipelines/stability/driven_sphere_stability.hpp"

namespace rwmi::stability {

inline constexpr const char* kCoupledHeader =
    "tau,collision,bounce_back,max_stable_u,particle_re,first_unstable_u,drag_ratio,runs,wall_s,"
    "radius,distance,min_steps,u_low,u_high,resolution,note,failure";

struct CoupledMapOptions {
  std::vector<double> taus;
  std::vector<lbm::Collision> collisions;
  std::vector<coupling::BounceBack> rules;
  DrivenSphereSettings settings;
};

// The full map: tau in {0.5006, 0.501, 0.505, 0.51, 0.55, 0.6, 0.8, 1.0}, bgk, trt,
// regularized, linear, ibb, halfway, 5 % bisection. Quick (<= ~5 minutes on 2 threads): tau in
// {0.5006, 0.51, 0.6, 1.0}, 25 % bisection, a 10-cell crossing of at least 1000 steps (so its
// limits are not the full map's: shorter runs leave slow instabilities less time, and the
// coarser bracket's stable end lies lower).
CoupledMapOptions coupled_map_options(bool quick);

// Every (tau, operator, rule) of the options, in that nesting order; `progress` after each.
std::vector<StabilityEntry> run_coupled_map(
    const CoupledMapOptions& options, const std::function<void(const StabilityEntry&)>& progress);

// Reads a stability_coupled.csv back (e.g. several `--taus` runs' files joined under one
// header): the entries and the settings of its first row. InputError naming the file and row
// when a column is missing or a value does not parse.
std::vector<StabilityEntry> read_coupled_csv(const std::filesystem::path& path,
                                             DrivenSphereSettings& settings);

void write_coupled_csv(const std::filesystem::path& path, const std::vector<StabilityEntry>& map,
                       const DrivenSphereSettings& settings);
// `command` is the command line that produced the map (quoted in the table's caption).
void write_coupled_table(const std::filesystem::path& path, const std::vector<StabilityEntry>& map,
                         const DrivenSphereSettings& settings, const std::string& command);
// One PNG per rule in the map, named stability_coupled_<rule>.png in `dir`; returns the paths.
std::vector<std::filesystem::path> write_coupled_heatmaps(const std::filesystem::path& dir,
                                                          const std::vector<StabilityEntry>& map);

}  // namespace rwmi::stability
