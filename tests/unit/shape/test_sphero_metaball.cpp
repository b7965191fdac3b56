// Sphero-metaball form: the core dilated by R_s reproduces the target f = 1 surface within
// δx/10 for particles of the paper's size (R = 5 lattice units, δx = 1).
#include <gtest/gtest.h>

#include <cmath>

#include "solver/common/error.hpp"
#include "solver/shape/mass_properties.hpp"
#include "solver/shape/metaball_fit.hpp"
#include "solver/shape/sphero_metaball.hpp"

namespace rwmi {
namespace {

constexpr double kDx = 1.0;  // lattice spacing; particles have R = 5 δx (paper §4)

TEST(SpheroMetaball, SphereCoreIsExact) {
  const Metaball target({Vec3(1, 2, 3)}, {25.0});
  const SpheroMetaball s = make_sphero_metaball(target, 1.5);
  ASSERT_EQ(s.core.size(), 1u);
  EXPECT_NEAR(std::sqrt(s.core.weight(0)), 5.0 - 1.5, 1e-6);  // core radius R − R_s
  EXPECT_LT(s.max_deviation, 1e-6);
}

TEST(SpheroMetaball, TwoPointParticleMatchesWithinTenthOfDx) {
  const Metaball target =
      scaled_to_equivalent_radius(Metaball({Vec3(-0.51, 0, 0), Vec3(0.51, 0, 0)}, {1.0, 1.0}), 5.0);
  const SpheroMetaball s = make_sphero_metaball(target, 1.0 * kDx);
  EXPECT_LT(s.max_deviation, 0.1 * kDx);
  // Independent check of the dilation: points R_s outside the core surface lie on f = 1.
  for (const SurfaceSample& c : sample_surface(s.core, 200)) {
    const Vec3 x = c.point + s.dilation_radius * c.normal;
    EXPECT_LT(std::abs(signed_distance(target, x)), 0.1 * kDx);
  }
}

TEST(SpheroMetaball, ThreePointParticleMatchesWithinTenthOfDx) {
  const double a = 0.955;
  const Metaball raw({Vec3(a, 0, 0), Vec3(-0.5 * a, 0.866 * a, 0), Vec3(-0.5 * a, -0.866 * a, 0)},
                     {1.0, 1.0, 1.0});
  const Metaball target = scaled_to_equivalent_radius(raw, 5.0);
  const SpheroMetaball s = make_sphero_metaball(target, 1.0 * kDx);
  EXPECT_LT(s.max_deviation, 0.1 * kDx);
}

TEST(SpheroMetaball, RejectsTooLargeDilation) {
  const Metaball target({Vec3::Zero()}, {1.0});
  EXPECT_THROW(make_sphero_metaball(target, 0.95), InputError);
  EXPECT_THROW(make_sphero_metaball(target, 0.0), InputError);
}

}  // namespace
}  // namespace rwmi
