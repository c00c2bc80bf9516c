#pragma once
/// \file reachability.hpp
/// Reachability of an action by the arm (thesis §3.5 and chapter 5): every waypoint of the
/// action must have an inverse-kinematics solution within the joint limits, each seeded from the
/// previous one, starting from the arm's current configuration. A two-finger grasp is symmetric,
/// so the whole action may also be done with the gripper turned by π about its approach axis;
/// both are tried. ArmOracle answers the planner's backtracking with it.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/geometry/waypoints.hpp"
#include "tableclear/kinematics/ik.hpp"
#include "tableclear/kinematics/robot_model.hpp"
#include "tableclear/symbolic/backtracking.hpp"

namespace tableclear::reach {

struct ReachOptions {
  kinematics::IkOptions ik;
  geometry::WaypointOptions waypoints;
  bool allow_flip = true;  ///< also try the gripper turned by π about its approach axis
};

struct ActionReach {
  bool reachable = false;
  bool flipped = false;                 ///< solved with the gripper turned by π
  std::vector<Eigen::VectorXd> joints;  ///< one configuration per waypoint, when reachable
  int failed_waypoint = -1;             ///< first waypoint without a solution (unflipped try)
  std::string why;                      ///< e.g. "waypoint 3 (final): not reachable"
  int ik_calls = 0;
  double time_ms = 0.0;
};

/// Solves the waypoints in order. \param[in] start configuration the arm starts from
ActionReach reachWaypoints(const kinematics::RobotModel& robot, kinematics::IkWorkspace& workspace,
                           const std::vector<geometry::Waypoint>& waypoints,
                           const Eigen::VectorXd& start, const ReachOptions& options = {});

/// The planner's ReachabilityOracle on a real arm: the waypoints of an action come from the
/// state generation result (poses of every object's grasp and pushes); the arm starts from its
/// home configuration.
class ArmOracle : public symbolic::ReachabilityOracle {
 public:
  /// Keeps references to `robot`, `result` and `table`: they must outlive the oracle.
  ArmOracle(const kinematics::RobotModel& robot, const geometry::StateResult& result,
            const TablePlane& table, ReachOptions options = {});

  bool reachable(const symbolic::State& state, const symbolic::Action& action,
                 std::string* why) override;

  /// The answer to the last query (joint waypoints when reachable).
  const ActionReach& last() const { return last_; }
  int queries() const { return queries_; }
  double ikTimeMs() const { return ik_ms_; }

 private:
  const kinematics::RobotModel& robot_;
  const geometry::StateResult& result_;
  const TablePlane& table_;
  ReachOptions options_;
  kinematics::IkWorkspace workspace_;
  ActionReach last_;
  int queries_ = 0;
  double ik_ms_ = 0.0;
};

}  // namespace tableclear::reach
