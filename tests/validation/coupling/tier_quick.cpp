#include <gtest/gtest.h>

#include "tests/validation/coupling/coupling_validation.hpp"

namespace rwmi::validation {

// CI tier: a few seconds on 2 cores.
const CouplingTier kCouplingTier = {"quick", 100000, 200000};

TEST(CouplingValidationQuick, PointSourceNearALargeSphereMatchesImages) {
  validate_large_sphere_images();
}
TEST(CouplingValidationQuick, ShellAroundASphereMatchesTheFiniteVolumeReference) {
  validate_sphere_shell();
}

}  // namespace rwmi::validation
