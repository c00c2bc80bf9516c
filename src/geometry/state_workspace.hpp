#pragma once
/// \file state_workspace.hpp
/// (internal) What the parts of state generation share (state_generator.cpp runs them in
/// order): the objects' hulls and the gripper as FCL shapes, the collision and clearance tests on
/// them, where a moved object may go, and the steps that compute each kind of fact.

#include <algorithm>
#include <limits>
#include <memory>
#include <vector>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tableclear/geometry/state_generator.hpp"

namespace tableclear::geometry::detail {

/// An FCL shape with its bounds in its own frame (for the cheap cull).
struct Shape {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  Eigen::AlignedBox3d local_bounds;
};

/// The convex hull `hull` as an FCL convex shape.
Shape convexShape(const TriangleMesh& hull);

/// A box of `size` centred on its frame.
Shape boxShape(const Eigen::Vector3d& size);

/// World bounds of a local box under a pose (all 8 corners).
inline Eigen::AlignedBox3d transformBounds(const Eigen::AlignedBox3d& box, const Pose& pose) {
  Eigen::AlignedBox3d out;
  for (int i = 0; i < 8; ++i)
    out.extend(pose * box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i)));
  return out;
}

inline bool boundsWithin(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b,
                         double margin) {
  return (a.min().array() - margin <= b.max().array()).all() &&
         (b.min().array() - margin <= a.max().array()).all();
}

inline bool collide(const Shape& a, const Pose& ta, const Shape& b, const Pose& tb) {
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  return fcl::collide(a.geometry.get(), ta, b.geometry.get(), tb, request, result) > 0;
}

/// Separation distance; ≤ 0 when the shapes overlap.
inline double distance(const Shape& a, const Pose& ta, const Shape& b, const Pose& tb) {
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
  std::vector<double> bottom, top;          // each hull's lowest and highest point above the table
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
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const auto& v : model.hull.vertices) {
        lo = std::min(lo, table.signedDistance(v));
        hi = std::max(hi, table.signedDistance(v));
      }
      bottom.push_back(lo);
      top.push_back(hi);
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

/// supports[a][b]: on(a, b).
using Supports = std::vector<std::vector<char>>;

/// A push's cost from d_min, its clearance: ⌈exp(push_cost_gain · (push_cost_safe_distance_m −
/// d_min))⌉, clamped to [1, 1e9].
int pushCost(double clearance, const StateOptions& o);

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

/// on(A, B) facts (state_on.cpp): appended to `on`; returns who stands on whom.
Supports onFacts(const Workspace& ws, std::vector<symbolic::On>* on);

/// Grasps raised above what their objects stand on (state_grasp.cpp).
void raiseGraspsAboveSupports(const Supports& supports, Workspace* ws, StateResult* result);

/// block_grasp(B, A) facts (state_grasp.cpp).
void graspBlockFacts(const Supports& supports, Workspace* ws, StateResult* result);

/// Push d of object a (state_push.cpp); its blockers are appended to `block_push`.
PushInfo evaluatePush(const Workspace& ws, int a, symbolic::DirectionId d,
                      std::vector<symbolic::BlockPush>* block_push);

/// The ambiguous segments' singulations and facts (state_singulation.cpp).
void singulationFacts(const Workspace& ws, StateResult* result);

}  // namespace tableclear::geometry::detail
