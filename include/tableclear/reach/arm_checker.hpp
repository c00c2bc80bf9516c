#pragma once
/// \file arm_checker.hpp
/// The loop's action checker for an arm with a RobotModel (pipeline/action_check.hpp): IK of every
/// waypoint and, with MotionOptions::plan_paths, the whole motion with OMPL and FCL — one
/// ArmOracle per state the loop plans on.

#include <memory>

#include "tableclear/kinematics/robot_model.hpp"
#include "tableclear/pipeline/action_check.hpp"
#include "tableclear/reach/reachability.hpp"

namespace tableclear::reach {

class ArmChecker : public pipeline::ActionChecker {
 public:
  /// Keeps a reference to `robot`: it must outlive the checker. `options.waypoints` and
  /// `options.motion`'s push_may_shove and grasp_may_touch are not used: each request says them
  /// (the loop's waypoints and the rung's contacts).
  explicit ArmChecker(const kinematics::RobotModel& robot, ReachOptions options = {});

  std::unique_ptr<pipeline::ActionOracle> oracleFor(
      const pipeline::ActionCheckRequest& request) override;
  /// IK and the path planner stop when `stop` says so (IkOptions::stop, PathPlannerOptions::stop).
  void setStop(const Termination& stop) override;

  const ReachOptions& options() const { return options_; }

 private:
  const kinematics::RobotModel& robot_;
  ReachOptions options_;
};

}  // namespace tableclear::reach
