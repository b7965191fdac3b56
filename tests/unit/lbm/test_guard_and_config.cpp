// Run-time guard (NaN, negative density, Mach above the limit -> NumericalError naming the step
// and the cell) and configuration validation (InputError naming the scene key).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "solver/common/error.hpp"
#include "solver/lbm/lbm_solver.hpp"

namespace rwmi::lbm {
namespace {

LbmConfig small_box(Streaming streaming) {
  LbmConfig c;
  c.cells = {8, 8, 8};
  c.units = Units{1.0, 1.0, 1.0};
  c.viscosity = 0.05;
  c.streaming = streaming;
  return c;
}

TEST(Guard, NaNStopsAtTheNextStepNamingTheCell) {
  for (Streaming scheme : {Streaming::kFast, Streaming::kReference}) {
    auto s = LbmSolver::create(small_box(scheme));
    s->run(3);  // odd step count: the AA state is in its swapped phase
    s->set_population(5, s->node_index(2, 3, 4), std::numeric_limits<double>::quiet_NaN());
    try {
      s->step();
      FAIL() << "no NumericalError";
    } catch (const NumericalError& e) {
      EXPECT_EQ(e.step(), 4);
      EXPECT_NE(std::string(e.what()).find("cell (2, 3, 4)"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos) << e.what();
    }
  }
}

TEST(Guard, MachAboveLimitAndNegativeDensity) {
  auto s = LbmSolver::create(small_box(Streaming::kFast));
  s->set_equilibrium(s->node_index(5, 1, 6), 1.0, Vec3(0.35, 0.0, 0.0));  // Mach 0.61 > 0.5
  EXPECT_THROW(s->step(), NumericalError);
  auto t = LbmSolver::create(small_box(Streaming::kFast));
  t->set_equilibrium(t->node_index(1, 1, 1), -0.2, Vec3::Zero());
  try {
    t->step();
    FAIL();
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("non-positive density"), std::string::npos) << e.what();
  }
}

TEST(Guard, QuietFlowDoesNotTrigger) {
  LbmConfig c = small_box(Streaming::kFast);
  c.initial_velocity = Vec3(0.1, 0.05, 0);  // Mach 0.19
  auto s = LbmSolver::create(c);
  EXPECT_NO_THROW(s->run(20));
}

std::string key_of(const LbmConfig& c) {
  try {
    c.validate();
  } catch (const InputError& e) {
    return e.key();
  }
  return "";
}

TEST(Config, ValidationNamesTheKey) {
  LbmConfig c = small_box(Streaming::kFast);
  EXPECT_EQ(key_of(c), "");
  c.viscosity = -1;
  EXPECT_EQ(key_of(c), "fluid.viscosity");
  c = small_box(Streaming::kFast);
  c.units.rho = 0;
  EXPECT_EQ(key_of(c), "fluid.density");
  c = small_box(Streaming::kFast);
  c.faces[2].kind = BoundaryKind::kNoSlip;              // y_min wall, y_max periodic
  EXPECT_EQ(key_of(c), "fluid.boundaries.y_min.kind");  // must match periodic y_max
  c = small_box(Streaming::kFast);
  c.faces[4].kind = c.faces[5].kind = BoundaryKind::kMovingWall;
  c.faces[5].velocity = Vec3(0, 0, 0.1);  // normal to the wall
  EXPECT_EQ(key_of(c), "fluid.boundaries.z_max.velocity");
  c = small_box(Streaming::kFast);
  c.initial_velocity = Vec3(0.4, 0, 0);  // Mach 0.69 > 0.5
  EXPECT_EQ(key_of(c), "numerics.dt");
  EXPECT_THROW(parse_collision("numerics.collision", "mrt"), InputError);
  EXPECT_EQ(parse_collision("numerics.collision", "trt"), Collision::kTrt);
  EXPECT_EQ(parse_precision("numerics.precision", "float"), Precision::kFloat);
  EXPECT_THROW(parse_boundary_kind("fluid.boundaries.x_min.kind", "wall"), InputError);
}

// The paper's settings: dx = 1e-3 m, dt = 2e-4 s, nu = 1e-6 m^2/s give tau = 0.5006. With a
// flow of 0.25 m/s (lattice velocity 0.05, Mach 0.087) BGK and TRT are beyond their stability
// limit at this tau (with the safety factor) and are refused with the remedy named; the
// regularized operator is accepted, and describe() prints tau, Mach and grid Re.
TEST(Config, PaperSettingsNeedAStableOperator) {
  LbmConfig c;
  c.cells = {16, 16, 16};
  c.units = Units{1e-3, 2e-4, 1000.0};
  c.viscosity = 1e-6;
  c.expected_velocity = 0.25;
  EXPECT_NEAR(c.tau(), 0.5006, 1e-12);
  c.collision = Collision::kBgk;
  try {
    c.validate();
    FAIL() << "BGK accepted at tau = 0.5006";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "numerics.collision");
    EXPECT_NE(std::string(e.what()).find("regularized"), std::string::npos);
  }
  c.collision = Collision::kTrt;
  try {
    c.validate();
    FAIL() << "TRT accepted at tau = 0.5006";
  } catch (const InputError& e) {
    // The remedy names only what the stability table says works: not "trt" itself, not BGK
    // (also unstable here), and a dt that the table accepts for TRT.
    const std::string m = e.what();
    EXPECT_NE(m.find("numerics.collision = \"regularized\""), std::string::npos) << m;
    EXPECT_EQ(m.find("numerics.collision = \"trt\""), std::string::npos) << m;
    EXPECT_EQ(m.find("numerics.collision = \"bgk\""), std::string::npos) << m;
    const auto at = m.find("numerics.dt <= ");
    ASSERT_NE(at, std::string::npos) << m;
    LbmConfig smaller = c;
    smaller.units = Units{1e-3, std::stod(m.substr(at + 15)), 1000.0};
    EXPECT_NO_THROW(smaller.validate()) << m;
  }
  c.collision = Collision::kRegularized;
  EXPECT_NO_THROW(c.validate());
  EXPECT_NE(c.describe().find("tau = 0.5006"), std::string::npos) << c.describe();
  EXPECT_NE(c.describe().find("Mach"), std::string::npos);
  EXPECT_NE(c.describe().find("grid Reynolds number = 250"), std::string::npos) << c.describe();
}

}  // namespace
}  // namespace rwmi::lbm
