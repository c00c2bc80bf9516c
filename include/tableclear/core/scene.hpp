#pragma once
/// \file scene.hpp
/// Ground truth of a table-clearing scene (format `tableclear-scene/1`, see docs/design.md).
///
/// Scene frame: table top at z = 0, z up, x away from the robot; the arm's J1 axis passes
/// through (0, 0). All lengths in metres, angles in radians.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/mesh.hpp"
#include "tableclear/core/pose.hpp"

namespace tableclear {

enum class ShapeType { kBox, kCylinder, kMesh };

/// "box", "cylinder", "mesh".
const char* shapeTypeName(ShapeType type);

struct SceneObject {
  std::string name;
  ShapeType shape = ShapeType::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box: full lengths along its x, y, z
  double radius = 0.0;                             ///< cylinder radius (axis = local z)
  double length = 0.0;                             ///< cylinder full length along local z
  std::string mesh_file;                           ///< mesh: path as written in the scene file
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
  TriangleMesh mesh;             ///< mesh: loaded and scaled, in the object frame (origin = `pose`)
  Pose pose = Pose::Identity();  ///< box/cylinder: centre; mesh: mesh origin
  Eigen::Vector4d rgba{0.6, 0.6, 0.6, 1.0};
  double mass = 0.1;  ///< kg

  /// The object's surface as a closed triangle mesh in the scene frame (cylinders get
  /// `segments` sides).
  TriangleMesh surfaceMesh(int segments = 32) const;
};

/// Rectangular table top, axis-aligned in the scene frame, its top at z = 0.
struct Table {
  Eigen::Vector2d center{0.75, 0.0};
  Eigen::Vector2d size{1.2, 1.0};
  bool contains(const Eigen::Vector2d& xy, double margin = 0.0) const;
};

/// Pinhole camera looking from `xyz` at `look_at`. Default: where the thesis's Kinect was
/// (§1.4: t = [0.9015, −0.0594, 0.7252] m in the robot's base frame, "on top of the table
/// pointing downward"), aimed at (0.6, 0), the middle of the arm's workspace: 22° from the
/// vertical, back towards the robot. (Until issue 16 the default stood straight above
/// (0.6, 0) at 0.7 m; with the arm in the loop a sensor there is in the way of the forearm of
/// nearly every top-down grasp under it, and the thesis's own sensor was not there.)
struct Camera {
  Eigen::Vector3d xyz{0.9015, -0.0594, 0.7252};
  Eigen::Vector3d look_at{0.6, 0.0, 0.0};
  int width = 640;
  int height = 480;
  double fovy_deg = 45.0;
};

/// Robot mount. Default: at the scene origin, unrotated.
struct Robot {
  Eigen::Vector3d base_xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d base_rpy = Eigen::Vector3d::Zero();
};

/// Bin the grasped objects are dropped in. Default: beside the table, to the robot's right.
struct Bin {
  Eigen::Vector3d xyz{0.4, -0.75, 0.0};
  Eigen::Vector3d size{0.3, 0.3, 0.2};
};

struct Scene {
  std::string name;
  Table table;
  Camera camera;
  Robot robot;
  Bin bin;
  std::vector<SceneObject> objects;
};

}  // namespace tableclear
