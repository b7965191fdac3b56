// DemSystem: metaball bodies settle in a box; a crowded box above every serial threshold of the
// DEM's loops is bit-identical for 1 and 2 threads; validate() names the key and the valid
// range, periodic wrapping, sub-steps.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <random>

#include "solver/common/error.hpp"
#include "solver/common/parallel.hpp"
#include "solver/dem/dem_system.hpp"
#include "solver/dem/loops.hpp"
#include "solver/dem/time_step.hpp"
#include "tests/unit/dem/test_contact_reference.hpp"

namespace rwmi::dem {
namespace {

DemConfig box(double half) {
  DemConfig c;
  c.domain.lo = Vec3(-half, -half, 0.0);
  c.domain.hi = Vec3(half, half, 4.0 * half);
  c.body_forces.gravity = Vec3(0, 0, -9.81);
  c.materials[0].density = 2500.0;
  c.materials[0].normal_stiffness = 2e3;
  c.materials[0].restitution = 0.3;
  c.materials[0].friction = 0.4;
  c.materials[0].rolling_friction = 0.15;  // > tan(tilt) = 0.05: spheres do not roll down the floor
  for (int a = 0; a < 2; ++a)
    for (double side : {-1.0, 1.0}) {
      PlaneWall w;
      w.point = Vec3::Zero();
      w.point[a] = side * half;
      w.normal = Vec3::Zero();
      w.normal[a] = -side;
      c.walls.push_back(w);
    }
  PlaneWall floor;
  floor.normal = Vec3(0.05, 0.0, 1.0);  // slightly tilted: walls in any orientation
  c.walls.push_back(floor);
  return c;
}

std::vector<ContactShape> test_shapes() {
  std::mt19937 rng(3);
  std::vector<ContactShape> shapes;
  for (int k = 0; k < 3; ++k) {
    ContactShape s = reference::random_core(rng, 0.1);
    for (Vec3& p : s.points) p *= 0.01;  // 1 cm bodies
    for (double& w : s.weights) w *= 1e-4;
    s.dilation *= 0.01;
    s.volume = 4.0 / 3.0 * M_PI * std::pow(0.0055, 3);
    s.inertia_per_density = Vec3(0.9, 1.0, 1.1) * 0.4 * s.volume * 0.0055 * 0.0055;
    finish_contact_shape(s);
    shapes.push_back(s);
  }
  shapes.push_back(make_sphere_contact_shape(0.005, 0.3));
  return shapes;
}

DemSystem settle(int threads, int steps) {
  set_thread_count(threads);
  DemConfig c = box(0.03);
  DemSystem probe(c, test_shapes());
  probe.add_body(0, 0, Vec3(0, 0, 0.05));
  c.dt = 0.2 * probe.critical_time_step();
  DemSystem dem(c, test_shapes());
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 30; ++k) {  // layers of 3 x 3, 13 mm apart (bodies are <= 12 mm)
    const Vec3 x(0.013 * (k % 3 - 1) + 0.002 * u(rng), 0.013 * (k / 3 % 3 - 1),
                 0.012 + 0.013 * (k / 9));
    dem.add_body(k % 4, 0, x, reference::random_rotation(rng), Vec3(0.1 * u(rng), 0, 0));
  }
  for (int k = 0; k < steps; ++k) {
    dem.step();
    if (std::getenv("RWMI_DEBUG") && k % 1000 == 0)
      std::printf("step %d t %g ke %g contacts %zu approx %zu max overlap %g\n", k, dem.time(),
                  total_kinetic_energy(dem.bodies()), dem.stats().contacts, dem.stats().approximate,
                  dem.stats().max_overlap_ratio);
  }
  return dem;
}

// A crowded box above every serial threshold of the DEM's loops (loops.hpp): more than
// kSerialBelow bodies (body loops, wall contacts) and candidate pairs (pair loop), and more than
// one broad-phase block of kBodyBlock bodies. Layers of 8 x 8 bodies 12.5 mm apart (bodies are
// <= 12 mm) with random velocities, periodic in x (pairs across the faces), walls in y and a
// tilted floor, so that pairs, periodic pairs and wall contacts all form within the run.
DemSystem crowded_box(int threads, int steps) {
  set_thread_count(threads);
  const index_t n = std::max(kSerialBelow, kBodyBlock) + 64;
  const double half = 0.05, spacing = 0.0125;
  DemConfig c = box(half);
  c.domain.periodic = {true, false, false};
  c.walls.erase(c.walls.begin(), c.walls.begin() + 2);  // the x walls
  DemSystem probe(c, test_shapes());
  probe.add_body(0, 0, Vec3(0, 0, 0.05));
  c.dt = 0.2 * probe.critical_time_step();
  DemSystem dem(c, test_shapes());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (index_t k = 0; k < n; ++k) {
    const Vec3 x(spacing * (k % 8 - 3.5), spacing * (k / 8 % 8 - 3.5), 0.008 + spacing * (k / 64));
    dem.add_body(static_cast<int>(k % 4), 0, x, reference::random_rotation(rng),
                 Vec3(0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng)));
  }
  for (int k = 0; k < steps; ++k) dem.step();
  return dem;
}

TEST(DemSystem, CrowdedBoxIsBitIdenticalForOneAndTwoThreads) {
  // 250 steps of 0.2 x the damped critical step (x 0.81 at e = 0.5, issue 15): the same
  // simulated time as 200 steps of the undamped one, so that enough bodies reach the walls.
  const DemSystem one = crowded_box(1, 250);
  const DemSystem two = crowded_box(2, 250);
  EXPECT_EQ(thread_count(), 2);
  set_thread_count(0);
  std::printf("bodies %zu, candidate pairs %zu, contacts %zu (%zu with walls)\n",
              one.bodies().size(), one.stats().candidate_pairs, one.stats().contacts,
              one.stats().wall_contacts);
  // The parallel branches really ran: every loop was above its serial threshold.
  EXPECT_GT(static_cast<index_t>(one.bodies().size()), std::max(kSerialBelow, kBodyBlock));
  EXPECT_GT(static_cast<index_t>(one.stats().candidate_pairs), kSerialBelow);
  EXPECT_GT(one.stats().contacts, 20u);
  EXPECT_GT(one.stats().wall_contacts, 10u);
  EXPECT_EQ(one.stats().contacts, two.stats().contacts);
  EXPECT_EQ(one.stats().iterations, two.stats().iterations);
  for (std::size_t i = 0; i < one.bodies().size(); ++i) {
    ASSERT_EQ(one.bodies().position[i], two.bodies().position[i]) << i;
    ASSERT_EQ(one.bodies().velocity[i], two.bodies().velocity[i]) << i;
    ASSERT_EQ(one.bodies().orientation[i].coeffs(), two.bodies().orientation[i].coeffs()) << i;
    ASSERT_EQ(one.bodies().angular_velocity[i], two.bodies().angular_velocity[i]) << i;
  }
}

TEST(DemSystem, BodiesComeToRestAboveTheFloor) {
  const DemSystem dem = settle(2, 25000);
  double ke = total_kinetic_energy(dem.bodies()), mgh = 0.0;
  for (std::size_t i = 0; i < dem.bodies().size(); ++i) mgh += dem.bodies().mass[i] * 9.81 * 0.01;
  // Kinetic energy has decayed to < 1e-4 of m g (1 cm) (rms speed < 1% of sqrt(g 1 cm), from
  // ~1 m g h at the pour); overlaps stay a fraction of R_s.
  EXPECT_LT(ke, 1e-4 * mgh);
  EXPECT_LT(dem.stats().max_overlap_ratio, 0.5);
  EXPECT_EQ(dem.stats().failed, 0u);
  for (std::size_t i = 0; i < dem.bodies().size(); ++i)
    EXPECT_GT(dem.config().walls.back().distance(dem.bodies().position[i]), 0.002);
}

TEST(DemSystem, ValidateRejectsTooLargeStep) {
  DemConfig c = box(0.03);
  DemSystem dem(c, test_shapes());
  dem.add_body(0, 0, Vec3(0, 0, 0.05));
  const double critical = dem.critical_time_step();
  c.dt = 0.9 * c.safety * critical;
  EXPECT_NO_THROW(c.validate(dem.bodies(), dem.shapes()));
  c.dt = 1.1 * c.safety * critical;
  try {
    c.validate(dem.bodies(), dem.shapes());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "numerics.dem_dt");
    EXPECT_NE(e.valid().find("critical"), std::string::npos);
  }
}

TEST(DemSystem, CriticalStepOfSphereIsAnalytic) {
  // omega^2 = k (2/m + 2 r^2 / I), I = 2/5 m r^2 for a sphere: dt_c = 2 sqrt(m / (7 k)).
  EXPECT_NEAR(critical_time_step(2.0, 0.4 * 2.0 * 0.01, 0.1, 1e4), 2.0 * std::sqrt(2.0 / 7e4),
              1e-15);
}

TEST(DemSystem, SubStepsMustDivideTheFluidStep) {
  EXPECT_EQ(dem_sub_steps(2e-4, 2e-6), 100);  // the paper's steps
  EXPECT_THROW(dem_sub_steps(2e-4, 3e-6), InputError);
  EXPECT_THROW(dem_sub_steps(2e-4, 0.0), InputError);
}

TEST(DemSystem, PeriodicAxisWrapsAndCollidesAcross) {
  DemConfig c;
  c.domain.lo = Vec3(0, 0, 0);
  c.domain.hi = Vec3(0.1, 0.1, 0.1);
  c.domain.periodic = {true, true, true};
  c.materials[0].restitution = 1.0;
  c.materials[0].friction = 0.0;
  const ContactShape s = make_sphere_contact_shape(0.01);
  DemSystem probe(c, {s});
  probe.add_body(0, 0, Vec3(0.05, 0.05, 0.05));
  c.dt = 0.05 * probe.critical_time_step();
  DemSystem dem(c, {s});
  // Two spheres approaching each other across the x faces.
  dem.add_body(0, 0, Vec3(0.015, 0.05, 0.05), Quat::Identity(), Vec3(-0.2, 0, 0));
  dem.add_body(0, 0, Vec3(0.085, 0.05, 0.05), Quat::Identity(), Vec3(0.2, 0, 0));
  const int steps = static_cast<int>(0.15 / c.dt);
  bool touched = false;
  for (int k = 0; k < steps; ++k) {
    dem.step();
    touched |= dem.stats().contacts > 0;
    for (const Vec3& x : dem.bodies().position) {
      ASSERT_GE(x.x(), 0.0);
      ASSERT_LT(x.x(), 0.1);
    }
  }
  EXPECT_TRUE(touched);
  // Elastic head-on collision of equal masses: the velocities are exchanged.
  EXPECT_NEAR(dem.bodies().velocity[0].x(), 0.2, 2e-3);
  EXPECT_NEAR(dem.bodies().velocity[1].x(), -0.2, 2e-3);
}

}  // namespace
}  // namespace rwmi::dem
