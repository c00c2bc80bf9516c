#pragma once
/// \file action_check.hpp
/// Whether the arm can do an action, and how: the loop's contract with motion planning. The loop
/// core asks an ActionChecker (Backends, backends.hpp) for an oracle per state it plans on; the
/// planner's backtracking asks that oracle about each action it proposes (a
/// symbolic::ReachabilityOracle), and the loop hands the last answer (ActionReach) to the
/// environment that executes it. The loop links no motion planner: the arm's checker with IK and
/// OMPL is reach::ArmChecker (reach/arm_checker.hpp); a user with another planner (MoveIt, a
/// vendor's) implements these two classes, as OMPL's users implement a StateValidityChecker.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/object_model.hpp"
#include "tableclear/core/termination.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/geometry/waypoints.hpp"
#include "tableclear/symbolic/backtracking.hpp"

namespace tableclear::pipeline {

/// One piece of an action's motion, in execution order.
struct MotionSegment {
  enum class Kind { kFree, kContact, kOpenFingers, kCloseFingers };
  Kind kind = Kind::kFree;
  std::string from;  ///< waypoint names: "home", "pre-push", …, "drop"
  std::string to;
  /// Joint configurations, first = where the segment starts: kFree the planner's waypoints
  /// (joined by straight collision-free segments), kContact one per Cartesian step; empty for
  /// the finger steps.
  std::vector<Eigen::VectorXd> path;
  std::string planner;  ///< "direct", "rrt_connect" (kFree), "cartesian" (kContact)
  double planning_ms = 0.0;
};
/// "free", "contact", "open_fingers", "close_fingers".
const char* segmentKindName(MotionSegment::Kind kind);

/// Why an action's motion failed.
enum class MotionFailure { kNone, kNoIk, kPathBlocked, kContactSegmentCollides };
/// "", "no_ik", "path_blocked", "contact_segment_collides".
const char* motionFailureName(MotionFailure failure);

/// The answer for one action: IK solutions for its waypoints and, when the checker plans the
/// motion, the motion itself.
struct ActionReach {
  bool reachable = false;
  bool flipped = false;                 ///< solved with the gripper turned by π
  std::vector<Eigen::VectorXd> joints;  ///< one configuration per waypoint, when reachable
  int failed_waypoint = -1;             ///< first waypoint without a solution (unflipped try)
  /// e.g. "no_ik: waypoint 3 (final): not reachable" — the reason (motionFailureName) first.
  std::string why;
  MotionFailure failure = MotionFailure::kNone;
  /// When the checker planned the motion (reach::MotionOptions::plan_paths) and it is reachable:
  /// the executed motion, in order (for a push, not the grasp after it, whose waypoints are checked
  /// by IK only).
  std::vector<MotionSegment> segments;
  int paths_planned = 0;       ///< free-segment planner calls (both tries, every IK goal)
  int path_failures = 0;       ///< of those, without a path
  int goals_in_collision = 0;  ///< IK goals rejected before planning: the arm collides there
  /// The contact segments let the gripper touch other objects (ActionCheckRequest::push_may_shove,
  /// grasp_may_touch): what an executor should not count as an unplanned contact.
  bool gripper_may_shove = false;
  std::vector<double> path_ms;  ///< time of each planner call
  int ik_calls = 0;
  double time_ms = 0.0;
};

/// The checker's oracle for one state: answers the planner's questions (ReachabilityOracle)
/// and keeps the whole answer to the last one, which the loop executes.
class ActionOracle : public symbolic::ReachabilityOracle {
 public:
  /// The answer to the last query (joint waypoints when reachable).
  virtual const ActionReach& last() const = 0;
  /// Over all queries: the time spent in IK and motion planning, and the free-segment planner's
  /// calls (0 and empty for a checker that plans no paths).
  virtual double ikTimeMs() const = 0;
  virtual int pathsPlanned() const { return 0; }
  virtual int pathFailures() const { return 0; }
  virtual std::vector<double> pathMs() const { return {}; }
};

/// What the loop asks a checker about: the actions of one state generated at one rung of the
/// relaxation ladder. The pointed-to objects outlive the oracle made for them.
struct ActionCheckRequest {
  const geometry::StateResult* state = nullptr;       ///< every object's grasp and pushes
  const TablePlane* table = nullptr;                  ///< the perceived table
  const std::vector<ObjectModel>* objects = nullptr;  ///< the perceived objects (obstacles)
  /// Where the arm is (Environment::armConfiguration); empty: at its home.
  Eigen::VectorXd start;
  /// The gripper poses of an action (geometry::actionWaypoints): those the loop hands the
  /// environment, so the checker must check these (LoopOptions::waypoints).
  geometry::WaypointOptions waypoints;
  /// The rung lets a push's gripper shove other objects along (its gripper_path_blocks_push is
  /// false), and a grasp's fingers brush neighbours (its clearance is below the ladder's first):
  /// contacts a motion checker should then accept.
  bool push_may_shove = false;
  bool grasp_may_touch = false;
};

/// Makes the oracles: one per state the loop plans on.
class ActionChecker {
 public:
  virtual ~ActionChecker() = default;
  virtual std::unique_ptr<ActionOracle> oracleFor(const ActionCheckRequest& request) = 0;
  /// The termination condition of the step in progress (core/termination.hpp), set by the loop
  /// before deciding and cleared after: a checker that can cut IK or planning short honours it
  /// (the query then answers "not reachable"). The default ignores it.
  virtual void setStop(const Termination& stop) { (void)stop; }
};

}  // namespace tableclear::pipeline
