#include "solver/imaging/release_orientation.hpp"

#include <cmath>

#include "solver/imaging/shape_features.hpp"

namespace rwmi {

ReleaseOrientation max_projection_release(const Metaball& shape, const Vec3& gravity,
                                          const Mat3& principal_axes, double snap_degrees) {
  ReleaseOrientation out;
  Vec3 d = max_projection_direction(shape);
  const double snap = snap_degrees * 3.14159265358979323846 / 180.0;
  // A principal axis within the snap angle (B, C: the plane normal) ...
  for (int a = 0; a < 3 && !out.snapped_to_principal_axis; ++a) {
    const Vec3 axis = principal_axes.col(a).normalized();
    const double c = axis.dot(d);
    if (std::abs(c) >= std::cos(snap)) {
      d = c > 0 ? axis : Vec3(-axis);
      out.snapped_to_principal_axis = true;
    }
  }
  // ... else the plane normal to one (a body of revolution such as A: its A_m directions
  // form the plane normal to the axis; the search lands anywhere in it).
  for (int a = 0; a < 3 && !out.snapped_to_principal_axis; ++a) {
    const Vec3 axis = principal_axes.col(a).normalized();
    if (std::abs(axis.dot(d)) <= std::sin(snap)) {
      d = (d - axis.dot(d) * axis).normalized();
      out.snapped_to_principal_axis = true;
    }
  }
  out.projection_direction = d;
  out.max_projected_area = projected_silhouette(shape, d, ShapeFeatureOptions{}.fine_grid).area;
  // d and -d see the same silhouette: turn d onto gravity (the smaller rotation of the two).
  const Vec3 g = gravity.normalized();
  const Vec3 from = d.dot(g) >= 0 ? d : Vec3(-d);
  out.shape_to_world = Eigen::Quaterniond::FromTwoVectors(from, g).normalized();
  return out;
}

}  // namespace rwmi
