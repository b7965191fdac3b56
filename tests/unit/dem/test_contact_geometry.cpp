// Sphero-metaball contact geometry (Eqs. 6-11): analytic sphere cases, and random metaball
// pairs against brute-force dense surface sampling.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <vector>

#include "solver/dem/contact_geometry.hpp"
#include "solver/dem/rigid_body.hpp"
#include "tests/unit/dem/test_contact_reference.hpp"

namespace rwmi::dem {
namespace {

struct Posed {
  ContactShape shape;
  std::vector<Vec3> world;
  Vec3 position;
  Mat3 rotation;
  CoreView view() const { return core_view(shape, world.data(), position, rotation); }
};

Posed pose(const ContactShape& s, const Vec3& x, const Quat& q) {
  Posed p{s, std::vector<Vec3>(s.size()), x, q.toRotationMatrix()};
  pose_core_points(s, x, q.toRotationMatrix(), p.world.data());
  return p;
}

TEST(ContactGeometry, SpheresGiveAnalyticOverlapNormalAndPoint) {
  const ContactShape a = make_sphere_contact_shape(1.0, 0.3),
                     b = make_sphere_contact_shape(0.5, 0.4);
  const Vec3 dir = Vec3(1.0, 2.0, -0.5).normalized();
  for (double distance : {1.2, 1.45, 1.6}) {
    const Posed p0 = pose(a, Vec3(0.1, 0.2, 0.3), Quat::Identity());
    const Posed p1 = pose(b, Vec3(0.1, 0.2, 0.3) + distance * dir, Quat(0.5, 0.5, 0.5, 0.5));
    const PairContact c = metaball_pair_contact(p0.view(), a.dilation, p1.view(), b.dilation,
                                                a.core_scale(), nullptr);
    ASSERT_EQ(c.status, ContactStatus::kConverged);
    const double overlap = 1.5 - distance;
    EXPECT_NEAR(c.overlap, overlap, 1e-10);
    EXPECT_NEAR((c.normal - dir).norm(), 0.0, 1e-10);
    // Eq. 9: the contact point halfway through the overlap.
    const Vec3 expected_point = Vec3(0.1, 0.2, 0.3) + (1.0 - 0.5 * overlap) * dir;
    EXPECT_NEAR((c.point - expected_point).norm(), 0.0, 1e-10);
    // The paper's estimate (stages 1-2) is exact for spheres too.
    const PairContact e =
        metaball_pair_estimate(p0.view(), a.dilation, p1.view(), b.dilation, a.core_scale());
    EXPECT_NEAR(e.overlap, overlap, 1e-10);
  }
}

TEST(ContactGeometry, SphereOnPlane) {
  const ContactShape s = make_sphere_contact_shape(0.5, 0.2);
  const Vec3 n = Vec3(0.0, 1.0, 1.0).normalized();
  const Vec3 wall = Vec3(1.0, 0.0, 0.0);
  const Posed p = pose(s, wall + 0.45 * n + Vec3(0.3, 0.0, 0.0), Quat::Identity());
  const PlaneContact c =
      metaball_plane_contact(p.view(), s.dilation, wall, n, s.core_scale(), nullptr);
  ASSERT_EQ(c.status, ContactStatus::kConverged);
  EXPECT_NEAR(c.overlap, 0.05, 1e-10);
  // Eq. 11: x_cp = x_cw + delta/2 n.
  EXPECT_NEAR((c.point - (wall + Vec3(0.3, 0, 0) + 0.025 * n)).norm(), 0.0, 1e-10);
}

struct PoseStats {
  int poses = 0, approximate = 0, failed = 0, fallback = 0;
  int solves = 0, outside_tolerance = 0;  // solves with overlap error > 1% R_s or normal > 0.01
  double max_overlap_error = 0.0, max_normal_error = 0.0;  // relative to R_s / absolute
};

// Places body 1 along u so that the solver's overlap is near `target` (3 secant-free updates;
// the reference check below is independent of how the pose was chosen).
void place(reference::PosedCore& b0, reference::PosedCore& b1, const Vec3& u, double target) {
  double distance = b0.shape.bounding_radius + b1.shape.bounding_radius;
  for (int it = 0; it < 4; ++it) {
    b1.position = b0.position + distance * u;
    b1.update();
    const PairContact c = metaball_pair_contact(b0.view(), b0.shape.dilation, b1.view(),
                                                b1.shape.dilation, 0.5, nullptr);
    if (c.status == ContactStatus::kFailed) return;
    distance += (c.overlap - target) / std::max(0.3, std::abs(u.dot(c.normal)));
  }
  b1.position = b0.position + distance * u;
  b1.update();
}

// Random relative poses of two cores against the brute-force reference: overlap error < 1% of
// R_s and normal error < 0.01 (issue 5), cold and warm-started.
PoseStats random_pose_check(int poses, unsigned seed,
                            const std::function<ContactShape(std::mt19937&)>& make_shape) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  PoseStats st;
  for (int k = 0; k < poses; ++k) {
    reference::PosedCore b0{make_shape(rng)}, b1{make_shape(rng)};
    b0.orientation = reference::random_rotation(rng);
    b1.orientation = reference::random_rotation(rng);
    b0.update();
    const Vec3 u = reference::random_rotation(rng) * Vec3::UnitX();
    const double rs = b0.shape.dilation + b1.shape.dilation;
    place(b0, b1, u, rs * (-0.2 + 0.6 * uni(rng)));
    const double scale = std::min(b0.shape.core_scale(), b1.shape.core_scale());
    const reference::Reference ref = reference::brute_force(
        b0.view(), b0.shape.core_scale() + 0.1, b1.view(), b1.shape.core_scale() + 0.1, 1500);
    if (ref.intersecting) continue;
    const double ref_overlap = rs - ref.core_distance;
    const double rs_min = std::min(b0.shape.dilation, b1.shape.dilation);
    auto check = [&](const PairContact& c) {
      st.approximate += c.status == ContactStatus::kApproximate;
      st.failed += c.status == ContactStatus::kFailed;
      st.fallback += c.status == ContactStatus::kFallback;
      if (c.status == ContactStatus::kFailed) return;
      const double err = std::abs(c.overlap - ref_overlap) / rs_min;
      if (err > 0.01 && std::getenv("RWMI_DEBUG"))
        std::printf("pose %d status %d overlap %g ref %g it %d n %zu %zu gap %g\n", k,
                    static_cast<int>(c.status), c.overlap, ref_overlap, c.iterations,
                    b0.shape.size(), b1.shape.size(), ref.core_distance);
      const double normal_err = (c.normal - ref.normal).norm();
      ++st.solves;
      st.outside_tolerance += err > 0.01 || normal_err > 0.01;
      st.max_overlap_error = std::max(st.max_overlap_error, err);
      st.max_normal_error = std::max(st.max_normal_error, normal_err);
    };
    const PairContact cold = metaball_pair_contact(b0.view(), b0.shape.dilation, b1.view(),
                                                   b1.shape.dilation, scale, nullptr);
    check(cold);
    // Warm start from a pose one small step earlier (0.5% of the size, 0.01 rad).
    const Vec3 keep = b1.position;
    const Quat keep_q = b1.orientation;
    b1.position += 0.005 * (reference::random_rotation(rng) * Vec3::UnitX());
    b1.orientation = Quat(Eigen::AngleAxisd(0.01, Vec3::UnitZ())) * b1.orientation;
    b1.update();
    const PairContact earlier = metaball_pair_contact(b0.view(), b0.shape.dilation, b1.view(),
                                                      b1.shape.dilation, scale, nullptr);
    b1.position = keep;
    b1.orientation = keep_q;
    b1.update();
    PairGuess guess;
    guess.valid = earlier.status != ContactStatus::kFailed;
    guess.a = earlier.a;
    guess.b = earlier.b;
    guess.lambda = earlier.lambda;
    guess.mu = earlier.mu;
    check(metaball_pair_contact(b0.view(), b0.shape.dilation, b1.view(), b1.shape.dilation, scale,
                                &guess));
    ++st.poses;
  }
  return st;
}

TEST(ContactGeometry, RandomMetaballPairsMatchBruteForce) {
  const PoseStats st = random_pose_check(
      60, 11, [](std::mt19937& rng) { return reference::random_core(rng, 0.12); });
  std::printf(
      "poses %d solves %d outside tolerance %d approximate %d fallback %d "
      "max overlap error %.2e R_s, normal %.2e\n",
      st.poses, st.solves, st.outside_tolerance, st.approximate, st.fallback, st.max_overlap_error,
      st.max_normal_error);
  EXPECT_GT(st.poses, 50);
  EXPECT_EQ(st.failed, 0);
  // Issue 5: overlap error < 1% of R_s and normal error < 0.01 for every solve (cold and warm);
  // these random cores are non-convex (2-4 points with waists), so this needs the global cold
  // start and the global check of warm solutions. The reference's own error is ~1e-5 R.
  EXPECT_EQ(st.outside_tolerance, 0) << "approximate " << st.approximate;
}

TEST(ContactGeometry, MetaballOnPlaneMatchesSampling) {
  // The support point towards the wall is the lowest core point along the wall normal:
  // compare with the lowest of dense surface samples.
  std::mt19937 rng(5);
  for (int k = 0; k < 30; ++k) {
    reference::PosedCore b{reference::random_core(rng, 0.1)};
    b.orientation = reference::random_rotation(rng);
    b.update();
    const Vec3 n = reference::random_rotation(rng) * Vec3::UnitZ();
    const Vec3 wall = -0.45 * n;
    const PlaneContact c =
        metaball_plane_contact(b.view(), 0.1, wall, n, b.shape.core_scale(), nullptr);
    ASSERT_NE(c.status, ContactStatus::kFailed);
    std::vector<Vec3> dirs;
    for (int i = 0; i < 8000; ++i) dirs.push_back(reference::fibonacci_direction(i, 8000));
    const reference::Sampled s = reference::sample_directions(
        b.view(), reference::core_centre(b.view()), b.shape.core_scale() + 0.1, dirs);
    double lowest = 1e30;
    for (const Vec3& p : s.points) lowest = std::min(lowest, n.dot(p - wall));
    // Sample spacing h ~0.04 rad: the lowest sample is within ~R h^2/2 ~ 5e-4 of the support.
    EXPECT_NEAR(c.overlap, 0.1 - lowest, 6e-4) << k;
    EXPECT_GE(c.overlap, 0.1 - lowest - 1e-9);  // the true support is never above a sample
  }
}

}  // namespace
}  // namespace rwmi::dem
