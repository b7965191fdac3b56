#include <gtest/gtest.h>

#include "tests/validation/rwm/validation_cases.hpp"
#include "tests/validation/rwm/validation_tier.hpp"

namespace rwmi::validation {

// Paper size: a point source of 1e6 particles (§3.1).
const Tier kTier = {"full", 1000000, 2000000, 1000000};

TEST(RwmValidationFull, PointSourceNoFlowMatchesEq31) {
  validate_point_source_no_flow();
}
TEST(RwmValidationFull, PointSourceConstantFlowMatchesEq34) {
  validate_point_source_constant_flow();
}
TEST(RwmValidationFull, UniformCloudInClosedBoxStaysUniform) {
  validate_closed_box_uniform();
}
TEST(RwmValidationFull, PointSourceNearWallMatchesMethodOfImages) {
  validate_wall_images();
}

}  // namespace rwmi::validation
