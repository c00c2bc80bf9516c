#include "tableclear/core/scene.hpp"

#include <algorithm>
#include <cmath>

namespace tableclear {

const char* shapeTypeName(ShapeType type) {
  switch (type) {
    case ShapeType::kBox:
      return "box";
    case ShapeType::kCylinder:
      return "cylinder";
    case ShapeType::kMesh:
      return "mesh";
  }
  return "?";
}

TriangleMesh SceneObject::surfaceMesh(int segments) const {
  TriangleMesh local;
  switch (shape) {
    case ShapeType::kBox:
      local = boxMesh(size);
      break;
    case ShapeType::kMesh:
      local = mesh;
      break;
    case ShapeType::kCylinder: {
      const int n = std::max(segments, 3);
      const double h = 0.5 * length;
      for (int i = 0; i < n; ++i) {
        const double a = 2.0 * M_PI * i / n;
        local.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), -h);
        local.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), h);
      }
      const int bottom = static_cast<int>(local.vertices.size());
      local.vertices.emplace_back(0, 0, -h);
      local.vertices.emplace_back(0, 0, h);
      for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        local.triangles.emplace_back(2 * i, 2 * j, 2 * j + 1);
        local.triangles.emplace_back(2 * i, 2 * j + 1, 2 * i + 1);
        local.triangles.emplace_back(bottom, 2 * j, 2 * i);
        local.triangles.emplace_back(bottom + 1, 2 * i + 1, 2 * j + 1);
      }
      break;
    }
  }
  return local.transformed(pose);
}

bool Table::contains(const Eigen::Vector2d& xy, double margin) const {
  const Eigen::Vector2d d = (xy - center).cwiseAbs();
  return d.x() <= 0.5 * size.x() - margin && d.y() <= 0.5 * size.y() - margin;
}

}  // namespace tableclear
