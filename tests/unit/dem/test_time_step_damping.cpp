// The damped critical step (solver/dem/time_step.hpp, issue 15): (2/omega)(sqrt(1 + zeta^2) -
// zeta) for the most damped material, and what it guards against: velocity Verlet on one
// damped linear spring-dashpot (the DEM's kick-drift-kick with the force evaluated at the
// half-step velocity) blows up just above that bound and stays bounded just below it.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/dem/contact_law.hpp"
#include "solver/dem/dem_system.hpp"
#include "solver/dem/time_step.hpp"

namespace rwmi::dem {
namespace {

TEST(DemTimeStep, DampingFactorIsTheCentralDifferenceBound) {
  EXPECT_DOUBLE_EQ(damped_step_factor(0.0), 1.0);
  const double zeta = damping_ratio_from_restitution(0.3);
  EXPECT_NEAR(damped_step_factor(zeta), std::sqrt(1 + zeta * zeta) - zeta, 1e-15);
  EXPECT_NEAR(damped_step_factor(zeta), 0.70, 0.01);  // e = 0.3, as docs/stress.md quotes
}

// Largest |x| over n steps of kick-drift-kick for m x'' = -k x - c x', the damping force taken
// at the velocity after the first half kick (what DemSystem::step does).
double verlet_amplitude(double omega, double zeta, double dt, int steps) {
  double x = 1.0, v = 0.0, a = -omega * omega * x, peak = 0.0;
  for (int n = 0; n < steps; ++n) {
    v += 0.5 * dt * a;
    x += dt * v;
    a = -omega * omega * x - 2.0 * zeta * omega * v;
    v += 0.5 * dt * a;
    peak = std::max(peak, std::abs(x));
  }
  return peak;
}

TEST(DemTimeStep, DampedBoundSeparatesStableFromUnstable) {
  const double omega = 1.0;
  for (double e : {0.9, 0.5, 0.3}) {
    const double zeta = damping_ratio_from_restitution(e);
    const double bound = 2.0 / omega * damped_step_factor(zeta);
    EXPECT_LT(verlet_amplitude(omega, zeta, 0.98 * bound, 2000), 10.0) << "e " << e;
    EXPECT_GT(verlet_amplitude(omega, zeta, 1.02 * bound, 2000), 1e3) << "e " << e;
  }
}

TEST(DemTimeStep, SystemStepCarriesTheMostDampedMaterial) {
  DemConfig c;
  c.materials = {Material{}, Material{}};
  c.materials[0].restitution = 1.0;
  c.materials[1].restitution = 0.3;
  DemSystem dem(c, {make_sphere_contact_shape(0.01)});
  dem.add_body(0, 0, Vec3(0.5, 0.5, 0.5));
  const double m = dem.bodies().mass[0], i = dem.bodies().inertia[0].minCoeff();
  const double r = dem.shapes()[0].bounding_radius, k = c.materials[0].normal_stiffness;
  EXPECT_NEAR(
      dem.critical_time_step(),
      critical_time_step(m, i, r, k) * damped_step_factor(damping_ratio_from_restitution(0.3)),
      1e-15);
}

}  // namespace
}  // namespace rwmi::dem
