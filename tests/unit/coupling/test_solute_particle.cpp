// Solute-body interaction (paper §2.4.2, Fig. 2, Algorithms 1-2): geometry of the reflection
// against the analytic sphere, the four cases on hand-made segments (also with a moving body),
// returns to the start in a narrow gap, no solute left inside bodies, thread-count identity,
// and the first-step removal.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "solver/common/error.hpp"
#include "solver/common/parallel.hpp"
#include "solver/common/rng.hpp"
#include "solver/coupling/solute_particle.hpp"
#include "solver/shape/shape_file.hpp"

namespace rwmi::coupling {
namespace {

constexpr double kTol = 1e-3;  // Algorithm 1's |f - 1| < tol

// One control point at the origin: f = k / r^2, surface r = sqrt(k).
Metaball sphere(double radius) {
  return Metaball({Vec3::Zero()}, {radius * radius});
}

BodyPoses poses_at(const std::vector<Vec3>& centres, const std::vector<int>& shapes = {}) {
  BodyPoses p;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    Pose pose;
    pose.position = centres[i];
    p.pose.push_back(pose);
    p.shape.push_back(shapes.empty() ? 0 : shapes[i]);
  }
  return p;
}

SoluteDomain big_box() {
  return make_box_domain(Vec3::Constant(-50.0), Vec3::Constant(50.0), FaceBoundary::kPeriodic);
}

// One particle that moved from xp to xf.
SoluteParticles moved(const std::vector<Vec3>& xp, const std::vector<Vec3>& xf) {
  SoluteParticles p;
  p.track_previous(true);
  for (std::size_t i = 0; i < xp.size(); ++i) {
    p.push_back(xf[i], i);
    p.x_prev[i] = xp[i].x();
    p.y_prev[i] = xp[i].y();
    p.z_prev[i] = xp[i].z();
  }
  return p;
}

SoluteBodyParams params(double diffusion = 0.0, double dt = 1.0) {
  SoluteBodyParams p;
  p.diffusion = diffusion;
  p.dt = dt;
  p.seed = 7;
  return p;
}

SoluteLedger ledger_for(const SoluteParticles& p) {
  SoluteLedger l;
  l.record_injected(p.size());
  return l;
}

// First intersection of a + t (b - a) with the sphere |x| = r (a outside, b inside).
double sphere_entry(const Vec3& a, const Vec3& b, double r) {
  const Vec3 d = b - a;
  const double qa = d.squaredNorm(), qb = 2.0 * a.dot(d), qc = a.squaredNorm() - r * r;
  return (-qb - std::sqrt(qb * qb - 4.0 * qa * qc)) / (2.0 * qa);
}

// (a) Reflection off f = k / r^2 vs the analytic segment-sphere intersection and mirror image.
// |f - 1| < tol on the computed crossing means a radial error dr <= r tol / 2 (1 + tol), hence
// a distance along the segment e = dr / |cos(theta)| (theta between segment and normal); the
// reflected end moves by at most 2 e (crossing and t_i) + 4 |t_i| |dn| with |dn| <= e / r.
TEST(SoluteParticle, ReflectionMatchesTheAnalyticSphere) {
  const double r = 2.0;
  const std::vector<Metaball> shapes = {sphere(r)};
  const SoluteBodyInteraction interaction(shapes, big_box(), params());
  const std::vector<Vec3> xp = {
      {3.0, 0.1, 0.0}, {2.2, 1.5, -0.3}, {0.0, -2.5, 1.0}, {-1.9, 1.0, 0.9}, {1.0, 1.0, 1.9}};
  const std::vector<Vec3> xf = {
      {1.0, 0.0, 0.0}, {1.2, 0.9, 0.1}, {0.2, -1.2, 0.4}, {-0.9, 0.3, 0.5}, {0.5, 0.2, 1.1}};
  SoluteParticles p = moved(xp, xf);
  SoluteLedger ledger = ledger_for(p);
  const BodyPoses at = poses_at({Vec3::Zero()});
  const SoluteBodyStats st = interaction.apply(p, at, at, 1, ledger);
  EXPECT_EQ(st.outside_inside, xp.size());
  EXPECT_EQ(st.returned_to_start, 0u);
  EXPECT_GE(st.bisection_max, 1);
  EXPECT_LE(st.bisection_max, 200);
  for (std::size_t i = 0; i < xp.size(); ++i) {
    const double t = sphere_entry(xp[i], xf[i], r);
    const Vec3 xc = xp[i] + t * (xf[i] - xp[i]);
    const Vec3 n = xc / r;
    const Vec3 ti = xf[i] - xc;
    const Vec3 expected = xc + ti - 2.0 * ti.dot(n) * n;
    const double cos_theta = std::abs((xf[i] - xp[i]).normalized().dot(n));
    const double e = r * kTol / 2.0 * (1.0 + kTol) / cos_theta;
    const double bound = 2.0 * e + 4.0 * ti.norm() * e / r;
    EXPECT_LT((p.position(i) - expected).norm(), bound) << "segment " << i;
    EXPECT_GT(p.position(i).norm(), r);  // outside: f < 1
  }
}

// (b) The four cases of Fig. 2 on hand-made segments against a resting unit sphere.
TEST(SoluteParticle, FourCasesOnHandMadeSegments) {
  const std::vector<Metaball> shapes = {sphere(1.0)};
  const double d = 0.005, dt = 1.0;  // refill radius sqrt(2 D dt) = 0.1
  const SoluteBodyInteraction interaction(shapes, big_box(), params(d, dt));
  const std::vector<Vec3> xp = {{2.0, 0, 0}, {0.5, 0, 0}, {0.9, 0, 0}, {1.5, 0, 0}};
  const std::vector<Vec3> xf = {{2.3, 0, 0}, {0, 0.6, 0}, {1.2, 0, 0}, {0.8, 0, 0}};
  SoluteParticles p = moved(xp, xf);
  SoluteLedger ledger = ledger_for(p);
  const BodyPoses at = poses_at({Vec3::Zero()});
  const SoluteBodyStats st = interaction.apply(p, at, at, 3, ledger);
  EXPECT_EQ(st.inside_inside, 1u);
  EXPECT_EQ(st.inside_outside, 1u);
  EXPECT_EQ(st.outside_inside, 1u);
  EXPECT_EQ(p.position(0), xf[0]);  // I: free
  EXPECT_EQ(p.position(2), xf[2]);  // III: free
  // II: pushed to the surface point (0, 1, 0), then within 0.1 of it, outside.
  EXPECT_LE((p.position(1) - Vec3(0, 1, 0)).norm(), 0.1 + 1e-9);
  EXPECT_GE(p.position(1).norm(), 1.0);
  // IV: crossing at x = 1, reflected to 1 + 0.2.
  EXPECT_NEAR(p.position(3).x(), 1.2, 2.0 * kTol);
  EXPECT_TRUE(ledger.balanced());
}

// (b) Moving bodies, tested in the body frame. A sphere moving by 0.1 in x while a particle
// moves from 1.2 to 1.05: body frame 1.2 (outside) -> 0.95 (inside), x_p outside the moved body:
// type IV, reflected about the surface at body-frame 1 to 1.05, i.e. world 1.15. A sphere
// moving by 1.5 over a resting particle at 1.2 (inside the moved body: swept) is type II: with
// D = 0 it ends on the moved surface, pushed out along grad f (body-frame -0.3 -> -1, world 0.5).
TEST(SoluteParticle, MovingBodySweepsOverRestingParticles) {
  const std::vector<Metaball> shapes = {sphere(1.0)};
  const SoluteBodyInteraction interaction(shapes, big_box(), params(0.0));
  SoluteParticles p = moved({{1.2, 0, 0}}, {{1.05, 0, 0}});
  SoluteLedger ledger = ledger_for(p);
  SoluteBodyStats st =
      interaction.apply(p, poses_at({Vec3::Zero()}), poses_at({Vec3(0.1, 0, 0)}), 1, ledger);
  EXPECT_EQ(st.outside_inside, 1u);
  EXPECT_NEAR(p.position(0).x(), 1.15, 4.0 * kTol);
  EXPECT_NEAR(p.position(0).y(), 0.0, 1e-12);

  SoluteParticles q = moved({{1.2, 0, 0}, {1.2, 0.1, 0}}, {{1.2, 0, 0}, {1.2, 0.1, 0}});
  ledger = ledger_for(q);
  st = interaction.apply(q, poses_at({Vec3::Zero()}), poses_at({Vec3(1.5, 0, 0)}), 1, ledger);
  EXPECT_EQ(st.inside_inside, 2u);
  EXPECT_EQ(st.outside_inside, 0u);
  // D = 0: on the surface of the moved body (projection tolerance 1e-10, epsilon 1e-6).
  EXPECT_NEAR((q.position(0) - Vec3(0.5, 0, 0)).norm(), 0.0, 2e-6);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR((q.position(i) - Vec3(1.5, 0, 0)).norm(), 1.0, 2e-6);
    EXPECT_GE((q.position(i) - Vec3(1.5, 0, 0)).norm(), 1.0);
  }
}

// (c) A narrow gap: the reflection off the right sphere lands inside the left one, so the
// particle returns to its start.
TEST(SoluteParticle, ReturnsToStartInANarrowGap) {
  const std::vector<Metaball> shapes = {sphere(1.0)};
  const SoluteBodyInteraction interaction(shapes, big_box(), params());
  SoluteParticles p = moved({{0, 0, 0}}, {{0.5, 0, 0}});
  SoluteLedger ledger = ledger_for(p);
  const BodyPoses at = poses_at({Vec3(-1.05, 0, 0), Vec3(1.05, 0, 0)});
  const SoluteBodyStats st = interaction.apply(p, at, at, 1, ledger);
  EXPECT_EQ(st.outside_inside, 1u);
  EXPECT_EQ(st.returned_to_start, 1u);
  EXPECT_EQ(p.position(0), Vec3(0, 0, 0));
}

// Three bodies of the data/particles shapes (R = 5), apart, rotated, moved between the poses.
struct ThreeBodies {
  std::vector<Metaball> shapes;
  BodyPoses before, after;
  ThreeBodies() {
    for (const char* name : {"A", "B", "C"})
      shapes.push_back(
          read_shape_file(std::string(RWMI_DATA_DIR) + "/particles/" + name + ".json").shape);
    before = poses_at({Vec3(-8, 0, 0), Vec3(6, 1, 0), Vec3(0, 0, 11)}, {0, 1, 2});
    after = before;
    for (std::size_t b = 0; b < 3; ++b) {
      before.pose[b].orientation =
          Eigen::Quaterniond(Eigen::AngleAxisd(0.3 + b, Vec3(1, 2, 3).normalized()));
      after.pose[b].orientation =
          Eigen::Quaterniond(Eigen::AngleAxisd(0.5 + b, Vec3(1, 2, 3).normalized()));
      after.pose[b].position += Vec3(0.4, -0.3, 0.5 * b);
    }
  }
};

// A cloud around the bodies, outside them at t, walked by N(0, 1) steps.
SoluteParticles walked_cloud(const SoluteBodyInteraction& interaction, const BodyPoses& before,
                             std::size_t n, SoluteLedger& ledger) {
  SoluteParticles p;
  for (std::size_t i = 0; i < n; ++i) {
    const auto w = philox_words(11, i, 0);
    const Vec3 u(unit_closed_open(w[0]), unit_closed_open(w[1]), unit_closed_open(w[2]));
    p.push_back(Vec3(-16, -8, -8) + u.cwiseProduct(Vec3(30, 17, 27)), i);
  }
  ledger = ledger_for(p);
  interaction.remove_inside(p, before, ledger);
  p.track_previous(true);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto z = counter_normals3(11, p.id[i], 1);
    p.x[i] += z[0];
    p.y[i] += z[1];
    p.z[i] += z[2];
  }
  return p;
}

// (d) After apply(): no particle inside any body, the ledger exact.
TEST(SoluteParticle, NoSoluteLeftInsideBodies) {
  const ThreeBodies bodies;
  const SoluteBodyInteraction interaction(bodies.shapes, big_box(), params(0.5, 1.0));
  SoluteLedger ledger;
  SoluteParticles p = walked_cloud(interaction, bodies.before, 20000, ledger);
  const SoluteBodyStats st = interaction.apply(p, bodies.before, bodies.after, 1, ledger);
  EXPECT_GT(st.outside_inside, 0u);
  EXPECT_GT(st.inside_inside, 0u);
  EXPECT_EQ(st.refill_fallbacks, 0u);  // D > 0: a random point outside is always found
  EXPECT_GT(st.inside_outside, 0u);
  std::size_t inside = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool in = interaction.inside_any(p.position(i), bodies.after);
    inside += in;
    if (in) ADD_FAILURE() << "particle id " << p.id[i] << " at " << p.position(i).transpose();
  }
  EXPECT_EQ(inside, 0u);
  EXPECT_TRUE(ledger.balanced());
  EXPECT_EQ(ledger.present, p.size());
}

// (d') A body straddling a periodic face, moving across it and wrapped by the DEM between the
// two poses: the solute on the far side of the face meets its periodic image. Checked against
// the sphere's analytic inside test |x - c - kL| < 1 for the images k = -1, 0, 1 along x.
TEST(SoluteParticle, BodiesAcrossAPeriodicFaceMeetTheSoluteBeyondIt) {
  const std::vector<Metaball> shapes = {sphere(1.0)};
  const SoluteDomain box = make_box_domain(Vec3(0, -3, -3), Vec3(6, 3, 3), FaceBoundary::kPeriodic);
  const SoluteBodyInteraction interaction(shapes, box, params(0.01, 1.0));
  // Centre at x = 5.9 at t, at 6.2 (stored wrapped, 0.2) at t + dt.
  const BodyPoses before = poses_at({Vec3(5.9, 0, 0)}), after = poses_at({Vec3(0.2, 0, 0)});
  auto inside_sphere = [](const Vec3& x, const Vec3& c) {
    for (int k = -1; k <= 1; ++k)
      if ((x - c - Vec3(6.0 * k, 0, 0)).norm() < 1.0) return true;
    return false;
  };
  // A cloud in the slab x in [0, 1.4) (beyond the face from the centre at t) and x in [4.6, 6),
  // outside the body at t, each walked by N(0, 0.1^2) steps.
  SoluteParticles p;
  for (std::size_t i = 0; i < 20000; ++i) {
    const auto w = philox_words(13, i, 0);
    const double u = unit_closed_open(w[0]) * 2.8;
    const Vec3 x(u < 1.4 ? u : u + 3.2, 2.4 * unit_closed_open(w[1]) - 1.2,
                 2.4 * unit_closed_open(w[2]) - 1.2);
    if (!inside_sphere(x, Vec3(5.9, 0, 0))) p.push_back(x, i);
  }
  SoluteLedger ledger = ledger_for(p);
  p.track_previous(true);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto z = counter_normals3(13, p.id[i], 1);
    Vec3 x = p.position(i) + 0.1 * Vec3(z[0], z[1], z[2]);
    x.x() = x.x() < 0 ? x.x() + 6.0 : (x.x() >= 6.0 ? x.x() - 6.0 : x.x());  // the walk's wrap
    p.x[i] = x.x();
    p.y[i] = x.y();
    p.z[i] = x.z();
  }
  const SoluteBodyStats st = interaction.apply(p, before, after, 1, ledger);
  EXPECT_GT(st.inside_inside, 100u);  // swept by the image's motion across the face
  EXPECT_GT(st.outside_inside, 10u);
  std::size_t inside = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    inside += inside_sphere(p.position(i), Vec3(0.2, 0, 0));
    ASSERT_EQ(interaction.inside_any(p.position(i), after),
              inside_sphere(p.position(i), Vec3(0.2, 0, 0)))
        << "particle " << p.id[i] << " at " << p.position(i).transpose();
  }
  EXPECT_EQ(inside, 0u);
  EXPECT_TRUE(ledger.balanced());
  // remove_inside sees the image too.
  SoluteParticles q;
  q.push_back(Vec3(0.5, 0, 0), 0);  // inside the image of the body at 5.9 (|0.5 + 6 - 5.9| < 1)
  q.push_back(Vec3(3.0, 0, 0), 1);  // far from both
  SoluteLedger lq = ledger_for(q);
  EXPECT_EQ(interaction.remove_inside(q, before, lq), 1u);
  EXPECT_EQ(q.size(), 1u);
}

// (e) 1 vs 2 threads: bit-identical positions and counts (>= 100000 particles so that the
// parallel loop splits).
TEST(SoluteParticle, ThreadCountBitIdentical) {
  const ThreeBodies bodies;
  const SoluteBodyInteraction interaction(bodies.shapes, big_box(), params(0.5, 1.0));
  SoluteParticles runs[2];
  SoluteBodyStats stats[2];
  for (int t = 0; t < 2; ++t) {
    const ScopedThreadCount threads(t + 1);
    SoluteLedger ledger;
    runs[t] = walked_cloud(interaction, bodies.before, 120000, ledger);
    stats[t] = interaction.apply(runs[t], bodies.before, bodies.after, 1, ledger);
  }
  ASSERT_GE(runs[0].size(), 100000u);
  EXPECT_EQ(runs[0].x, runs[1].x);
  EXPECT_EQ(runs[0].y, runs[1].y);
  EXPECT_EQ(runs[0].z, runs[1].z);
  EXPECT_EQ(runs[0].id, runs[1].id);
  EXPECT_EQ(stats[0].outside_inside, stats[1].outside_inside);
  EXPECT_EQ(stats[0].inside_inside, stats[1].inside_inside);
  EXPECT_EQ(stats[0].bisection_iterations, stats[1].bisection_iterations);
}

// (f) remove_inside: exactly the grid points with |x| < 1 (none on the surface) are removed.
TEST(SoluteParticle, RemoveInsideCountsAndLedger) {
  const std::vector<Metaball> shapes = {sphere(1.0)};
  const SoluteBodyInteraction interaction(shapes, big_box(), params());
  SoluteParticles p;
  std::uint64_t expected = 0, id = 0;
  for (int i = -15; i <= 15; ++i)
    for (int j = -15; j <= 15; ++j)
      for (int k = -15; k <= 15; ++k) {
        const Vec3 x = 0.0973 * Vec3(i, j, k) + Vec3(0.01, 0.02, 0.03);
        expected += x.squaredNorm() < 1.0;
        p.push_back(x, id++);
      }
  SoluteLedger ledger = ledger_for(p);
  const std::uint64_t removed = interaction.remove_inside(p, poses_at({Vec3::Zero()}), ledger);
  EXPECT_GT(expected, 1000u);
  EXPECT_EQ(removed, expected);
  EXPECT_EQ(ledger.removed, expected);
  EXPECT_EQ(ledger.present, p.size());
  EXPECT_TRUE(ledger.balanced());
}

// Algorithm 1 that cannot converge (one midpoint allowed) is an error naming particle and step.
TEST(SoluteParticle, BisectionFailureNamesParticleAndStep) {
  const std::vector<Metaball> shapes = {sphere(1.0)};
  SoluteBodyParams prm = params();
  prm.max_bisections = 1;
  const SoluteBodyInteraction interaction(shapes, big_box(), prm);
  SoluteParticles p = moved({{3.0, 0, 0}}, {{0.2, 0, 0}});
  SoluteLedger ledger = ledger_for(p);
  const BodyPoses at = poses_at({Vec3::Zero()});
  try {
    interaction.apply(p, at, at, 42, ledger);
    FAIL() << "no error";
  } catch (const NumericalError& e) {
    EXPECT_EQ(e.step(), 42);
    EXPECT_NE(std::string(e.what()).find("solute particle id 0"), std::string::npos) << e.what();
  }
}

// A reflection that crosses an open face: the particle leaves and the ledger counts it.
TEST(SoluteParticle, ReflectedThroughAnOpenFaceLeaves) {
  const std::vector<Metaball> shapes = {sphere(1.0)};
  const SoluteDomain domain =
      make_box_domain(Vec3(-1.1, -5, -5), Vec3(5, 5, 5), FaceBoundary::kOpen);
  const SoluteBodyInteraction interaction(shapes, domain, params());
  SoluteParticles p = moved({{-1.05, 0, 0}, {2, 0, 0}}, {{-0.5, 0, 0}, {2.5, 0, 0}});
  SoluteLedger ledger = ledger_for(p);
  const BodyPoses at = poses_at({Vec3::Zero()});
  const SoluteBodyStats st = interaction.apply(p, at, at, 1, ledger);
  EXPECT_EQ(st.left, 1u);
  EXPECT_EQ(ledger.left[kXMinus], 1u);
  EXPECT_EQ(p.size(), 1u);
  EXPECT_EQ(ledger.present, 1u);
  EXPECT_TRUE(ledger.balanced());
}

}  // namespace
}  // namespace rwmi::coupling
