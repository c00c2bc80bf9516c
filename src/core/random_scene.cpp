#include "tableclear/core/random_scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "planar_layout.hpp"

#include "tableclear/core/error.hpp"

namespace tableclear {
namespace {

using planar::contactDistance;
using planar::corners;
using planar::Footprint;
using planar::overlap;
using planar::Uniform;

/// The camera of ClutterSceneOptions, ready to project scene points.
struct View {
  Pose scene_to_camera;
  CameraIntrinsics k;
  double margin_px;
  explicit View(const ClutterSceneOptions& o)
      : scene_to_camera(cameraPose(o.camera).inverse()),
        k(CameraIntrinsics::fromFovy(o.camera.width, o.camera.height, o.camera.fovy_deg)),
        margin_px(o.view_margin_px) {}
  bool sees(const Eigen::Vector3d& p) const {
    return k.projectsInside(scene_to_camera * p, margin_px);
  }
};

/// Inside the region, the reach circle and the view, from `bottom` to `top` (z).
bool insideRegion(const Footprint& f, double bottom, double top, const ClutterSceneOptions& o,
                  const View& view) {
  for (const Eigen::Vector2d& c : corners(f)) {
    if ((c.array() < o.region_min.array()).any() || (c.array() > o.region_max.array()).any())
      return false;
    if (c.norm() > o.reach_radius_m) return false;
    if (!view.sees({c.x(), c.y(), bottom}) || !view.sees({c.x(), c.y(), top})) return false;
  }
  return true;
}

struct Item {
  SceneObject object;
  Footprint footprint;
  double height = 0.0;
  bool carries = false;  ///< something stands on it
};

double massOf(double volume_m3, const ClutterSceneOptions& o) {
  return std::clamp(700.0 * volume_m3, o.mass_min_kg, o.mass_max_kg);
}

/// A box or a cylinder with the options' sizes; its footprint centre still unset.
Item randomItem(Uniform& u, const ClutterSceneOptions& o) {
  Item it;
  SceneObject& obj = it.object;
  obj.rgba = {u(0.2, 1.0), u(0.2, 1.0), u(0.2, 1.0), 1.0};
  const double across = u(o.across_min_m, o.across_max_m);
  const double length = u(std::max(o.length_min_m, across), std::max(o.length_max_m, across));
  if (u(0, 1) < o.cylinder_probability) {
    obj.shape = ShapeType::kCylinder;
    obj.radius = 0.5 * across;
    obj.length = length;
    it.footprint.half = Eigen::Vector2d::Constant(obj.radius);
    it.height = length;
    obj.mass = massOf(M_PI * obj.radius * obj.radius * length, o);
  } else {
    obj.shape = ShapeType::kBox;
    const double height = u(0.03, std::max(0.03, std::min(across, 0.07)));
    obj.size = {across, length, height};
    it.footprint.half = 0.5 * obj.size.head<2>();
    it.height = height;
    obj.mass = massOf(across * length * height, o);
  }
  it.footprint.yaw = u(-M_PI, M_PI);
  return it;
}

/// Puts `it` against a random earlier table object (or near the middle of the region when there
/// is none) where it keeps min_gap_m from all; false when max_attempts run out.
bool placeOnTable(Uniform& u, const ClutterSceneOptions& o, const View& view,
                  std::vector<Item>& table, Item it) {
  const Eigen::Vector2d lo = o.region_min, hi = o.region_max, mid = 0.5 * (lo + hi);
  for (int attempt = 0; attempt < o.max_attempts; ++attempt) {
    if (table.empty()) {
      it.footprint.center = mid + Eigen::Vector2d(u(-0.25, 0.25) * (hi.x() - lo.x()),
                                                  u(-0.25, 0.25) * (hi.y() - lo.y()));
    } else {
      const Footprint& anchor =
          table[static_cast<size_t>(u.index(static_cast<int>(table.size())))].footprint;
      const double angle = u(-M_PI, M_PI);
      const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
      it.footprint.yaw = u(-M_PI, M_PI);
      const double gap = u(o.min_gap_m, o.max_gap_m);
      it.footprint.center = anchor.center + contactDistance(it.footprint, anchor, dir, gap) * dir;
    }
    if (!insideRegion(it.footprint, 0.0, it.height, o, view)) continue;
    const bool free = std::none_of(table.begin(), table.end(), [&](const Item& other) {
      return overlap(it.footprint, other.footprint, o.min_gap_m);
    });
    if (!free) continue;
    table.push_back(it);
    return true;
  }
  return false;
}

/// One layout attempt; false when an object found no place.
bool layout(Uniform& u, const ClutterSceneOptions& o, std::vector<Item>& table,
            std::vector<Item>& stacked) {
  const View view(o);
  const int n_stacked = static_cast<int>(std::lround(o.stack_fraction * o.objects));
  for (int i = 0; i < o.objects - n_stacked; ++i) {
    if (!placeOnTable(u, o, view, table, randomItem(u, o))) return false;
  }
  // Stacks: a box on a box that carries nothing, inside its top.
  for (int i = 0; i < n_stacked; ++i) {
    std::vector<int> bases;
    for (int k = 0; k < static_cast<int>(table.size()); ++k) {
      const Item& b = table[static_cast<size_t>(k)];
      if (b.object.shape == ShapeType::kBox && !b.carries &&
          2 * b.footprint.half.x() >= o.across_min_m + 0.005 &&
          2 * b.footprint.half.y() >= std::max(o.length_min_m, o.across_min_m) + 0.005) {
        bases.push_back(k);
      }
    }
    if (bases.empty()) break;  // the rest go on the table below
    Item& base = table[static_cast<size_t>(
        bases[static_cast<size_t>(u.index(static_cast<int>(bases.size())))])];
    Item it;
    it.object.rgba = {u(0.2, 1.0), u(0.2, 1.0), u(0.2, 1.0), 1.0};
    it.object.shape = ShapeType::kBox;
    const double across = u(o.across_min_m, 2 * base.footprint.half.x() - 0.005);
    const double length =
        u(std::max(o.length_min_m, across), std::max(2 * base.footprint.half.y() - 0.005, across));
    const double height = u(0.03, std::max(0.03, std::min(across, 0.07)));
    it.object.size = {across, length, height};
    it.object.mass = massOf(across * length * height, o);
    it.footprint.half = 0.5 * it.object.size.head<2>();
    it.footprint.yaw = base.footprint.yaw;
    const Eigen::Vector2d slack = base.footprint.half - it.footprint.half;
    it.footprint.center =
        base.footprint.center +
        base.footprint.axes() * Eigen::Vector2d(u(-0.5, 0.5) * slack.x(), u(-0.5, 0.5) * slack.y());
    it.height = base.height;  // its bottom
    if (!insideRegion(it.footprint, base.height, base.height + height, o, view)) {
      base.carries = true;  // not this base again; this object tries the next one
      --i;
      continue;
    }
    base.carries = true;
    stacked.push_back(it);
  }
  // Stacked objects that found no base go on the table like the others.
  while (static_cast<int>(table.size() + stacked.size()) < o.objects) {
    if (!placeOnTable(u, o, view, table, randomItem(u, o))) return false;
  }
  return true;
}

}  // namespace

void ClutterSceneOptions::validate() const {
  auto bad = [](const std::string& what) { throw InvalidArgument("ClutterSceneOptions: " + what); };
  if (objects < 1 || objects > 64) bad("objects must be in 1..64, got " + std::to_string(objects));
  if (!(stack_fraction >= 0.0 && stack_fraction <= 0.5))
    bad("stack_fraction must be in [0, 0.5], got " + std::to_string(stack_fraction));
  if (!(cylinder_probability >= 0.0 && cylinder_probability <= 1.0))
    bad("cylinder_probability must be in [0, 1]");
  if (!(across_min_m > 0.0 && across_min_m <= across_max_m))
    bad("need 0 < across_min_m <= across_max_m");
  if (!(length_min_m > 0.0 && length_min_m <= length_max_m))
    bad("need 0 < length_min_m <= length_max_m");
  if (!(mass_min_kg > 0.0 && mass_min_kg <= mass_max_kg))
    bad("need 0 < mass_min_kg <= mass_max_kg");
  if (!(min_gap_m >= 0.0 && min_gap_m <= max_gap_m)) bad("need 0 <= min_gap_m <= max_gap_m");
  if (!((region_min.array() < region_max.array()).all()))
    bad("region_min must be below region_max");
  if (!(reach_radius_m > 0.0)) bad("reach_radius_m must be > 0");
  if (!(view_margin_px >= 0.0)) bad("view_margin_px must be >= 0");
  if (max_attempts < 1) bad("max_attempts must be >= 1");
}

Scene generateClutteredScene(std::uint32_t seed, const ClutterSceneOptions& o) {
  o.validate();
  Uniform u(seed);
  std::vector<Item> table, stacked;
  bool ok = false;
  for (int tries = 0; tries < 20 && !ok; ++tries) {
    table.clear();
    stacked.clear();
    ok = layout(u, o, table, stacked);
  }
  if (!ok) {
    throw std::runtime_error("generateClutteredScene: no room for " + std::to_string(o.objects) +
                             " objects in the region after 20 layouts (seed " +
                             std::to_string(seed) + ")");
  }
  Scene scene;
  scene.camera = o.camera;
  scene.name = "clutter" + std::to_string(o.objects) + "_seed" + std::to_string(seed);
  if (o.stack_fraction > 0)
    scene.name += "_stack" + std::to_string(std::lround(100 * o.stack_fraction));
  if (o.across_min_m != ClutterSceneOptions{}.across_min_m) {
    scene.name += "_min" + std::to_string(std::lround(1000 * o.across_min_m)) + "mm";
  }
  auto add = [&](Item& it, double bottom) {
    it.object.name = "obj" + std::to_string(scene.objects.size());
    const double h = it.object.shape == ShapeType::kBox ? it.object.size.z() : it.object.length;
    it.object.pose =
        poseFromXyzRpy({it.footprint.center.x(), it.footprint.center.y(), bottom + 0.5 * h},
                       {0, 0, it.object.shape == ShapeType::kBox ? it.footprint.yaw : 0.0});
    scene.objects.push_back(it.object);
  };
  for (Item& it : table) add(it, 0.0);
  for (Item& it : stacked) add(it, it.height);
  return scene;
}

Scene randomClutteredScene(int count, std::uint32_t seed, const RandomSceneOptions& o) {
  std::mt19937 rng(seed);
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  Scene scene;
  const double side = std::sqrt(o.area_per_object_m2 * std::max(count, 1));
  std::vector<Footprint> placed;  // objects standing on the table
  std::vector<double> top;        // their heights
  std::vector<char> covered;      // already carries an object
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
      const int base =
          std::uniform_int_distribution<int>(0, static_cast<int>(placed.size()) - 1)(rng);
      const Footprint& b = placed[static_cast<size_t>(base)];
      if (!covered[static_cast<size_t>(base)] && b.half.minCoeff() > 0.022) {
        obj.size.x() = std::min(obj.size.x(), 2 * b.half.minCoeff() - 0.005);
        obj.size.y() = std::min(obj.size.y(), 2 * b.half.maxCoeff() - 0.005);
        obj.size.x() = std::max(obj.size.x(), 0.035);
        obj.pose = poseFromXyzRpy(
            {b.center.x(), b.center.y(), top[static_cast<size_t>(base)] + 0.5 * obj.size.z()},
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
