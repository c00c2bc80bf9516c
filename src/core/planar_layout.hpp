#pragma once
// Rectangles on the table and the random numbers the scene generators place them with
// (random_scene.cpp, benchmark_scenes.cpp). Internal to core.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace tableclear::planar {

/// Footprint of an object on the table: centre, half extents and yaw of a rectangle.
struct Footprint {
  Eigen::Vector2d center;
  Eigen::Vector2d half;
  double yaw;
  Eigen::Matrix2d axes() const {
    Eigen::Matrix2d r;
    r << std::cos(yaw), -std::sin(yaw), std::sin(yaw), std::cos(yaw);
    return r;
  }
};

/// Separating-axis test for two rectangles grown by `gap`.
inline bool overlap(const Footprint& a, const Footprint& b, double gap) {
  const Eigen::Matrix2d ra = a.axes(), rb = b.axes();
  const Eigen::Vector2d t = b.center - a.center;
  for (const Eigen::Matrix2d* r : {&ra, &rb}) {
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector2d axis = r->col(k);
      const double pa =
          a.half.x() * std::abs(ra.col(0).dot(axis)) + a.half.y() * std::abs(ra.col(1).dot(axis));
      const double pb =
          b.half.x() * std::abs(rb.col(0).dot(axis)) + b.half.y() * std::abs(rb.col(1).dot(axis));
      if (std::abs(t.dot(axis)) > pa + pb + gap) return false;
    }
  }
  return true;
}

/// Uniform numbers from mt19937's raw output (its sequence is fixed by the standard; the
/// standard distributions are not).
class Uniform {
 public:
  explicit Uniform(std::uint32_t seed) : rng_(seed) {}
  double operator()(double lo, double hi) {
    const double u = static_cast<double>(rng_() >> 5) * (1.0 / 134217728.0);  // [0, 1)
    return lo + (hi - lo) * u;
  }
  int index(int n) {
    return std::min(n - 1, static_cast<int>((*this)(0.0, static_cast<double>(n))));
  }

 private:
  std::mt19937 rng_;
};

inline std::array<Eigen::Vector2d, 4> corners(const Footprint& f) {
  const Eigen::Matrix2d r = f.axes();
  std::array<Eigen::Vector2d, 4> out;
  int k = 0;
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-1.0, 1.0})
      out[static_cast<size_t>(k++)] =
          f.center + r * Eigen::Vector2d(sx * f.half.x(), sy * f.half.y());
  }
  return out;
}

/// Smallest distance s along `dir` from `anchor`'s centre at which `f` keeps `gap` from it
/// (bisection: the positions within `gap` of a convex footprint form an interval along a ray).
inline double contactDistance(Footprint f, const Footprint& anchor, const Eigen::Vector2d& dir,
                              double gap) {
  double lo = 0.0, hi = anchor.half.norm() + f.half.norm() + gap + 0.01;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    f.center = anchor.center + mid * dir;
    (overlap(f, anchor, gap) ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace tableclear::planar
