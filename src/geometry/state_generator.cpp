#include "tableclear/geometry/state_generator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <Eigen/Cholesky>

namespace tableclear::geometry {

bool widerThanTheGripper(const ObjectModel& model, const StateOptions& o) {
  const double wide = o.gripper.opening_m + o.ambiguous_width_margin_m;
  return model.box.size.x() > wide && model.box.size.y() > wide;
}

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/// An FCL shape with its bounds in its own frame (for the cheap cull).
struct Shape {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  Eigen::AlignedBox3d local_bounds;
};

Shape convexShape(const TriangleMesh& hull) {
  auto vertices = std::make_shared<std::vector<Eigen::Vector3d>>(hull.vertices);
  auto faces = std::make_shared<std::vector<int>>();
  faces->reserve(hull.triangles.size() * 4);
  for (const auto& t : hull.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
  Shape s;
  s.geometry =
      std::make_shared<fcl::Convexd>(vertices, static_cast<int>(hull.triangles.size()), faces);
  s.geometry->computeLocalAABB();
  s.local_bounds = hull.bounds();
  return s;
}

Shape boxShape(const Eigen::Vector3d& size) {
  Shape s;
  s.geometry = std::make_shared<fcl::Boxd>(size);
  s.geometry->computeLocalAABB();
  s.local_bounds = Eigen::AlignedBox3d(-0.5 * size, 0.5 * size);
  return s;
}

/// World bounds of a local box under a pose (all 8 corners).
Eigen::AlignedBox3d transformBounds(const Eigen::AlignedBox3d& box, const Pose& pose) {
  Eigen::AlignedBox3d out;
  for (int i = 0; i < 8; ++i)
    out.extend(pose * box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i)));
  return out;
}

bool boundsWithin(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b, double margin) {
  return (a.min().array() - margin <= b.max().array()).all() &&
         (b.min().array() - margin <= a.max().array()).all();
}

bool collide(const Shape& a, const Pose& ta, const Shape& b, const Pose& tb) {
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  return fcl::collide(a.geometry.get(), ta, b.geometry.get(), tb, request, result) > 0;
}

/// Separation distance; ≤ 0 when the shapes overlap.
double distance(const Shape& a, const Pose& ta, const Shape& b, const Pose& tb) {
  fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  const double d = fcl::distance(a.geometry.get(), ta, b.geometry.get(), tb, request, result);
  return d < 0 ? 0.0 : d;
}

/// The gripper as FCL boxes with their poses in the gripper frame.
struct GripperShapes {
  std::vector<Shape> parts;
  std::vector<Pose> part_poses;
  explicit GripperShapes(const std::vector<GripperPart>& gripper_parts) {
    for (const auto& p : gripper_parts) {
      parts.push_back(boxShape(p.size));
      Pose at = Pose::Identity();
      at.translation() = p.center;
      part_poses.push_back(at);
    }
  }
};

/// A gripper at one pose: each part's pose and bounds, computed once and then tested against
/// every object.
struct PlacedGripper {
  const GripperShapes* shapes;
  std::vector<Pose> part_poses;
  std::vector<Eigen::AlignedBox3d> part_bounds;
  Eigen::AlignedBox3d bounds;
  PlacedGripper(const GripperShapes& gripper, const Pose& pose) : shapes(&gripper) {
    for (size_t k = 0; k < gripper.parts.size(); ++k) {
      part_poses.push_back(pose * gripper.part_poses[k]);
      part_bounds.push_back(transformBounds(gripper.parts[k].local_bounds, part_poses.back()));
      bounds.extend(part_bounds.back());
    }
  }
};

/// Everything the fact computations share: hull shapes, bounds, grasps.
struct Workspace {
  const std::vector<ObjectModel>& models;
  const TablePlane& table;
  const StateOptions& options;
  std::vector<Shape> hulls;
  std::vector<Eigen::AlignedBox3d> bounds;  // hull bounds, scene frame
  std::vector<GraspInfo> grasps;
  GripperShapes open_gripper, closed_gripper;

  Workspace(const std::vector<ObjectModel>& m, const TablePlane& t, const StateOptions& o)
      : models(m),
        table(t),
        options(o),
        open_gripper(gripperParts(o.gripper, true)),
        closed_gripper(gripperParts(o.gripper, false)) {
    for (const auto& model : models) {
      hulls.push_back(convexShape(model.hull));
      bounds.push_back(model.hull.bounds());
      grasps.push_back(graspFor(model, table, options));
    }
  }
  int size() const { return static_cast<int>(models.size()); }

  /// Clearance from the placed gripper to object b, or `cap` if the bounds are already farther
  /// apart than `cap`.
  double gripperClearance(const PlacedGripper& gripper, int b, double cap) const {
    const auto& target = bounds[static_cast<size_t>(b)];
    if (!boundsWithin(gripper.bounds, target, cap)) return cap;
    double best = cap;
    for (size_t k = 0; k < gripper.part_poses.size(); ++k) {
      if (!boundsWithin(gripper.part_bounds[k], target, best)) continue;
      best = std::min(best, distance(gripper.shapes->parts[k], gripper.part_poses[k],
                                     hulls[static_cast<size_t>(b)], Pose::Identity()));
      if (best <= 0.0) return 0.0;
    }
    return best;
  }

  bool gripperCollides(const PlacedGripper& gripper, int b) const {
    const auto& target = bounds[static_cast<size_t>(b)];
    if (!boundsWithin(gripper.bounds, target, 0.0)) return false;
    for (size_t k = 0; k < gripper.part_poses.size(); ++k) {
      if (boundsWithin(gripper.part_bounds[k], target, 0.0) &&
          collide(gripper.shapes->parts[k], gripper.part_poses[k], hulls[static_cast<size_t>(b)],
                  Pose::Identity())) {
        return true;
      }
    }
    return false;
  }

  /// Does object a's hull, translated by `offset`, collide with object b's?
  bool hullsCollide(int a, const Eigen::Vector3d& offset, int b) const {
    Eigen::AlignedBox3d moved = bounds[static_cast<size_t>(a)];
    moved.translate(offset);
    if (!boundsWithin(moved, bounds[static_cast<size_t>(b)], 0.0)) return false;
    Pose shift = Pose::Identity();
    shift.translation() = offset;
    return collide(hulls[static_cast<size_t>(a)], shift, hulls[static_cast<size_t>(b)],
                   Pose::Identity());
  }
};

/// Points of `a`'s table projection inside `b`'s footprint.
int projectedPointsInside(const ObjectModel& a, const ObjectModel& b, const TablePlane& table) {
  int count = 0;
  for (const auto& p : a.projected_points) count += footprintContains(b, table, p) ? 1 : 0;
  return count;
}

int pushCost(double clearance, const StateOptions& o) {
  const double c =
      std::ceil(std::exp(o.push_cost_gain * (o.push_cost_safe_distance_m - clearance)));
  return static_cast<int>(std::clamp(c, 1.0, 1e9));
}

void requireUniqueNames(const std::vector<ObjectModel>& models) {
  std::set<std::string> names;
  for (const auto& m : models) {
    if (!names.insert(m.name).second) {
      throw std::invalid_argument("generateState: two object models are named '" + m.name + "'");
    }
  }
}

/// supports[a][b]: on(a, b).
using Supports = std::vector<std::vector<char>>;

/// Points of `a`'s table projection that must fall inside another's footprint for on(a, ·).
double onThreshold(const Workspace& ws, int i) {
  return std::max<double>(
      ws.options.on_min_points,
      ws.options.on_min_fraction *
          static_cast<double>(ws.models[static_cast<size_t>(i)].projected_points.size()));
}

/// Median height above the table of `a`'s surface points over `b`'s footprint; nullopt when
/// none is there.
std::optional<double> medianHeightOver(const ObjectModel& a, const ObjectModel& b,
                                       const TablePlane& table) {
  std::vector<double> heights;
  for (const auto& p : a.top_points) {
    if (footprintContains(b, table, p)) heights.push_back(table.signedDistance(p));
  }
  if (heights.empty()) return std::nullopt;
  const auto mid = heights.begin() + static_cast<std::ptrdiff_t>(heights.size() / 2);
  std::nth_element(heights.begin(), mid, heights.end());
  return *mid;
}

/// Which of two objects whose table projections both fall inside the other's footprint is on
/// top: +1 a on b, -1 b on a, 0 neither. The one whose surface over the overlap is higher by
/// more than on_height_margin_m (a box leaning on a lower one covers part of its footprint and
/// reaches down to the table beside it, so both projections overlap the other's footprint).
int higherOverOverlap(const ObjectModel& a, const ObjectModel& b, const TablePlane& table,
                      const StateOptions& o) {
  const std::optional<double> ha = medianHeightOver(a, b, table);
  const std::optional<double> hb = medianHeightOver(b, a, table);
  if (!ha || !hb) return 0;
  if (*ha > *hb + o.on_height_margin_m) return 1;
  if (*hb > *ha + o.on_height_margin_m) return -1;
  return 0;
}

/// Distance on the table from `p` to a convex footprint (0 inside).
double distanceToFootprint(const Eigen::Vector3d& p, const ObjectModel& m,
                           const TablePlane& table) {
  if (footprintContains(m, table, p)) return 0.0;
  const Eigen::Vector3d q = table.project(p);
  double best = std::numeric_limits<double>::infinity();
  const auto& f = m.footprint;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Eigen::Vector3d a = f[i], ab = f[(i + 1) % f.size()] - a;
    const double t =
        ab.squaredNorm() > 0 ? std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (q - (a + t * ab)).norm());
  }
  return best;
}

/// Gradient of a model's surface: of the plane h = a·u + b·v + c fitted (least squares) to its
/// surface points' heights over the table, as the vector a·axis1 + b·axis2 on the table (its
/// norm is the tangent of the slope; zero when degenerate).
Eigen::Vector3d surfaceGradient(const ObjectModel& m, const TablePlane& table) {
  if (m.top_points.size() < 3) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d u = m.axis1, v = m.axis2;
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  const Eigen::Vector3d origin = m.top_points.front();
  for (const auto& p : m.top_points) {
    const Eigen::Vector3d row((p - origin).dot(u), (p - origin).dot(v), 1.0);
    ata += row * row.transpose();
    atb += row * table.signedDistance(p);
  }
  const Eigen::Vector3d x = ata.ldlt().solve(atb);
  if (!x.allFinite()) return Eigen::Vector3d::Zero();
  return x.x() * u + x.y() * v;
}

/// A rests on B's edge: the case the projections cannot decide because B is seen only where A
/// does not hide it, so that their footprints meet without overlapping (a box leaning on a
/// lower one, seen from above). A's surface is tilted by at least on_lean_min_tilt_deg, rising
/// towards B, and where it comes within on_lean_gap_m of B's footprint it is not below B's top
/// (90 % of those points above B's highest less on_height_margin_m): it rises to B and lies
/// on it, rather than standing beside it.
bool restsOnEdgeOf(const ObjectModel& a, const ObjectModel& b, const TablePlane& table,
                   const StateOptions& o) {
  const Eigen::Vector3d rise = surfaceGradient(a, table);
  if (!(o.on_lean_gap_m > 0) ||
      std::atan(rise.norm()) < o.on_lean_min_tilt_deg * EIGEN_PI / 180.0 ||
      rise.dot(b.centroid - a.centroid) <= 0.0) {
    return false;  // flat, or sloping down towards b
  }
  std::vector<double> near;
  for (const auto& p : a.top_points) {
    if (distanceToFootprint(p, b, table) <= o.on_lean_gap_m)
      near.push_back(table.signedDistance(p));
  }
  if (static_cast<int>(near.size()) < o.on_min_points) return false;
  double b_top = -std::numeric_limits<double>::infinity();
  for (const auto& p : b.top_points) b_top = std::max(b_top, table.signedDistance(p));
  const auto p10 = near.begin() + static_cast<std::ptrdiff_t>(near.size() / 10);
  std::nth_element(near.begin(), p10, near.end());
  return *p10 >= b_top - o.on_height_margin_m;
}

/// on(A, B), from the table projections (thesis §4.4.3): appends the facts to `on`, in pair
/// order, and returns who stands on whom. Where the thesis's rule says nothing because each
/// projection falls inside the other's footprint, the height over the overlap decides
/// (higherOverOverlap); where neither projection falls inside the other's footprint, a tilted
/// object rising to the other's edge rests on it (restsOnEdgeOf).
Supports onFacts(const Workspace& ws, std::vector<symbolic::On>* on) {
  const int n = ws.size();
  Supports supports(static_cast<size_t>(n), std::vector<char>(static_cast<size_t>(n), 0));
  const double gap = std::max(0.0, ws.options.on_lean_gap_m);
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const auto& ba = ws.bounds[static_cast<size_t>(a)];
      const auto& bb = ws.bounds[static_cast<size_t>(b)];
      if (ba.min().x() > bb.max().x() + gap || bb.min().x() > ba.max().x() + gap ||
          ba.min().y() > bb.max().y() + gap || bb.min().y() > ba.max().y() + gap) {
        continue;
      }
      const auto& ma = ws.models[static_cast<size_t>(a)];
      const auto& mb = ws.models[static_cast<size_t>(b)];
      const bool a_over_b = projectedPointsInside(ma, mb, ws.table) >= onThreshold(ws, a);
      const bool b_over_a = projectedPointsInside(mb, ma, ws.table) >= onThreshold(ws, b);
      int top = a_over_b && !b_over_a ? 1 : (b_over_a && !a_over_b ? -1 : 0);
      if (a_over_b && b_over_a) top = higherOverOverlap(ma, mb, ws.table, ws.options);
      if (!a_over_b && !b_over_a) {
        const bool a_on_b = restsOnEdgeOf(ma, mb, ws.table, ws.options);
        const bool b_on_a = restsOnEdgeOf(mb, ma, ws.table, ws.options);
        top = a_on_b && !b_on_a ? 1 : (b_on_a && !a_on_b ? -1 : 0);
      }
      if (top > 0) {
        on->push_back({a, b});
        supports[static_cast<size_t>(a)][static_cast<size_t>(b)] = 1;
      } else if (top < 0) {
        on->push_back({b, a});
        supports[static_cast<size_t>(b)][static_cast<size_t>(a)] = 1;
      }
    }
  }
  return supports;
}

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

/// block_grasp(B, A) for every A; with turned_grasps, A's grasp turns a quarter where that
/// leaves fewer blockers.
void graspBlockFacts(const Supports& supports, Workspace* ws, StateResult* result) {
  const StateOptions& options = ws->options;
  for (int a = 0; a < ws->size(); ++a) {
    GraspInfo& grasp = ws->grasps[static_cast<size_t>(a)];
    std::vector<int> blockers = graspBlockers(*ws, supports, a, grasp.pose);
    const ObjectModel& model = ws->models[static_cast<size_t>(a)];
    if (options.turned_grasps && grasp.fits && !blockers.empty() &&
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

/// Distance of the grasp point (the centroid) and of the farthest footprint point from the
/// workspace centre, in the table plane: the arm must reach down to the one and the object
/// must not reach beyond the other.
struct Reach {
  double centroid = 0.0;
  double farthest = 0.0;
};

/// Where a moved object may go (a pushed object, or a singulation's end part): the table
/// outline, the workspace ring and the view, each relative to where the object is now.
struct MoveLimits {
  const StateOptions& options;
  const TablePlane& table;
  const ObjectModel& model;
  Reach reach_now;
  int out_of_view_now = 0;

  MoveLimits(const StateOptions& o, const TablePlane& t, const ObjectModel& m)
      : options(o), table(t), model(m) {
    reach_now = reachAt(Eigen::Vector3d::Zero());
    out_of_view_now = options.in_view ? outOfView(Eigen::Vector3d::Zero()) : 0;
  }

  Reach reachAt(const Eigen::Vector3d& offset) const {
    const Eigen::Vector3d center = table.project(options.workspace_center);
    Reach r;
    r.centroid = (table.project(model.centroid + offset) - center).norm();
    for (const auto& v : model.footprint)
      r.farthest = std::max(r.farthest, (table.project(v + offset) - center).norm());
    return r;
  }

  /// An object already outside the workspace (shoved there by a neighbour) may still be pushed
  /// back: only a step that ends outside it *and* farther out than the object is now leaves it.
  bool leavesWorkspace(const Reach& r) const {
    return (r.farthest > options.workspace_radius_m && r.farthest > reach_now.farthest + 1e-9) ||
           (r.centroid < options.workspace_min_radius_m && r.centroid < reach_now.centroid - 1e-9);
  }

  int outOfView(const Eigen::Vector3d& offset) const {
    int out = 0;
    for (const auto& v : model.hull.vertices) out += options.in_view(v + offset) ? 0 : 1;
    return out;
  }

  /// Likewise an object already at the edge of the view may be pushed further in.
  bool stepLeavesView(const Eigen::Vector3d& offset) const {
    if (!options.in_view) return false;
    return outOfView(offset) > out_of_view_now;
  }

  bool stepLeavesTable(const Eigen::Vector3d& offset) const {
    for (const auto& v : model.footprint) {
      if (!table.containsProjection(v + offset, options.table_margin_m)) return true;
    }
    return false;
  }

  bool insideWorkspace(const Reach& r) const {
    return r.centroid >= options.workspace_min_radius_m && r.farthest <= options.workspace_radius_m;
  }

  /// Why a step to `offset` is infeasible (table, workspace, view), or kFeasible.
  PushStatus step(const Eigen::Vector3d& offset) const {
    if (stepLeavesTable(offset)) return PushStatus::kLeavesTable;
    if (leavesWorkspace(reachAt(offset))) return PushStatus::kLeavesWorkspace;
    if (stepLeavesView(offset)) return PushStatus::kLeavesView;
    return PushStatus::kFeasible;
  }
};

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
    const double closing_height =
        std::max(top_height - options.grasp_depth_m,
                 0.5 * gp.finger_height_m + options.push_table_clearance_m);
    push->pushing_pose = Pose::Identity();
    push->pushing_pose.linear() << y.cross(z), y, z;
    push->pushing_pose.translation() =
        table.project(model.centroid) -
        (behind + options.pushing_offset_m + 0.5 * gp.depth_m) * dir +
        closing_height * table.normal;
    // The gripper starts pushing_offset_m short of A, so it travels that much further than A.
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

// ---------------------------------------------------------------------------------------------
// The singulation push of an ambiguous segment (issue 17; state_generator.hpp).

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
    double top = 0.0;
    for (const auto& v : model.hull.vertices) top = std::max(top, table.signedDistance(v));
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

}  // namespace

void StateOptions::validate() const {
  gripper.validate();
  auto check = [](bool ok, const char* field, double value, const char* expected) {
    if (!ok) {
      throw std::invalid_argument(std::string("StateOptions::") + field + " must be " + expected +
                                  ", got " + std::to_string(value));
    }
  };
  check(grasp_depth_m >= 0 && grasp_depth_m <= gripper.finger_height_m, "grasp_depth_m",
        grasp_depth_m, "in [0, gripper.finger_height_m]");
  check(grasp_clearance_m >= 0 && std::isfinite(grasp_clearance_m), "grasp_clearance_m",
        grasp_clearance_m, ">= 0");
  check(workspace_radius_m > 0, "workspace_radius_m", workspace_radius_m, "> 0");
  check(workspace_min_radius_m >= 0 && workspace_min_radius_m < workspace_radius_m,
        "workspace_min_radius_m", workspace_min_radius_m, "in [0, workspace_radius_m)");
  check(width_tolerance_m >= 0 && width_tolerance_m < gripper.closing_m, "width_tolerance_m",
        width_tolerance_m, "in [0, gripper.closing_m)");
  check(support_clearance_m >= 0 && std::isfinite(support_clearance_m), "support_clearance_m",
        support_clearance_m, ">= 0");
  check(push_step_m > 1e-4 && std::isfinite(push_step_m), "push_step_m", push_step_m, "> 1e-4");
  check(push_max_length_m >= push_step_m && std::isfinite(push_max_length_m), "push_max_length_m",
        push_max_length_m, ">= push_step_m");
  check(pushing_offset_m >= 0 && std::isfinite(pushing_offset_m), "pushing_offset_m",
        pushing_offset_m, ">= 0");
  check(push_table_clearance_m >= 0, "push_table_clearance_m", push_table_clearance_m, ">= 0");
  check(push_cost_gain > 0 && std::isfinite(push_cost_gain), "push_cost_gain", push_cost_gain,
        "> 0");
  check(push_cost_safe_distance_m >= 0, "push_cost_safe_distance_m", push_cost_safe_distance_m,
        ">= 0");
  check(on_min_fraction > 0 && on_min_fraction <= 1, "on_min_fraction", on_min_fraction,
        "in (0, 1]");
  check(on_min_points >= 1, "on_min_points", on_min_points, ">= 1");
  check(on_height_margin_m >= 0 && std::isfinite(on_height_margin_m), "on_height_margin_m",
        on_height_margin_m, ">= 0");
  check(on_lean_gap_m >= 0 && on_lean_gap_m < 1, "on_lean_gap_m", on_lean_gap_m, "in [0, 1)");
  check(on_lean_min_tilt_deg >= 0 && on_lean_min_tilt_deg <= 90, "on_lean_min_tilt_deg",
        on_lean_min_tilt_deg, "in [0, 90]");
  check(table_margin_m >= 0, "table_margin_m", table_margin_m, ">= 0");
  check(ambiguous_width_margin_m >= 0 && std::isfinite(ambiguous_width_margin_m),
        "ambiguous_width_margin_m", ambiguous_width_margin_m, ">= 0");
  check(singulation_margin_m >= 0 && std::isfinite(singulation_margin_m), "singulation_margin_m",
        singulation_margin_m, ">= 0");
  check(singulation_end_fraction > 0 && singulation_end_fraction <= 0.5, "singulation_end_fraction",
        singulation_end_fraction, "in (0, 0.5]");
}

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
      throw std::invalid_argument("push direction index must be 0..3, got " + std::to_string(d));
  }
}

GraspInfo graspFor(const ObjectModel& model, const TablePlane& table, const StateOptions& o) {
  GraspInfo g;
  const Eigen::Vector3d z = -table.normal;  // approach down the table normal
  const Eigen::Vector3d y = model.axis2;    // fingers close across the principal axis
  g.pose = Pose::Identity();
  g.pose.linear() << y.cross(z), y, z;
  g.pose.translation() = model.top_centroid + o.grasp_depth_m * z;
  g.width_m = model.box.size.y();
  g.fits =
      g.width_m >= o.gripper.closing_m - o.width_tolerance_m && g.width_m <= o.gripper.opening_m;
  return g;
}

StateResult generateState(const std::vector<ObjectModel>& models, const TablePlane& table,
                          const StateOptions& options) {
  options.validate();
  requireUniqueNames(models);
  const auto t_start = Clock::now();
  Workspace ws(models, table, options);  // grasps of stacked objects are raised below
  const int n = ws.size();

  StateResult result;
  result.objects.resize(static_cast<size_t>(n));
  result.state.objects.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    result.state.objects[static_cast<size_t>(i)].name = models[static_cast<size_t>(i)].name;
    result.state.objects[static_cast<size_t>(i)].grasp_feasible =
        ws.grasps[static_cast<size_t>(i)].fits;
    result.objects[static_cast<size_t>(i)].grasp = ws.grasps[static_cast<size_t>(i)];
  }

  auto t0 = Clock::now();
  const Supports supports = onFacts(ws, &result.state.on);
  raiseGraspsAboveSupports(supports, &ws, &result);
  result.timings.on_ms = msSince(t0);

  t0 = Clock::now();
  graspBlockFacts(supports, &ws, &result);
  result.timings.block_grasp_ms = msSince(t0);

  // block_push(B, A, d), push lengths and costs (thesis Algorithm 4, per-direction BO).
  t0 = Clock::now();
  for (int a = 0; a < n; ++a) {
    auto& info = result.state.objects[static_cast<size_t>(a)];
    for (int d = 0; d < symbolic::kNumDirections; ++d) {
      PushInfo& push = result.objects[static_cast<size_t>(a)].pushes[static_cast<size_t>(d)];
      push = evaluatePush(ws, a, d, &result.state.block_push);
      info.push_feasible[static_cast<size_t>(d)] = push.feasible();
      info.push_cost[static_cast<size_t>(d)] = push.cost;
    }
  }
  if (options.singulation) singulationFacts(ws, &result);
  result.timings.block_push_ms = msSince(t0);
  result.timings.total_ms = msSince(t_start);
  result.state.canonicalize();
  return result;
}

void markPushInfeasible(StateResult& result, std::size_t object, std::size_t dir,
                        PushStatus status) {
  if (object >= result.objects.size() || object >= result.state.objects.size() ||
      dir >= symbolic::kNumDirections) {
    throw std::invalid_argument("markPushInfeasible: object " + std::to_string(object) + " dir " +
                                std::to_string(dir) + " out of range");
  }
  if (status == PushStatus::kFeasible)
    throw std::invalid_argument("markPushInfeasible: status must not be feasible");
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

namespace {

ObjectState& ambiguousObject(StateResult& result, std::size_t object, const char* caller) {
  if (object >= result.objects.size() || object >= result.state.objects.size()) {
    throw std::invalid_argument(std::string(caller) + ": object " + std::to_string(object) +
                                " out of range");
  }
  if (!result.objects[object].ambiguous || !result.state.objects[object].ambiguous) {
    throw std::invalid_argument(std::string(caller) + ": object " + std::to_string(object) +
                                " is not ambiguous");
  }
  return result.objects[object];
}

}  // namespace

void markSingulationInfeasible(StateResult& result, std::size_t object, PushStatus status) {
  ObjectState& o = ambiguousObject(result, object, "markSingulationInfeasible");
  if (status == PushStatus::kFeasible)
    throw std::invalid_argument("markSingulationInfeasible: status must not be feasible");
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
