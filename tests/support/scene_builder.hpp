#pragma once
// Hand-built scenes for tests: boxes and cylinders on the default table (x 0.15..1.35,
// y −0.5..0.5, top at z = 0).

#include <cmath>
#include <string>

#include "tableclear/core/scene.hpp"

namespace tableclear::test {

/// A box resting on the table (or at `z_bottom`), yaw in rad. \param size full lengths
inline SceneObject box(const std::string& name, double x, double y, Eigen::Vector3d size,
                       double yaw = 0.0, double z_bottom = 0.0) {
  SceneObject o;
  o.name = name;
  o.shape = ShapeType::kBox;
  o.size = size;
  o.pose = poseFromXyzRpy({x, y, z_bottom + 0.5 * size.z()}, {0, 0, yaw});
  return o;
}

/// A cylinder standing on the table (axis up).
inline SceneObject cylinder(const std::string& name, double x, double y, double radius,
                            double length, double z_bottom = 0.0) {
  SceneObject o;
  o.name = name;
  o.shape = ShapeType::kCylinder;
  o.radius = radius;
  o.length = length;
  o.pose = poseFromXyzRpy({x, y, z_bottom + 0.5 * length}, {0, 0, 0});
  return o;
}

/// A box of `size` (x across, y along its slope, z thick) tilted by `tilt` rad about the x
/// axis, rising towards +y, its lower bottom edge on the table along x at (x, y0). Its bottom
/// face is at height h over y0 + h / tan(tilt): a support of height h with its near top edge
/// there holds it.
inline SceneObject leaningBox(const std::string& name, double x, double y0, Eigen::Vector3d size,
                              double tilt) {
  SceneObject o;
  o.name = name;
  o.shape = ShapeType::kBox;
  o.size = size;
  const Eigen::Vector3d up_slope(0.0, std::cos(tilt), std::sin(tilt));
  const Eigen::Vector3d thickness(0.0, -std::sin(tilt), std::cos(tilt));
  const Eigen::Vector3d centre =
      Eigen::Vector3d(x, y0, 0.0) + 0.5 * size.y() * up_slope + 0.5 * size.z() * thickness;
  o.pose = poseFromXyzRpy(centre, {tilt, 0, 0});
  return o;
}

/// The default camera until issue 16: 0.7 m straight above (0.6, 0). Tests whose geometry is
/// that of a straight-down view (depth = height, image axes along scene axes) use it.
inline Camera overheadCamera() {
  Camera c;
  c.xyz = {0.6, 0.0, 0.7};
  c.look_at = {0.6, 0.0, 0.0};
  return c;
}

inline Scene sceneOf(std::initializer_list<SceneObject> objects, const std::string& name = "test") {
  Scene s;
  s.name = name;
  s.objects = objects;
  return s;
}

}  // namespace tableclear::test
