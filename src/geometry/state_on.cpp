// on(A, B) (state_workspace.hpp): which perceived object stands on which, from their table
// projections, and where those say nothing, from their surfaces' heights and slopes.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Cholesky>

#include "state_workspace.hpp"

namespace tableclear::geometry::detail {
namespace {

/// Points of `a`'s table projection inside `b`'s footprint.
int projectedPointsInside(const ObjectModel& a, const ObjectModel& b, const TablePlane& table) {
  int count = 0;
  for (const auto& p : a.projected_points) count += footprintContains(b, table, p) ? 1 : 0;
  return count;
}

/// Points of `a`'s table projection that must fall inside another's footprint for on(a, ·).
double onThreshold(const Workspace& ws, int i) {
  return std::max<double>(
      ws.options.on_min_points,
      ws.options.on_min_fraction *
          static_cast<double>(ws.models[static_cast<size_t>(i)].projected_points.size()));
}

/// Median height above the table of `a`'s surface points over `b`'s footprint; nullopt when
/// none is there.
std::optional<double> medianHeightOver(const ObjectModel& a, const ObjectModel& b,
                                       const TablePlane& table) {
  std::vector<double> heights;
  for (const auto& p : a.top_points) {
    if (footprintContains(b, table, p)) heights.push_back(table.signedDistance(p));
  }
  if (heights.empty()) return std::nullopt;
  const auto mid = heights.begin() + static_cast<std::ptrdiff_t>(heights.size() / 2);
  std::nth_element(heights.begin(), mid, heights.end());
  return *mid;
}

/// Which of two objects whose table projections both fall inside the other's footprint is on
/// top: +1 a on b, -1 b on a, 0 neither. The one whose surface over the overlap is higher by
/// more than on_height_margin_m (a box leaning on a lower one covers part of its footprint and
/// reaches down to the table beside it, so both projections overlap the other's footprint).
int higherOverOverlap(const ObjectModel& a, const ObjectModel& b, const TablePlane& table,
                      const StateOptions& o) {
  const std::optional<double> ha = medianHeightOver(a, b, table);
  const std::optional<double> hb = medianHeightOver(b, a, table);
  if (!ha || !hb) return 0;
  if (*ha > *hb + o.on_height_margin_m) return 1;
  if (*hb > *ha + o.on_height_margin_m) return -1;
  return 0;
}

/// Distance on the table from `p` to a convex footprint (0 inside).
double distanceToFootprint(const Eigen::Vector3d& p, const ObjectModel& m,
                           const TablePlane& table) {
  if (footprintContains(m, table, p)) return 0.0;
  const Eigen::Vector3d q = table.project(p);
  double best = std::numeric_limits<double>::infinity();
  const auto& f = m.footprint;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Eigen::Vector3d a = f[i], ab = f[(i + 1) % f.size()] - a;
    const double t =
        ab.squaredNorm() > 0 ? std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (q - (a + t * ab)).norm());
  }
  return best;
}

/// Gradient of a model's surface: of the plane h = a·u + b·v + c fitted (least squares) to its
/// surface points' heights over the table, as the vector a·axis1 + b·axis2 on the table (its
/// norm is the tangent of the slope; zero when degenerate).
Eigen::Vector3d surfaceGradient(const ObjectModel& m, const TablePlane& table) {
  if (m.top_points.size() < 3) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d u = m.axis1, v = m.axis2;
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  const Eigen::Vector3d origin = m.top_points.front();
  for (const auto& p : m.top_points) {
    const Eigen::Vector3d row((p - origin).dot(u), (p - origin).dot(v), 1.0);
    ata += row * row.transpose();
    atb += row * table.signedDistance(p);
  }
  const Eigen::Vector3d x = ata.ldlt().solve(atb);
  if (!x.allFinite()) return Eigen::Vector3d::Zero();
  return x.x() * u + x.y() * v;
}

/// A rests on B's edge: the case the projections cannot decide because B is seen only where A
/// does not hide it, so that their footprints meet without overlapping (a box leaning on a
/// lower one, seen from above). A's surface is tilted by at least on_lean_min_tilt_deg, rising
/// towards B, and where it comes within on_lean_gap_m of B's footprint it is not below B's top
/// (90 % of those points above B's highest less on_height_margin_m): it rises to B and lies
/// on it, rather than standing beside it.
bool restsOnEdgeOf(const ObjectModel& a, const ObjectModel& b, const TablePlane& table,
                   const StateOptions& o) {
  const Eigen::Vector3d rise = surfaceGradient(a, table);
  if (!(o.on_lean_gap_m > 0) ||
      std::atan(rise.norm()) < o.on_lean_min_tilt_deg * EIGEN_PI / 180.0 ||
      rise.dot(b.centroid - a.centroid) <= 0.0) {
    return false;  // flat, or sloping down towards b
  }
  std::vector<double> near;
  for (const auto& p : a.top_points) {
    if (distanceToFootprint(p, b, table) <= o.on_lean_gap_m)
      near.push_back(table.signedDistance(p));
  }
  if (static_cast<int>(near.size()) < o.on_min_points) return false;
  double b_top = -std::numeric_limits<double>::infinity();
  for (const auto& p : b.top_points) b_top = std::max(b_top, table.signedDistance(p));
  const auto p10 = near.begin() + static_cast<std::ptrdiff_t>(near.size() / 10);
  std::nth_element(near.begin(), p10, near.end());
  return *p10 >= b_top - o.on_height_margin_m;
}

}  // namespace

/// on(A, B), from the table projections (thesis §4.4.3): appends the facts to `on`, in pair
/// order, and returns who stands on whom. Where the thesis's rule says nothing because each
/// projection falls inside the other's footprint, the height over the overlap decides
/// (higherOverOverlap); where neither projection falls inside the other's footprint, a tilted
/// object rising to the other's edge rests on it (restsOnEdgeOf).
Supports onFacts(const Workspace& ws, std::vector<symbolic::On>* on) {
  const int n = ws.size();
  Supports supports(static_cast<size_t>(n), std::vector<char>(static_cast<size_t>(n), 0));
  const double gap = std::max(0.0, ws.options.on_lean_gap_m);
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const auto& ba = ws.bounds[static_cast<size_t>(a)];
      const auto& bb = ws.bounds[static_cast<size_t>(b)];
      if (ba.min().x() > bb.max().x() + gap || bb.min().x() > ba.max().x() + gap ||
          ba.min().y() > bb.max().y() + gap || bb.min().y() > ba.max().y() + gap) {
        continue;
      }
      const auto& ma = ws.models[static_cast<size_t>(a)];
      const auto& mb = ws.models[static_cast<size_t>(b)];
      const bool a_over_b = projectedPointsInside(ma, mb, ws.table) >= onThreshold(ws, a);
      const bool b_over_a = projectedPointsInside(mb, ma, ws.table) >= onThreshold(ws, b);
      int top = a_over_b && !b_over_a ? 1 : (b_over_a && !a_over_b ? -1 : 0);
      if (a_over_b && b_over_a) top = higherOverOverlap(ma, mb, ws.table, ws.options);
      if (!a_over_b && !b_over_a) {
        const bool a_on_b = restsOnEdgeOf(ma, mb, ws.table, ws.options);
        const bool b_on_a = restsOnEdgeOf(mb, ma, ws.table, ws.options);
        top = a_on_b && !b_on_a ? 1 : (b_on_a && !a_on_b ? -1 : 0);
      }
      if (top > 0) {
        on->push_back({a, b});
        supports[static_cast<size_t>(a)][static_cast<size_t>(b)] = 1;
      } else if (top < 0) {
        on->push_back({b, a});
        supports[static_cast<size_t>(b)][static_cast<size_t>(a)] = 1;
      }
    }
  }
  return supports;
}

}  // namespace tableclear::geometry::detail
