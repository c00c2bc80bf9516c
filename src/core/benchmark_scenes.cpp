#include "tableclear/core/benchmark_scenes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "planar_layout.hpp"
#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/error.hpp"

namespace tableclear {
namespace {

using planar::Footprint;
using planar::Uniform;

constexpr double kLeanAngleRad = 30.0 * M_PI / 180.0;

/// Objects placed as one: their poses in the group's frame (origin on the table, x along the
/// group's footprint axis), the footprint rectangle (half extents about that origin), and
/// whether the colours are already chosen (one colour for a touching row).
struct Group {
  std::vector<SceneObject> objects;
  Eigen::Vector2d half = Eigen::Vector2d::Zero();
  bool coloured = false;
};

SceneObject boxObject(const Eigen::Vector3d& size, const Pose& pose) {
  SceneObject o;
  o.shape = ShapeType::kBox;
  o.size = size;
  o.pose = pose;
  o.mass = std::clamp(700.0 * size.prod(), 0.05, 1.0);
  return o;
}

SceneObject cylinderObject(double radius, double length, const Pose& pose) {
  SceneObject o;
  o.shape = ShapeType::kCylinder;
  o.radius = radius;
  o.length = length;
  o.pose = pose;
  o.mass = std::clamp(700.0 * M_PI * radius * radius * length, 0.05, 1.0);
  return o;
}

Pose standing(double height, double yaw = 0.0, double bottom = 0.0) {
  return poseFromXyzRpy({0, 0, bottom + 0.5 * height}, {0, 0, yaw});
}

Group single(SceneObject o, const Eigen::Vector2d& half) {
  Group g;
  g.objects.push_back(std::move(o));
  g.half = half;
  return g;
}

/// A flat box (3–7 cm tall, 4–7 × 4–12 cm) or a standing cylinder (radius 2–3.5 cm, 5–12 cm).
Group ordinaryObject(Uniform& u) {
  if (u(0, 1) < 0.3) {
    const double r = u(0.02, 0.035), h = u(0.05, 0.12);
    return single(cylinderObject(r, h, standing(h)), {r, r});
  }
  const double across = u(0.04, 0.07), length = u(across, 0.12), height = u(0.03, 0.07);
  return single(boxObject({across, length, height}, standing(height)),
                {0.5 * across, 0.5 * length});
}

/// A box 10–25 cm tall (a carton) or a standing cylinder of radius 3–5 cm (a bottle or can).
Group tallObject(Uniform& u) {
  const double height = u(0.10, 0.25);
  if (u(0, 1) < 0.5) {
    const double r = u(0.03, 0.05);
    return single(cylinderObject(r, height, standing(height)), {r, r});
  }
  const double across = u(0.05, 0.09), length = u(across, 0.12);
  return single(boxObject({across, length, height}, standing(height)),
                {0.5 * across, 0.5 * length});
}

/// A cylinder lying on its side, its axis along the group's y.
Group toppledCylinder(Uniform& u) {
  const double r = u(0.02, 0.04), length = u(0.08, 0.20);
  return single(cylinderObject(r, length, poseFromXyzRpy({0, 0, r}, {M_PI / 2, 0, 0})),
                {r, 0.5 * length});
}

/// A box on a larger box, inside its top (at least 1 cm in from every edge: a thinner rim of the
/// base is a few pixels wide, too little to be an object), the same yaw.
Group stack(Uniform& u) {
  Group g;
  const double across = u(0.06, 0.10), length = u(across, 0.15), height = u(0.03, 0.07);
  g.objects.push_back(boxObject({across, length, height}, standing(height)));
  const double top_across = u(0.04, across - 0.02);
  const double top_length = u(std::min(top_across, length - 0.02), length - 0.02);
  const double top_height = u(0.03, 0.06);
  const double sx = 0.5 * (across - top_across) - 0.01, sy = 0.5 * (length - top_length) - 0.01;
  Pose top = standing(top_height, 0.0, height);
  top.translation().x() += u(-1, 1) * std::max(0.0, sx);
  top.translation().y() += u(-1, 1) * std::max(0.0, sy);
  g.objects.push_back(boxObject({top_across, top_length, top_height}, top));
  g.half = {0.5 * across, 0.5 * length};
  return g;
}

/// Two or three boxes of one height side by side along x, touching (no gap), their y lengths
/// free; they get one colour when placed.
Group touchingRow(Uniform& u, int n) {
  Group g;
  const double height = u(0.03, 0.07);
  std::vector<Eigen::Vector2d> sizes;
  double total = 0.0, widest = 0.0;
  for (int i = 0; i < n; ++i) {
    sizes.emplace_back(u(0.04, 0.07), u(0.05, 0.12));
    total += sizes.back().x();
    widest = std::max(widest, sizes.back().y());
  }
  double x = -0.5 * total;
  for (const Eigen::Vector2d& s : sizes) {
    Pose pose = standing(height);
    pose.translation().x() = x + 0.5 * s.x();
    x += s.x();
    g.objects.push_back(boxObject({s.x(), s.y(), height}, pose));
  }
  g.half = {0.5 * total, 0.5 * widest};
  g.coloured = true;
  return g;
}

/// The leaning box and its support. In the group frame the box (6 cm wide along y, 15 cm long,
/// 7 cm thick) rises along +x at 30°: the edge of its low end's bottom face lies on the table
/// at x = a, and its bottom face rests on the near top edge of the support (6 cm tall), which
/// is where that face reaches 6 cm: h / tan 30° beyond a. The box's lowest points are that
/// edge; the support touches it along one line: no interpenetration.
Group leaningPair(Uniform& u) {
  Group g;
  const double length = 0.15, width = 0.06, thick = 0.07, support_h = 0.06;
  const double c = std::cos(kLeanAngleRad), s = std::sin(kLeanAngleRad);
  const double support_depth = u(0.04, 0.06), support_width = u(0.08, 0.10);
  const double reach = support_h / std::tan(kLeanAngleRad);  // edge on the table → support
  // The footprint along x: from the low end's top edge (a − thick·s) to the support's far face.
  const double x_min = -thick * s, x_max = reach + support_depth;
  const double a = -0.5 * (x_min + x_max);  // centre the footprint on the origin
  const Eigen::Vector3d centre(a + 0.5 * length * c - 0.5 * thick * s, 0.0,
                               0.5 * length * s + 0.5 * thick * c);
  g.objects.push_back(
      boxObject({length, width, thick}, poseFromXyzRpy(centre, {0, -kLeanAngleRad, 0})));
  Pose support = standing(support_h);
  support.translation().x() = a + reach + 0.5 * support_depth;
  g.objects.push_back(boxObject({support_depth, support_width, support_h}, support));
  g.half = {0.5 * (x_max - x_min), 0.5 * std::max(width, support_width)};
  return g;
}

/// The category's own groups, then ordinary objects up to `n` objects in all (the last groups
/// of a category may be cut to fit n).
std::vector<Group> categoryGroups(const std::string& category, int n, Uniform& u) {
  std::vector<Group> groups;
  int count = 0;
  auto add = [&](Group g) {
    count += static_cast<int>(g.objects.size());
    groups.push_back(std::move(g));
  };
  if (category == "touching_same_colour") {
    add(touchingRow(u, n >= 3 && u(0, 1) < 0.5 ? 3 : 2));
    if (n - count >= 3 && u(0, 1) < 0.5) add(touchingRow(u, 2));
  } else if (category == "tall") {
    const int tall = std::min(n, 2 + u.index(3));
    for (int i = 0; i < tall; ++i) add(tallObject(u));
  } else if (category == "toppled") {
    const int lying = std::min(n, 1 + u.index(3));
    for (int i = 0; i < lying; ++i) add(toppledCylinder(u));
  } else if (category == "stacks") {
    add(stack(u));
    if (n - count >= 3 && u(0, 1) < 0.5) add(stack(u));
  } else if (category == "leaning") {
    add(leaningPair(u));
  }
  const bool mixed = category == "mixed";
  while (count < n) {
    const double p = u(0, 1);
    if (mixed && p < 0.12) {
      add(toppledCylinder(u));
    } else if (mixed && p < 0.22 && n - count >= 2) {
      add(stack(u));
    } else {
      add(ordinaryObject(u));
    }
  }
  return groups;
}

/// The benchmark cameras, ready to project scene points.
struct Views {
  std::vector<Pose> scene_to_camera;
  std::vector<Eigen::Vector3d> eye;
  std::vector<CameraIntrinsics> k;
  Views() {
    for (const auto& c : perceptionBenchmarkCameras()) {
      scene_to_camera.push_back(cameraPose(c.camera).inverse());
      eye.push_back(c.camera.xyz);
      k.push_back(CameraIntrinsics::fromFovy(c.camera.width, c.camera.height, c.camera.fovy_deg));
    }
  }
  bool sees(const Eigen::Vector3d& p, const BenchmarkSceneOptions& o) const {
    for (std::size_t i = 0; i < k.size(); ++i) {
      if ((p - eye[i]).norm() < o.min_range_m) return false;
      if (!k[i].projectsInside(scene_to_camera[i] * p, o.view_margin_px)) return false;
    }
    return true;
  }
};

/// Corners of an object's bounding box (a cylinder's: its circumscribed square prism).
std::array<Eigen::Vector3d, 8> boxCorners(const SceneObject& o) {
  const Eigen::Vector3d h = o.shape == ShapeType::kBox
                                ? Eigen::Vector3d(0.5 * o.size)
                                : Eigen::Vector3d(o.radius, o.radius, 0.5 * o.length);
  std::array<Eigen::Vector3d, 8> out;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d sign((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1);
    out[static_cast<std::size_t>(i)] = o.pose * Eigen::Vector3d(sign.cwiseProduct(h));
  }
  return out;
}

Pose groupPose(const Footprint& f) {
  return poseFromXyzRpy({f.center.x(), f.center.y(), 0.0}, {0, 0, f.yaw});
}

bool fits(const Group& g, const Footprint& f, const std::vector<Footprint>& placed,
          const Views& views, const BenchmarkSceneOptions& o) {
  for (const Eigen::Vector2d& c : planar::corners(f)) {
    if ((c.array() < o.region_min.array()).any() || (c.array() > o.region_max.array()).any())
      return false;
  }
  for (const Footprint& other : placed) {
    if (planar::overlap(f, other, o.min_gap_m)) return false;
  }
  const Pose pose = groupPose(f);
  for (SceneObject object : g.objects) {
    object.pose = pose * object.pose;
    for (const Eigen::Vector3d& p : boxCorners(object)) {
      if (!views.sees(p, o)) return false;
    }
  }
  return true;
}

/// Places `g`: the first group near the middle of the region, every other against a random
/// earlier one at a random gap. False when max_attempts run out.
bool place(Uniform& u, const Group& g, std::vector<Footprint>& placed, const Views& views,
           const BenchmarkSceneOptions& o, Footprint* where) {
  const Eigen::Vector2d mid = 0.5 * (o.region_min + o.region_max);
  const Eigen::Vector2d span = o.region_max - o.region_min;
  for (int attempt = 0; attempt < o.max_attempts; ++attempt) {
    Footprint f{Eigen::Vector2d::Zero(), g.half, u(-M_PI, M_PI)};
    if (placed.empty() || attempt >= o.max_attempts / 2) {
      // Near the middle first; late attempts anywhere in the region.
      const double spread = placed.empty() ? 0.25 : 0.5;
      f.center =
          mid + Eigen::Vector2d(u(-spread, spread) * span.x(), u(-spread, spread) * span.y());
    } else {
      const Footprint& anchor =
          placed[static_cast<std::size_t>(u.index(static_cast<int>(placed.size())))];
      const double angle = u(-M_PI, M_PI);
      const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
      f.center = anchor.center +
                 planar::contactDistance(f, anchor, dir, u(o.min_gap_m, o.max_gap_m)) * dir;
    }
    if (!fits(g, f, placed, views, o)) continue;
    placed.push_back(f);
    *where = f;
    return true;
  }
  return false;
}

/// A colour at least 0.25 (rgb distance) from every used one and from the table's grey.
Eigen::Vector4d distinctColour(Uniform& u, std::vector<Eigen::Vector3d>& used) {
  Eigen::Vector3d c;
  for (int attempt = 0; attempt < 200; ++attempt) {
    c = {u(0.1, 0.95), u(0.1, 0.95), u(0.1, 0.95)};
    const bool apart = (c - Eigen::Vector3d::Constant(0.55)).norm() >= 0.25 &&
                       std::all_of(used.begin(), used.end(), [&](const Eigen::Vector3d& x) {
                         return (c - x).norm() >= 0.25;
                       });
    if (apart) break;
  }
  used.push_back(c);
  return {c.x(), c.y(), c.z(), 1.0};
}

std::uint32_t mixSeed(std::uint32_t seed, int index) {
  // SplitMix32-style finaliser: neighbouring (seed, index) pairs give unrelated seeds.
  std::uint32_t x = seed * 0x9e3779b9u + static_cast<std::uint32_t>(index) * 0x85ebca6bu + 1u;
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

}  // namespace

const std::vector<BenchmarkCamera>& perceptionBenchmarkCameras() {
  static const std::vector<BenchmarkCamera> cameras = [] {
    std::vector<BenchmarkCamera> out;
    Camera overhead;
    overhead.xyz = {0.6, 0.0, 0.7};
    overhead.look_at = {0.6, 0.0, 0.0};
    out.push_back({"overhead", overhead});
    out.push_back({"oblique", Camera{}});
    Camera far;
    const double tilt = 45.0 * M_PI / 180.0, range = 1.3;
    far.xyz = {0.6 + range * std::sin(tilt), 0.0, range * std::cos(tilt)};
    far.look_at = {0.6, 0.0, 0.0};
    out.push_back({"far_oblique", far});
    return out;
  }();
  return cameras;
}

const BenchmarkCamera& perceptionBenchmarkCamera(const std::string& name) {
  std::string known;
  for (const auto& c : perceptionBenchmarkCameras()) {
    if (c.name == name) return c;
    known += (known.empty() ? "" : ", ") + c.name;
  }
  throw InvalidArgument("unknown benchmark camera '" + name + "' (known: " + known + ")");
}

const std::vector<std::string>& perceptionBenchmarkCategories() {
  static const std::vector<std::string> categories = {
      "touching_same_colour", "tall", "toppled", "stacks", "leaning", "mixed"};
  return categories;
}

void BenchmarkSceneOptions::validate() const {
  auto bad = [](const std::string& what) {
    throw InvalidArgument("BenchmarkSceneOptions: " + what);
  };
  if (!(min_objects >= 3 && min_objects <= max_objects && max_objects <= 30))
    bad("need 3 <= min_objects <= max_objects <= 30");
  if (!(region_min.array() < region_max.array()).all()) bad("region_min must be below region_max");
  if (!(view_margin_px >= 0)) bad("view_margin_px must be >= 0");
  if (!(min_range_m >= 0)) bad("min_range_m must be >= 0");
  if (!(min_gap_m >= 0 && min_gap_m <= max_gap_m)) bad("need 0 <= min_gap_m <= max_gap_m");
  if (max_attempts < 1) bad("max_attempts must be >= 1");
}

Scene perceptionBenchmarkScene(const std::string& category, std::uint32_t seed,
                               const BenchmarkSceneOptions& options) {
  options.validate();
  const auto& names = perceptionBenchmarkCategories();
  if (std::find(names.begin(), names.end(), category) == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw InvalidArgument("unknown benchmark category '" + category + "' (known: " + known + ")");
  }
  Uniform u(seed);
  const int n = options.min_objects + u.index(options.max_objects - options.min_objects + 1);
  const std::vector<Group> groups = categoryGroups(category, n, u);
  static const Views views;
  Scene scene;
  scene.name = category;
  std::vector<Footprint> placed;
  std::vector<Eigen::Vector3d> used_colours;
  for (const Group& g : groups) {
    Footprint where;
    if (!place(u, g, placed, views, options, &where)) continue;
    const Pose pose = groupPose(where);
    Eigen::Vector4d shared;
    if (g.coloured) shared = distinctColour(u, used_colours);
    for (SceneObject o : g.objects) {
      o.pose = pose * o.pose;
      o.rgba = g.coloured ? shared : distinctColour(u, used_colours);
      o.name = "obj" + std::to_string(scene.objects.size());
      scene.objects.push_back(std::move(o));
    }
  }
  return scene;
}

std::vector<BenchmarkScene> perceptionBenchmarkScenes(int count, std::uint32_t seed,
                                                      const BenchmarkSceneOptions& options) {
  if (count < 0) throw InvalidArgument("perceptionBenchmarkScenes: count must be >= 0");
  const auto& categories = perceptionBenchmarkCategories();
  std::vector<BenchmarkScene> out;
  out.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    BenchmarkScene b;
    b.index = i;
    b.category = categories[static_cast<std::size_t>(i) % categories.size()];
    b.seed = mixSeed(seed, i);
    b.scene = perceptionBenchmarkScene(b.category, b.seed, options);
    b.scene.name = b.category + "_" + std::to_string(i) + "_seed" + std::to_string(seed);
    out.push_back(std::move(b));
  }
  return out;
}

}  // namespace tableclear
