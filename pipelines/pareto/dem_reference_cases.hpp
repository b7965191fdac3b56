#pragma once
// A head-on binary collision of two equal bodies (frictionless, no gravity) against what the
// linear spring-dashpot promises analytically (solver/dem/contact_law.hpp): the coefficient of
// restitution e requested, and the largest overlap
//   delta_max = v0 sqrt(m_eff / k_n) exp(-zeta arccos(zeta) / sqrt(1 - zeta^2)),
// the maximum of delta(t) = v0 / omega_d exp(-zeta omega_0 t) sin(omega_d t) (omega_0 =
// sqrt(k_n / m_eff), omega_d = omega_0 sqrt(1 - zeta^2)), reached at omega_d t = arccos(zeta).
// Shared by the DEM contact-law test (tests/unit/dem/test_contact_law.cpp) and the pareto
// study's DEM cases (pareto_cases_dem.cpp).
#include "solver/dem/dem_system.hpp"

namespace rwmi::pareto {

enum class CollisionShape {
  kSphere,    // radius 0.05 m, R_s = half of it
  kMetaball,  // two control points on the axis (a prolate core, aspect ~2), tip to tip
};

struct BinaryCollisionSpec {
  CollisionShape shape = CollisionShape::kSphere;
  double restitution = 0.5;
  double dt = 0.0;              // DEM step [s]; 0: dt_fraction x the critical step
  double dt_fraction = 0.2;     // of DemSystem::critical_time_step() (numerics.dem_safety)
  double tolerance = 1e-3;      // contact solver residual tolerance (ContactSolverOptions)
  double approach_speed = 1.0;  // v0 [m/s], relative
  // The start gap grows by phase x v0 dt: where in a step the contact begins (the
  // discrete onset and end make the error depend on it at first order in dt).
  double phase = 0.0;
};

struct BinaryCollisionResult {
  double restitution = 0.0;  // measured: separation speed / approach speed
  double max_overlap = 0.0, max_overlap_reference = 0.0;  // [m]
  double contact_duration = 0.0;                          // pi / omega_d [s]
  double dt = 0.0;
  long steps = 0, contact_steps = 0;
  bool separated = false;  // the contact ended within the run
};

// Contact duration pi / omega_d of the spec's pair (for choosing dt per contact).
double binary_contact_duration(const BinaryCollisionSpec& spec);

BinaryCollisionResult run_binary_collision(const BinaryCollisionSpec& spec);

}  // namespace rwmi::pareto
