#include "tests/validation/rwm/validation_tier.hpp"

namespace rwmi::validation {
// Paper size: a point source of 1e6 particles (§3.1).
const Tier kTier = {"full", 1000000, 2000000, 1000000};
}  // namespace rwmi::validation
