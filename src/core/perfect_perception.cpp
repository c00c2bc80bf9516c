#include "tableclear/core/perfect_perception.hpp"

#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>

#include "tableclear/core/error.hpp"
#include "tableclear/core/raycast.hpp"

namespace tableclear {

void PerfectPerceptionOptions::validate() const {
  if (!(grid_step_m > 1e-4 && grid_step_m < 0.1)) {
    throw InvalidArgument("PerfectPerceptionOptions::grid_step_m must be in (1e-4, 0.1) m, got " +
                          std::to_string(grid_step_m));
  }
  if (min_points < 3) {
    throw InvalidArgument("PerfectPerceptionOptions::min_points must be >= 3, got " +
                          std::to_string(min_points));
  }
}

PerfectPerceptionResult perceiveGroundTruth(const Scene& scene,
                                            const PerfectPerceptionOptions& options) {
  options.validate();
  PerfectPerceptionResult result;
  const Eigen::Vector2d lo = scene.table.center - 0.5 * scene.table.size;
  const Eigen::Vector2d hi = scene.table.center + 0.5 * scene.table.size;
  result.table.outline = {
      {lo.x(), lo.y(), 0}, {hi.x(), lo.y(), 0}, {hi.x(), hi.y(), 0}, {lo.x(), hi.y(), 0}};

  const SceneRaycaster caster(scene);
  const int n = caster.size();
  const double step = options.grid_step_m;
  const Eigen::Vector3d down(0, 0, -1);
  // Points less than this above the table are the table (a camera could not tell them apart).
  constexpr double kMinHeight = 1e-4;

  std::vector<std::vector<Eigen::Vector3d>> seen(static_cast<size_t>(n));
  // Grid cell of each seen point, for the hull pre-filter below.
  std::vector<std::unordered_map<std::int64_t, double>> heights(static_cast<size_t>(n));
  auto cellKey = [](long ix, long iy) {
    return (static_cast<std::int64_t>(ix) << 32) ^ (iy & 0xffffffff);
  };
  for (int i = 0; i < n; ++i) {
    const auto& b = caster.bounds(i);
    if (b.max().z() < kMinHeight) continue;
    const double ray_z = b.max().z() + 1.0;
    // Rays on the global grid ((k + ½)·step) that fall inside this object's bounds: every
    // object is sampled by the same rays, as by one camera.
    const long ix0 = std::lround(std::ceil(b.min().x() / step - 0.5));
    const long ix1 = std::lround(std::floor(b.max().x() / step - 0.5));
    const long iy0 = std::lround(std::ceil(b.min().y() / step - 0.5));
    const long iy1 = std::lround(std::floor(b.max().y() / step - 0.5));
    for (long ix = ix0; ix <= ix1; ++ix) {
      for (long iy = iy0; iy <= iy1; ++iy) {
        const Eigen::Vector3d origin((static_cast<double>(ix) + 0.5) * step,
                                     (static_cast<double>(iy) + 0.5) * step, ray_z);
        const auto own = caster.castObject(i, origin, down);
        if (!own) continue;
        const double z = ray_z - *own;
        if (z < kMinHeight) continue;
        // Occluded if another object is hit first.
        bool occluded = false;
        for (int j = 0; j < n && !occluded; ++j) {
          if (j == i) continue;
          const auto& bj = caster.bounds(j);
          if (bj.max().z() <= z || origin.x() < bj.min().x() || origin.x() > bj.max().x() ||
              origin.y() < bj.min().y() || origin.y() > bj.max().y()) {
            continue;
          }
          const auto other = caster.castObject(j, origin, down);
          occluded = other && *other < *own;
        }
        if (!occluded) {
          seen[static_cast<size_t>(i)].emplace_back(origin.x(), origin.y(), z);
          heights[static_cast<size_t>(i)].emplace(cellKey(ix, iy), z);
        }
      }
    }
  }

  for (int i = 0; i < n; ++i) {
    const std::string& name = scene.objects[static_cast<size_t>(i)].name;
    auto& points = seen[static_cast<size_t>(i)];
    if (static_cast<int>(points.size()) < options.min_points) {
      result.unseen.push_back(name + ": " + std::to_string(points.size()) +
                              " points seen from above (hidden or too small)");
      continue;
    }
    // A point midway between its two grid neighbours (along x or y, same slope) is no hull
    // vertex: leaving such points out is exact, and turns the thousands of points of a flat top
    // into its outline, which makes the hull several times cheaper.
    const auto& h = heights[static_cast<size_t>(i)];
    auto heightAt = [&](long ix, long iy, double* z) {
      const auto it = h.find(cellKey(ix, iy));
      if (it == h.end()) return false;
      *z = it->second;
      return true;
    };
    std::vector<Eigen::Vector3d> candidates;
    for (const auto& p : points) {
      const long ix = std::lround(p.x() / step - 0.5), iy = std::lround(p.y() / step - 0.5);
      double a, b;
      const bool midpoint_x = heightAt(ix - 1, iy, &a) && heightAt(ix + 1, iy, &b) &&
                              std::abs(a + b - 2 * p.z()) < 1e-12;
      const bool midpoint_y = heightAt(ix, iy - 1, &a) && heightAt(ix, iy + 1, &b) &&
                              std::abs(a + b - 2 * p.z()) < 1e-12;
      if (!midpoint_x && !midpoint_y) candidates.push_back(p);
    }
    std::string why;
    auto model = buildObjectModel(name, std::move(points), result.table, &why, &candidates);
    if (!model) {
      result.unseen.push_back(name + ": " + why);
      continue;
    }
    result.models.push_back(std::move(*model));
    result.model_to_scene.push_back(i);
  }
  return result;
}

}  // namespace tableclear
