#pragma once
// Basic value types shared by the whole engine.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cubepack {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;  ///< unit quaternion, body (principal) frame -> world

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace cubepack
