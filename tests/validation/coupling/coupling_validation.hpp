#pragma once
// The solute-body validation cases (gtest assertions inside) and the sizes of one tier
// (tier_quick.cpp: CI, tier_full.cpp: larger).
#include <cstdint>
#include <string>

namespace rwmi::validation {

struct CouplingTier {
  std::string name;               // "quick" or "full"
  std::uint64_t image_particles;  // 3a: point source near a large sphere
  std::uint64_t shell_particles;  // 3b: shell source around a sphere of radius sqrt(2 D t)
};

extern const CouplingTier kCouplingTier;

void validate_large_sphere_images();  // 3a: method of images for the tangent plane
void validate_sphere_shell();         // 3b: finite-volume reference (radial_reference.hpp)

}  // namespace rwmi::validation
