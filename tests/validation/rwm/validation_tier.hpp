#pragma once
// Sizes of one validation tier (defined in tier_quick.cpp or tier_full.cpp).
#include <cstdint>
#include <string>

namespace rwmi::validation {

struct Tier {
  std::string name;                      // "quick" or "full"
  std::uint64_t point_source_particles;  // §3.1 point sources
  std::uint64_t uniform_particles;       // closed-box uniformity (chi-square)
  std::uint64_t wall_source_particles;   // point source near a wall (method of images)
};

extern const Tier kTier;

}  // namespace rwmi::validation
