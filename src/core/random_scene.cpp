#include "tableclear/core/random_scene.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace tableclear {
namespace {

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
bool overlap(const Footprint& a, const Footprint& b, double gap) {
  const Eigen::Matrix2d ra = a.axes(), rb = b.axes();
  const Eigen::Vector2d t = b.center - a.center;
  for (const Eigen::Matrix2d* r : {&ra, &rb}) {
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector2d axis = r->col(k);
      const double pa = a.half.x() * std::abs(ra.col(0).dot(axis)) + a.half.y() * std::abs(ra.col(1).dot(axis));
      const double pb = b.half.x() * std::abs(rb.col(0).dot(axis)) + b.half.y() * std::abs(rb.col(1).dot(axis));
      if (std::abs(t.dot(axis)) > pa + pb + gap) return false;
    }
  }
  return true;
}

}  // namespace

Scene randomClutteredScene(int count, std::uint32_t seed, const RandomSceneOptions& o) {
  std::mt19937 rng(seed);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  Scene scene;
  const double side = std::sqrt(o.area_per_object_m2 * std::max(count, 1));
  std::vector<Footprint> placed;             // objects standing on the table
  std::vector<double> top;                   // their heights
  std::vector<char> covered;                 // already carries an object
  for (int i = 0; i < count; ++i) {
    SceneObject obj;
    obj.name = "obj" + std::to_string(i);
    obj.rgba = {uniform(0.2, 1.0), uniform(0.2, 1.0), uniform(0.2, 1.0), 1.0};
    const bool is_cylinder = uniform(0, 1) < o.cylinder_probability;
    Footprint fp;
    double height;
    if (is_cylinder) {
      obj.shape = ShapeType::kCylinder;
      obj.radius = uniform(0.02, 0.033);
      obj.length = uniform(0.05, 0.12);
      fp.half = Eigen::Vector2d::Constant(obj.radius);
      height = obj.length;
    } else {
      obj.shape = ShapeType::kBox;
      obj.size = {uniform(0.04, 0.065), uniform(0.05, 0.16), uniform(0.03, 0.08)};
      fp.half = 0.5 * obj.size.head<2>();
      height = obj.size.z();
    }
    fp.yaw = uniform(-M_PI, M_PI);

    bool done = false;
    // A stack: a small box on a free earlier box, inside its top.
    if (!is_cylinder && !placed.empty() && uniform(0, 1) < o.stack_probability) {
      const int base = std::uniform_int_distribution<int>(0, static_cast<int>(placed.size()) - 1)(rng);
      const Footprint& b = placed[static_cast<size_t>(base)];
      if (!covered[static_cast<size_t>(base)] && b.half.minCoeff() > 0.022) {
        obj.size.x() = std::min(obj.size.x(), 2 * b.half.minCoeff() - 0.005);
        obj.size.y() = std::min(obj.size.y(), 2 * b.half.maxCoeff() - 0.005);
        obj.size.x() = std::max(obj.size.x(), 0.035);
        obj.pose = poseFromXyzRpy({b.center.x(), b.center.y(), top[static_cast<size_t>(base)] + 0.5 * obj.size.z()},
                                  {0, 0, b.yaw});
        covered[static_cast<size_t>(base)] = 1;
        done = true;
      }
    }
    for (int attempt = 0; !done && attempt < o.max_attempts; ++attempt) {
      fp.center = o.center + Eigen::Vector2d(uniform(-0.5, 0.5), uniform(-0.5, 0.5)) * side;
      bool free = true;
      for (const auto& other : placed) {
        if (overlap(fp, other, o.min_gap_m)) {
          free = false;
          break;
        }
      }
      if (!free) continue;
      obj.pose = poseFromXyzRpy({fp.center.x(), fp.center.y(), 0.5 * height}, {0, 0, fp.yaw});
      placed.push_back(fp);
      top.push_back(height);
      covered.push_back(0);
      done = true;
    }
    if (done) scene.objects.push_back(obj);
  }
  scene.name = "random" + std::to_string(count) + "_seed" + std::to_string(seed);
  if (static_cast<int>(scene.objects.size()) < count) {
    scene.name += "_only" + std::to_string(scene.objects.size());
  }
  return scene;
}

}  // namespace tableclear
