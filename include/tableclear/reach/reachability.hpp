#pragma once
/// \file reachability.hpp
/// Reachability of an action by the arm (thesis §3.5 and chapter 5): every waypoint of the
/// action must have an inverse-kinematics solution within the joint limits, each seeded from the
/// previous one, starting from the arm's current configuration. A two-finger grasp is symmetric,
/// so the whole action may also be done with the gripper turned by π about its approach axis;
/// both are tried. ArmOracle answers the planner's backtracking with it. With
/// MotionOptions::plan_paths (arm_motion.hpp) the check is the whole motion: collision-free
/// free paths and contact segments along the straight line.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/object_model.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/geometry/waypoints.hpp"
#include "tableclear/kinematics/ik.hpp"
#include "tableclear/kinematics/robot_model.hpp"
#include "tableclear/pipeline/action_check.hpp"
#include "tableclear/reach/arm_motion.hpp"
#include "tableclear/symbolic/backtracking.hpp"

namespace tableclear::reach {

struct ReachOptions {
  kinematics::IkOptions ik;
  geometry::WaypointOptions waypoints;
  bool allow_flip = true;  ///< also try the gripper turned by π about its approach axis
  MotionOptions motion;    ///< plan_paths: check the whole motion, not IK only
};

// The answer for one action: pipeline/action_check.hpp (the loop's contract, which ArmOracle
// implements).
using pipeline::ActionReach;

/// An action's waypoints reached by the whole motion (arm_motion.hpp): for a grasp (3
/// waypoints: approach, grasp, post-grasp) home → post-grasp, open, → approach → grasp, close,
/// → post-grasp, → drop, open, → 10 cm up, → home; for a push (5: pre-push, pushing, midway, final,
/// post-push) close, home → pre-push, → … → post-push, → home; `checked` (the grasp after a
/// push) by IK only, seeded from the end of the push. `objects` holds every obstacle but the
/// fixed ones (the perceived objects); `target` names the object acted on in it, and
/// `target_hull` (scene frame) is what a grasp carries from the lift to the bin, attached to
/// the gripper (empty: nothing is attached).
/// \pre options.motion.plan_paths
ActionReach reachWithMotion(const kinematics::RobotModel& robot, kinematics::IkWorkspace& workspace,
                            bool grasp, const std::vector<geometry::Waypoint>& waypoints,
                            const std::vector<geometry::Waypoint>& checked,
                            const motion::CollisionWorld& objects, const std::string& target,
                            const std::vector<Eigen::Vector3d>& target_hull,
                            const Eigen::VectorXd& start, const ReachOptions& options);

/// The same gripper pose turned by π about its approach (z) axis: a two-finger grasp is
/// symmetric, so an action may be done either way (ReachOptions::allow_flip).
Pose flippedAboutApproach(const Pose& p);

/// Solves the waypoints in order. \param[in] start configuration the arm starts from
ActionReach reachWaypoints(const kinematics::RobotModel& robot, kinematics::IkWorkspace& workspace,
                           const std::vector<geometry::Waypoint>& waypoints,
                           const Eigen::VectorXd& start, const ReachOptions& options = {});

/// The planner's ReachabilityOracle on a real arm: the waypoints of an action come from the
/// state generation result (poses of every object's grasp and pushes); the arm starts from its
/// home configuration.
class ArmOracle : public pipeline::ActionOracle {
 public:
  /// Keeps references to `robot`, `result` and `table`: they must outlive the oracle.
  /// \param[in] objects the perceived objects, as the state's (their hulls are the obstacles
  ///   when options.motion.plan_paths; unused otherwise)
  /// \param[in] start where the arm is (empty: its home)
  ArmOracle(const kinematics::RobotModel& robot, const geometry::StateResult& result,
            const TablePlane& table, ReachOptions options = {},
            const std::vector<ObjectModel>& objects = {}, Eigen::VectorXd start = {});

  bool reachable(const symbolic::State& state, const symbolic::Action& action,
                 std::string* why) override;

  /// The answer to the last query (joint waypoints when reachable).
  const ActionReach& last() const override { return last_; }
  int queries() const { return queries_; }
  /// Free-segment path planning over all queries (MotionOptions::plan_paths).
  int pathsPlanned() const override { return paths_planned_; }
  int pathFailures() const override { return path_failures_; }
  std::vector<double> pathMs() const override { return path_ms_; }
  double ikTimeMs() const override { return ik_ms_; }

 private:
  const kinematics::RobotModel& robot_;
  const geometry::StateResult& result_;
  const TablePlane& table_;
  ReachOptions options_;
  kinematics::IkWorkspace workspace_;
  Eigen::VectorXd start_;
  motion::CollisionWorld objects_;                   ///< the perceived hulls (plan_paths only)
  std::vector<std::string> names_;                   ///< obstacle name of each state object
  std::vector<std::vector<Eigen::Vector3d>> hulls_;  ///< hull vertices of each state object
  ActionReach last_;
  int queries_ = 0;
  double ik_ms_ = 0.0;
  int paths_planned_ = 0;
  int path_failures_ = 0;
  std::vector<double> path_ms_;
};

}  // namespace tableclear::reach
