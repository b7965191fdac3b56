#pragma once
// Fluid-particle validations through the scene time loop (issue 11, validations 4-6): scenes
// with particles and fluid.model = "lbm" run by scene::Simulation, each against a published
// reference. One tier (tier_quick.cpp: CI, tier_full.cpp: finer lattices) sets the sizes.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipelines/pareto/ten_cate_reference.hpp"
#include "solver/scene/simulation.hpp"

namespace rwmi::validation {

struct FluidParticleTier {
  std::string name;             // "quick" or "full"
  int settling_cells;           // ten Cate box: lattice cells across its 100 mm width
  int jeffery_half_length;      // Jeffery orbit: the spheroid's semi-major axis in cells
  int jeffery_quarter_periods;  // quarter periods timed (after the start-up)
  int shape_cells;              // shapes A-C: cells across the 40 mm box
};

extern const FluidParticleTier kFluidParticleTier;

// Validation 5: a sphere settling in a closed box vs ten Cate et al. (2002), case "E2" or "E4",
// with numerics.bounce_back = rule ("ibb", "linear", "halfway"); cells: across the box.
using SettlingResult = pareto::SettlingResult;  // pipelines/pareto/ten_cate_reference.hpp
SettlingResult run_ten_cate(const std::string& case_name, int cells, const std::string& rule);
void validate_ten_cate(const std::string& case_name, double tolerance);
void validate_ten_cate_convergence(const std::string& case_name, double tolerance);
void compare_bounce_back_ten_cate(const std::string& case_name, int cells);

// Validation 4: Jeffery orbit of a free prolate metaball in simple shear.
void validate_jeffery_orbit();

// Validation 6: shapes A-C settling: the maximum projected area ends perpendicular to gravity.
void validate_shape_settling(const std::string& shape);

// The solid map against f >= 1 at the node centres (pipelines/pareto/ten_cate_reference.hpp).
using MapCheck = pareto::MapCheck;

}  // namespace rwmi::validation
