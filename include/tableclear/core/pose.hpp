#pragma once
/// \file pose.hpp
/// Rigid poses. Convention as URDF/SDF: rpy are fixed-axis roll, pitch, yaw in rad and
/// R = Rz(yaw) · Ry(pitch) · Rx(roll).

#include <Eigen/Geometry>

namespace tableclear {

using Pose = Eigen::Isometry3d;

/// \param[in] rpy roll, pitch, yaw (rad)
Eigen::Matrix3d rotationFromRpy(const Eigen::Vector3d& rpy);
/// Inverse of rotationFromRpy; pitch in [-π/2, π/2]. At gimbal lock roll is set to 0.
Eigen::Vector3d rpyFromRotation(const Eigen::Matrix3d& rotation);
/// \param[in] xyz translation (m) \param[in] rpy rotation as above (rad)
Pose poseFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);

}  // namespace tableclear
