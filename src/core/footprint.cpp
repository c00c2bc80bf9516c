#include "tableclear/core/footprint.hpp"

#include <algorithm>
#include <cstddef>

namespace tableclear {
namespace {

bool insideConvex(const std::vector<Eigen::Vector3d>& poly, double x, double y) {
  if (poly.size() < 3) return false;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector3d& p = poly[i];
    const Eigen::Vector3d& q = poly[(i + 1) % poly.size()];
    if ((q.x() - p.x()) * (y - p.y()) - (q.y() - p.y()) * (x - p.x()) < 0) return false;
  }
  return true;
}

}  // namespace

double footprintIoU(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                    double cell_m) {
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const auto* poly : {&a, &b}) {
    for (const auto& p : *poly) {
      x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), y0 = std::min(y0, p.y()),
      y1 = std::max(y1, p.y());
    }
  }
  long inter = 0, uni = 0;
  for (double x = x0 + cell_m / 2; x < x1; x += cell_m) {
    for (double y = y0 + cell_m / 2; y < y1; y += cell_m) {
      const bool in_a = insideConvex(a, x, y), in_b = insideConvex(b, x, y);
      inter += in_a && in_b;
      uni += in_a || in_b;
    }
  }
  return uni == 0 ? 0.0 : static_cast<double>(inter) / static_cast<double>(uni);
}

}  // namespace tableclear
