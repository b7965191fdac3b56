#include "solver/dem/forces.hpp"

#include <cmath>

#include "solver/dem/loops.hpp"

namespace rwmi::dem {

Vec3 PrescribedAcceleration::at(double t) const {
  if (amplitude == 0.0) return Vec3::Zero();
  return amplitude * std::cos(2.0 * M_PI * t / period + phase) * direction.normalized();
}

void add_body_forces(const BodyForces& f, double t, RigidBodies& b) {
  const Vec3 a = f.oscillation.at(t);
  for_each_body(static_cast<index_t>(b.size()), [&](index_t i) {
    b.force[i] += b.mass[i] * (f.gravity + a) - f.fluid_density * b.volume[i] * f.gravity +
                  b.external_force[i];
    b.torque[i] += b.external_torque[i];
  });
}

}  // namespace rwmi::dem
