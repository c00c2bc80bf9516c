#pragma once
/// \file arm_checker.hpp
/// Internal to src/motion: the FCL side of CollisionWorld and a reusable arm checker.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <fcl/geometry/collision_geometry.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tableclear/kinematics/robot_model.hpp"
#include "tableclear/motion/motion.hpp"

namespace tableclear::motion {

struct CollisionWorld::Impl {
  struct Obstacle {
    std::string name;
    std::shared_ptr<const fcl::CollisionGeometryd> geometry;
    Pose pose = Pose::Identity();
    Eigen::AlignedBox3d bounds;  ///< scene frame
  };
  std::vector<Obstacle> obstacles;
  std::vector<std::pair<std::string, std::string>> allowed;  ///< (link, obstacle) may touch
  /// Objects carried by the gripper: `pose` is their pose in the TCP frame (identity: the
  /// vertices were given in it), `bounds` unused.
  std::vector<Obstacle> attached;
};

/// The arm's FCL shapes, built once per robot, and scratch poses: checks configurations of one
/// robot against one world. Not thread-safe (one per thread).
class ArmChecker {
 public:
  /// \param[in] padding_m every arm shape grows by this much (sphere/cylinder radius, box and
  ///   cylinder half-lengths)
  ArmChecker(const kinematics::RobotModel& robot, const CollisionWorld& world,
             double padding_m = 0.0);
  /// True when the arm at q hits an obstacle; `what` names the pair.
  bool collides(const Eigen::VectorXd& q, std::string* what = nullptr);
  /// Straight segment qa → qb, both ends included, steps ≤ resolution (Euclidean).
  bool segmentCollides(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb, double resolution,
                       std::string* what = nullptr);

 private:
  struct ArmShape {
    std::shared_ptr<const fcl::CollisionGeometryd> geometry;
    double radius;  ///< bounding sphere about the shape's origin
    const std::string* link;
  };
  const kinematics::RobotModel& robot_;
  const CollisionWorld::Impl& world_;
  bool attachedCollides(std::string* what);

  std::vector<ArmShape> shapes_;
  std::vector<Pose> poses_;
  std::vector<Pose> frames_;  ///< joint frames (RobotModel::jointFrames)
  std::vector<char> holds_;   ///< per shape: a tool link (never checked against attached)
  /// allowed_[i * obstacles + k]: shape i may touch obstacle k (CollisionWorld::allowContact).
  std::vector<char> allowed_;
};

}  // namespace tableclear::motion
