#include "tests/validation/rwm/validation_tier.hpp"

namespace rwmi::validation {
// CI tier: a few seconds in all on 2 cores.
const Tier kTier = {"quick", 200000, 200000, 200000};
}  // namespace rwmi::validation
