#pragma once
// Helpers shared by the LBM validation tests (lattice units throughout: dx = dt = rho0 = 1).
// They live with the LBM reference cases of the Pareto study (pipelines/pareto), which run the
// same set-ups.
#include "pipelines/pareto/lbm_lattice_setup.hpp"

namespace rwmi::lbm::validation {

using pareto::kPi;
using pareto::lattice_config;
using pareto::set_velocity_field;
using pareto::velocity;

}  // namespace rwmi::lbm::validation
