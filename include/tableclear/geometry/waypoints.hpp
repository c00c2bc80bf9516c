#pragma once
/// \file waypoints.hpp
/// Gripper poses an action passes through (docs/design.md "Waypoints", thesis chapter 5), in the
/// scene frame, gripper frame as in gripper.hpp (+z approach, +y closing).

#include <string>
#include <vector>

#include "tableclear/core/object_model.hpp"
#include "tableclear/core/pose.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/symbolic/planner.hpp"

namespace tableclear::geometry {

struct WaypointOptions {
  double approach_height_m = 0.10;  ///< approach pose above the grasp, along −approach
  double lift_height_m = 0.30;      ///< post-grasp, pre-push and post-push heights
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
