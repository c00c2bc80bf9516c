#pragma once
/// \file raycast.hpp
/// Exact ray casting against a Scene's ground-truth shapes (boxes, cylinders, meshes). Used to
/// sample what a camera sees: perfect perception here, the virtual depth camera later.

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tableclear/core/scene.hpp"

namespace tableclear {

struct RayHit {
  double distance = 0.0;  ///< along the unit ray direction (m)
  int object = -1;        ///< index into Scene::objects
};

/// Immutable ray caster over a scene's objects (the table itself is not an obstacle).
class SceneRaycaster {
 public:
  explicit SceneRaycaster(const Scene& scene);

  /// First object hit by the ray origin + t·direction, 0 < t ≤ max_distance.
  /// \param[in] direction unit vector
  std::optional<RayHit> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                             double max_distance = 1e9) const;
  /// Scene-frame bounds of object i.
  const Eigen::AlignedBox3d& bounds(int i) const { return bounds_[static_cast<size_t>(i)]; }
  int size() const { return static_cast<int>(bounds_.size()); }
  /// Distance to object i along the ray, if it is hit.
  std::optional<double> castObject(int i, const Eigen::Vector3d& origin,
                                   const Eigen::Vector3d& direction) const;
  /// Unit normal of object i's surface at `point`, a hit of the ray along `direction` (scene
  /// frame), turned to face the ray: a box's face, a cylinder's side or cap, a mesh's triangle
  /// (found by casting the ray `point − 0.01·direction` → `direction` again).
  Eigen::Vector3d normalAt(int i, const Eigen::Vector3d& point,
                           const Eigen::Vector3d& direction) const;

 private:
  const Scene* scene_;
  std::vector<Eigen::AlignedBox3d> bounds_;
  std::vector<Pose> inverse_poses_;
};

}  // namespace tableclear
