// The rollout world (push_prediction.hpp): the perceived objects as the solids a push is
// simulated on, and the scene that holds them.
#include "tableclear/pipeline/push_prediction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tableclear/core/footprint.hpp"
#include "tableclear/core/mesh.hpp"
#include "tableclear/core/splitmix.hpp"

namespace tableclear::pipeline {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

/// Drops the vertex whose triangle with its neighbours is smallest until `max_vertices` are
/// left: the convex polygon loses the least area.
std::vector<Eigen::Vector2d> simplifyPolygon(std::vector<Eigen::Vector2d> p, int max_vertices) {
  while (static_cast<int>(p.size()) > std::max(3, max_vertices)) {
    std::size_t best = 0;
    double best_area = kInf;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Eigen::Vector2d& a = p[(i + p.size() - 1) % p.size()];
      const Eigen::Vector2d& c = p[(i + 1) % p.size()];
      const Eigen::Vector2d u = p[i] - a, v = c - a;
      const double area = std::abs(u.x() * v.y() - u.y() * v.x());
      if (area < best_area) {
        best_area = area;
        best = i;
      }
    }
    p.erase(p.begin() + static_cast<std::ptrdiff_t>(best));
  }
  return p;
}

double topHeight(const ObjectModel& m, const TablePlane& table) {
  double top = 0.0;
  for (const auto& v : m.hull.vertices) top = std::max(top, table.signedDistance(v));
  return top;
}

Table rolloutTable(const TablePlane& table) {
  Table t;
  if (table.outline.empty()) {
    t.center = Eigen::Vector2d(0.6, 0.0);
    t.size = Eigen::Vector2d(3.0, 3.0);
    return t;
  }
  Eigen::Vector2d lo(kInf, kInf), hi(-kInf, -kInf);
  for (const auto& p : table.outline) {
    lo = lo.cwiseMin(p.head<2>());
    hi = hi.cwiseMax(p.head<2>());
  }
  t.center = 0.5 * (lo + hi);
  t.size = hi - lo;
  return t;
}

/// One perceived object as the rollout world's solid (object frame: origin at its footprint's
/// centre on its base, z up): a box where the footprint fills its bounding rectangle, a
/// cylinder where it is round, else the footprint's prism (a convex mesh: slower to simulate).
struct Solid {
  ShapeType shape = ShapeType::kMesh;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box
  double radius = 0.0;                             ///< cylinder
  double height = 0.0;
  double yaw = 0.0;                    ///< box: of its x axis
  std::vector<Eigen::Vector3d> local;  ///< footprint ring at the base, then at the top
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double volume = 0.0;
};

std::vector<Eigen::Vector2d> footprintRing(const ObjectModel& m) {
  std::vector<Eigen::Vector2d> ring;
  for (const auto& p : m.footprint) ring.push_back(p.head<2>());
  if (ring.size() >= 3) return ring;
  const Eigen::Vector3d c = m.box.pose.translation();  // a degenerate footprint: the box's
  const Eigen::Vector3d a = 0.5 * m.box.size.x() * m.axis1, b = 0.5 * m.box.size.y() * m.axis2;
  return {(c - a - b).head<2>(), (c + a - b).head<2>(), (c + a + b).head<2>(),
          (c - a + b).head<2>()};
}

void ringsOf(Solid& s, const std::vector<Eigen::Vector2d>& ring) {
  for (double z : {0.0, s.height}) {
    for (const auto& p : ring) s.local.emplace_back(p.x(), p.y(), z);
  }
}

Solid solidOf(const ObjectModel& m, const TablePlane& table, double base_z,
              const PredictionOptions& o) {
  const std::vector<Eigen::Vector2d> ring = footprintRing(m);
  const double area = std::abs(signedArea(ring));
  const double w = m.box.size.x(), l = m.box.size.y();
  const double fill = w * l > 0 ? area / (w * l) : 0.0;
  const double inflate = o.footprint_inflation_m;
  Solid s;
  s.height = std::max(0.005, topHeight(m, table) - base_z);
  if (fill >= 0.88) {  // a box: the bounding rectangle, grown by the inflation
    s.shape = ShapeType::kBox;
    s.size = Eigen::Vector3d(w + 2 * inflate, l + 2 * inflate, s.height);
    s.yaw = std::atan2(m.axis1.y(), m.axis1.x());
    s.origin = Eigen::Vector3d(m.box.pose.translation().x(), m.box.pose.translation().y(), base_z);
    const Eigen::Rotation2Dd r(s.yaw);
    std::vector<Eigen::Vector2d> corners;
    for (const auto& c : {Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1), Eigen::Vector2d(1, 1),
                          Eigen::Vector2d(-1, 1)}) {
      corners.push_back(r * Eigen::Vector2d(0.5 * c.x() * s.size.x(), 0.5 * c.y() * s.size.y()));
    }
    ringsOf(s, corners);
    s.volume = s.size.prod();
    return s;
  }
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : ring) c += p;
  c /= static_cast<double>(ring.size());
  s.origin = Eigen::Vector3d(c.x(), c.y(), base_z);
  const double aspect = std::min(w, l) / std::max({w, l, 1e-9});
  if (fill >= 0.7 && aspect >= 0.85) {  // round: a cylinder of the footprint's area
    s.shape = ShapeType::kCylinder;
    s.radius = std::sqrt(area / kPi) + inflate;
    std::vector<Eigen::Vector2d> circle;
    for (int k = 0; k < 16; ++k) {
      const double a = 2.0 * kPi * k / 16.0;
      circle.emplace_back(s.radius * std::cos(a), s.radius * std::sin(a));
    }
    ringsOf(s, circle);
    s.volume = kPi * s.radius * s.radius * s.height;
    return s;
  }
  std::vector<Eigen::Vector2d> local = simplifyPolygon(ring, o.max_footprint_vertices);
  for (auto& p : local) {
    p -= c;
    if (p.norm() > 1e-9) p += inflate * p.normalized();
  }
  ringsOf(s, local);
  s.volume = std::abs(signedArea(local)) * s.height;
  return s;
}

}  // namespace

Scene rolloutScene(const std::vector<ObjectModel>& objects, const TablePlane& table,
                   const std::vector<int>& on, const PredictionOptions& options,
                   std::uint32_t sample_seed, int sample,
                   std::vector<std::vector<Eigen::Vector3d>>* prisms) {
  Scene scene;
  scene.name = "rollout";
  scene.table = rolloutTable(table);
  SplitMix64 rng(sample_seed);
  if (prisms) prisms->clear();
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const int below = i < on.size() ? on[i] : -1;
    const double base_z =
        below >= 0 ? topHeight(objects[static_cast<std::size_t>(below)], table) : 0.0;
    const Solid solid = solidOf(objects[i], table, base_z, options);
    SceneObject o;
    o.name = objects[i].name;
    o.shape = solid.shape;
    o.size = solid.size;
    o.radius = solid.radius;
    o.length = solid.height;
    if (solid.shape == ShapeType::kMesh) o.mesh = convexHull(solid.local);
    o.mass =
        std::clamp(solid.volume * options.density_kg_m3, options.mass_min_kg, options.mass_max_kg);
    double yaw = solid.yaw;
    Eigen::Vector3d origin = solid.origin;
    if (sample > 0) {
      o.mass *= rng.uniform(1.0 - options.mass_spread, 1.0 + options.mass_spread);
      origin.x() += options.position_sigma_m * rng.normal();
      origin.y() += options.position_sigma_m * rng.normal();
      yaw += options.yaw_sigma_deg * kPi / 180.0 * rng.normal();
    }
    // Stacked solids start 1 mm above their support: touching faces would start in contact.
    if (below >= 0) origin.z() += 0.001;
    // The solid's frame: its base centre, turned by `yaw` (its ring is already turned by the
    // nominal yaw); a box and a cylinder are placed by their centre.
    Pose base = Pose::Identity();
    base.translation() = origin;
    base.linear() = Eigen::AngleAxisd(yaw - solid.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    o.pose = base;
    if (solid.shape != ShapeType::kMesh) {
      o.pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      o.pose.translation().z() += 0.5 * solid.height;
    }
    if (prisms) {
      std::vector<Eigen::Vector3d> world;
      for (const auto& v : solid.local) world.push_back(base * v);
      prisms->push_back(std::move(world));
    }
    scene.objects.push_back(std::move(o));
  }
  return scene;
}

}  // namespace tableclear::pipeline
