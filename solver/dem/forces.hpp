#pragma once
// Body forces of Eq. 4: gravity m g, buoyancy -rho_f V g, a prescribed time-dependent
// acceleration such as the paper's Eq. 37, a(t) = A cos(2 pi t / T + phase) d, and the external
// force/torque hook (RigidBodies::external_force/external_torque, held over the sub-steps).
#include "solver/dem/rigid_body.hpp"

namespace rwmi::dem {

struct PrescribedAcceleration {
  double amplitude = 0.0;          // A [m/s^2]
  double period = 1.0;             // T [s]
  double phase = 0.0;              // [rad]
  Vec3 direction = Vec3::UnitX();  // d (normalised on use)
  Vec3 at(double t) const;         // Eq. 37
};

struct BodyForces {
  Vec3 gravity = Vec3::Zero();  // [m/s^2]
  double fluid_density = 0.0;   // [kg/m^3], 0 = dry
  PrescribedAcceleration oscillation;
};

// Adds the body forces at time t and the external hook to bodies.force / bodies.torque.
void add_body_forces(const BodyForces& forces, double t, RigidBodies& bodies);

}  // namespace rwmi::dem
