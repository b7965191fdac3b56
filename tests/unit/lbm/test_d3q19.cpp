// Descriptor and equilibrium: the lattice moments that the Chapman-Enskog recovery of
// Navier-Stokes needs (isotropy up to fourth order) and the equilibrium moments of Eq. 13.
#include <gtest/gtest.h>

#include "solver/lbm/collision.hpp"
#include "solver/lbm/d3q19.hpp"

namespace rwmi::lbm {
namespace {

constexpr double kExact = 1e-15;  // sums of 19 exact binary fractions: only rounding

double delta(int a, int b) {
  return a == b ? 1.0 : 0.0;
}

TEST(D3Q19, OppositesAndPairs) {
  for (int i = 0; i < kQ; ++i) {
    EXPECT_EQ(kOpp[kOpp[i]], i);
    for (int a = 0; a < 3; ++a) EXPECT_EQ(kE[kOpp[i]][a], -kE[i][a]);
    EXPECT_EQ(kW[kOpp[i]], kW[i]);
  }
  for (int p = 0; p < kPairs; ++p) EXPECT_EQ(kOpp[2 * p + 1], 2 * p + 2);
}

TEST(D3Q19, IsotropicMomentsUpToFourthOrder) {
  double m0 = 0, m1[3] = {0, 0, 0}, m2[3][3] = {}, m3[3][3][3] = {}, m4[3][3][3][3] = {};
  for (int i = 0; i < kQ; ++i) {
    m0 += kW[i];
    for (int a = 0; a < 3; ++a) {
      m1[a] += kW[i] * kE[i][a];
      for (int b = 0; b < 3; ++b) {
        m2[a][b] += kW[i] * kE[i][a] * kE[i][b];
        for (int c = 0; c < 3; ++c) {
          m3[a][b][c] += kW[i] * kE[i][a] * kE[i][b] * kE[i][c];
          for (int d = 0; d < 3; ++d)
            m4[a][b][c][d] += kW[i] * kE[i][a] * kE[i][b] * kE[i][c] * kE[i][d];
        }
      }
    }
  }
  EXPECT_NEAR(m0, 1.0, kExact);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(m1[a], 0.0, kExact);
    for (int b = 0; b < 3; ++b) {
      EXPECT_NEAR(m2[a][b], kCs2 * delta(a, b), kExact);
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(m3[a][b][c], 0.0, kExact);
        for (int d = 0; d < 3; ++d)
          EXPECT_NEAR(m4[a][b][c][d],
                      kCs2 * kCs2 *
                          (delta(a, b) * delta(c, d) + delta(a, c) * delta(b, d) +
                           delta(a, d) * delta(b, c)),
                      kExact);
      }
    }
  }
}

TEST(D3Q19, EquilibriumMoments) {
  const double rho = 1.03, u[3] = {0.05, -0.02, 0.03};
  double r = 0, j[3] = {0, 0, 0}, pi[3][3] = {};
  for (int i = 0; i < kQ; ++i) {
    const double f = kW[i] + equilibrium_shifted<double>(i, rho, u[0], u[1], u[2]);
    r += f;
    for (int a = 0; a < 3; ++a) {
      j[a] += f * kE[i][a];
      for (int b = 0; b < 3; ++b) pi[a][b] += f * kE[i][a] * kE[i][b];
    }
  }
  EXPECT_NEAR(r, rho, 1e-14);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(j[a], rho * u[a], 1e-15);
    for (int b = 0; b < 3; ++b)
      EXPECT_NEAR(pi[a][b], rho * kCs2 * delta(a, b) + rho * u[a] * u[b], 1e-15);
  }
}

// Every operator conserves mass and, without force, momentum; with force F the post-collision
// momentum is rho u + F/2 (Guo), i.e. the pre-collision momentum plus F.
template <Collision kOp, bool kSmag>
void check_conservation(const Vec3& force) {
  double h[kQ];
  for (int i = 0; i < kQ; ++i)
    h[i] = equilibrium_shifted<double>(i, 1.02, 0.04, -0.03, 0.02) + 1e-3 * std::sin(1.0 + 3 * i);
  double rho0 = 0, j0[3] = {0, 0, 0};
  for (int i = 0; i < kQ; ++i) {
    rho0 += h[i];
    for (int a = 0; a < 3; ++a) j0[a] += kE[i][a] * h[i];
  }
  LbmConfig c;
  c.collision = kOp;
  c.smagorinsky = kSmag ? 0.17 : 0.0;
  c.units = Units{1.0, 1.0, 1.0};
  c.viscosity = 0.01;
  c.body_acceleration = force;
  CollisionParams<double> p = make_collision_params<double>(c);
  EXPECT_EQ((collide_node<kOp, kSmag>(h, p)), 0);
  double rho1 = 0, j1[3] = {0, 0, 0};
  for (int i = 0; i < kQ; ++i) {
    rho1 += h[i];
    for (int a = 0; a < 3; ++a) j1[a] += kE[i][a] * h[i];
  }
  EXPECT_NEAR(rho1, rho0, 1e-15);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(j1[a], j0[a] + force[a], 1e-15);
}

TEST(Collision, ConservesMassAndMomentum) {
  const Vec3 zero = Vec3::Zero(), f(1e-4, -2e-4, 3e-5);
  check_conservation<Collision::kBgk, false>(zero);
  check_conservation<Collision::kTrt, false>(zero);
  check_conservation<Collision::kRegularized, false>(zero);
  check_conservation<Collision::kBgk, true>(zero);
  check_conservation<Collision::kBgk, false>(f);
  check_conservation<Collision::kTrt, false>(f);
  check_conservation<Collision::kRegularized, false>(f);
  check_conservation<Collision::kRegularized, true>(f);
}

TEST(Collision, EquilibriumIsAFixedPointWithoutForce) {
  for (Collision op : {Collision::kBgk, Collision::kTrt, Collision::kRegularized}) {
    double h[kQ], h0[kQ];
    for (int i = 0; i < kQ; ++i)
      h[i] = h0[i] = equilibrium_shifted<double>(i, 0.98, 0.03, 0.01, -0.05);
    LbmConfig c;
    c.collision = op;
    c.units = Units{1.0, 1.0, 1.0};
    c.viscosity = 0.05;
    const auto p = make_collision_params<double>(c);
    if (op == Collision::kBgk) collide_node<Collision::kBgk, false>(h, p);
    if (op == Collision::kTrt) collide_node<Collision::kTrt, false>(h, p);
    if (op == Collision::kRegularized) collide_node<Collision::kRegularized, false>(h, p);
    // The regularized operator keeps only the second-order Hermite part of f^eq's
    // non-equilibrium; Eq. 13 has no higher Hermite terms, so it too is a fixed point.
    for (int i = 0; i < kQ; ++i) EXPECT_NEAR(h[i], h0[i], 1e-16) << to_string(op) << " i=" << i;
  }
}

}  // namespace
}  // namespace rwmi::lbm
