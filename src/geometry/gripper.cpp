#include "tableclear/geometry/gripper.hpp"

#include <cmath>
#include <string>

#include "tableclear/core/error.hpp"

namespace tableclear::geometry {

void GripperParams::validate() const {
  auto positive = [](double value, const char* name) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw InvalidArgument(std::string("GripperParams::") + name +
                            " must be a finite number > 0, got " + std::to_string(value));
    }
  };
  positive(opening_m, "opening_m");
  positive(closing_m, "closing_m");
  positive(finger_width_m, "finger_width_m");
  positive(finger_height_m, "finger_height_m");
  positive(depth_m, "depth_m");
  positive(height_m, "height_m");
  if (closing_m > opening_m) {
    throw InvalidArgument("GripperParams: closing_m (" + std::to_string(closing_m) +
                          ") must not exceed opening_m (" + std::to_string(opening_m) + ")");
  }
  if (height_m <= finger_height_m) {
    throw InvalidArgument("GripperParams: height_m (" + std::to_string(height_m) +
                          ") must exceed finger_height_m (" + std::to_string(finger_height_m) +
                          ") to leave room for the palm");
  }
}

std::vector<GripperPart> gripperParts(const GripperParams& p, bool open) {
  const double gap = open ? p.opening_m : p.closing_m;
  const double finger_y = 0.5 * (gap + p.finger_width_m);
  const double palm_height = p.height_m - p.finger_height_m;
  const Eigen::Vector3d finger_size(p.depth_m, p.finger_width_m, p.finger_height_m);
  return {
      {Eigen::Vector3d(0, finger_y, 0), finger_size},
      {Eigen::Vector3d(0, -finger_y, 0), finger_size},
      {Eigen::Vector3d(0, 0, -0.5 * (p.finger_height_m + palm_height)),
       Eigen::Vector3d(p.depth_m, p.opening_m + 2 * p.finger_width_m, palm_height)},
  };
}

TriangleMesh gripperMesh(const GripperParams& params, bool open) {
  TriangleMesh mesh;
  for (const auto& part : gripperParts(params, open)) {
    Pose at = Pose::Identity();
    at.translation() = part.center;
    const TriangleMesh box = boxMesh(part.size).transformed(at);
    const int base = static_cast<int>(mesh.vertices.size());
    mesh.vertices.insert(mesh.vertices.end(), box.vertices.begin(), box.vertices.end());
    for (const auto& t : box.triangles)
      mesh.triangles.push_back(t + Eigen::Vector3i::Constant(base));
  }
  return mesh;
}

}  // namespace tableclear::geometry
