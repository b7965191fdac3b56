// Contact law: restitution of the linear spring-dashpot, Coulomb sticking/sliding on an
// incline, rolling without slipping, no energy drift without damping.
#include <gtest/gtest.h>

#include <cmath>

#include "pipelines/pareto/dem_reference_cases.hpp"
#include "solver/common/error.hpp"
#include "solver/dem/dem_system.hpp"

namespace rwmi::dem {
namespace {

DemConfig box_config(double half) {
  DemConfig c;
  c.domain.lo = Vec3(-half, -half, -half);
  c.domain.hi = Vec3(half, half, half);
  c.materials[0].density = 1000.0;
  c.materials[0].normal_stiffness = 1e4;
  return c;
}

// Head-on pair of spheres (pipelines/pareto/dem_reference_cases.hpp, shared with the pareto
// study) at t_c / 400 (t_c = pi / omega_d, the contact duration): the half-step lag of the
// dashpot velocity in velocity Verlet makes e err by ~1% at t_c / 150 for e = 0.2, ~0.4% here.
double measured_restitution_pair(double e) {
  pareto::BinaryCollisionSpec spec;
  spec.restitution = e;
  spec.dt = pareto::binary_contact_duration(spec) / 400.0;
  const pareto::BinaryCollisionResult r = pareto::run_binary_collision(spec);
  EXPECT_TRUE(r.separated);
  return r.restitution;
}

TEST(ContactLaw, HeadOnRestitutionMatchesRequest) {
  for (double e : {0.2, 0.5, 0.8, 1.0}) {
    const double measured = measured_restitution_pair(e);
    EXPECT_NEAR(measured / e, 1.0, 0.01) << "e = " << e;  // issue 5: within 1%
  }
}

TEST(ContactLaw, WallRestitutionMatchesRequest) {
  const double e = 0.6;
  DemConfig c = box_config(1.0);
  c.materials[0].restitution = e;
  PlaneWall wall;
  wall.point = Vec3(0, 0, -0.5);
  wall.normal = Vec3(0, 0, 1);
  c.walls = {wall};
  DemSystem probe(c, {make_sphere_contact_shape(0.05)});
  probe.add_body(0, 0, Vec3::Zero());
  c.dt = M_PI * std::sqrt(probe.bodies().mass[0] / c.materials[0].normal_stiffness) / 150.0;
  DemSystem dem(c, {make_sphere_contact_shape(0.05)});
  dem.add_body(0, 0, Vec3(0, 0, -0.44), Quat::Identity(), Vec3(0, 0, -1.0));
  for (int s = 0; s < 20000; ++s) dem.step();
  EXPECT_NEAR(dem.bodies().velocity[0].z() / e, 1.0, 0.01);
}

TEST(ContactLaw, RestitutionDampingRelationRoundTrips) {
  for (double e : {0.05, 0.3, 0.7, 0.99})
    EXPECT_NEAR(restitution_from_damping_ratio(damping_ratio_from_restitution(e)), e, 1e-12);
  EXPECT_EQ(damping_ratio_from_restitution(1.0), 0.0);
}

// A sphere resting on the plane z = 0 under gravity tilted by theta (an incline), with its
// rotation locked so that only the sliding threshold of Eq. 5 is tested.
struct InclineResult {
  double displacement;  // along the slope after settling
  double acceleration;  // measured late in the run
};
InclineResult run_incline(double tan_theta, double mu, bool lock_rotation, double duration) {
  DemConfig c = box_config(10.0);
  c.materials[0].friction = mu;
  c.materials[0].restitution = 0.3;
  PlaneWall wall;
  wall.point = Vec3::Zero();
  wall.normal = Vec3::UnitZ();
  c.walls = {wall};
  const double theta = std::atan(tan_theta), g = 9.81;
  c.body_forces.gravity = g * Vec3(std::sin(theta), 0.0, -std::cos(theta));
  const double r = 0.05;
  DemSystem probe(c, {make_sphere_contact_shape(r)});
  probe.add_body(0, 0, Vec3::Zero());
  c.dt = 0.2 * probe.critical_time_step();
  DemSystem dem(c, {make_sphere_contact_shape(r)});
  // Start at the static overlap m g cos(theta) / k_n.
  const double m = probe.bodies().mass[0];
  dem.add_body(0, 0, Vec3(0, 0, r - m * g * std::cos(theta) / c.materials[0].normal_stiffness));
  if (lock_rotation) dem.bodies().inertia[0] = Vec3::Constant(1e30);
  const int steps = static_cast<int>(duration / c.dt);
  const double x_settled = 0.0;
  double v_mid = 0.0, t_mid = 0.0;
  for (int s = 0; s < steps; ++s) {
    dem.step();
    if (s == steps / 2) {
      v_mid = dem.bodies().velocity[0].x();
      t_mid = dem.time();
    }
  }
  InclineResult out;
  out.displacement = dem.bodies().position[0].x() - x_settled;
  out.acceleration = (dem.bodies().velocity[0].x() - v_mid) / (dem.time() - t_mid);
  return out;
}

TEST(ContactLaw, InclineSticksBelowFrictionAngleAndSlidesAbove) {
  const double mu = 0.5, g = 9.81;
  // Sticking: the tangential spring holds the block; it only creeps by the spring's static
  // stretch m g sin / k_t (~1e-4 m here), far below the 1 m a free slide would cover.
  const InclineResult stick = run_incline(0.8 * mu, mu, true, 0.5);
  EXPECT_LT(std::abs(stick.displacement), 2e-3);
  EXPECT_NEAR(stick.acceleration, 0.0, 1e-2);
  // Sliding: a = g (sin - mu cos).
  const double tan_slide = 1.2 * mu;
  const InclineResult slide = run_incline(tan_slide, mu, true, 0.5);
  const double theta = std::atan(tan_slide);
  const double expected = g * (std::sin(theta) - mu * std::cos(theta));
  EXPECT_NEAR(slide.acceleration / expected, 1.0, 0.02);
}

TEST(ContactLaw, SphereRollsWithoutSlipping) {
  // Free sphere, tan theta = 0.3 < 7 mu / 2: rolls with a = (5/7) g sin theta (I = 2/5 m r^2).
  const double tan_theta = 0.3;
  const InclineResult roll = run_incline(tan_theta, 0.5, false, 0.5);
  const double expected = 5.0 / 7.0 * 9.81 * std::sin(std::atan(tan_theta));
  EXPECT_NEAR(roll.acceleration / expected, 1.0, 0.02);
}

TEST(ContactLaw, NoEnergyDriftWithoutDamping) {
  // Elastic (e = 1), frictionless spheres bouncing in a closed box under gravity: the total
  // energy (kinetic + potential + springs) must not drift.
  DemConfig c = box_config(0.3);
  c.materials[0].restitution = 1.0;
  c.materials[0].friction = 0.0;
  c.body_forces.gravity = Vec3(0, 0, -9.81);
  for (int a = 0; a < 3; ++a) {
    for (double side : {-1.0, 1.0}) {
      PlaneWall w;
      w.point = Vec3::Zero();
      w.point[a] = side * 0.3;
      w.normal = Vec3::Zero();
      w.normal[a] = -side;
      c.walls.push_back(w);
    }
  }
  DemSystem probe(c, {make_sphere_contact_shape(0.05)});
  probe.add_body(0, 0, Vec3::Zero());
  // 0.05 x critical: omega dt ~ 0.05 for a pair, so the O((omega dt)^2) per-collision error of
  // velocity Verlet is ~1e-3 of the collision energy.
  c.dt = 0.05 * probe.critical_time_step();
  DemSystem dem(c, {make_sphere_contact_shape(0.05)});
  for (int k = 0; k < 8; ++k)
    dem.add_body(0, 0, Vec3(-0.15 + 0.1 * (k % 4), -0.1 + 0.2 * (k / 4), 0.1 * (k % 3)),
                 Quat::Identity(), Vec3(std::cos(1.3 * k), std::sin(2.1 * k), std::cos(0.7 * k)));
  dem.compute_forces();
  const double e0 = dem.total_energy();
  // Energy scale: kinetic energy plus the potential energy above the floor.
  double scale = total_kinetic_energy(dem.bodies());
  for (std::size_t i = 0; i < dem.bodies().size(); ++i)
    scale += dem.bodies().mass[i] * 9.81 * (dem.bodies().position[i].z() + 0.25);
  double e_first = 0.0, e_last = 0.0, max_dev = 0.0;
  int n_first = 0, n_last = 0;
  std::size_t contact_steps = 0;
  const int steps = 60000;
  for (int s = 0; s < steps; ++s) {
    dem.step();
    if (dem.stats().contacts > 0) {  // inside a contact the shadow energy differs by O(dt^2)
      ++contact_steps;
      continue;
    }
    const double e = dem.total_energy();
    max_dev = std::max(max_dev, std::abs(e - e0) / scale);
    if (s < steps / 5) e_first += e, ++n_first;
    if (s >= steps - steps / 5) e_last += e, ++n_last;
  }
  EXPECT_GT(contact_steps, 1000u);  // many collisions happened
  // Between collisions the energy is that of the start up to the O((omega dt)^2) per-collision
  // errors of velocity Verlet, which do not accumulate (a 0.2 x critical step gives 2%).
  EXPECT_LT(max_dev, 3e-3);
  EXPECT_LT(std::abs(e_last / n_last - e_first / n_first) / scale, 1e-3);
}

TEST(ContactLaw, InvalidMaterialNamesKey) {
  Material m;
  m.restitution = 1.5;
  try {
    validate_material(m, "particles.materials[2]");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "particles.materials[2].restitution");
  }
}

}  // namespace
}  // namespace rwmi::dem
