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
  // R = Rz(y) Ry(p) Rx(r): r20 = −sin p, r10 = sin y cos p, r00 = cos y cos p. atan2 keeps pitch
  // accurate near ±π/2 (objects lying on their side), where asin loses half the digits. Roll is
  // read from Rz(−yaw)·R = Ry(p)·Rx(r) rather than from r21, r22, which carry a factor cos p
  // that vanishes at gimbal lock.
  const double cos_pitch = std::hypot(r(0, 0), r(1, 0));
  const double pitch = std::atan2(-r(2, 0), cos_pitch);
  // At gimbal lock only yaw ∓ roll is defined: then R = Rz(yaw)·Ry(pitch) with roll = 0.
  const double yaw =
      cos_pitch < 1e-15 ? std::atan2(-r(0, 1), r(1, 1)) : std::atan2(r(1, 0), r(0, 0));
  const double sy = std::sin(yaw), cy = std::cos(yaw);
  const double roll = std::atan2(sy * r(0, 2) - cy * r(1, 2), cy * r(1, 1) - sy * r(0, 1));
  return {roll, pitch, yaw};
}

Pose poseFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Pose pose = Pose::Identity();
  pose.linear() = rotationFromRpy(rpy);
  pose.translation() = xyz;
  return pose;
}

}  // namespace tableclear
