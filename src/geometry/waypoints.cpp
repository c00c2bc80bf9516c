#include "tableclear/geometry/waypoints.hpp"

#include "tableclear/core/error.hpp"

namespace tableclear::geometry {
namespace {

Pose raised(const Pose& p, const TablePlane& table, double height) {
  Pose out = p;
  out.translation() += height * table.normal;
  return out;
}

}  // namespace

std::vector<Waypoint> graspWaypoints(const GraspInfo& grasp, const TablePlane& table,
                                     const WaypointOptions& o) {
  return {{"approach", raised(grasp.pose, table, o.approach_height_m)},
          {"grasp", grasp.pose},
          {"post-grasp", raised(grasp.pose, table, o.graspLift(grasp))}};
}

std::vector<Waypoint> pushWaypoints(const PushInfo& push, const TablePlane& table,
                                    const WaypointOptions& o) {
  Pose midway = push.pushing_pose;
  midway.translation() = 0.5 * (push.pushing_pose.translation() + push.final_pose.translation());
  return {{"pre-push", raised(push.pushing_pose, table, o.lift_height_m)},
          {"pushing", push.pushing_pose},
          {"midway", midway},
          {"final", push.final_pose},
          {"post-push", raised(push.final_pose, table, o.lift_height_m)}};
}

GraspInfo graspAfterPush(const GraspInfo& grasp, const PushInfo& push) {
  GraspInfo moved = grasp;
  moved.pose.translation() += push.length_m * push.direction;
  return moved;
}

std::vector<Waypoint> actionWaypoints(const StateResult& result, const symbolic::Action& action,
                                      const TablePlane& table, const WaypointOptions& o) {
  if (action.object < 0 || action.object >= static_cast<int>(result.objects.size())) {
    throw InvalidArgument("actionWaypoints: object index " + std::to_string(action.object) +
                          " out of range");
  }
  const ObjectState& object = result.objects[static_cast<size_t>(action.object)];
  if (action.kind == symbolic::Action::Kind::kGrasp) return graspWaypoints(object.grasp, table, o);
  if (action.kind == symbolic::Action::Kind::kSingulate) {
    // Its part's grasp comes after the next observation, as a new object's.
    if (!object.ambiguous) {
      throw InvalidArgument("actionWaypoints: object " + std::to_string(action.object) +
                            " is not ambiguous: it has no singulation");
    }
    return pushWaypoints(object.singulation.push, table, o);
  }
  const PushInfo& push = object.pushes.at(static_cast<size_t>(action.dir));
  std::vector<Waypoint> out = pushWaypoints(push, table, o);
  for (Waypoint w : graspWaypoints(graspAfterPush(object.grasp, push), table, o)) {
    w.name = "pushed " + w.name;
    out.push_back(std::move(w));
  }
  return out;
}

}  // namespace tableclear::geometry
