#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "solver/coupling/solid_fraction.hpp"
#include "solver/rwm/concentration.hpp"
#include "solver/rwm/solute_sources.hpp"

namespace rwmi::coupling {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A sphere metaball: one control point with weight R² (f = R² / |x − c|², surface |x − c| = R).
Metaball sphere(double radius) {
  return Metaball({Vec3::Zero()}, {radius * radius});
}

BodyPoses one_body_at(const Vec3& centre) {
  BodyPoses p;
  Pose pose;
  pose.position = centre;
  p.pose.push_back(pose);
  p.shape.push_back(0);
  return p;
}

NodeGrid cube_grid(int n, double dx) {
  NodeGrid g;
  g.dx = dx;
  g.n = {n, n, n};
  return g;
}

// Rigorous bound of the midpoint-rule error: only sub-cells (side h) that the surface cuts can be
// misclassified, and they lie within √3 h / 2 of it.
double shell_volume(double radius, double h) {
  const double w = std::sqrt(3.0) * h / 2.0;
  return 4.0 / 3.0 * kPi * (std::pow(radius + w, 3) - std::pow(std::max(radius - w, 0.0), 3));
}

double total_volume(const std::vector<double>& eps, double dx) {
  double sum = 0.0;
  for (double e : eps) sum += e;
  return sum * dx * dx * dx;
}

TEST(SolidFraction, SphereVolumeWithinTheSubSamplingBound) {
  const double dx = 1e-3, radius = 4.3e-3;
  const NodeGrid grid = cube_grid(16, dx);
  const std::vector<Metaball> shapes = {sphere(radius)};
  const BodyPoses poses = one_body_at(Vec3(7.77e-3, 8.13e-3, 8.41e-3));
  const double exact = 4.0 / 3.0 * kPi * std::pow(radius, 3);
  for (int s : {2, 4, 8, 16}) {
    std::vector<double> eps;
    solid_fraction(shapes, poses, grid, eps, s);
    const double error = std::abs(total_volume(eps, dx) - exact);
    EXPECT_LE(error, shell_volume(radius, dx / s)) << "s = " << s;
    std::printf("solid fraction s=%d: |sum eps dx^3 - V| / V = %.2e, bound %.2e\n", s,
                error / exact, shell_volume(radius, dx / s) / exact);
    for (double e : eps) ASSERT_TRUE(e >= 0.0 && e <= 1.0);
  }
}

TEST(SolidFraction, CellsFullyInsideAreOneAndOutsideAreZero) {
  const double dx = 1.0, radius = 3.0;
  const NodeGrid grid = cube_grid(10, dx);
  const std::vector<Metaball> shapes = {sphere(radius)};
  const Vec3 centre(5.0, 5.0, 5.0);  // a lattice corner: cells [4,5]^3 ... are inside
  std::vector<double> eps;
  solid_fraction(shapes, one_body_at(centre), grid, eps);
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) {
        const Vec3 node = grid.node_position(i, j, k);
        const double corner = (node - centre).cwiseAbs().norm() + std::sqrt(3.0) * dx / 2;
        const double near = std::max(0.0, (node - centre).norm() - std::sqrt(3.0) * dx / 2);
        const double e = eps[grid.linear_index(i, j, k)];
        if (corner < radius) EXPECT_EQ(e, 1.0) << i << ' ' << j << ' ' << k;
        if (near > radius) EXPECT_EQ(e, 0.0) << i << ' ' << j << ' ' << k;
      }
  EXPECT_EQ(eps[grid.linear_index(4, 4, 4)], 1.0);
  EXPECT_EQ(eps[grid.linear_index(0, 0, 0)], 0.0);
}

// A body across a periodic seam has the same total volume as in the middle of the box, and two
// overlapping bodies are counted once.
TEST(SolidFraction, PeriodicImagesAndOverlapsCountOnce) {
  const double dx = 1.0, radius = 2.6;
  NodeGrid grid = cube_grid(12, dx);
  grid.periodic = {true, false, false};
  const std::vector<Metaball> shapes = {sphere(radius)};
  std::vector<double> middle, seam;
  solid_fraction(shapes, one_body_at(Vec3(6.2, 6.1, 5.9)), grid, middle, 8);
  solid_fraction(shapes, one_body_at(Vec3(0.2, 6.1, 5.9)), grid, seam, 8);
  EXPECT_NEAR(total_volume(seam, dx), total_volume(middle, dx), 1e-12);
  BodyPoses twice = one_body_at(Vec3(6.2, 6.1, 5.9));
  twice.pose.push_back(twice.pose[0]);
  twice.shape.push_back(0);
  std::vector<double> both;
  solid_fraction(shapes, twice, grid, both, 8);
  EXPECT_EQ(both, middle);
}

TEST(SolidFraction, FluidVolumeDividesAndEmptiesFullySolidCells) {
  std::vector<double> c = {2.0, 2.0, 2.0, 2.0};
  apply_fluid_volume(c, {0.0, 0.5, 1.0, 1.0 - 1e-13});
  EXPECT_EQ(c, (std::vector<double>{2.0, 4.0, 0.0, 0.0}));
  EXPECT_THROW(apply_fluid_volume(c, {0.0}), std::invalid_argument);
}

// A uniform cloud with a sphere cut out: per unit fluid volume ("fluid") the concentration near
// the sphere is the uniform one, within the Poisson noise of each cell's count; per cell
// volume ("cell", Eq. 16) it is diluted by the solid fraction.
TEST(SolidFraction, FluidConcentrationOfACloudAroundASphereIsUniform) {
  const double dx = 1.0, radius = 4.2;
  const int n = 16;
  const NodeGrid grid = cube_grid(n, dx);
  const Vec3 centre(8.3, 7.9, 8.1);
  const std::vector<Metaball> shapes = {sphere(radius)};
  SoluteParticles p;
  const std::uint64_t count = 2'000'000;
  add_uniform_box(p, Vec3::Zero(), Vec3::Constant(n * dx), count, 0, 3);
  std::vector<bool> keep(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) keep[i] = (p.position(i) - centre).norm() > radius;
  p.remove_if_not(keep);
  const double uniform = static_cast<double>(count) / std::pow(n * dx, 3);  // mass 1 each
  std::vector<double> eps, cell, fluid;
  solid_fraction(shapes, one_body_at(centre), grid, eps, 16);
  bin_concentration(p, 1.0, grid, Binning::kNearestNode, cell);
  fluid = cell;
  apply_fluid_volume(fluid, eps);
  double z_sum = 0.0, z2_sum = 0.0, dilution = 0.0;
  int cut = 0;
  for (std::size_t i = 0; i < eps.size(); ++i) {
    if (eps[i] >= 1.0) EXPECT_EQ(fluid[i], 0.0);
    if (eps[i] == 0.0 || eps[i] > 0.8) continue;       // cut cells with >= 20 % fluid
    const double expected = uniform * (1.0 - eps[i]);  // particles expected in the cell
    const double z = (fluid[i] / uniform - 1.0) * std::sqrt(expected);
    z_sum += z;
    z2_sum += z * z;
    dilution += cell[i] / uniform;
    ++cut;
  }
  ASSERT_GT(cut, 100);
  // Poisson: each z has mean 0 and variance 1 (the ε error of s = 16 shifts z by ~0.05).
  EXPECT_LT(std::abs(z_sum / cut), 5.0 / std::sqrt(cut));
  EXPECT_NEAR(z2_sum / cut, 1.0, 0.25);
  EXPECT_LT(dilution / cut, 0.8);  // "cell" counts the solid volume too
  std::printf(
      "fluid volume: %d cut cells, mean z %.3f (bound %.3f), mean z^2 %.3f, "
      "mean C_cell / C_uniform %.3f\n",
      cut, z_sum / cut, 5.0 / std::sqrt(cut), z2_sum / cut, dilution / cut);
}

}  // namespace
}  // namespace rwmi::coupling
