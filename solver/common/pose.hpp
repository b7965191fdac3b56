#pragma once
// Rigid-body pose: position of the body-frame origin in the world and a unit quaternion that
// rotates body-frame vectors into the world frame:  x_world = position + orientation * x_body.
#include <Eigen/Geometry>

#include "solver/common/vec.hpp"

namespace rwmi {

struct Pose {
  Vec3 position = Vec3::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // kept unit-norm

  // Points (rotate and translate).
  Vec3 to_world(const Vec3& body_point) const { return position + orientation * body_point; }
  Vec3 to_body(const Vec3& world_point) const {
    return orientation.conjugate() * (world_point - position);
  }
  // Free vectors such as gradients, normals, forces (rotate only).
  Vec3 direction_to_world(const Vec3& body_vector) const { return orientation * body_vector; }
  Vec3 direction_to_body(const Vec3& world_vector) const {
    return orientation.conjugate() * world_vector;
  }
  // Rotation matrix R with x_world = position + R x_body.
  Mat3 rotation() const { return orientation.toRotationMatrix(); }
  // Tensor T_body (e.g. inertia) expressed in the world frame: R T Rᵀ.
  Mat3 tensor_to_world(const Mat3& body_tensor) const {
    const Mat3 r = rotation();
    return r * body_tensor * r.transpose();
  }
  // The pose of the composition: first `inner` (body -> intermediate), then *this.
  Pose compose(const Pose& inner) const {
    Pose out;
    out.position = to_world(inner.position);
    out.orientation = (orientation * inner.orientation).normalized();
    return out;
  }
  Pose inverse() const {
    Pose out;
    out.orientation = orientation.conjugate();
    out.position = -(out.orientation * position);
    return out;
  }
};

}  // namespace rwmi
