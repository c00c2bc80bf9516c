#pragma once
/// \file waypoints.hpp
/// Gripper poses an action passes through (docs/design.md "Waypoints", thesis chapter 5), in the
/// scene frame, gripper frame as in gripper.hpp (+z approach, +y closing).

#include <algorithm>
#include <string>
#include <vector>

#include "tableclear/core/object_model.hpp"
#include "tableclear/core/pose.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/symbolic/planner.hpp"

namespace tableclear::geometry {

struct WaypointOptions {
  double approach_height_m = 0.10;  ///< approach pose above the grasp, along −approach
  double lift_height_m = 0.30;      ///< pre-push and post-push heights; the highest lift
  /// The grasp's lift (its post-grasp pose, where the carry to the bin starts) is the lowest
  /// that takes the grasped object's lowest point lift_clearance_m above its neighbours
  /// (GraspInfo::rise_to_clear_m), at least min_lift_m and at most lift_height_m. The carry
  /// from there is planned with the object attached (reach/arm_motion.hpp). Issue 32: the
  /// fixed 0.30 m lift put the wrist of an arm holding a 30 cm object into a camera mount
  /// 0.7 m above the table. min_lift_m = approach_height_m: the arm comes down to the grasp
  /// from where it lifts the object to, and a 30 cm object 0.6 m from the WAM's base lifted
  /// 0.15 m still had its wrist in that mount.
  double min_lift_m = 0.10;
  double lift_clearance_m = 0.05;
  /// The grasp's lift above its grasp pose, for `grasp`.
  double graspLift(const GraspInfo& grasp) const {
    return std::min(lift_height_m, std::max(min_lift_m, grasp.rise_to_clear_m + lift_clearance_m));
  }
};

struct Waypoint {
  std::string name;  ///< "approach", "grasp", "post-grasp", "pre-push", "pushing", …
  Pose pose;
};

/// Grasp: approach (above), grasp, post-grasp (lifted). The gripper closes at "grasp".
std::vector<Waypoint> graspWaypoints(const GraspInfo& grasp, const TablePlane& table,
                                     const WaypointOptions& options = {});

/// Push: pre-push (above the pushing pose), pushing, midway, final, post-push (above the final).
std::vector<Waypoint> pushWaypoints(const PushInfo& push, const TablePlane& table,
                                    const WaypointOptions& options = {});

/// The grasp of the object after `push`: its grasp translated by the push length.
GraspInfo graspAfterPush(const GraspInfo& grasp, const PushInfo& push);

/// Waypoints of a planner action on the objects of `result` (for a push: the push, then the
/// grasp at the pushed pose, as the thesis checks both before pushing; for a singulation: its
/// push's five waypoints only, since its parts are grasped after the next observation).
/// \throws InvalidArgument for an object index out of range, or a singulation of an
///   object that is not ambiguous.
std::vector<Waypoint> actionWaypoints(const StateResult& result, const symbolic::Action& action,
                                      const TablePlane& table, const WaypointOptions& options = {});

}  // namespace tableclear::geometry
