#pragma once
// The coupled stability map of `rwmi study stability --parts coupled` (issue 15, "Stability
// stress"): the largest lattice velocity at which a sphere driven through fluid at rest stays
// stable, for one collision operator, bounce-back rule and tau.
//
// The case: a metaball sphere of radius R = 5 dx (the resolution of the paper's oscillating-bed
// bodies, pipelines/scenes/paper_4_oscillator.json: R_eq = 5 mm on dx = 1 mm) in a periodic
// 6R x 4R x 4R box (the Galilean-invariance validation's box, solid fraction 4.4 %), centre off
// the lattice, moved at a prescribed lattice velocity u along x through fluid at rest
// (coupling::CoupledSphere, re-mapped every step with the scene's refill and momentum
// exchange). It crosses `distance` = 20 cells and runs at least `min_steps` = 3000 steps: near
// tau = 1/2 the instabilities of the boundary rules grow slowly (ibb stops after ~270-830
// steps, tests/validation/coupling/validate_galilean.cpp; at the map's limits most runs stop
// after 1000-3000 steps), so the limit depends on the run's length and is stated with it.
// Stable means all of:
//   - the lattice guard (NaN, non-positive density, Mach |u| / c_s above numerics.mach_limit's
//     default 0.5, so u < 0.289) never fires;
//   - the drag is finite at every step;
//   - the drag averaged over the second half of the first crossing, divided by the
//     quasi-steady drag 1/2 rho u^2 pi R^2 C_d(Re) of an isolated sphere (Schiller-Naumann,
//     Re = 2 R u / nu), lies within +-kDragBand: a run that does not blow up but whose force
//     runs away is not a usable coupled run.
#include <string>

#include "solver/coupling/bounce_back.hpp"
#include "solver/lbm/lbm_config.hpp"

namespace rwmi::stability {

// The sane band of the mean drag over the quasi-steady drag. The periodic box raises the drag
// over the isolated sphere's (Hasimoto: ~2.4x at 4.4 % solids in Stokes flow) and the fluid
// started at rest adds the added-mass and history forces of the impulsive start, so values of a
// few are physical. The halfway rule's mean drag over a crossing can be negative at small u:
// its drag is dominated by the impulses of the nodes it covers and uncovers
// (docs/fluid_particle.md); that is an accuracy matter (rwmi study pareto), not a blow-up, so
// the band is symmetric.
inline constexpr double kDragBand = 20.0;

struct DrivenSphereCase {
  lbm::Collision collision = lbm::Collision::kRegularized;
  coupling::BounceBack rule = coupling::BounceBack::kLinear;
  double tau = 0.5006;
};

struct DrivenSphereSettings {
  double radius = 5.0;                  // sphere radius [dx]
  double distance = 20.0;               // cells crossed
  long min_steps = 3000;                // steps at least, whatever u
  double u_low = 0.005, u_high = 0.28;  // bisection bracket (lattice velocities)
  double resolution = 0.05;             // bisection stops when u_unstable / u_stable < 1 + this
};

struct DriveOutcome {
  bool stable = true;
  long steps = 0;           // steps run (the step where it failed when unstable)
  double drag_ratio = 0.0;  // mean drag (second half of the first crossing) / quasi-steady
  std::string reason;       // why unstable: "guard at step 312", "drag ratio 41", ...
};

// Kinematic viscosity in lattice units, (tau - 1/2) / 3, and the particle Reynolds number
// u 2R / nu.
double lattice_viscosity(double tau);
double particle_reynolds(double u, double radius, double tau);

// One run of the driven sphere at lattice velocity u.
DriveOutcome drive_sphere(const DrivenSphereCase& c, double u, const DrivenSphereSettings& s);

struct StabilityEntry {
  DrivenSphereCase c;
  double max_stable_u = 0.0;      // 0: unstable already at u_low
  double first_unstable_u = 0.0;  // the bisection's upper end (u_high when nothing failed)
  double drag_ratio = 0.0;        // of the run at max_stable_u
  int runs = 0;
  double wall_s = 0.0;
  std::string note;     // "", "stable at the bracket's top", "unstable at the bracket's bottom"
  std::string failure;  // DriveOutcome::reason of the run at first_unstable_u
};

// Largest stable u in [u_low, u_high] by bisection in log u (stable below, unstable above).
StabilityEntry largest_stable_velocity(const DrivenSphereCase& c, const DrivenSphereSettings& s);

}  // namespace rwmi::stability
