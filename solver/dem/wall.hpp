#pragma once
// Planar walls in any orientation (infinite planes; the half-space behind is solid).
#include <string>

#include "solver/common/vec.hpp"

namespace rwmi::dem {

struct PlaneWall {
  Vec3 point = Vec3::Zero();     // any point of the plane [m]
  Vec3 normal = Vec3::UnitZ();   // unit, from the wall into the domain
  Vec3 velocity = Vec3::Zero();  // translational velocity of the wall [m/s] (not moved)
  int material = 0;
  // Signed distance of x from the plane (positive on the domain side).
  double distance(const Vec3& x) const { return normal.dot(x - point); }
};

// Normalises the normal; throws rwmi::InputError (key + ".normal") for a zero or non-finite one.
void validate_wall(PlaneWall& wall, const std::string& key);

}  // namespace rwmi::dem
