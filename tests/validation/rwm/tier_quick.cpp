#include <gtest/gtest.h>

#include "tests/validation/rwm/validation_cases.hpp"
#include "tests/validation/rwm/validation_tier.hpp"

namespace rwmi::validation {

// CI tier: about 5 s of CPU in all on 2 cores.
const Tier kTier = {"quick", 100000, 200000, 100000};

TEST(RwmValidationQuick, PointSourceNoFlowMatchesEq31) {
  validate_point_source_no_flow();
}
TEST(RwmValidationQuick, PointSourceConstantFlowMatchesEq34) {
  validate_point_source_constant_flow();
}
TEST(RwmValidationQuick, UniformCloudInClosedBoxStaysUniform) {
  validate_closed_box_uniform();
}
TEST(RwmValidationQuick, PointSourceNearWallMatchesMethodOfImages) {
  validate_wall_images();
}

}  // namespace rwmi::validation
