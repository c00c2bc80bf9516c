#include "tableclear/core/pose.hpp"

#include <algorithm>
#include <cmath>

namespace tableclear {

Eigen::Matrix3d rotationFromRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d rpyFromRotation(const Eigen::Matrix3d& r) {
  // R = Rz(y) Ry(p) Rx(r): r20 = −sin p, r21 = cos p sin r, r22 = cos p cos r,
  // r10 = sin y cos p, r00 = cos y cos p. atan2 keeps pitch accurate near ±π/2, where asin
  // would lose half the digits (objects lying on their side have pitch ≈ ±π/2).
  const double cos_pitch = std::hypot(r(0, 0), r(1, 0));
  const double pitch = std::atan2(-r(2, 0), cos_pitch);
  if (cos_pitch < 1e-10) {
    // Gimbal lock: only yaw ∓ roll is defined; take roll = 0, so R = Rz(yaw)·Ry(pitch) and
    // r01 = −sin yaw, r11 = cos yaw.
    return {0.0, pitch, std::atan2(-r(0, 1), r(1, 1))};
  }
  return {std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0))};
}

Pose poseFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Pose pose = Pose::Identity();
  pose.linear() = rotationFromRpy(rpy);
  pose.translation() = xyz;
  return pose;
}

}  // namespace tableclear
