#include "tableclear/core/object_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include <Eigen/Eigenvalues>

namespace tableclear {
namespace {

/// Orthonormal basis (u, v) of the plane with u × v = normal; u as close to +x as possible.
std::pair<Eigen::Vector3d, Eigen::Vector3d> planeBasis(const Eigen::Vector3d& n) {
  Eigen::Vector3d u = Eigen::Vector3d::UnitX() - n.x() * n;
  if (u.norm() < 1e-6) u = Eigen::Vector3d::UnitY() - n.y() * n;
  u.normalize();
  return {u, n.cross(u)};
}

/// Applies the sign rule of ObjectModel::axis1.
Eigen::Vector3d canonicalSign(Eigen::Vector3d a) {
  if (a.x() < -1e-9 || (std::abs(a.x()) <= 1e-9 && a.y() < 0)) a = -a;
  return a;
}

/// Direction of the longer side of the minimum-area rectangle around a convex polygon.
Eigen::Vector3d minAreaRectangleAxis(const std::vector<Eigen::Vector3d>& polygon,
                                     const Eigen::Vector3d& n) {
  double best_area = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_axis = Eigen::Vector3d::UnitX();
  const size_t m = polygon.size();
  for (size_t i = 0; i < m; ++i) {
    Eigen::Vector3d e = polygon[(i + 1) % m] - polygon[i];
    e -= e.dot(n) * n;
    if (e.norm() < 1e-12) continue;
    e.normalize();
    const Eigen::Vector3d f = n.cross(e);
    double emin = 1e300, emax = -1e300, fmin = 1e300, fmax = -1e300;
    for (const auto& p : polygon) {
      emin = std::min(emin, p.dot(e)), emax = std::max(emax, p.dot(e));
      fmin = std::min(fmin, p.dot(f)), fmax = std::max(fmax, p.dot(f));
    }
    const double area = (emax - emin) * (fmax - fmin);
    // Prefer strictly smaller areas so the choice is stable under tiny numeric differences.
    if (area < best_area * (1.0 - 1e-9)) {
      best_area = area;
      best_axis = (emax - emin) >= (fmax - fmin) ? e : f;
    }
  }
  return best_axis;
}

}  // namespace

bool TablePlane::containsProjection(const Eigen::Vector3d& p, double margin) const {
  if (outline.size() < 3) return true;
  const Eigen::Vector3d q = project(p);
  const size_t m = outline.size();
  for (size_t i = 0; i < m; ++i) {
    const Eigen::Vector3d e = outline[(i + 1) % m] - outline[i];
    const double len = e.norm();
    if (len < 1e-12) continue;
    // Inward distance from the edge line (outline is counter-clockwise about the normal).
    const double inward = normal.cross(e).dot(q - outline[i]) / len;
    if (inward < margin) return false;
  }
  return true;
}

bool footprintContains(const ObjectModel& model, const TablePlane& table,
                       const Eigen::Vector3d& p) {
  const auto& poly = model.footprint;
  if (poly.size() < 3) return false;
  const Eigen::Vector3d q = table.project(p);
  const size_t m = poly.size();
  for (size_t i = 0; i < m; ++i) {
    const Eigen::Vector3d e = poly[(i + 1) % m] - poly[i];
    if (table.normal.dot(e.cross(q - poly[i])) < -1e-12) return false;
  }
  return true;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> principalDirections(
    const std::vector<Eigen::Vector3d>& projected, const std::vector<Eigen::Vector3d>& footprint,
    const TablePlane& table, double isotropy_ratio) {
  const Eigen::Vector3d& n = table.normal;
  const auto [u, v] = planeBasis(n);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : projected) mean += Eigen::Vector2d(p.dot(u), p.dot(v));
  mean /= static_cast<double>(projected.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : projected) {
    const Eigen::Vector2d q = Eigen::Vector2d(p.dot(u), p.dot(v)) - mean;
    cov += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d ev = eig.eigenvalues();  // ascending
  Eigen::Vector3d axis1;
  if (ev(1) > 0 && ev(0) / ev(1) <= isotropy_ratio) {
    const Eigen::Vector2d a = eig.eigenvectors().col(1);
    axis1 = (a.x() * u + a.y() * v).normalized();
  } else {
    axis1 = minAreaRectangleAxis(footprint, n);
  }
  axis1 = canonicalSign(axis1);
  return {axis1, n.cross(axis1)};
}

std::optional<ObjectModel> buildObjectModel(const std::string& name,
                                            std::vector<Eigen::Vector3d> top_points,
                                            const TablePlane& table, std::string* why,
                                            const std::vector<Eigen::Vector3d>* hull_candidates) {
  auto fail = [&](const std::string& reason) -> std::optional<ObjectModel> {
    if (why) *why = reason;
    return std::nullopt;
  };
  if (top_points.size() < 3) return fail("fewer than 3 surface points");
  double max_height = 0.0;
  for (const auto& p : top_points) {
    if (!p.allFinite()) return fail("a surface point is not finite");
    max_height = std::max(max_height, table.signedDistance(p));
  }
  if (max_height < 1e-6) return fail("no surface point above the table");

  ObjectModel m;
  m.name = name;
  m.top_points = std::move(top_points);
  m.projected_points.reserve(m.top_points.size());
  for (const auto& p : m.top_points) m.projected_points.push_back(table.project(p));

  // Footprint: 2D hull of the projection, in plane coordinates, lifted back onto the plane.
  const auto [u, v] = planeBasis(table.normal);
  const Eigen::Vector3d origin = -table.d * table.normal;
  // A midpoint of two points projects to the midpoint of their projections, so the hull
  // candidates serve the 2D hull as well.
  const std::vector<Eigen::Vector3d>& outline_input =
      hull_candidates ? *hull_candidates : m.top_points;
  std::vector<Eigen::Vector2d> flat;
  flat.reserve(outline_input.size());
  for (const auto& top : outline_input) {
    const Eigen::Vector3d p = table.project(top);
    flat.emplace_back((p - origin).dot(u), (p - origin).dot(v));
  }
  std::string hull_why;
  const auto hull2d = convexHull2d(flat, &hull_why);
  if (hull2d.empty()) return fail("table footprint is degenerate: " + hull_why);
  for (const auto& q : hull2d) m.footprint.push_back(origin + q.x() * u + q.y() * v);

  // 3D hull of the surface and its projection (thesis Fig. 4.29): only the footprint's corners
  // are needed from the projection, which keeps the hull small.
  std::vector<Eigen::Vector3d> hull_input = hull_candidates ? *hull_candidates : m.top_points;
  hull_input.insert(hull_input.end(), m.footprint.begin(), m.footprint.end());
  m.hull = convexHull(hull_input, &hull_why);
  if (m.hull.empty()) return fail("3D hull is degenerate: " + hull_why);

  Eigen::Vector3d sum_top = Eigen::Vector3d::Zero(), sum_proj = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < m.top_points.size(); ++i) {
    sum_top += m.top_points[i];
    sum_proj += m.projected_points[i];
  }
  const double count = static_cast<double>(m.top_points.size());
  m.top_centroid = sum_top / count;
  m.centroid = (sum_top + sum_proj) / (2.0 * count);

  std::tie(m.axis1, m.axis2) = principalDirections(m.projected_points, m.footprint, table);

  Eigen::Matrix3d axes;
  axes << m.axis1, m.axis2, table.normal;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (const auto& p : m.hull.vertices) {
    const Eigen::Vector3d q = axes.transpose() * p;
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  m.box.pose = Pose::Identity();
  m.box.pose.linear() = axes;
  m.box.pose.translation() = axes * (0.5 * (lo + hi));
  m.box.size = hi - lo;
  return m;
}

}  // namespace tableclear
