// The singulation push of an ambiguous segment (issue 17; state_generator.hpp): which segments
// are ambiguous, the push that would split one, and the edits that mark it infeasible or drop
// the ambiguity.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "state_workspace.hpp"
#include "tableclear/core/error.hpp"

namespace tableclear::geometry {

bool widerThanTheGripper(const ObjectModel& model, const StateOptions& o) {
  const double wide = o.gripper.opening_m + o.ambiguous_width_margin_m;
  return model.box.size.x() > wide && model.box.size.y() > wide;
}

namespace detail {
namespace {

bool isAmbiguous(const ObjectModel& model, const GraspInfo& grasp, const StateOptions& o) {
  return o.singulation && !grasp.fits && widerThanTheGripper(model, o);
}

/// Distance along axis1 from the segment's box centre to the inner boundary of an end part.
double endBoundary(const ObjectModel& model, const StateOptions& o) {
  return (0.5 - o.singulation_end_fraction) * model.box.size.x();
}

/// The end part of a segment: its top points beyond endBoundary towards end `end` of axis1,
/// modelled as perception models an object.
std::optional<ObjectModel> endPart(const ObjectModel& model, const TablePlane& table, int end,
                                   const StateOptions& o) {
  const Eigen::Vector3d center = model.box.pose.translation();
  const double boundary = endBoundary(model, o);
  std::vector<Eigen::Vector3d> points;
  for (const auto& p : model.top_points) {
    if (end * (p - center).dot(model.axis1) >= boundary) points.push_back(p);
  }
  return buildObjectModel(model.name + (end > 0 ? ":end+" : ":end-"), std::move(points), table);
}

/// One candidate singulation: segment a, its end part, the push direction.
struct SingulationCandidate {
  const Workspace& ws;
  int a;
  const ObjectModel& model;
  const ObjectModel& part;
  int end;
  Eigen::Vector3d dir;
  Shape part_shape;
  MoveLimits limits;

  SingulationCandidate(const Workspace& w, int object, const ObjectModel& end_part, int which,
                       const Eigen::Vector3d& direction)
      : ws(w),
        a(object),
        model(w.models[static_cast<size_t>(object)]),
        part(end_part),
        end(which),
        dir(direction),
        part_shape(convexShape(end_part.hull)),
        limits(w.options, w.table, end_part) {}

  /// The closed gripper, fingers in line with dir, beside the end part; the final pose after
  /// the part's travel.
  PushInfo place() const {
    const StateOptions& o = ws.options;
    const GripperParams& gp = o.gripper;
    const TablePlane& table = ws.table;
    PushInfo push;
    push.direction = dir;
    push.length_m = model.box.size.y() + o.singulation_margin_m;
    const Eigen::Vector3d c = table.project(model.box.pose.translation());
    double behind = 0.0;  // extent of the part behind the segment's centre along −dir
    for (const auto& v : part.hull.vertices) behind = std::max(behind, (c - v).dot(dir));
    const double top = std::max(0.0, ws.top[static_cast<size_t>(a)]);
    const double closing = std::max(top + o.push_table_clearance_m - 0.5 * gp.finger_height_m,
                                    0.5 * gp.finger_height_m + o.push_table_clearance_m);
    const double along = end * (endBoundary(model, o) + 0.5 * gp.depth_m);
    const double front = 0.5 * gp.closing_m + gp.finger_width_m;  // front finger's face
    const Eigen::Vector3d z = -table.normal;
    push.pushing_pose = Pose::Identity();
    push.pushing_pose.linear() << dir.cross(z), dir, z;
    push.pushing_pose.translation() = c + along * model.axis1 -
                                      (behind + o.pushing_offset_m + front) * dir +
                                      closing * table.normal;
    push.final_pose = push.pushing_pose;
    push.final_pose.translation() += (push.length_m + o.pushing_offset_m) * dir;
    return push;
  }

  bool partHits(const Eigen::Vector3d& offset, int b, double margin) const {
    Eigen::AlignedBox3d moved = part.hull.bounds();
    moved.translate(offset);
    if (!boundsWithin(moved, ws.bounds[static_cast<size_t>(b)], margin)) return false;
    Pose shift = Pose::Identity();
    shift.translation() = offset;
    if (margin <= 0.0) {
      return collide(part_shape, shift, ws.hulls[static_cast<size_t>(b)], Pose::Identity());
    }
    return distance(part_shape, shift, ws.hulls[static_cast<size_t>(b)], Pose::Identity()) < margin;
  }

  /// kBlocked when the part (on its way, and at its final place by grasp_clearance_m) or the
  /// gripper (at the pushing pose and on its way) hits another object; the part's limits.
  PushStatus check(const PushInfo& push) const {
    const StateOptions& o = ws.options;
    const double step = o.push_step_m;
    const int steps = static_cast<int>(std::ceil(push.length_m / step - 1e-9));
    for (int k = 1; k <= steps; ++k) {
      const Eigen::Vector3d offset = std::min(k * step, push.length_m) * dir;
      const PushStatus limit = limits.step(offset);
      if (limit != PushStatus::kFeasible) return limit;
      for (int b = 0; b < ws.size(); ++b) {
        if (b != a && partHits(offset, b, 0.0)) return PushStatus::kBlocked;
      }
    }
    for (int b = 0; b < ws.size(); ++b) {
      if (b != a && partHits(push.length_m * dir, b, o.grasp_clearance_m))
        return PushStatus::kBlocked;
    }
    const double travel = push.length_m + o.pushing_offset_m;
    for (double t = 0.0; t < travel + 0.5 * step; t += step) {
      Pose at = push.pushing_pose;
      at.translation() += std::min(t, travel) * dir;
      const PlacedGripper gripper(ws.closed_gripper, at);
      for (int b = 0; b < ws.size(); ++b) {
        if (b != a && ws.gripperCollides(gripper, b)) return PushStatus::kBlocked;
      }
    }
    return PushStatus::kFeasible;
  }

  SingulationInfo evaluate() const {
    SingulationInfo out;
    out.end = end;
    out.part_centroid = part.centroid;
    out.push = place();
    out.push.status = check(out.push);
    if (!out.push.feasible()) {
      out.push.cost = 1;
      return out;
    }
    const PlacedGripper gripper(ws.closed_gripper, out.push.pushing_pose);
    double c = ws.options.push_cost_safe_distance_m;
    for (int b = 0; b < ws.size() && c > 0.0; ++b) {
      if (b != a) c = std::min(c, ws.gripperClearance(gripper, b, c));
    }
    out.push.clearance_m = c;
    out.push.cost = pushCost(c, ws.options);
    return out;
  }
};

/// The singulation of ambiguous segment a: of the four candidates, the feasible one with the
/// largest clearance (the first on a tie); with none feasible, the first candidate (its status
/// says why).
SingulationInfo evaluateSingulation(const Workspace& ws, int a) {
  const ObjectModel& model = ws.models[static_cast<size_t>(a)];
  std::optional<SingulationInfo> best, first;
  for (int end : {1, -1}) {
    const std::optional<ObjectModel> part = endPart(model, ws.table, end, ws.options);
    if (!part) continue;
    for (const Eigen::Vector3d& dir :
         {Eigen::Vector3d(model.axis2), Eigen::Vector3d(-model.axis2)}) {
      const SingulationInfo candidate = SingulationCandidate(ws, a, *part, end, dir).evaluate();
      if (!first) first = candidate;
      if (candidate.feasible() && (!best || candidate.push.clearance_m > best->push.clearance_m)) {
        best = candidate;
      }
    }
  }
  if (best) return *best;
  if (first) return *first;
  SingulationInfo none;  // no end part could be modelled
  none.push.status = PushStatus::kGripperDoesNotFit;
  return none;
}

}  // namespace

/// Ambiguous segments: their singulation, and the symbolic view (state.hpp).
void singulationFacts(const Workspace& ws, StateResult* result) {
  for (int a = 0; a < ws.size(); ++a) {
    const auto i = static_cast<size_t>(a);
    if (!isAmbiguous(ws.models[i], ws.grasps[i], ws.options)) continue;
    ObjectState& object = result->objects[i];
    object.ambiguous = true;
    object.singulation = evaluateSingulation(ws, a);
    symbolic::ObjectInfo& info = result->state.objects[i];
    info.ambiguous = true;
    info.grasp_feasible = true;  // its parts, once singulated
    info.singulate_feasible = object.singulation.feasible();
    info.singulate_cost = info.singulate_feasible ? object.singulation.push.cost : 1;
  }
}

}  // namespace detail

namespace {

ObjectState& ambiguousObject(StateResult& result, std::size_t object, const char* caller) {
  if (object >= result.objects.size() || object >= result.state.objects.size()) {
    throw InvalidArgument(std::string(caller) + ": object " + std::to_string(object) +
                          " out of range");
  }
  if (!result.objects[object].ambiguous || !result.state.objects[object].ambiguous) {
    throw InvalidArgument(std::string(caller) + ": object " + std::to_string(object) +
                          " is not ambiguous");
  }
  return result.objects[object];
}

}  // namespace

void markSingulationInfeasible(StateResult& result, std::size_t object, PushStatus status) {
  ObjectState& o = ambiguousObject(result, object, "markSingulationInfeasible");
  if (status == PushStatus::kFeasible)
    throw InvalidArgument("markSingulationInfeasible: status must not be feasible");
  o.singulation.push.status = status;
  symbolic::ObjectInfo& info = result.state.objects[object];
  info.singulate_feasible = false;
  info.singulate_cost = 1;
}

void dropAmbiguity(StateResult& result, std::size_t object) {
  ObjectState& o = ambiguousObject(result, object, "dropAmbiguity");
  o.ambiguous = false;
  o.singulation.push.status = PushStatus::kTooManySingulations;
  symbolic::ObjectInfo& info = result.state.objects[object];
  info.ambiguous = false;
  info.singulate_feasible = false;
  info.singulate_cost = 1;
  info.grasp_feasible = o.grasp.fits;
  const auto id = static_cast<symbolic::ObjectId>(object);
  for (auto* facts : {&result.state.singulated, &result.state.ik_unfeasible_singulate}) {
    facts->erase(std::remove(facts->begin(), facts->end(), id), facts->end());
  }
}

}  // namespace tableclear::geometry
