// Contact geometry of the shipped sphero-metaball particles (data/particles: sphere, A-D as
// present) over random relative poses against brute-force dense surface sampling of the two
// cores: overlap error < 1% of R_s and normal error < 0.01 (issue 5) for every solve; no
// non-converged solve (kApproximate / kFailed); and the metaball-plane support point (global
// lowest point) against dense sampling.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <random>

#include "solver/common/error.hpp"
#include "solver/common/parallel.hpp"
#include "solver/dem/contact_geometry.hpp"
#include "solver/dem/contact_shape_metaball.hpp"
#include "tests/unit/dem/test_contact_reference.hpp"

namespace rwmi::dem {
namespace {

double dilation_fraction(const std::string& name) {
  return name == "D" ? 0.1 : 0.2;
}

std::vector<ContactShape> shipped_shapes() {
  static std::vector<ContactShape> shapes = [] {
    std::vector<ContactShape> s;
    for (const char* name : {"A", "B", "C", "D"}) {
      const std::string path = std::string(RWMI_SOURCE_DIR) + "/data/particles/" + name + ".json";
      if (!std::filesystem::exists(path)) continue;
      // Unit equivalent radius, R_s = 0.2 (as the demo scene); the flat stone D at 0.1 (its
      // core fit fails at 0.2: docs/shapes.md, particle D).
      s.push_back(contact_shape_from_file(path, 1.0, dilation_fraction(name)));
    }
    return s;
  }();
  return shapes;
}

struct Result {
  int solves = 0, outside = 0, approximate = 0, failed = 0;
  double max_overlap_error = 0.0, max_normal_error = 0.0;
};

Result check_poses(int poses, unsigned seed) {
  const std::vector<ContactShape> shapes = shipped_shapes();
  Result r;
  if (shapes.empty()) return r;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(shapes.size()) - 1);
  for (int k = 0; k < poses; ++k) {
    reference::PosedCore b0{shapes[pick(rng)]}, b1{shapes[pick(rng)]};
    b0.orientation = reference::random_rotation(rng);
    b1.orientation = reference::random_rotation(rng);
    b0.update();
    const Vec3 u = reference::random_rotation(rng) * Vec3::UnitX();
    const double rs = b0.shape.dilation + b1.shape.dilation;
    const double target = rs * (-0.2 + 0.6 * uni(rng));
    const double scale = std::min(b0.shape.core_scale(), b1.shape.core_scale());
    double distance = b0.shape.bounding_radius + b1.shape.bounding_radius;
    PairContact c;
    for (int it = 0; it < 5; ++it) {  // place body 1 near the target overlap
      b1.position = distance * u;
      b1.update();
      c = metaball_pair_contact(b0.view(), b0.shape.dilation, b1.view(), b1.shape.dilation, scale,
                                nullptr);
      if (c.status == ContactStatus::kFailed) break;
      distance += (c.overlap - target) / std::max(0.3, std::abs(u.dot(c.normal)));
    }
    b1.position = distance * u;
    b1.update();
    c = metaball_pair_contact(b0.view(), b0.shape.dilation, b1.view(), b1.shape.dilation, scale,
                              nullptr);
    reference::Reference ref = reference::brute_force(b0.view(), b0.shape.core_scale() + 0.1,
                                                      b1.view(), b1.shape.core_scale() + 0.1, 1500);
    // The solver's closest points lie on both core surfaces, so its gap bounds the true distance
    // from above, as every reference sample pair does: a reference farther than that (beyond its
    // refinement error, < 1e-8 R) has missed the closest region. That happens where two flat
    // faces of the 16-point stone D nearly conform (1 of 3000 full-tier poses, 2.9e-5 R
    // farther, normal 0.015 off; 3000 directions find the solver's pair): sample twice as
    // densely then.
    const bool on_surfaces = std::abs(core_value(b0.view(), c.a) - 1.0) < 1e-6 &&
                             std::abs(core_value(b1.view(), c.b) - 1.0) < 1e-6;
    if (c.status != ContactStatus::kFailed && on_surfaces &&
        c.core_gap < ref.core_distance - 1e-7 * scale)
      ref = reference::brute_force(b0.view(), b0.shape.core_scale() + 0.1, b1.view(),
                                   b1.shape.core_scale() + 0.1, 3000);
    if (ref.intersecting) continue;
    ++r.solves;
    r.approximate += c.status == ContactStatus::kApproximate;
    if (c.status == ContactStatus::kFailed) {
      ++r.failed;
      continue;
    }
    const double err = std::abs(c.overlap - (rs - ref.core_distance)) /
                       std::min(b0.shape.dilation, b1.shape.dilation);
    const double nerr = (c.normal - ref.normal).norm();
    r.outside += err > 0.01 || nerr > 0.01;
    if ((err > 0.01 || nerr > 0.01) && std::getenv("RWMI_DEBUG"))
      std::printf(
          "pose %d status %d gap %.6f ref %.6f nerr %.3f it %d n %zu %zu f1(a) %.3g "
          "f0(b) %.3g |b-a| %.6f f0(a) %.9f f1(b) %.9f lam %.3g mu %.3g\n",
          k, static_cast<int>(c.status), c.core_gap, ref.core_distance, nerr, c.iterations,
          b0.shape.size(), b1.shape.size(), core_value(b1.view(), c.a), core_value(b0.view(), c.b),
          (c.b - c.a).norm(), core_value(b0.view(), c.a), core_value(b1.view(), c.b), c.lambda,
          c.mu);
    r.max_overlap_error = std::max(r.max_overlap_error, err);
    r.max_normal_error = std::max(r.max_normal_error, nerr);
  }
  std::printf(
      "shapes %zu solves %d outside tolerance %d approximate %d failed %d "
      "max overlap error %.2e R_s, max normal error %.2e\n",
      shapes.size(), r.solves, r.outside, r.approximate, r.failed, r.max_overlap_error,
      r.max_normal_error);
  return r;
}

void expect_good(const Result& r, int poses) {
  if (shipped_shapes().empty()) GTEST_SKIP() << "no data/particles shapes";
  EXPECT_GT(r.solves, poses / 2);
  EXPECT_EQ(r.failed, 0);
  // Issue 5: every solve within 1% of R_s and 0.01 in the normal. The reference's own error
  // (final ray spacing h/64, see test_contact_reference.hpp) is ~1e-5 R, far below the bound,
  // so no solve may be outside it. (Before the global cold start from surface samples,
  // 7 of 200 solves landed on a local closest-point pair of the non-convex cores B, C, D.)
  EXPECT_EQ(r.outside, 0);
  EXPECT_EQ(r.approximate, 0);
}

// Metaball-plane (Eqs. 10-11) on A-D: the support point towards the wall must be the lowest
// core point (global, also for the concave waists), checked against the lowest of dense
// surface samples refined around the lowest few: |delta - delta_ref| < 1% of R_s, and the solver
// never above the reference by more than the reference's own error.
void check_plane(int poses, unsigned seed) {
  const std::vector<ContactShape> shapes = shipped_shapes();
  if (shapes.empty()) GTEST_SKIP() << "no data/particles shapes";
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(shapes.size()) - 1);
  int outside = 0;
  double max_error = 0.0;
  for (int k = 0; k < poses; ++k) {
    reference::PosedCore b{shapes[pick(rng)]};
    b.orientation = reference::random_rotation(rng);
    b.update();
    const Vec3 n = reference::random_rotation(rng) * Vec3::UnitZ();
    const Vec3 wall = -(b.shape.bounding_radius - 0.1) * n;
    const CoreView v = b.view();
    const double reach = b.shape.core_scale() + 0.1;
    const PlaneContact c =
        metaball_plane_contact(v, b.shape.dilation, wall, n, b.shape.core_scale(), nullptr);
    ASSERT_NE(c.status, ContactStatus::kFailed);
    EXPECT_NE(c.status, ContactStatus::kApproximate);
    // Reference: the lowest sample, refined twice around the lowest 4 distinct ones.
    const int rays = std::max(120, 3000 / v.count);
    const reference::RaySamples s = reference::sample_from_control_points(v, reach, rays);
    std::vector<int> order(s.points.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::sort(order.begin(), order.end(),
              [&](int a, int q) { return n.dot(s.points[a]) < n.dot(s.points[q]); });
    const double h = std::sqrt(4.0 * M_PI / rays);
    double lowest = std::numeric_limits<double>::infinity();
    std::vector<Vec3> tried;
    for (int i : order) {
      if (tried.size() >= 4) break;
      bool distinct = true;
      for (const Vec3& t : tried) distinct = distinct && (s.points[i] - t).norm() > 0.2;
      if (!distinct) continue;
      tried.push_back(s.points[i]);
      reference::RaySamples level = s;
      int best = i;
      for (double f : {2.0, 0.25}) {
        level = reference::refine(v, level, best, f * h, reach);
        best = 0;
        for (std::size_t q = 0; q < level.points.size(); ++q)
          if (n.dot(level.points[q]) < n.dot(level.points[best])) best = static_cast<int>(q);
      }
      lowest = std::min(lowest, n.dot(level.points[best] - wall));
    }
    const double err = std::abs(c.overlap - (b.shape.dilation - lowest)) / b.shape.dilation;
    outside += err > 0.01;
    max_error = std::max(max_error, err);
    // The true support is never above a sample (up to the bisection's 1e-12).
    EXPECT_GE(c.overlap, b.shape.dilation - lowest - 1e-9) << k;
  }
  std::printf("plane poses %d outside tolerance %d max overlap error %.2e R_s\n", poses, outside,
              max_error);
  EXPECT_EQ(outside, 0);
}

// RWMI_DEM_POSE_COUNT: 200 in the quick tier, 3000 in the full tier (see CMakeLists.txt).
// The suite name (RWMI_DEM_SUITE) differs per tier so that the ctest names are unique.
#define RWMI_TIER_TEST(suite, name) TEST(suite, name)
RWMI_TIER_TEST(RWMI_DEM_SUITE, RandomPosesMatchBruteForce) {
  const int poses = RWMI_DEM_POSE_COUNT;
  expect_good(check_poses(poses, 1), poses);
}

// A warm start on a LOCAL closest-point pair (what the control-point seeds alone find on some
// poses: options.global_search = false) must be replaced by the global pair when the warm
// solution is checked (PairGuess::global_check), and is kept when it is not (so the check is
// what does it). Poses as in check_poses; at least one such pose must occur.
RWMI_TIER_TEST(RWMI_DEM_SUITE, WarmStartOnLocalPairSwitchesToGlobal) {
  const std::vector<ContactShape> shapes = shipped_shapes();
  if (shapes.empty()) GTEST_SKIP() << "no data/particles shapes";
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(shapes.size()) - 1);
  ContactSolverOptions local_only;
  local_only.global_search = false;
  int switched = 0;
  for (int k = 0; k < 200 && switched < 5; ++k) {
    reference::PosedCore b0{shapes[pick(rng)]}, b1{shapes[pick(rng)]};
    b0.orientation = reference::random_rotation(rng);
    b1.orientation = reference::random_rotation(rng);
    b0.update();
    const Vec3 u = reference::random_rotation(rng) * Vec3::UnitX();
    const double rs = b0.shape.dilation + b1.shape.dilation;
    const double rs_min = std::min(b0.shape.dilation, b1.shape.dilation);
    b1.position = (b0.shape.bounding_radius + b1.shape.bounding_radius - rs * uni(rng)) * u;
    b1.update();
    const double scale = std::min(b0.shape.core_scale(), b1.shape.core_scale());
    const PairContact global = metaball_pair_contact(b0.view(), b0.shape.dilation, b1.view(),
                                                     b1.shape.dilation, scale, nullptr);
    const PairContact local = metaball_pair_contact(b0.view(), b0.shape.dilation, b1.view(),
                                                    b1.shape.dilation, scale, nullptr, local_only);
    if (global.status != ContactStatus::kConverged || local.status != ContactStatus::kConverged ||
        global.core_gap < 0.0 || local.core_gap < global.core_gap + 0.01 * rs_min)
      continue;
    ++switched;
    PairGuess guess;
    guess.valid = true;
    guess.a = local.a;
    guess.b = local.b;
    guess.lambda = local.lambda;
    guess.mu = local.mu;
    const PairContact checked = metaball_pair_contact(b0.view(), b0.shape.dilation, b1.view(),
                                                      b1.shape.dilation, scale, &guess);
    EXPECT_NEAR(checked.core_gap, global.core_gap, 1e-6 * rs_min) << k;
    guess.global_check = false;
    const PairContact tracked = metaball_pair_contact(b0.view(), b0.shape.dilation, b1.view(),
                                                      b1.shape.dilation, scale, &guess);
    EXPECT_NEAR(tracked.core_gap, local.core_gap, 1e-6 * rs_min) << k;
  }
  std::printf("warm starts on a local pair: %d\n", switched);
  EXPECT_GE(switched, 1);
}

RWMI_TIER_TEST(RWMI_DEM_SUITE, PlaneSupportPointIsGlobal) {
  check_plane(RWMI_DEM_POSE_COUNT / 2, 3);
}

// The contact shapes built from the shape files (sphero-metaball core fit, mass properties,
// surface samples) are bit-identical for 1 and 2 threads, as the DEM is: otherwise a scene's
// bodies differ with the thread count before the first step. (Eigen's own OpenMP-parallel
// matrix products block their sums by the thread count; they are off: EIGEN_DONT_PARALLELIZE.)
RWMI_TIER_TEST(RWMI_DEM_SUITE, ShapesFromFilesAreIndependentOfTheThreadCount) {
  for (const char* name : {"B", "D"}) {
    const std::string path = std::string(RWMI_SOURCE_DIR) + "/data/particles/" + name + ".json";
    if (!std::filesystem::exists(path)) continue;
    set_thread_count(1);
    const ContactShape one = contact_shape_from_file(path, 1.0, dilation_fraction(name));
    set_thread_count(2);
    const ContactShape two = contact_shape_from_file(path, 1.0, dilation_fraction(name));
    set_thread_count(0);
    EXPECT_EQ(one.points, two.points) << name;
    EXPECT_EQ(one.weights, two.weights) << name;
    EXPECT_EQ(one.dilation, two.dilation) << name;
    EXPECT_EQ(one.volume, two.volume) << name;
    EXPECT_EQ(one.inertia_per_density, two.inertia_per_density) << name;
    EXPECT_EQ(one.bounding_radius, two.bounding_radius) << name;
    EXPECT_EQ(one.surface_samples, two.surface_samples) << name;
  }
}

// A core that does not reproduce its shape is refused (contact_shape_from_metaball: max
// deviation of the dilated core from the target <= 0.1 R_eq): the flat stone D at R_s = 0.2
// R_eq (its core fit grows a blob 2.5 R_eq out) but not at 0.1 R_eq, nor A-C at 0.2 R_eq.
RWMI_TIER_TEST(RWMI_DEM_SUITE, CoreThatMissesTheShapeIsRefused) {
  const std::string dir = std::string(RWMI_SOURCE_DIR) + "/data/particles/";
  for (const char* name : {"A", "B", "C"})
    EXPECT_NO_THROW(contact_shape_from_file(dir + name + ".json", 1.0, 0.2)) << name;
  EXPECT_NO_THROW(contact_shape_from_file(dir + "D.json", 1.0, 0.1));
  EXPECT_THROW(contact_shape_from_file(dir + "D.json", 1.0, 0.2), InputError);
}

}  // namespace
}  // namespace rwmi::dem
