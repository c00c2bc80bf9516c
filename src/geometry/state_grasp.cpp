// Grasps (state_generator.hpp, state_workspace.hpp): each object's grasp pose, raised above
// what it stands on, and the block_grasp facts of the objects in the open gripper's way.
#include <algorithm>
#include <utility>
#include <vector>

#include "state_workspace.hpp"

namespace tableclear::geometry {

namespace {

/// The top-down grasp closing across `across` (a unit axis on the table), `width_m` between the
/// fingers.
GraspInfo graspAcross(const ObjectModel& model, const TablePlane& table, const StateOptions& o,
                      const Eigen::Vector3d& across, double width_m) {
  GraspInfo g;
  const Eigen::Vector3d z = -table.normal;  // approach down the table normal
  g.pose = Pose::Identity();
  g.pose.linear() << across.cross(z), across, z;
  g.pose.translation() = model.top_centroid + o.grasp_depth_m * z;
  g.width_m = width_m;
  g.fits = width_m >= o.gripper.closing_m - o.width_tolerance_m && width_m <= o.gripper.opening_m;
  return g;
}

}  // namespace

GraspInfo graspFor(const ObjectModel& model, const TablePlane& table, const StateOptions& o) {
  // Fingers close across the principal axis (docs/design.md) ...
  GraspInfo g = graspAcross(model, table, o, model.axis2, model.box.size.y());
  // ... unless it is too narrow that way and fits the other: a block 2.1 cm across its principal
  // axis and 4.8 cm along it is grasped across its 4.8 cm side, not left on the table as "does
  // not fit" (issue 32; the gripper closes to 3 cm).
  if (!g.fits && o.turned_grasps) {
    GraspInfo turned = graspAcross(model, table, o, model.axis1, model.box.size.x());
    turned.turned = true;
    if (turned.fits) return turned;
  }
  return g;
}

namespace detail {

/// An object is grasped high enough that the fingertips stay support_clearance_m above what it
/// stands on: another object (a 2.25 cm grasp depth would otherwise pinch the support too) or
/// the table. An object under 4.5 cm tall would otherwise have the fingertips aimed below the
/// table top: the arm stops on the table and the fingers close at its surface, from where a
/// toppled 3–3.6 cm cylinder was squeezed out (45 % of the grasps of toppled cylinders failed
/// in the 20-scene bench; 20 toppled cylinders, each alone on the table, took 53 grasps of
/// which 41 failed, and with the raised grasp 19 grasps, none failed).
void raiseGraspsAboveSupports(const Supports& supports, Workspace* ws, StateResult* result) {
  const int n = ws->size();
  const TablePlane& table = ws->table;
  const StateOptions& options = ws->options;
  for (int a = 0; a < n; ++a) {
    double support_top = 0.0;  // the table
    for (int b = 0; b < n; ++b) {
      if (!supports[static_cast<size_t>(a)][static_cast<size_t>(b)]) continue;
      for (const auto& v : ws->models[static_cast<size_t>(b)].hull.vertices) {
        support_top = std::max(support_top, table.signedDistance(v));
      }
    }
    GraspInfo& grasp = ws->grasps[static_cast<size_t>(a)];
    const double top = table.signedDistance(ws->models[static_cast<size_t>(a)].top_centroid);
    const double lowest =
        support_top + options.support_clearance_m + 0.5 * options.gripper.finger_height_m;
    const double closing = std::min(std::max(top - options.grasp_depth_m, lowest), top);
    grasp.pose.translation() +=
        (table.signedDistance(grasp.pose.translation()) - closing) * -table.normal;
    result->objects[static_cast<size_t>(a)].grasp = grasp;
  }
}

namespace {

/// The objects that block the open gripper at `pose` grasping object a (block_grasp(B, a)):
/// closer than grasp_clearance_m, a's supports exempt (thesis Algorithm 3).
std::vector<int> graspBlockers(const Workspace& ws, const Supports& supports, int a,
                               const Pose& pose) {
  const PlacedGripper gripper(ws.open_gripper, pose);
  std::vector<int> blockers;
  for (int b = 0; b < ws.size(); ++b) {
    if (b == a || supports[static_cast<size_t>(a)][static_cast<size_t>(b)]) continue;
    if (ws.gripperClearance(gripper, b, ws.options.grasp_clearance_m) <
        ws.options.grasp_clearance_m) {
      blockers.push_back(b);
    }
  }
  return blockers;
}

}  // namespace

/// block_grasp(B, A) for every A; with turned_grasps, A's grasp turns a quarter where that
/// leaves fewer blockers.
void graspBlockFacts(const Supports& supports, Workspace* ws, StateResult* result) {
  const StateOptions& options = ws->options;
  for (int a = 0; a < ws->size(); ++a) {
    GraspInfo& grasp = ws->grasps[static_cast<size_t>(a)];
    std::vector<int> blockers = graspBlockers(*ws, supports, a, grasp.pose);
    const ObjectModel& model = ws->models[static_cast<size_t>(a)];
    if (options.turned_grasps && grasp.fits && !grasp.turned && !blockers.empty() &&
        model.box.size.x() <= options.gripper.opening_m) {
      GraspInfo turned = grasp;
      const Eigen::Vector3d z = grasp.pose.linear().col(2);
      const Eigen::Vector3d y = model.axis1;
      turned.pose.linear() << y.cross(z), y, z;
      turned.width_m = model.box.size.x();
      turned.turned = true;
      std::vector<int> turned_blockers = graspBlockers(*ws, supports, a, turned.pose);
      if (turned_blockers.size() < blockers.size()) {
        grasp = turned;
        blockers = std::move(turned_blockers);
        result->objects[static_cast<size_t>(a)].grasp = grasp;
      }
    }
    for (int b : blockers) result->state.block_grasp.push_back({b, a});
  }
}

}  // namespace detail
}  // namespace tableclear::geometry
