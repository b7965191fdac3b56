#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "solver/common/error.hpp"
#include "solver/rwm/solute_sources.hpp"

namespace rwmi {
namespace {

TEST(SoluteSources, PointSourceAssignsConsecutiveIds) {
  SoluteParticles p;
  EXPECT_EQ(add_point_source(p, Vec3(1, 2, 3), 100, 50), 100u);
  ASSERT_EQ(p.size(), 100u);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p.id[i], 50 + i);
    EXPECT_EQ(p.position(i), Vec3(1, 2, 3));
  }
}

// Uniform box: inside the bounds, mean at the centre within 5 standard errors
// (std of a uniform coordinate is L / sqrt(12)), deterministic for a seed, different otherwise.
TEST(SoluteSources, UniformBoxIsInsideUniformAndDeterministic) {
  const Vec3 lo(-1, 0, 2), hi(1, 0.5, 6);
  SoluteParticles a, b, c;
  const std::uint64_t n = 40000;
  add_uniform_box(a, lo, hi, n, 7, 123);
  add_uniform_box(b, lo, hi, n, 7, 123);
  add_uniform_box(c, lo, hi, n, 7, 124);
  ASSERT_EQ(a.size(), n);
  Vec3 mean = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 q = a.position(i);
    ASSERT_TRUE((q.array() >= lo.array()).all() && (q.array() < hi.array()).all());
    mean += q / n;
    EXPECT_EQ(q, b.position(i));
    EXPECT_EQ(a.id[i], 7 + i);
  }
  EXPECT_NE(a.x, c.x);
  const Vec3 se = (hi - lo) / std::sqrt(12.0 * n);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(mean[d], 0.5 * (lo[d] + hi[d]), 5 * se[d]);
}

// Uniform ball: inside the radius; the fraction inside half the radius is 1/8 (binomial std
// sqrt(p (1-p) / N), 5 sigma).
TEST(SoluteSources, UniformSphereIsInsideAndUniform) {
  SoluteParticles p, q;
  const Vec3 centre(0.5, -0.5, 2.0);
  const std::uint64_t n = 40000;
  add_uniform_sphere(p, centre, 0.25, n, 0, 9);
  add_uniform_sphere(q, centre, 0.25, n, 0, 9);
  ASSERT_EQ(p.size(), n);
  int inner = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = (p.position(i) - centre).norm();
    ASSERT_LT(r, 0.25);
    inner += r < 0.125;
  }
  EXPECT_EQ(p.x, q.x);
  EXPECT_NEAR(inner / double(n), 0.125, 5 * std::sqrt(0.125 * 0.875 / n));
}

TEST(SoluteSources, ReadsPointsFromAFile) {
  const std::string path = ::testing::TempDir() + "rwm_points.csv";
  {
    std::ofstream f(path);
    f << "x,y,z\n# comment\n0.1, 0.2, 0.3\n\n1e-3\t2e-3 3e-3\n-1 -2 -3\n";
  }
  SoluteParticles p;
  EXPECT_EQ(add_points_from_file(p, path, 10), 3u);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p.position(0), Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(p.position(1), Vec3(1e-3, 2e-3, 3e-3));
  EXPECT_EQ(p.id[2], 12u);
  {
    std::ofstream f(path);
    f << "0.1 0.2 0.3\n0.4 0.5\n";
  }
  try {
    add_points_from_file(p, path, 0, "solute.sources[0].file");
    FAIL() << "a two-column line must be rejected";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "solute.sources[0].file");
    EXPECT_NE(e.value().find(":2"), std::string::npos);
  }
  EXPECT_THROW(add_points_from_file(p, path + ".missing", 0), InputError);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace rwmi
