#pragma once
// DEM stability stress (issue 15): the step dt against the critical step of
// solver/dem/time_step.hpp (dt_crit = 2 / omega, omega^2 = k (2/m + 2 r^2 / I)).
//  - binary collision: two bodies meet head-on (no gravity, no friction); for e = 1 the kinetic
//    energy after / before measures the integration's energy error, for e < 1 the measured
//    restitution (spheres: normal relative velocity after / before) its damping error;
//  - resting pack: N bodies poured into a box under gravity and settled at a safe step, then
//    continued at dt / dt_crit: the energy change per unit time in units of N m g R_eq (growth is
//    numerical: the damped pack can only lose energy), the kinetic energy left and the overlap.
// Shapes: the sphere and the scanned stone D (data/particles/D.json, R_s = 0.1 R_eq).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "pipelines/stress/stress_report.hpp"
#include "solver/dem/contact_shape.hpp"

namespace rwmi::stress {

// "sphere" (exact sphere, R_s = 0.2 R) or a shape of data/particles (D: R_s = 0.1 R_eq, others
// 0.2 R_eq), at equivalent radius `radius` [m].
dem::ContactShape stress_contact_shape(const std::string& name, double radius);
std::filesystem::path stress_particles_dir();

struct CollisionSettings {
  double stiffness = 1e4;              // k_n [N/m]
  double restitution = 1.0;            // e
  double ratio = 0.2;                  // dt / dt_crit (the estimate)
  double impact_speed = 0.2;           // relative approach speed [m/s]
  std::uint64_t orientation_seed = 0;  // 0: identity orientations, else random ones
  // Contact solver residual tolerance (fraction of the core scale); 0: the time stepping's
  // default (dem::dynamics_solver_options, 1e-3).
  double contact_tolerance = 0.0;
};

struct CollisionResult {
  double dt = 0.0, critical_dt = 0.0;
  double energy_ratio = 0.0;       // kinetic energy after / before
  double restitution = 0.0;        // measured normal restitution (head-on centre line)
  double max_overlap_ratio = 0.0;  // max delta / R_s during the contact
  long steps_in_contact = 0;
  bool separated = false;  // the bodies left each other within the step budget
  bool blew_up = false;    // non-finite state, failed contact solve or E ratio > 1e3
};

CollisionResult run_collision(const dem::ContactShape& shape, const CollisionSettings& s);

struct PackSettings {
  int count = 20;
  double stiffness = 2e4;  // k_n [N/m] (pipelines/scenes/dem_pour_AD.json)
  double restitution = 0.3;
  double friction = 0.5;
  double settle_ratio = 0.2;   // dt / dt_crit while pouring and settling
  double settle_time = 0.4;    // [s]
  double measure_time = 0.05;  // [s] at each ratio
  std::uint64_t seed = 2024;
};

struct PackResult {
  double ratio = 0.0, dt = 0.0, critical_dt = 0.0;
  double energy_growth_rate = 0.0;  // (E_end - E_start) / (N m g R_eq) per second [1/s]
  double kinetic_end = 0.0;         // kinetic energy at the end / (N m g R_eq)
  double max_overlap_ratio = 0.0;   // max delta / R_s over the measurement
  double max_overlap_radius = 0.0;  // the same over R_eq
  bool blew_up = false;
};

// The settled pack (poured and settled once), then one measurement per ratio.
std::vector<PackResult> run_pack(const dem::ContactShape& shape, const PackSettings& s,
                                 const std::vector<double>& ratios);

StressReport run_dem_stress(Sweep sweep, const std::filesystem::path& out_dir);

}  // namespace rwmi::stress
