#include "tableclear/core/raycast.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace tableclear {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMinDistance = 1e-9;

/// Slab test against the box [-h, h]; returns the entry distance (or exit when starting inside).
std::optional<double> rayBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                             const Eigen::Vector3d& h) {
  double t0 = -kInf, t1 = kInf;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (std::abs(o[k]) > h[k]) return std::nullopt;
      continue;
    }
    double a = (-h[k] - o[k]) / d[k], b = (h[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return std::nullopt;
  }
  if (t1 < kMinDistance) return std::nullopt;
  return t0 > kMinDistance ? t0 : t1;
}

/// Cylinder of radius r about local z, |z| ≤ h: nearest positive hit on side or caps.
std::optional<double> rayCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r,
                                  double h) {
  double best = kInf;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-18) {
    const double b = 2.0 * (o.x() * d.x() + o.y() * d.y());
    const double c = o.x() * o.x() + o.y() * o.y() - r * r;
    const double disc = b * b - 4 * a * c;
    if (disc >= 0) {
      const double s = std::sqrt(disc);
      for (double t : {(-b - s) / (2 * a), (-b + s) / (2 * a)}) {
        if (t > kMinDistance && t < best && std::abs(o.z() + t * d.z()) <= h) best = t;
      }
    }
  }
  if (std::abs(d.z()) > 1e-15) {
    for (double zc : {-h, h}) {
      const double t = (zc - o.z()) / d.z();
      if (t > kMinDistance && t < best) {
        const Eigen::Vector3d p = o + t * d;
        if (p.x() * p.x() + p.y() * p.y() <= r * r) best = t;
      }
    }
  }
  if (best == kInf) return std::nullopt;
  return best;
}

/// Möller–Trumbore over every triangle; `triangle` (if given) gets the index of the one hit.
std::optional<double> rayMesh(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                              const TriangleMesh& mesh, std::size_t* triangle = nullptr) {
  double best = kInf;
  for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
    const auto& t = mesh.triangles[k];
    const Eigen::Vector3d& v0 = mesh.vertices[static_cast<size_t>(t[0])];
    const Eigen::Vector3d e1 = mesh.vertices[static_cast<size_t>(t[1])] - v0;
    const Eigen::Vector3d e2 = mesh.vertices[static_cast<size_t>(t[2])] - v0;
    const Eigen::Vector3d p = d.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-18) continue;
    const double inv = 1.0 / det;
    const Eigen::Vector3d s = o - v0;
    const double u = s.dot(p) * inv;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = d.dot(q) * inv;
    if (v < 0 || u + v > 1) continue;
    const double dist = e2.dot(q) * inv;
    if (dist > kMinDistance && dist < best) {
      best = dist;
      if (triangle != nullptr) *triangle = k;
    }
  }
  if (best == kInf) return std::nullopt;
  return best;
}

/// Slab test on an axis-aligned box in the scene frame (cull before the exact test).
bool hitsBounds(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                double max_distance) {
  double t0 = 0.0, t1 = max_distance;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (o[k] < box.min()[k] || o[k] > box.max()[k]) return false;
      continue;
    }
    double a = (box.min()[k] - o[k]) / d[k], b = (box.max()[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

SceneRaycaster::SceneRaycaster(const Scene& scene) : scene_(&scene) {
  bounds_.reserve(scene.objects.size());
  inverse_poses_.reserve(scene.objects.size());
  for (const auto& object : scene.objects) {
    bounds_.push_back(object.surfaceMesh(64).bounds());
    // Cylinder facets lie inside the true surface: pad by the chord error (r·(1 − cos π/64)).
    if (object.shape == ShapeType::kCylinder) {
      const double pad = object.radius * (1.0 - std::cos(M_PI / 64.0)) + 1e-9;
      bounds_.back().min().array() -= pad;
      bounds_.back().max().array() += pad;
    }
    inverse_poses_.push_back(object.pose.inverse());
  }
}

std::optional<double> SceneRaycaster::castObject(int i, const Eigen::Vector3d& origin,
                                                 const Eigen::Vector3d& direction) const {
  const SceneObject& object = scene_->objects[static_cast<size_t>(i)];
  const Pose& inv = inverse_poses_[static_cast<size_t>(i)];
  const Eigen::Vector3d o = inv * origin;
  const Eigen::Vector3d d = inv.linear() * direction;
  switch (object.shape) {
    case ShapeType::kBox:
      return rayBox(o, d, 0.5 * object.size);
    case ShapeType::kCylinder:
      return rayCylinder(o, d, object.radius, 0.5 * object.length);
    case ShapeType::kMesh:
      return rayMesh(o, d, object.mesh);
  }
  return std::nullopt;
}

Eigen::Vector3d SceneRaycaster::normalAt(int i, const Eigen::Vector3d& point,
                                         const Eigen::Vector3d& direction) const {
  const SceneObject& object = scene_->objects[static_cast<size_t>(i)];
  const Pose& inv = inverse_poses_[static_cast<size_t>(i)];
  const Eigen::Vector3d p = inv * point;
  const Eigen::Vector3d d = inv.linear() * direction;
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  switch (object.shape) {
    case ShapeType::kBox: {
      // The face the point is nearest to, relative to the half extents.
      const Eigen::Vector3d h = 0.5 * object.size;
      Eigen::Index k = 0;
      (p.cwiseAbs() - h).maxCoeff(&k);
      n = Eigen::Vector3d::Zero();
      n[k] = p[k] >= 0 ? 1.0 : -1.0;
      break;
    }
    case ShapeType::kCylinder: {
      const double radial = p.head<2>().norm();
      const double to_cap = 0.5 * object.length - std::abs(p.z());
      const double to_side = object.radius - radial;
      if (to_cap <= to_side || radial < 1e-12) {
        n = Eigen::Vector3d(0, 0, p.z() >= 0 ? 1.0 : -1.0);
      } else {
        n = Eigen::Vector3d(p.x() / radial, p.y() / radial, 0.0);
      }
      break;
    }
    case ShapeType::kMesh: {
      std::size_t k = 0;
      if (rayMesh(p - 0.01 * d, d, object.mesh, &k) && k < object.mesh.triangles.size()) {
        const auto& t = object.mesh.triangles[k];
        const Eigen::Vector3d& v0 = object.mesh.vertices[static_cast<size_t>(t[0])];
        const Eigen::Vector3d c = (object.mesh.vertices[static_cast<size_t>(t[1])] - v0)
                                      .cross(object.mesh.vertices[static_cast<size_t>(t[2])] - v0);
        if (c.norm() > 0) n = c.normalized();
      }
      break;
    }
  }
  if (n.dot(d) > 0) n = -n;
  return object.pose.linear() * n;
}

std::optional<RayHit> SceneRaycaster::cast(const Eigen::Vector3d& origin,
                                           const Eigen::Vector3d& direction,
                                           double max_distance) const {
  std::optional<RayHit> best;
  for (int i = 0; i < size(); ++i) {
    const double limit = best ? best->distance : max_distance;
    if (!hitsBounds(bounds_[static_cast<size_t>(i)], origin, direction, limit)) continue;
    if (auto t = castObject(i, origin, direction); t && *t <= limit) best = RayHit{*t, i};
  }
  return best;
}

}  // namespace tableclear
