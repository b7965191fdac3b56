#include <gtest/gtest.h>

#include "tests/validation/coupling/coupling_validation.hpp"

namespace rwmi::validation {

// Larger tier: 10x the point-source particles, 5x the shell.
const CouplingTier kCouplingTier = {"full", 1000000, 1000000};

TEST(CouplingValidationFull, PointSourceNearALargeSphereMatchesImages) {
  validate_large_sphere_images();
}
TEST(CouplingValidationFull, ShellAroundASphereMatchesTheFiniteVolumeReference) {
  validate_sphere_shell();
}

}  // namespace rwmi::validation
