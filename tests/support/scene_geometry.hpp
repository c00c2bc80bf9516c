#pragma once
// Exact planar geometry of scene objects for the scene-generator tests (test_random_scene,
// test_designed_scenes), independent of the generators' own code: convex footprints, a
// cylinder as its circumscribed 32-gon (so the tests are, if anything, stricter).

#include <algorithm>
#include <cmath>
#include <vector>

#include "tableclear/core/scene.hpp"

namespace tableclear::scene_geometry {

using Polygon = std::vector<Eigen::Vector2d>;  // convex, counter-clockwise

inline double bottomOf(const SceneObject& o) {
  return o.pose.translation().z() - 0.5 * (o.shape == ShapeType::kBox ? o.size.z() : o.length);
}
inline double topOf(const SceneObject& o) {
  return o.pose.translation().z() + 0.5 * (o.shape == ShapeType::kBox ? o.size.z() : o.length);
}

inline Polygon footprint(const SceneObject& o) {
  const Eigen::Vector2d c = o.pose.translation().head<2>();
  Polygon p;
  if (o.shape == ShapeType::kCylinder) {
    const int n = 32;
    const double r = o.radius / std::cos(M_PI / n);
    for (int k = 0; k < n; ++k)
      p.push_back(c + r * Eigen::Vector2d(std::cos(2 * M_PI * k / n), std::sin(2 * M_PI * k / n)));
    return p;
  }
  const Eigen::Matrix2d rot = o.pose.linear().topLeftCorner<2, 2>();
  const double hx = 0.5 * o.size.x(), hy = 0.5 * o.size.y();
  for (const Eigen::Vector2d& l : {Eigen::Vector2d(-hx, -hy), Eigen::Vector2d(hx, -hy),
                                   Eigen::Vector2d(hx, hy), Eigen::Vector2d(-hx, hy)}) {
    p.push_back(c + rot * l);
  }
  return p;
}

inline double pointSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

/// True when some edge normal of either polygon separates them (exact for convex polygons).
inline bool separated(const Polygon& a, const Polygon& b) {
  for (const Polygon* poly : {&a, &b}) {
    for (std::size_t i = 0; i < poly->size(); ++i) {
      const Eigen::Vector2d e = (*poly)[(i + 1) % poly->size()] - (*poly)[i];
      const Eigen::Vector2d n(e.y(), -e.x());
      double amax = -1e9, amin = 1e9, bmax = -1e9, bmin = 1e9;
      for (const auto& v : a) amax = std::max(amax, n.dot(v)), amin = std::min(amin, n.dot(v));
      for (const auto& v : b) bmax = std::max(bmax, n.dot(v)), bmin = std::min(bmin, n.dot(v));
      if (amax < bmin || bmax < amin) return true;
    }
  }
  return false;
}

/// Distance between two separated convex polygons.
inline double distance(const Polygon& a, const Polygon& b) {
  double d = 1e9;
  for (int pass = 0; pass < 2; ++pass) {
    const Polygon& p = pass ? b : a;
    const Polygon& q = pass ? a : b;
    for (const auto& v : p) {
      for (std::size_t i = 0; i < q.size(); ++i)
        d = std::min(d, pointSegment(v, q[i], q[(i + 1) % q.size()]));
    }
  }
  return d;
}

inline bool insidePolygon(const Eigen::Vector2d& p, const Polygon& poly, double tol = 1e-9) {
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d e = poly[(i + 1) % poly.size()] - poly[i];
    if (e.x() * (p - poly[i]).y() - e.y() * (p - poly[i]).x() < -tol) return false;
  }
  return true;
}

}  // namespace tableclear::scene_geometry
