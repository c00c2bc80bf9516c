// Grasps (state_generator.hpp, state_workspace.hpp): each object's grasp pose, raised above
// what it stands on, and the block_grasp facts of the objects in the open gripper's way.
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "state_workspace.hpp"

namespace tableclear::geometry {

namespace {

/// Whether an object `width_m` across fits the gripper: not narrower than it closes (less the
/// tolerance for perception), not wider than `widest`.
bool widthFits(double width_m, double widest, const StateOptions& o) {
  return width_m >= o.gripper.closing_m - o.width_tolerance_m && width_m <= widest;
}

/// Across a principal axis: the grasp across axis2, or turned a quarter.
bool acrossPrincipalAxis(const GraspInfo& g) { return g.turned || std::abs(g.yaw_deg) < 1e-9; }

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
  g.fits = widthFits(width_m, o.gripper.opening_m, o);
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
    turned.yaw_deg = 90.0;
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
      if (supports[static_cast<size_t>(a)][static_cast<size_t>(b)])
        support_top = std::max(support_top, ws->top[static_cast<size_t>(b)]);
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
/// closer than grasp_clearance_m, a's supports exempt (thesis Algorithm 3); and in `clearance`
/// the gripper's distance to the nearest of all of them, capped at push_cost_safe_distance_m.
std::vector<int> graspBlockers(const Workspace& ws, const Supports& supports, int a,
                               const Pose& pose, double* clearance) {
  const PlacedGripper gripper(ws.open_gripper, pose);
  const double cap = std::max(ws.options.push_cost_safe_distance_m, ws.options.grasp_clearance_m);
  std::vector<int> blockers;
  *clearance = cap;
  for (int b = 0; b < ws.size(); ++b) {
    if (b == a || supports[static_cast<size_t>(a)][static_cast<size_t>(b)]) continue;
    const double c = ws.gripperClearance(gripper, b, cap);
    *clearance = std::min(*clearance, c);
    if (c < ws.options.grasp_clearance_m) blockers.push_back(b);
  }
  return blockers;
}

/// The object's width across the unit table axis `across` (its hull projected on it).
double widthAcross(const ObjectModel& model, const Eigen::Vector3d& across) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const auto& v : model.hull.vertices) {
    lo = std::min(lo, v.dot(across));
    hi = std::max(hi, v.dot(across));
  }
  return hi > lo ? hi - lo : 0.0;
}

/// Each of `candidates` again with its closing point raised by grasp_raise_step_m, twice that,
/// ..., while its fingers still cover grasp_min_finger_overlap_m of the object (its lowest and
/// highest points are `bottom` and `top` above the table: one standing on another starts above
/// the table).
void addRaisedCandidates(const TablePlane& table, double bottom, double top, const StateOptions& o,
                         std::vector<GraspInfo>* candidates) {
  if (!(o.grasp_raise_step_m > 0)) return;
  const std::size_t n = candidates->size();
  for (std::size_t k = 0; k < n; ++k) {
    const GraspInfo base = (*candidates)[k];
    const double finger_bottom =
        table.signedDistance(base.pose.translation()) - 0.5 * o.gripper.finger_height_m;
    const double overlap = top - std::max(finger_bottom, bottom);
    for (double raise = o.grasp_raise_step_m;
         overlap - raise >= o.grasp_min_finger_overlap_m - 1e-9; raise += o.grasp_raise_step_m) {
      GraspInfo c = base;
      c.raise_m = raise;
      c.pose.translation() += raise * table.normal;
      candidates->push_back(c);
    }
  }
}

/// The grasps A may be taken with, `grasp` (already placed) first: the quarter turn with
/// turned_grasps, and the yaws every grasp_yaw_step_deg with it too; only those that fit.
std::vector<GraspInfo> graspCandidates(const ObjectModel& model, const GraspInfo& grasp,
                                       const StateOptions& o) {
  std::vector<GraspInfo> out{grasp};
  if (!o.turned_grasps) return out;
  const double step = o.grasp_yaw_step_deg > 0.0 ? o.grasp_yaw_step_deg : 90.0;
  const Eigen::Vector3d z = grasp.pose.linear().col(2);
  for (double yaw = step; yaw < 180.0 - 1e-9; yaw += step) {
    GraspInfo c = grasp;
    c.yaw_deg = yaw > 90.0 + 1e-9 ? yaw - 180.0 : yaw;
    if (std::abs(c.yaw_deg - grasp.yaw_deg) < 1e-9) continue;  // `grasp` itself
    const double rad = c.yaw_deg * M_PI / 180.0;
    const Eigen::Vector3d across = std::cos(rad) * model.axis2 + std::sin(rad) * model.axis1;
    c.turned = std::abs(c.yaw_deg - 90.0) < 1e-9;
    const bool principal = acrossPrincipalAxis(c);
    // Across a principal axis the box's extent, as docs/design.md's grasp; between them the hull's.
    c.width_m = c.turned    ? model.box.size.x()
                : principal ? model.box.size.y()
                            : widthAcross(model, across);
    const double widest = o.gripper.opening_m - (principal ? 0.0 : o.grasp_yaw_width_margin_m);
    c.fits = widthFits(c.width_m, widest, o);
    if (!c.fits) continue;
    c.pose.linear() << across.cross(z), across, z;
    out.push_back(c);
  }
  return out;
}

/// Whether candidate `a` is a better grasp than `b`: fewer blockers, then across a principal
/// axis, then deeper (the standard depth first), then farther from its neighbours (to the mm),
/// then less turned.
struct Candidate {
  GraspInfo grasp;
  std::vector<int> blockers;
};
bool better(const Candidate& a, const Candidate& b) {
  if (a.blockers.size() != b.blockers.size()) return a.blockers.size() < b.blockers.size();
  if (acrossPrincipalAxis(a.grasp) != acrossPrincipalAxis(b.grasp))
    return acrossPrincipalAxis(a.grasp);
  if (std::abs(a.grasp.raise_m - b.grasp.raise_m) > 1e-9) return a.grasp.raise_m < b.grasp.raise_m;
  const long ca = std::lround(a.grasp.clearance_m * 1000.0);
  const long cb = std::lround(b.grasp.clearance_m * 1000.0);
  if (ca != cb) return ca > cb;
  return std::abs(a.grasp.yaw_deg) < std::abs(b.grasp.yaw_deg);
}

/// How far object a must rise for its lowest point to clear the highest point of every other
/// object near it (GraspInfo::rise_to_clear_m).
double riseToClear(const Workspace& ws, int a) {
  const ObjectModel& ma = ws.models[static_cast<size_t>(a)];
  double rise = 0.0;
  for (int b = 0; b < ws.size(); ++b) {
    if (b == a) continue;
    const ObjectModel& mb = ws.models[static_cast<size_t>(b)];
    const double apart = (ws.table.project(ma.centroid) - ws.table.project(mb.centroid)).norm() -
                         0.5 * ma.box.size.head<2>().norm() - 0.5 * mb.box.size.head<2>().norm();
    if (apart < ws.options.lift_neighbour_m) {
      rise = std::max(rise, ws.top[static_cast<size_t>(b)] - ws.bottom[static_cast<size_t>(a)]);
    }
  }
  return std::isfinite(rise) ? rise : 0.0;
}

}  // namespace

/// block_grasp(B, A) for every A, for A's best grasp candidate (graspCandidates, better): the
/// grasp graspFor placed when nothing blocks it, else the least blocked candidate.
void graspBlockFacts(const Supports& supports, Workspace* ws, StateResult* result) {
  for (int a = 0; a < ws->size(); ++a) {
    GraspInfo& grasp = ws->grasps[static_cast<size_t>(a)];
    Candidate best{grasp, {}};
    best.blockers = graspBlockers(*ws, supports, a, grasp.pose, &best.grasp.clearance_m);
    if (grasp.fits && !best.blockers.empty()) {
      std::vector<GraspInfo> candidates =
          graspCandidates(ws->models[static_cast<size_t>(a)], grasp, ws->options);
      if (ws->options.turned_grasps)
        addRaisedCandidates(ws->table, ws->bottom[static_cast<size_t>(a)],
                            ws->top[static_cast<size_t>(a)], ws->options, &candidates);
      best.grasp.candidates = static_cast<int>(candidates.size());
      for (std::size_t k = 1; k < candidates.size(); ++k) {
        Candidate c{candidates[k], {}};
        c.blockers = graspBlockers(*ws, supports, a, c.grasp.pose, &c.grasp.clearance_m);
        c.grasp.candidates = best.grasp.candidates;
        if (better(c, best)) best = std::move(c);
      }
    }
    grasp = best.grasp;
    grasp.rise_to_clear_m = riseToClear(*ws, a);
    result->objects[static_cast<size_t>(a)].grasp = grasp;
    for (int b : best.blockers) result->state.block_grasp.push_back({b, a});
  }
}

}  // namespace detail
}  // namespace tableclear::geometry
