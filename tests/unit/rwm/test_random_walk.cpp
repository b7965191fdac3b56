#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

#include "solver/common/error.hpp"
#include "solver/common/parallel.hpp"
#include "solver/common/rng.hpp"
#include "solver/rwm/random_walk.hpp"
#include "solver/rwm/solute_sources.hpp"

namespace rwmi {
namespace {

SoluteParticles uniform_cloud(std::uint64_t n, const SoluteDomain& d, std::uint64_t seed = 5) {
  SoluteParticles p;
  add_uniform_box(p, d.lo, d.hi, n, 0, seed);
  return p;
}

// A smooth, non-trivial lattice field (periodic on x, walls on y and z).
struct TestField {
  NodeGrid grid;
  std::vector<double> ux, uy, uz;
  explicit TestField(const SoluteDomain& d, double dx) : grid(node_grid_for(d, dx)) {
    ux.resize(grid.node_count());
    uy.resize(grid.node_count());
    uz.resize(grid.node_count());
    for (int k = 0; k < grid.n[2]; ++k)
      for (int j = 0; j < grid.n[1]; ++j)
        for (int i = 0; i < grid.n[0]; ++i) {
          const std::size_t n = grid.linear_index(i, j, k);
          ux[n] = 0.3 * std::sin(0.7 * i + 0.2 * j);
          uy[n] = 0.1 * std::cos(0.3 * k);
          uz[n] = 0.05 * (i - j);
        }
  }
  LatticeVelocityField sampler() const { return {grid, ux.data(), uy.data(), uz.data()}; }
};

SoluteDomain mixed_domain() {
  SoluteDomain d;
  d.lo = Vec3(0.0, -0.5, 0.25);
  d.hi = Vec3(1.0, 0.5, 1.25);
  d.faces = {FaceBoundary::kPeriodic, FaceBoundary::kPeriodic,   FaceBoundary::kReflecting,
             FaceBoundary::kOpen,     FaceBoundary::kReflecting, FaceBoundary::kReflecting};
  return d;
}

// Runs `steps` steps with the given thread count and returns the particles.
SoluteParticles run(int threads, const VelocitySampler& sampler, const SoluteDomain& d,
                    std::uint64_t n, int steps, SoluteLedger& ledger, bool reference = false) {
  set_thread_count(threads);
  SoluteParticles p = uniform_cloud(n, d);
  ledger = SoluteLedger{};
  ledger.record_injected(p.size());
  RandomWalkParams params{2e-3, 1.0, 99, 3};
  for (int s = 0; s < steps; ++s) {
    if (reference)
      random_walk_step_reference(p, sampler, d, params, s, ledger);
    else
      random_walk_step(p, sampler, d, params, s, ledger);
  }
  set_thread_count(0);
  return p;
}

void expect_bit_identical(const SoluteParticles& a, const SoluteParticles& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.id[i], b.id[i]);
    ASSERT_EQ(a.x[i], b.x[i]);
    ASSERT_EQ(a.y[i], b.y[i]);
    ASSERT_EQ(a.z[i], b.z[i]);
  }
}

// The random numbers are keyed by (seed, id, step), never by position in a thread's chunk, so
// one and two threads must give the same bits -- for every sampler kind, with open faces that
// remove particles and with the lattice sampler's sorting.
TEST(RandomWalk, OneAndTwoThreadsGiveBitIdenticalResults) {
  const SoluteDomain d = mixed_domain();
  const TestField field(d, 0.1);
  const std::vector<VelocitySampler> samplers = {ZeroFlow{}, ConstantFlow{Vec3(0.01, 0.02, -0.01)},
                                                 PlanePoiseuille{2, 0, 0.25, 1.25, 0.05},
                                                 field.sampler()};
  for (const auto& sampler : samplers) {
    SoluteLedger l1, l2;
    const SoluteParticles a = run(1, sampler, d, 20011, 12, l1);
    const SoluteParticles b = run(2, sampler, d, 20011, 12, l2);
    expect_bit_identical(a, b);
    EXPECT_EQ(l1.left, l2.left);
    EXPECT_TRUE(l1.balanced() && l2.balanced());
    EXPECT_GT(l1.left[kYPlus], 0u) << "the open face should have removed some particles";
  }
}

// The vectorised kernel against the readable scalar reference: same ids, same boundary logic;
// the normals differ by < 1e-13 (NormalBatch test), times sigma = 0.063 per step plus exact
// advection, so positions agree to 1e-12 after 12 steps, and the same particles leave. (A
// particle within 1e-14 of a face could in principle be decided differently; with 2e4 particles
// the chance is ~1e-9.)
TEST(RandomWalk, FastKernelMatchesTheScalarReference) {
  const SoluteDomain d = mixed_domain();
  const TestField field(d, 0.1);
  for (const VelocitySampler& sampler :
       {VelocitySampler(ConstantFlow{Vec3(0.01, 0.02, -0.01)}), VelocitySampler(field.sampler())}) {
    SoluteLedger lf, lr;
    SoluteParticles fast = run(2, sampler, d, 20011, 12, lf);
    SoluteParticles ref = run(1, sampler, d, 20011, 12, lr, true);
    EXPECT_EQ(lf.left, lr.left);
    ASSERT_EQ(fast.size(), ref.size());
    std::map<std::uint64_t, Vec3> by_id;
    for (std::size_t i = 0; i < ref.size(); ++i) by_id[ref.id[i]] = ref.position(i);
    double worst = 0.0;
    for (std::size_t i = 0; i < fast.size(); ++i) {
      ASSERT_TRUE(by_id.count(fast.id[i]));
      worst = std::max(worst, (fast.position(i) - by_id[fast.id[i]]).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-12);
  }
}

// Image reflection is exact: with binary fractions the reflected coordinate is computed without
// rounding, including several reflections in one long step and the 2L-periodic shortcut.
TEST(RandomWalk, ReflectionIsExactImageReflection) {
  const SoluteDomain d = make_box_domain(Vec3(0, 0, 0), Vec3(1, 2, 4), FaceBoundary::kReflecting);
  struct Case {
    double in, out;
  };
  for (const Case c :
       {Case{-0.25, 0.25}, Case{1.25, 0.75}, Case{2.5, 0.5}, Case{-1.75, 0.25}, Case{-3.5, 0.5},
        Case{10.25, 0.25}, Case{11.75, 0.25}, Case{1.0, 1.0}, Case{0.0, 0.0}, Case{0.375, 0.375}}) {
    double q = c.in;
    EXPECT_EQ(apply_axis_boundary(q, 0, d), -1);
    EXPECT_EQ(q, c.out) << "from " << c.in;
  }
  double q = -0.125;
  apply_axis_boundary(q, 2, d);
  EXPECT_EQ(q, 0.125);
  q = 4.5;
  apply_axis_boundary(q, 2, d);
  EXPECT_EQ(q, 3.5);
}

// End to end: a particle next to a wall takes the free step x + sigma z and is reflected
// about the wall; a closed box never loses a particle even when sigma exceeds the box size.
TEST(RandomWalk, StepReflectsAtWallsAndKeepsEveryParticle) {
  const SoluteDomain d = make_box_domain(Vec3(0, 0, 0), Vec3(1, 1, 1), FaceBoundary::kReflecting);
  RandomWalkParams params{0.5e-2, 1.0, 7, 0};  // sigma = 0.1
  SoluteParticles p;
  for (int i = 0; i < 64; ++i) p.push_back(Vec3(0.01, 0.5, 0.99), i);
  SoluteLedger ledger;
  ledger.record_injected(p.size());
  random_walk_step(p, ZeroFlow{}, d, params, 3, ledger);
  int reflected = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto z = counter_normals3(7, p.id[i], 3);
    double fx = 0.01 + 0.1 * z[0], fz = 0.99 + 0.1 * z[2];
    if (fx < 0) fx = -fx, ++reflected;
    if (fz > 1) fz = 2.0 - fz;
    EXPECT_NEAR(p.x[i], fx, 1e-14);
    EXPECT_NEAR(p.z[i], fz, 1e-14);
  }
  EXPECT_GT(reflected, 10);
  RandomWalkParams big{50.0, 1.0, 7, 0};  // sigma = 10 box lengths
  for (int s = 0; s < 5; ++s) random_walk_step(p, ZeroFlow{}, d, big, 100 + s, ledger);
  EXPECT_EQ(p.size(), 64u);
  EXPECT_TRUE(ledger.balanced());
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_TRUE(d.contains(p.position(i)));
}

TEST(RandomWalk, PeriodicWrapLandsInTheHalfOpenBox) {
  const SoluteDomain d = make_box_domain(Vec3(-1, 0, 0), Vec3(1, 1, 1), FaceBoundary::kPeriodic);
  struct Case {
    double in, out;
  };
  for (const Case c : {Case{1.25, -0.75}, Case{-1.5, 0.5}, Case{1.0, -1.0}, Case{-1.0, -1.0},
                       Case{7.5, -0.5}, Case{-100.25, -0.25}}) {
    double q = c.in;
    EXPECT_EQ(apply_axis_boundary(q, 0, d), -1);
    EXPECT_EQ(q, c.out) << "from " << c.in;
  }
  // Just below lo: lo - tiny + L rounds to hi, which must come back to [lo, hi).
  double q = -1e-18;
  apply_axis_boundary(q, 1, d);
  EXPECT_GE(q, 0.0);
  EXPECT_LT(q, 1.0);
  // A fast, long flow across many periods keeps every particle inside.
  SoluteParticles p = uniform_cloud(5000, d);
  SoluteLedger ledger;
  ledger.record_injected(p.size());
  RandomWalkParams params{1e-3, 1.0, 1, 0};
  for (int s = 0; s < 4; ++s)
    random_walk_step(p, ConstantFlow{Vec3(7.3, -3.1, 0.6)}, d, params, s, ledger);
  EXPECT_EQ(p.size(), 5000u);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_TRUE(p.x[i] >= -1 && p.x[i] < 1 && p.y[i] >= 0 && p.y[i] < 1 && p.z[i] >= 0 &&
                p.z[i] < 1);
  }
}

// Open faces: every particle that crosses x+ is removed and counted; the survivors keep their
// ids in order; the ledger balances exactly at every step.
TEST(RandomWalk, OpenFaceRemovesAndCountsParticles) {
  SoluteDomain d = make_box_domain(Vec3(0, 0, 0), Vec3(1, 1, 1), FaceBoundary::kReflecting);
  d.faces[kXPlus] = FaceBoundary::kOpen;
  d.faces[kZMinus] = FaceBoundary::kOpen;
  SoluteParticles p = uniform_cloud(30000, d);
  SoluteLedger ledger;
  ledger.record_injected(p.size());
  RandomWalkParams params{1e-4, 1.0, 3, 0};
  for (int s = 0; s < 20; ++s) {
    const SoluteParticles before = p;
    random_walk_step(p, ConstantFlow{Vec3(0.02, 0, -0.01)}, d, params, s, ledger);
    ASSERT_TRUE(ledger.balanced()) << ledger.summary();
    ASSERT_EQ(ledger.present, p.size());
    for (std::size_t i = 1; i < p.size(); ++i) ASSERT_LT(p.id[i - 1], p.id[i]);
  }
  EXPECT_GT(ledger.left[kXPlus], 5000u);  // ~ 0.02 * 20 of the box has flowed out
  EXPECT_GT(ledger.left[kZMinus], 2000u);
  EXPECT_EQ(ledger.left[kXMinus] + ledger.left[kYMinus] + ledger.left[kYPlus], 0u);
  EXPECT_EQ(ledger.injected, p.size() + ledger.left_total());
}

// The coupling hook: after a step x_prev holds the positions before the move.
TEST(RandomWalk, KeepsPreviousPositionsWhenAsked) {
  const SoluteDomain d = mixed_domain();
  SoluteParticles p = uniform_cloud(1000, d);
  p.track_previous(true);
  const SoluteParticles start = p;
  SoluteLedger ledger;
  ledger.record_injected(p.size());
  random_walk_step(p, ZeroFlow{}, d, RandomWalkParams{1e-3, 1.0, 1, 0}, 0, ledger);
  std::map<std::uint64_t, std::size_t> index;
  for (std::size_t i = 0; i < start.size(); ++i) index[start.id[i]] = i;
  ASSERT_EQ(p.x_prev.size(), p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::size_t j = index.at(p.id[i]);
    EXPECT_EQ(p.x_prev[i], start.x[j]);
    EXPECT_EQ(p.y_prev[i], start.y[j]);
    EXPECT_EQ(p.z_prev[i], start.z[j]);
  }
}

// Sorting moves ids with the particles, so the result per id does not depend on sorting.
TEST(RandomWalk, SortingByCellDoesNotChangeTheResultPerId) {
  const SoluteDomain d = mixed_domain();
  const TestField field(d, 0.1);
  SoluteParticles a = uniform_cloud(5000, d), b = a;
  SoluteLedger la, lb;
  RandomWalkParams sorted{2e-3, 1.0, 4, 1}, unsorted{2e-3, 1.0, 4, 0};
  for (int s = 0; s < 5; ++s) {
    random_walk_step(a, field.sampler(), d, sorted, s, la);
    random_walk_step(b, field.sampler(), d, unsorted, s, lb);
  }
  ASSERT_EQ(a.size(), b.size());
  std::map<std::uint64_t, Vec3> by_id;
  for (std::size_t i = 0; i < b.size(); ++i) by_id[b.id[i]] = b.position(i);
  bool reordered = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.position(i), by_id.at(a.id[i]));
    reordered |= a.id[i] != b.id[i];
  }
  EXPECT_TRUE(reordered);
  // Rows (j, k) are non-decreasing right after a sort.
  sort_by_cell(a, field.grid);
  for (std::size_t i = 1; i < a.size(); ++i) {
    auto row = [&](std::size_t n) {
      return std::floor((a.z[n] - d.lo.z()) / 0.1) * 1000 + std::floor((a.y[n] - d.lo.y()) / 0.1);
    };
    ASSERT_LE(row(i - 1), row(i));
  }
}

TEST(SoluteDomain, RejectsUnpairedPeriodicFacesAndEmptyBoxes) {
  SoluteDomain d = make_box_domain(Vec3(0, 0, 0), Vec3(1, 1, 1), FaceBoundary::kPeriodic);
  EXPECT_NO_THROW(validate_domain(d));
  d.faces[kYPlus] = FaceBoundary::kOpen;
  EXPECT_THROW(validate_domain(d), InputError);
  d = make_box_domain(Vec3(0, 0, 0), Vec3(1, 0, 1), FaceBoundary::kReflecting);
  EXPECT_THROW(validate_domain(d), InputError);
}

TEST(SoluteLedger, PresentIsCountedFromInjectionsExitsAndRemovals) {
  SoluteLedger l;
  l.record_injected(10);
  EXPECT_EQ(l.present, 10u);
  l.record_left(kXPlus, 2);
  l.record_removed(1);
  EXPECT_EQ(l.present, 7u);
  EXPECT_TRUE(l.balanced());
  EXPECT_TRUE(l.matches(7));
  EXPECT_FALSE(l.matches(6));  // one particle more in the ledger than in the storage
  EXPECT_NE(l.summary().find("balanced"), std::string::npos);
  l.record_removed(8);  // more than present: a bookkeeping bug, reported, present clamped
  EXPECT_FALSE(l.balanced());
  EXPECT_EQ(l.present, 0u);
  EXPECT_NE(l.summary().find("NOT BALANCED"), std::string::npos);
}

// The storage and the ledger are independent: a particle dropped from the storage without a
// ledger entry is detected, and the same drop with record_removed is not.
TEST(SoluteLedger, DetectsAParticleRemovedFromStorageWithoutAnEntry) {
  const SoluteDomain d = make_box_domain(Vec3(0, 0, 0), Vec3(1, 1, 1), FaceBoundary::kOpen);
  SoluteParticles p = uniform_cloud(500, d);
  SoluteLedger ledger;
  ledger.record_injected(p.size());
  const RandomWalkParams params{1e-3, 1.0, 11, 0};
  for (int s = 0; s < 20; ++s) {
    random_walk_step(p, ZeroFlow{}, d, params, s, ledger);
    ASSERT_TRUE(ledger.matches(p.size())) << ledger.summary();
  }
  ASSERT_GT(ledger.left_total(), 0u);  // particles did leave through the open faces
  p.mark_for_removal(3);
  ASSERT_EQ(p.remove_marked(), 1u);
  EXPECT_FALSE(ledger.matches(p.size())) << "an unrecorded removal went unnoticed";
  // The next step must not hide it either (present is not re-read from the storage).
  random_walk_step(p, ZeroFlow{}, d, params, 20, ledger);
  EXPECT_FALSE(ledger.matches(p.size()));
  ledger.record_removed(1);
  EXPECT_TRUE(ledger.matches(p.size())) << ledger.summary();
}

}  // namespace
}  // namespace rwmi
