#pragma once
/// \file object_model.hpp
/// What state generation knows about an object: the model of thesis §4.4.1, built the same
/// way from perceived points (perception) or from ground truth (perfect_perception.hpp).

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/mesh.hpp"
#include "tableclear/core/pose.hpp"

namespace tableclear {

/// The table plane n·x + d = 0 with n the unit normal pointing up, and the table's outline.
struct TablePlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double d = 0.0;
  /// Outline of the table top (convex polygon, counter-clockwise seen from above) as points
  /// on the plane, scene frame. Empty = unbounded.
  std::vector<Eigen::Vector3d> outline;

  double signedDistance(const Eigen::Vector3d& p) const { return normal.dot(p) + d; }
  /// Orthogonal projection of `p` onto the plane (thesis §4.4.1).
  Eigen::Vector3d project(const Eigen::Vector3d& p) const { return p - signedDistance(p) * normal; }
  /// True if the projection of `p` lies inside the outline shrunk by `margin` (m).
  bool containsProjection(const Eigen::Vector3d& p, double margin = 0.0) const;
};

/// An oriented box: `pose` is its centre and axes, `size` its full lengths along them.
struct OrientedBox {
  Pose pose = Pose::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
};

/// Model of one object (thesis §4.4.1, Fig. 4.29). All in the scene frame.
struct ObjectModel {
  std::string name;
  std::vector<Eigen::Vector3d> top_points;        ///< surface points seen from above
  std::vector<Eigen::Vector3d> projected_points;  ///< top_points projected onto the table
  TriangleMesh hull;  ///< 3D convex hull of top_points ∪ projected_points
  /// First and second principal directions of the top surface projected on the table, unit
  /// vectors, axis2 = normal × axis1. Sign rule: axis1 points away from the robot (+x); when
  /// it is across x (|axis1.x| < 1e-9), towards +y.
  Eigen::Vector3d axis1 = Eigen::Vector3d::UnitX();
  Eigen::Vector3d axis2 = Eigen::Vector3d::UnitY();
  /// Convex hull of projected_points (the table footprint), counter-clockwise about the
  /// normal, points on the plane.
  std::vector<Eigen::Vector3d> footprint;
  /// Box with axes (axis1, axis2, normal) bounding the hull.
  OrientedBox box;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();      ///< mean of top ∪ projected points
  Eigen::Vector3d top_centroid = Eigen::Vector3d::Zero();  ///< mean of top_points
};

/// True if `p`, projected on the table, lies inside the model's footprint.
bool footprintContains(const ObjectModel& model, const TablePlane& table, const Eigen::Vector3d& p);

/// Principal directions of a set of points on the table plane (unit, in the plane, sign rule
/// of ObjectModel::axis1, axis2 = normal × axis1). PCA as in the thesis; when the two variances
/// are within `isotropy_ratio` of each other (a square or round top, where PCA's axes follow
/// sampling noise) the edges of the footprint's minimum-area rectangle are used instead.
std::pair<Eigen::Vector3d, Eigen::Vector3d> principalDirections(
    const std::vector<Eigen::Vector3d>& projected, const std::vector<Eigen::Vector3d>& footprint,
    const TablePlane& table, double isotropy_ratio = 0.8);

/// Builds an ObjectModel from an object's visible surface points (thesis §4.4.1): project them
/// on the table, hull both sets, PCA on the projection for the principal directions.
/// \param[in] hull_candidates optional subset of top_points known to contain every vertex of
///   their convex hull (points that are midpoints of two others can be left out); it only makes
///   the hull cheaper: nullptr = all top_points.
/// \return nullopt when the points are degenerate (fewer than 3, all collinear in the table
///   projection, or all on the table); `why` then says which.
std::optional<ObjectModel> buildObjectModel(
    const std::string& name, std::vector<Eigen::Vector3d> top_points, const TablePlane& table,
    std::string* why = nullptr, const std::vector<Eigen::Vector3d>* hull_candidates = nullptr);

}  // namespace tableclear
