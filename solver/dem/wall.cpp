#include "solver/dem/wall.hpp"

#include <cmath>
#include <sstream>

#include "solver/common/error.hpp"

namespace rwmi::dem {

void validate_wall(PlaneWall& wall, const std::string& key) {
  const double n = wall.normal.norm();
  if (!(n > 1e-12) || !std::isfinite(n)) {
    std::ostringstream v;
    v << "[" << wall.normal.x() << ", " << wall.normal.y() << ", " << wall.normal.z() << "]";
    throw InputError(key + ".normal", v.str(), "a non-zero finite vector");
  }
  wall.normal /= n;
}

}  // namespace rwmi::dem
