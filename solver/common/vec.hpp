#pragma once
// Small fixed-size vector types shared by every module.
#include <Eigen/Core>
#include <array>

namespace rwmi {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Index3 = std::array<int, 3>;
}  // namespace rwmi
