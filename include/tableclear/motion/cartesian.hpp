#pragma once
/// \file cartesian.hpp
/// Contact segments (issue 16, item 3): the pushing pose → final pose of a push, approach →
/// grasp → lift of a grasp, must follow the Cartesian straight line, not whatever curve joint
/// interpolation between their end configurations would sweep. The TCP is moved along the line
/// in small steps (position linear, orientation by slerp), IK at each step seeded from the last
/// with no random restart (a restart may jump to another branch), and each step's joint change
/// is checked: a jump means the arm could not follow the line continuously.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/pose.hpp"
#include "tableclear/kinematics/ik.hpp"
#include "tableclear/kinematics/robot_model.hpp"

namespace tableclear::motion {

struct CartesianOptions {
  double step_m = 0.01;             ///< TCP travel per step, at most
  double step_rad = 0.05;           ///< TCP rotation per step, at most
  double max_joint_step_rad = 0.2;  ///< largest change of any joint between two steps
  /// When a step's IK from the last solution fails, it is tried once more from a seed this
  /// fraction of the way from the last solution to the middle of the joint ranges (0: no
  /// retry; in [0, 1)).
  double limit_escape = 0.1;
  kinematics::IkOptions ik;  ///< max_restarts is ignored (0: continuity)
  /// \throws InvalidArgument naming the first bad field.
  void validate() const;
};

struct CartesianResult {
  enum class Status { kSolved, kNoIk, kJointJump };
  Status status = Status::kNoIk;
  /// One configuration per step, q_start first and the one at `to` last (when kSolved; up to the
  /// last good step otherwise).
  std::vector<Eigen::VectorXd> joints;
  int failed_step = -1;  ///< 1-based step that failed, -1 when solved
  std::string message;   ///< e.g. "step 7 of 20 (0.07 m along): no IK (not_reachable)"
  bool ok() const { return status == Status::kSolved; }
};

/// Moves the TCP from where `q_start` puts it to `to` (scene frame) along the straight line.
/// \pre robot.withinLimits(q_start)
/// \throws InvalidArgument for invalid options or a q_start of the wrong size.
CartesianResult cartesianSegment(const kinematics::RobotModel& robot,
                                 kinematics::IkWorkspace& workspace, const Eigen::VectorXd& q_start,
                                 const Pose& to, const CartesianOptions& options = {});

}  // namespace tableclear::motion
