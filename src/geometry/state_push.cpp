// Pushes (state_generator.hpp, state_workspace.hpp): each push's direction, length, poses,
// clearance and cost, and the block_push facts of the objects in its way (thesis Algorithm 4).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "state_workspace.hpp"
#include "tableclear/core/error.hpp"

namespace tableclear::geometry {
namespace detail {
namespace {

/// One push of one object being evaluated (thesis Algorithm 4): the pushed object, its
/// direction, the set BO of the objects already known to block it, and where it is now.
struct PushContext {
  const Workspace& ws;
  const StateOptions& options;
  const TablePlane& table;
  int a;
  symbolic::DirectionId d;
  const ObjectModel& model;
  const GraspInfo& grasp;
  Eigen::Vector3d dir;
  std::vector<char> known;  // BO
  MoveLimits limits;
  bool inside_now = false;

  PushContext(const Workspace& w, int object, symbolic::DirectionId direction)
      : ws(w),
        options(w.options),
        table(w.table),
        a(object),
        d(direction),
        model(w.models[static_cast<size_t>(object)]),
        grasp(w.grasps[static_cast<size_t>(object)]),
        dir(pushDirection(model, direction)),
        known(static_cast<size_t>(w.size()), 0),
        limits(w.options, w.table, model) {
    known[static_cast<size_t>(a)] = 1;
    inside_now = limits.insideWorkspace(limits.reach_now);
  }

  /// A graspable at `offset`, ignoring the objects in BO.
  bool graspableAt(const Eigen::Vector3d& offset) const {
    Pose pose = grasp.pose;
    pose.translation() += offset;
    const PlacedGripper gripper(ws.open_gripper, pose);
    for (int b = 0; b < ws.size(); ++b) {
      if (known[static_cast<size_t>(b)]) continue;
      if (ws.gripperClearance(gripper, b, options.grasp_clearance_m) < options.grasp_clearance_m) {
        return false;
      }
    }
    return true;
  }

  /// The push ends where A is graspable and, when it lies outside the workspace now, back
  /// inside it: a grasp beside the arm's base or beyond its reach fails however free A is.
  bool pushDone(const Eigen::Vector3d& offset, const Reach& reach) const {
    return graspableAt(offset) && (inside_now || limits.insideWorkspace(reach));
  }

  /// Translates A in push_step_m steps until pushDone; every object its hull hits on the way
  /// joins BO (and blocks the push, with path_blocks_push). Returns how the push ends and the
  /// steps taken in `steps`.
  PushStatus slide(int* steps, std::vector<symbolic::BlockPush>* block_push) {
    const int max_steps =
        static_cast<int>(std::floor(options.push_max_length_m / options.push_step_m + 1e-9));
    bool done = pushDone(Eigen::Vector3d::Zero(), limits.reach_now);
    while (!done) {
      ++*steps;
      if (*steps > max_steps) return PushStatus::kTooLong;
      const Eigen::Vector3d offset = (*steps * options.push_step_m) * dir;
      if (limits.stepLeavesTable(offset)) return PushStatus::kLeavesTable;
      const Reach reach = limits.reachAt(offset);
      if (limits.leavesWorkspace(reach)) return PushStatus::kLeavesWorkspace;
      if (limits.stepLeavesView(offset)) return PushStatus::kLeavesView;
      for (int b = 0; b < ws.size(); ++b) {
        if (!known[static_cast<size_t>(b)] && ws.hullsCollide(a, offset, b)) {
          known[static_cast<size_t>(b)] = 1;
          if (options.path_blocks_push) block_push->push_back({b, a, d});
        }
      }
      done = pushDone(offset, reach);
    }
    return PushStatus::kFeasible;
  }

  /// Pushing pose: closed gripper behind A, closing direction across the push; the final pose
  /// after push.length_m.
  void placeGripper(PushInfo* push) const {
    const GripperParams& gp = options.gripper;
    double behind = 0.0;  // extent of A's hull behind its centroid along −dir
    for (const auto& v : model.hull.vertices)
      behind = std::max(behind, (model.centroid - v).dot(dir));
    const Eigen::Vector3d z = -table.normal;
    const Eigen::Vector3d y = table.normal.cross(dir);
    const double top_height = table.signedDistance(model.top_centroid);
    const double lowest = 0.5 * gp.finger_height_m + options.push_table_clearance_m;
    double closing_height = std::max(top_height - options.grasp_depth_m, lowest);
    push->pushing_pose = Pose::Identity();
    push->pushing_pose.linear() << y.cross(z), y, z;
    // Where the fingers' front face meets A's back at the table: pushing_offset_m behind it.
    const Eigen::Vector3d face =
        table.project(model.centroid) - (behind + options.pushing_offset_m) * dir;
    if (options.low_pushes) {
      // Issue 32: no higher than half A's height, so that a tall object slides instead of
      // toppling or slipping under the fingers — while the palm's top stays above A's top
      // (the wrist above the palm is wider than the fingers and would hit A).
      closing_height = std::max(lowest, std::min(closing_height, 0.5 * top_height));
      const double palm_top = closing_height - 0.5 * gp.finger_height_m + gp.height_m;
      if (palm_top < top_height + options.push_palm_clearance_m) {
        placeTilted(face, push);
        return placeFinal(push);
      }
    }
    push->pushing_pose.translation() =
        face - 0.5 * gp.depth_m * dir + closing_height * table.normal;
    placeFinal(push);
  }

  /// A tall object's pushing pose: the gripper leans back by push_tilt_deg about its closing
  /// axis, its fingers' lower front edge against A's back just above the table and the wrist
  /// behind, clear of A's top.
  void placeTilted(const Eigen::Vector3d& face, PushInfo* push) const {
    const GripperParams& gp = options.gripper;
    const double t = options.push_tilt_deg * M_PI / 180.0;
    const Eigen::Matrix3d upright = push->pushing_pose.linear();
    const Eigen::Vector3d x0 = upright.col(0);                      // −dir
    const Eigen::Vector3d z0 = upright.col(2);                      // down
    const Eigen::Vector3d x = std::cos(t) * x0 + std::sin(t) * z0;  // back and down
    const Eigen::Vector3d z = std::cos(t) * z0 - std::sin(t) * x0;  // down and forward
    push->pushing_pose.linear() << x, upright.col(1), z;
    // The fingers' back lower edge is their lowest point, depth·sin(tilt) below the front one.
    const Eigen::Vector3d front_edge =
        face + (options.push_table_clearance_m + gp.depth_m * std::sin(t)) * table.normal;
    push->pushing_pose.translation() =
        front_edge + 0.5 * gp.depth_m * x - 0.5 * gp.finger_height_m * z;
  }

  /// The gripper starts pushing_offset_m short of A, so it travels that much further than A.
  void placeFinal(PushInfo* push) const {
    push->final_pose = push->pushing_pose;
    push->final_pose.translation() += (push->length_m + options.pushing_offset_m) * dir;
  }

  /// The objects the closed gripper hits at the pushing pose (and, with
  /// gripper_path_blocks_push, swept in push_step_m steps to the final pose) join BO and block
  /// the push.
  void gripperBlockers(const PushInfo& push, const PlacedGripper& gripper,
                       std::vector<symbolic::BlockPush>* block_push) {
    for (int b = 0; b < ws.size(); ++b) {
      if (!known[static_cast<size_t>(b)] && ws.gripperCollides(gripper, b)) {
        known[static_cast<size_t>(b)] = 1;
        block_push->push_back({b, a, d});
      }
    }
    if (!options.gripper_path_blocks_push) return;
    const double travel = push.length_m + options.pushing_offset_m;
    for (double s = options.push_step_m; s < travel + 0.5 * options.push_step_m;
         s += options.push_step_m) {
      Pose at = push.pushing_pose;
      at.translation() += std::min(s, travel) * dir;
      const PlacedGripper moved(ws.closed_gripper, at);
      for (int b = 0; b < ws.size(); ++b) {
        if (b != a && !known[static_cast<size_t>(b)] && ws.gripperCollides(moved, b)) {
          known[static_cast<size_t>(b)] = 1;
          block_push->push_back({b, a, d});
        }
      }
    }
  }

  /// d_min of the cost rule: the closed gripper at the pushing pose to the objects not in BO,
  /// capped at push_cost_safe_distance_m.
  double clearance(const PlacedGripper& gripper) const {
    double c = options.push_cost_safe_distance_m;
    for (int b = 0; b < ws.size() && c > 0.0; ++b) {
      if (known[static_cast<size_t>(b)]) continue;
      c = std::min(c, ws.gripperClearance(gripper, b, c));
    }
    return c;
  }
};

}  // namespace

/// Push d of object a: direction, status, length, poses, clearance and cost; its blockers
/// (block_push(B, a, d)) are appended to `block_push`.
PushInfo evaluatePush(const Workspace& ws, int a, symbolic::DirectionId d,
                      std::vector<symbolic::BlockPush>* block_push) {
  PushContext context(ws, a, d);
  PushInfo push;
  push.direction = context.dir;
  int steps = 0;
  push.status =
      context.grasp.fits ? context.slide(&steps, block_push) : PushStatus::kGripperDoesNotFit;
  if (push.status == PushStatus::kFeasible && steps == 0) push.status = PushStatus::kNoDisplacement;
  push.length_m = push.feasible() ? steps * ws.options.push_step_m : 0.0;
  context.placeGripper(&push);
  if (push.feasible()) {
    const PlacedGripper gripper(ws.closed_gripper, push.pushing_pose);
    context.gripperBlockers(push, gripper, block_push);
    push.clearance_m = context.clearance(gripper);
    push.cost = pushCost(push.clearance_m, ws.options);
  }
  return push;
}

}  // namespace detail

const char* pushStatusName(PushStatus status) {
  switch (status) {
    case PushStatus::kFeasible:
      return "feasible";
    case PushStatus::kGripperDoesNotFit:
      return "gripper_does_not_fit";
    case PushStatus::kTooLong:
      return "too_long";
    case PushStatus::kLeavesTable:
      return "leaves_table";
    case PushStatus::kLeavesWorkspace:
      return "leaves_workspace";
    case PushStatus::kLeavesView:
      return "leaves_view";
    case PushStatus::kRepeatsACycle:
      return "repeats_a_cycle";
    case PushStatus::kNotAllowed:
      return "not_allowed";
    case PushStatus::kBlocked:
      return "blocked";
    case PushStatus::kTooManySingulations:
      return "too_many_singulations";
    case PushStatus::kNoDisplacement:
      return "no_displacement";
    case PushStatus::kMissedBefore:
      return "missed_before";
  }
  return "?";
}

Eigen::Vector3d pushDirection(const ObjectModel& model, symbolic::DirectionId d) {
  switch (d) {
    case 0:
      return model.axis1;
    case 1:
      return -model.axis1;
    case 2:
      return model.axis2;
    case 3:
      return -model.axis2;
    default:
      throw InvalidArgument("push direction index must be 0..3, got " + std::to_string(d));
  }
}

void markPushInfeasible(StateResult& result, std::size_t object, std::size_t dir,
                        PushStatus status) {
  if (object >= result.objects.size() || object >= result.state.objects.size() ||
      dir >= symbolic::kNumDirections) {
    throw InvalidArgument("markPushInfeasible: object " + std::to_string(object) + " dir " +
                          std::to_string(dir) + " out of range");
  }
  if (status == PushStatus::kFeasible)
    throw InvalidArgument("markPushInfeasible: status must not be feasible");
  PushInfo& push = result.objects[object].pushes[dir];
  push.status = status;
  push.length_m = 0.0;
  result.state.objects[object].push_feasible[dir] = false;
  // An infeasible push's blockers no longer matter.
  auto& facts = result.state.block_push;
  facts.erase(std::remove_if(facts.begin(), facts.end(),
                             [object, dir](const symbolic::BlockPush& f) {
                               return static_cast<std::size_t>(f.pushed) == object &&
                                      static_cast<std::size_t>(f.dir) == dir;
                             }),
              facts.end());
}

}  // namespace tableclear::geometry
