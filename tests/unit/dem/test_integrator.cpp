// Rigid-body integration: torque-free asymmetric top (conservation, Dzhanibekov flip with the
// analytic elliptic-function period), second-order convergence, exact free fall.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "solver/dem/dem_system.hpp"
#include "solver/dem/integrator.hpp"

namespace rwmi::dem {
namespace {

struct Top {
  Quat q = Quat::Identity();
  Vec3 omega;
  Vec3 inertia{1.0, 2.0, 3.0};
  double energy() const { return 0.5 * omega.dot(inertia.cwiseProduct(omega)); }
  Vec3 momentum_world() const { return q * inertia.cwiseProduct(omega); }
};

// Period of omega_2 for the torque-free top (Landau & Lifshitz, Mechanics §37): with
// I1 < I2 < I3 and L^2 > 2 E I2, omega_2 ~ sn(lambda t, k), period 4 K(k) / lambda; for
// L^2 < 2 E I2 the roles of I1 and I3 swap.
double analytic_period(const Vec3& inertia, double energy, double l2) {
  double i1 = inertia[0], i2 = inertia[1], i3 = inertia[2];
  if (l2 < 2.0 * energy * i2) std::swap(i1, i3);
  const double lambda = std::sqrt((i3 - i2) * (l2 - 2.0 * energy * i1) / (i1 * i2 * i3));
  const double k2 = (i2 - i1) * (2.0 * energy * i3 - l2) / ((i3 - i2) * (l2 - 2.0 * energy * i1));
  return 4.0 * std::comp_ellint_1(std::sqrt(k2)) / lambda;
}

TEST(Integrator, TorqueFreeTopConservesEnergyAndMomentumAndFlips) {
  Top top;
  top.omega = Vec3(0.05, 2.0, 0.1);  // close to the unstable intermediate axis
  const double e0 = top.energy();
  const Vec3 l0 = top.momentum_world();
  const double period = analytic_period(top.inertia, e0, l0.squaredNorm());
  const double dt = 5e-4;
  const int steps = 100000;  // 50 s, about 3.7 periods
  double max_de = 0.0, max_dl = 0.0;
  std::vector<double> crossings;
  double previous = top.omega[1];
  for (int s = 1; s <= steps; ++s) {
    free_rotation(top.q, top.omega, top.inertia, dt);
    max_de = std::max(max_de, std::abs(top.energy() - e0) / e0);
    max_dl = std::max(max_dl, (top.momentum_world() - l0).norm() / l0.norm());
    const double now = top.omega[1];
    if ((previous < 0.0) != (now < 0.0))  // omega_2 changes sign: a flip
      crossings.push_back(dt * (s - 1 + previous / (previous - now)));
    previous = now;
  }
  // Issue 5: 1e-6 relative over 1e5 steps. The splitting's energy error is O((omega dt)^2)
  // and bounded (no drift); L is conserved to round-off.
  EXPECT_LT(max_de, 1e-6);
  EXPECT_LT(max_dl, 1e-6);
  // The intermediate axis flips: omega_2 changes sign every half period.
  ASSERT_GE(crossings.size(), 6u);
  const double measured =
      2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  // Phase error of a second-order scheme at omega dt = 1e-3 is ~1e-6 per unit time; 1e-4
  // relative leaves room for the interpolated crossing times.
  EXPECT_NEAR(measured / period, 1.0, 1e-4) << "period " << period << " measured " << measured;
}

TEST(Integrator, RotationIsSecondOrder) {
  auto run = [](double dt) {
    Top top;
    top.omega = Vec3(0.3, 1.0, -0.7);
    const int steps = static_cast<int>(std::lround(2.0 / dt));
    for (int s = 0; s < steps; ++s) free_rotation(top.q, top.omega, top.inertia, dt);
    return top;
  };
  const Top ref = run(1e-5), coarse = run(2e-3), fine = run(1e-3);
  const double e_coarse = (coarse.q * Vec3::UnitX() - ref.q * Vec3::UnitX()).norm();
  const double e_fine = (fine.q * Vec3::UnitX() - ref.q * Vec3::UnitX()).norm();
  // Halving dt divides the error by 4 for a second-order method (3.5..4.5 allows for the
  // higher-order terms at these step sizes).
  EXPECT_GT(e_coarse / e_fine, 3.5);
  EXPECT_LT(e_coarse / e_fine, 4.5);
}

TEST(Integrator, QuaternionStaysUnit) {
  Top top;
  top.omega = Vec3(3.0, -2.0, 5.0);
  for (int s = 0; s < 200000; ++s) free_rotation(top.q, top.omega, top.inertia, 1e-2);
  EXPECT_NEAR(top.q.norm(), 1.0, 1e-14);
}

TEST(Integrator, FreeFallIsExact) {
  // Velocity Verlet integrates a constant force exactly: x = x0 + v0 t + g t^2 / 2.
  DemConfig config;
  config.dt = 1e-3;
  config.domain.lo = Vec3(-10, -10, -10);
  config.domain.hi = Vec3(10, 10, 10);
  config.body_forces.gravity = Vec3(0.0, 0.0, -9.81);
  DemSystem dem(config, {make_sphere_contact_shape(0.1)});
  dem.add_body(0, 0, Vec3(0.0, 0.0, 1.0), Quat::Identity(), Vec3(0.5, 0.0, 2.0));
  dem.advance(1000);
  const double t = dem.time();
  EXPECT_NEAR(dem.bodies().position[0].x(), 0.5 * t, 1e-12);
  EXPECT_NEAR(dem.bodies().position[0].z(), 1.0 + 2.0 * t - 0.5 * 9.81 * t * t, 1e-11);
  EXPECT_NEAR(dem.bodies().velocity[0].z(), 2.0 - 9.81 * t, 1e-11);
}

TEST(Integrator, BuoyancyAndOscillationForces) {
  DemConfig config;
  config.dt = 1e-3;
  config.domain.lo = Vec3(-10, -10, -10);
  config.domain.hi = Vec3(10, 10, 10);
  config.materials[0].density = 2000.0;
  config.body_forces.gravity = Vec3(0.0, 0.0, -10.0);
  config.body_forces.fluid_density = 1000.0;
  // Eq. 37: a = A cos(2 pi t / T) d; its velocity is A T/(2 pi) sin(2 pi t / T) d.
  config.body_forces.oscillation.amplitude = 4.0;
  config.body_forces.oscillation.period = 0.5;
  config.body_forces.oscillation.direction = Vec3(2.0, 0.0, 0.0);  // normalised on use
  DemSystem dem(config, {make_sphere_contact_shape(0.1)});
  dem.add_body(0, 0, Vec3::Zero());
  dem.advance(400);
  const double t = dem.time();
  // Net gravity of a body twice as dense as the fluid: g (1 - 1000/2000) = -5 m/s^2, exact.
  EXPECT_NEAR(dem.bodies().velocity[0].z(), -5.0 * t, 1e-10);
  // Velocity Verlet (trapezoidal in time for the forcing): O(dt^2) = 1e-6 relative error.
  EXPECT_NEAR(dem.bodies().velocity[0].x(), 4.0 * 0.5 / (2 * M_PI) * std::sin(2 * M_PI * t / 0.5),
              1e-4);
}

}  // namespace
}  // namespace rwmi::dem
