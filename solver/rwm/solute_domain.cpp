#include "solver/rwm/solute_domain.hpp"

#include <cmath>

#include "solver/common/error.hpp"

namespace rwmi {

bool SoluteDomain::contains(const Vec3& p) const {
  for (int a = 0; a < 3; ++a) {
    if (!(p[a] >= lo[a])) return false;
    if (periodic(a) ? !(p[a] < hi[a]) : !(p[a] <= hi[a])) return false;
  }
  return true;
}

void validate_domain(const SoluteDomain& domain, const std::string& key) {
  static const char* axis_name[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    if (!(domain.lo[a] < domain.hi[a]) || !std::isfinite(domain.lo[a]) ||
        !std::isfinite(domain.hi[a])) {
      throw InputError(key + ".hi", format_number(domain.hi[a]),
                       std::string("finite and greater than lo on axis ") + axis_name[a] + " (" +
                           format_number(domain.lo[a]) + ")");
    }
    const bool low_periodic = domain.faces[2 * a] == FaceBoundary::kPeriodic;
    const bool high_periodic = domain.faces[2 * a + 1] == FaceBoundary::kPeriodic;
    if (low_periodic != high_periodic) {
      throw InputError(key + ".boundaries." + face_name(2 * a), boundary_name(domain.faces[2 * a]),
                       std::string("periodic on both ") + face_name(2 * a) + " and " +
                           face_name(2 * a + 1) + " or on neither");
    }
  }
}

SoluteDomain make_box_domain(const Vec3& lo, const Vec3& hi, FaceBoundary all_faces) {
  SoluteDomain d;
  d.lo = lo;
  d.hi = hi;
  d.faces.fill(all_faces);
  return d;
}

NodeGrid node_grid_for(const SoluteDomain& domain, double dx) {
  NodeGrid g;
  g.lo = domain.lo;
  g.dx = dx;
  for (int a = 0; a < 3; ++a) {
    g.n[a] = static_cast<int>(std::lround((domain.hi[a] - domain.lo[a]) / dx));
    if (g.n[a] < 1) g.n[a] = 1;
    g.periodic[a] = domain.periodic(a);
  }
  return g;
}

const char* face_name(int face) {
  return (face >= 0 && face < kFaceCount) ? kFaceSymbols[face] : "?";
}

const char* boundary_name(FaceBoundary b) {
  switch (b) {
    case FaceBoundary::kPeriodic:
      return "periodic";
    case FaceBoundary::kReflecting:
      return "reflecting";
    case FaceBoundary::kOpen:
      return "open";
  }
  return "?";
}

}  // namespace rwmi
