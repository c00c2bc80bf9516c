#pragma once
/// \file mesh.hpp
/// Triangle meshes (for hulls, the gripper, mesh objects) and their construction.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tableclear/core/pose.hpp"

namespace tableclear {

/// An indexed triangle mesh. Triangles are counter-clockwise seen from outside when the mesh is
/// closed (hulls and primitive meshes made here are).
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;

  bool empty() const { return triangles.empty(); }
  /// A copy with every vertex mapped by `pose`.
  TriangleMesh transformed(const Pose& pose) const;
  /// Axis-aligned bounds of the vertices (empty box for an empty mesh).
  Eigen::AlignedBox3d bounds() const;
  /// Enclosed volume (m³) of a closed, consistently oriented mesh.
  double volume() const;
};

/// Closed box mesh centred at the origin. \param[in] size full lengths along x, y, z (m)
TriangleMesh boxMesh(const Eigen::Vector3d& size);

/// 3D convex hull of `points` (Qhull). Returns an empty mesh when the points are fewer than 4 or
/// span no volume (coplanar/collinear); `why`, when given, then says which.
TriangleMesh convexHull(const std::vector<Eigen::Vector3d>& points, std::string* why = nullptr);

/// 2D convex hull of `points` (Qhull), counter-clockwise. Empty when fewer than 3 points or all
/// collinear; `why`, when given, then says which.
std::vector<Eigen::Vector2d> convexHull2d(const std::vector<Eigen::Vector2d>& points,
                                          std::string* why = nullptr);

/// Loads a triangle mesh from a Wavefront OBJ or STL (ASCII or binary) file.
/// \throws InputError naming the file and the problem: kFileNotFound, kMalformedFile (syntax,
///   truncated, non-finite, no triangles), kInvalidContent (extension not .obj/.stl).
TriangleMesh loadMesh(const std::string& path);

}  // namespace tableclear
