#include "tableclear/core/footprint.hpp"

#include <algorithm>
#include <cstddef>
#include <utility>

namespace tableclear {
namespace {

std::vector<Eigen::Vector2d> counterClockwise(std::vector<Eigen::Vector2d> p) {
  if (signedArea(p) < 0) std::reverse(p.begin(), p.end());
  return p;
}

}  // namespace

std::vector<Eigen::Vector2d> polygonFromAbove(const std::vector<Eigen::Vector3d>& footprint) {
  std::vector<Eigen::Vector2d> p;
  p.reserve(footprint.size());
  for (const auto& q : footprint) p.push_back(q.head<2>());
  return counterClockwise(std::move(p));
}

double signedArea(const std::vector<Eigen::Vector2d>& polygon) {
  if (polygon.size() < 3) return 0.0;
  double twice = 0.0;
  for (std::size_t i = 0, n = polygon.size(); i < n; ++i) {
    const Eigen::Vector2d& u = polygon[i];
    const Eigen::Vector2d& v = polygon[(i + 1) % n];
    twice += u.x() * v.y() - u.y() * v.x();
  }
  return 0.5 * twice;
}

std::vector<Eigen::Vector2d> convexOverlap(std::vector<Eigen::Vector2d> a,
                                           std::vector<Eigen::Vector2d> b) {
  if (a.size() < 3 || b.size() < 3) return {};
  a = counterClockwise(std::move(a));
  b = counterClockwise(std::move(b));
  for (std::size_t k = 0; k < b.size() && !a.empty(); ++k) {
    const Eigen::Vector2d p = b[k], q = b[(k + 1) % b.size()];
    const auto side = [&](const Eigen::Vector2d& x) {  // > 0: left of p → q, inside b
      return (q.x() - p.x()) * (x.y() - p.y()) - (q.y() - p.y()) * (x.x() - p.x());
    };
    std::vector<Eigen::Vector2d> kept;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const Eigen::Vector2d& u = a[i];
      const Eigen::Vector2d& v = a[(i + 1) % a.size()];
      const double su = side(u), sv = side(v);
      if (su >= 0) kept.push_back(u);
      if ((su >= 0) != (sv >= 0)) kept.push_back(u + (v - u) * (su / (su - sv)));
    }
    a = std::move(kept);
  }
  if (signedArea(a) <= 0) a.clear();  // fewer than 3 vertices, or only touching
  return a;
}

double footprintIoU(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  if (a.size() < 3 || b.size() < 3) return 0.0;
  const std::vector<Eigen::Vector2d> pa = polygonFromAbove(a), pb = polygonFromAbove(b);
  const double inter = signedArea(convexOverlap(pa, pb));  // > 0, or 0 when empty
  const double uni = signedArea(pa) + signedArea(pb) - inter;
  return uni > 0 ? inter / uni : 0.0;
}

}  // namespace tableclear
