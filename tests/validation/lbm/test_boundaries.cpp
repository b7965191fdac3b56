// Domain boundary kinds and solid flags against exact properties: mass conservation in a
// closed box, linear Couette flow under a moving wall, momentum balance of the link momentum
// exchange, continuity through a velocity inlet / pressure outlet channel, and solid-flag
// walls equal to face walls.
#include <gtest/gtest.h>

#include "tests/validation/lbm/lbm_validation.hpp"

namespace rwmi::lbm::validation {
namespace {

double total_mass(const LbmSolver& s) {
  double m = 0;
  for (index_t n = 0; n < s.node_count(); ++n)
    if (!s.solid()[n])
      for (int i = 0; i < 19; ++i) m += s.population(i, n);
  return m;
}

TEST(Boundaries, ClosedNoSlipBoxConservesMass) {
  for (Streaming scheme : {Streaming::kFast, Streaming::kReference}) {
    LbmConfig c = lattice_config({10, 9, 8}, 0.6, Collision::kRegularized);
    c.streaming = scheme;
    for (auto& f : c.faces) f.kind = BoundaryKind::kNoSlip;
    auto s = LbmSolver::create(c);
    set_velocity_field(*s, [](int i, int j, int k) {
      return Vec3(0.02 * std::sin(i + 2.0 * j), 0.01 * std::cos(k + 1.0), -0.01 * std::sin(j * k));
    });
    const double m0 = total_mass(*s);
    s->run(301);
    // Bounce-back returns every population that leaves: mass is conserved to rounding.
    EXPECT_NEAR(total_mass(*s), m0, 1e-11 * m0);
  }
}

TEST(Boundaries, CouetteFlowIsExactlyLinear) {
  constexpr int h = 10;
  for (Collision op : {Collision::kBgk, Collision::kTrt, Collision::kRegularized}) {
    LbmConfig c = lattice_config({1, 1, h}, 0.9, op);
    c.faces[4].kind = BoundaryKind::kNoSlip;
    c.faces[5].kind = BoundaryKind::kMovingWall;
    c.faces[5].velocity = Vec3(0.05, 0.02, 0);
    auto s = LbmSolver::create(c);
    s->run(std::lround(40.0 * h * h / (kPi * kPi * c.lattice_viscosity())));
    for (int k = 0; k < h; ++k) {
      const Vec3 u = velocity(*s, 0, 0, k);
      // Halfway bounce-back puts the walls on the faces z = 0 and z = h; the linear profile
      // has no second derivative, so bounce-back reproduces it to rounding.
      EXPECT_NEAR(u.x(), 0.05 * (k + 0.5) / h, 1e-12) << to_string(op) << " k=" << k;
      EXPECT_NEAR(u.y(), 0.02 * (k + 0.5) / h, 1e-12);
    }
    // The walls feel the shear stress: equal and opposite tangential momentum per step,
    // rho nu du/dz per unit area (one node column: area 1).
    const double tau_xz = c.lattice_viscosity() * 0.05 / h;
    EXPECT_NEAR(s->wall_momentum()[4].x(), tau_xz, 1e-10);
    EXPECT_NEAR(s->wall_momentum()[5].x(), -tau_xz, 1e-10);
  }
}

TEST(Boundaries, WallMomentumBalancesTheBodyForce) {
  LbmConfig c = lattice_config({4, 12, 3}, 0.8, Collision::kTrt);
  c.faces[2].kind = c.faces[3].kind = BoundaryKind::kNoSlip;
  const double g = 2e-6;
  c.body_acceleration = Vec3(g, 0, 0);
  auto s = LbmSolver::create(c);
  s->run(std::lround(40.0 * 144 / (kPi * kPi * c.lattice_viscosity())));
  // Steady state: the walls receive all momentum the force injects, g per node per step.
  const double injected = g * 4 * 12 * 3;
  EXPECT_NEAR(s->wall_momentum()[2].x() + s->wall_momentum()[3].x(), injected, 1e-9 * injected);
  EXPECT_NEAR(s->wall_momentum()[2].x(), injected / 2, 1e-9 * injected);
}

TEST(Boundaries, InletOutletChannelCarriesTheInflow) {
  constexpr int nx = 24, ny = 10;
  const double u_in = 0.02;
  LbmConfig c = lattice_config({nx, ny, 1}, 0.8, Collision::kTrt);
  c.faces[0].kind = BoundaryKind::kVelocityInlet;
  c.faces[0].velocity = Vec3(u_in, 0, 0);
  c.faces[1].kind = BoundaryKind::kPressureOutlet;
  c.faces[2].kind = c.faces[3].kind = BoundaryKind::kNoSlip;
  auto s = LbmSolver::create(c);
  s->run(12000);
  // Steady: the mass flux through every cross-section is the same (continuity) and equals
  // the mass the inlet links inject, 6 w e.u_in per link: u_in per inlet node, minus u_in/6
  // for each of the two edge links that cross into a no-slip wall (the stationary wall wins
  // at an edge), i.e. exactly u_in (ny - 1/3).
  std::vector<double> flux(nx, 0.0);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      double rho;
      Vec3 u;
      s->moments(s->node_index(i, j, 0), rho, u);
      flux[i] += rho * u.x();
    }
  for (int i = 1; i < nx; ++i) EXPECT_NEAR(flux[i], flux[0], 1e-8 * flux[0]) << "i=" << i;
  EXPECT_NEAR(flux[nx / 2], u_in * (ny - 1.0 / 3.0), 1e-7 * u_in * ny);
  // Far from the inlet the profile is the Poiseuille parabola of the same flux.
  const double u_max = 1.5 * flux[nx / 2] / ny;
  for (int j = 0; j < ny; ++j) {
    const double y = (j + 0.5) / ny;
    EXPECT_NEAR(velocity(*s, 3 * nx / 4, j, 0).x(), 4 * u_max * y * (1 - y), 0.03 * u_max);
  }
}

TEST(Boundaries, SolidFlagWallsEqualFaceWalls) {
  for (Streaming scheme : {Streaming::kFast, Streaming::kReference}) {
    LbmConfig faces = lattice_config({6, 8, 5}, 0.7, Collision::kBgk);
    faces.streaming = scheme;
    faces.faces[2].kind = faces.faces[3].kind = BoundaryKind::kNoSlip;
    faces.body_acceleration = Vec3(1e-5, 0, 2e-6);
    LbmConfig flags = faces;
    flags.cells = {6, 10, 5};  // one solid layer each side, periodic in y
    flags.faces[2].kind = flags.faces[3].kind = BoundaryKind::kPeriodic;
    auto a = LbmSolver::create(faces);
    auto b = LbmSolver::create(flags);
    std::vector<std::uint8_t> solid(b->node_count(), 0);
    for (int k = 0; k < 5; ++k)
      for (int i = 0; i < 6; ++i) solid[b->node_index(i, 0, k)] = solid[b->node_index(i, 9, k)] = 1;
    b->set_solid(solid);
    a->run(150);
    b->run(150);
    double worst = 0;
    for (int k = 0; k < 5; ++k)
      for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 6; ++i)
          for (int q = 0; q < 19; ++q)
            worst = std::max(worst, std::abs(a->population(q, a->node_index(i, j, k)) -
                                             b->population(q, b->node_index(i, j + 1, k))));
    EXPECT_LT(worst, 1e-14);  // identical arithmetic; only FMA contraction may differ
    EXPECT_NEAR(b->wall_momentum()[6].x(), a->wall_momentum()[2].x() + a->wall_momentum()[3].x(),
                1e-14);
  }
}

}  // namespace
}  // namespace rwmi::lbm::validation
