// The FCL shapes of state generation (state_workspace.hpp): hulls, gripper boxes, and the push
// cost rule that their clearance feeds.
#include "state_workspace.hpp"

#include <algorithm>
#include <cmath>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>

namespace tableclear::geometry::detail {

Shape convexShape(const TriangleMesh& hull) {
  auto vertices = std::make_shared<std::vector<Eigen::Vector3d>>(hull.vertices);
  auto faces = std::make_shared<std::vector<int>>();
  faces->reserve(hull.triangles.size() * 4);
  for (const auto& t : hull.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
  Shape s;
  s.geometry =
      std::make_shared<fcl::Convexd>(vertices, static_cast<int>(hull.triangles.size()), faces);
  s.geometry->computeLocalAABB();
  s.local_bounds = hull.bounds();
  return s;
}

Shape boxShape(const Eigen::Vector3d& size) {
  Shape s;
  s.geometry = std::make_shared<fcl::Boxd>(size);
  s.geometry->computeLocalAABB();
  s.local_bounds = Eigen::AlignedBox3d(-0.5 * size, 0.5 * size);
  return s;
}

int pushCost(double clearance, const StateOptions& o) {
  const double c =
      std::ceil(std::exp(o.push_cost_gain * (o.push_cost_safe_distance_m - clearance)));
  return static_cast<int>(std::clamp(c, 1.0, 1e9));
}

}  // namespace tableclear::geometry::detail
