#pragma once
// The release orientation of the paper's §3.2 experiments: "the maximum projection plane as
// perpendicular to the settling direction as possible". Computed from the shape: the viewing
// direction of the maximum projected area A_m (shape_features.hpp) is turned onto gravity.
#include <Eigen/Geometry>

#include "solver/common/vec.hpp"
#include "solver/shape/metaball.hpp"

namespace rwmi {

struct ReleaseOrientation {
  Eigen::Quaterniond shape_to_world = Eigen::Quaterniond::Identity();  // of the shape-file frame
  Vec3 projection_direction = Vec3::UnitZ();  // the A_m viewing direction, shape-file frame
  double max_projected_area = 0.0;            // A_m [m^2 when the shape is in m]
  bool snapped_to_principal_axis = false;     // to an axis or a principal plane
};

// The smallest rotation of the shape-file frame that turns the A_m viewing direction onto
// `gravity` (non-zero). The direction found by the silhouette search carries raster noise of a
// few 1e-3 rad; when it lies within `snap_degrees` of a principal axis of inertia
// (`principal_axes` as columns, shape-file frame) that axis is used, else when it lies within
// `snap_degrees` of the plane normal to one, its projection onto that plane (bodies of
// revolution), so that symmetric shapes are released exactly broadside.
ReleaseOrientation max_projection_release(const Metaball& shape, const Vec3& gravity,
                                          const Mat3& principal_axes, double snap_degrees = 3.0);

}  // namespace rwmi
