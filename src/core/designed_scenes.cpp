#include "tableclear/core/designed_scenes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "planar_layout.hpp"
#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/error.hpp"

namespace tableclear {
namespace {

using planar::contactDistance;
using planar::corners;
using planar::Footprint;
using planar::overlap;
using planar::Uniform;

/// Every object starts this far above what it stands on (a bridge twice: above its supports,
/// which are this far above the table) and drops onto it while the simulation settles: a box
/// whose bottom face is exactly on the table top's face trips MuJoCo 2.2.2's box–box contact
/// (found here: in a packed block some such boxes were thrown 1–14 cm at the first step).
constexpr double kDropM = 0.0003;

constexpr std::array<const char*, 4> kNames = {"packed-block", "long-across", "near-edge",
                                               "colliding-pair"};

/// One object being laid out: its footprint, its bottom and height (z), its look.
struct Item {
  Footprint fp{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), 0.0};
  double bottom = 0.0, height = 0.0;
  bool cylinder = false;
  Eigen::Vector4d rgba{0.6, 0.6, 0.6, 1.0};
};

/// Where an arrangement's objects may be: the region, the reach circle, the camera's view.
struct Frame {
  Eigen::Vector2d lo, hi;
  double reach;
  Pose scene_to_camera;
  CameraIntrinsics k;
  double margin_px;
  Frame(const Eigen::Vector2d& lo_, const Eigen::Vector2d& hi_, const Camera& cam,
        const DesignedSceneOptions& o)
      : lo(lo_),
        hi(hi_),
        reach(o.reach_radius_m),
        scene_to_camera(cameraPose(cam).inverse()),
        k(CameraIntrinsics::fromFovy(cam.width, cam.height, cam.fovy_deg)),
        margin_px(o.view_margin_px) {}
  bool holds(const Item& it) const {
    for (const Eigen::Vector2d& c : corners(it.fp)) {
      if ((c.array() < lo.array()).any() || (c.array() > hi.array()).any()) return false;
      if (c.norm() > reach) return false;
      for (double z : {it.bottom, it.bottom + it.height + 2 * kDropM}) {
        if (!k.projectsInside(scene_to_camera * Eigen::Vector3d(c.x(), c.y(), z), margin_px))
          return false;
      }
    }
    return true;
  }
};

Eigen::Vector4d randomColour(Uniform& u) { return {u(0.2, 1.0), u(0.2, 1.0), u(0.2, 1.0), 1.0}; }

/// A colour at least 0.35 away (RGB distance) from `other`.
Eigen::Vector4d colourUnlike(Uniform& u, const Eigen::Vector4d& other) {
  Eigen::Vector4d c = randomColour(u);
  for (int i = 0; i < 50 && (c - other).head<3>().norm() < 0.35; ++i) c = randomColour(u);
  return c;
}

Eigen::Vector2d along(double yaw) { return {std::cos(yaw), std::sin(yaw)}; }

/// A box lying flat: `size` x × y × z in its frame, footprint centre `c`, yaw.
Item box(const Eigen::Vector3d& size, const Eigen::Vector2d& c, double yaw, double bottom,
         const Eigen::Vector4d& rgba) {
  Item it;
  it.fp = Footprint{c, 0.5 * size.head<2>(), yaw};
  it.bottom = bottom;
  it.height = size.z();
  it.rgba = rgba;
  return it;
}

/// A loose object as the benchmark's clutter: a box (3.5–6.5 cm across, 4–10 cm long, 3–6 cm
/// high) or a standing cylinder (3.5–6.5 cm across, 5–10 cm high); centre still unset.
Item looseItem(Uniform& u, const Eigen::Vector4d& rgba) {
  const double across = u(0.035, 0.065);
  if (u(0, 1) < 0.3) {
    Item it = box({across, across, u(0.05, 0.10)}, Eigen::Vector2d::Zero(), 0.0, 0.0, rgba);
    it.cylinder = true;
    return it;
  }
  return box({across, u(std::max(0.04, across), 0.10), u(0.03, std::min(across, 0.06))},
             Eigen::Vector2d::Zero(), u(-M_PI, M_PI), 0.0, rgba);
}

/// True when `it` keeps `gap` from every item (levels ignored: conservative).
bool clearOfAll(const Item& it, const std::vector<Item>& items, double gap) {
  return std::none_of(items.begin(), items.end(),
                      [&](const Item& o) { return overlap(it.fp, o.fp, gap); });
}

/// Where the open gripper goes to grasp a long box: the middle 6 cm of its length.
Footprint graspZone(const Item& it) {
  return Footprint{it.fp.center, {std::min(0.03, it.fp.half.x()), it.fp.half.y()}, it.fp.yaw};
}

/// How far a loose object is put from the item it goes against, and from a bridge's middle.
struct LooseGaps {
  double min_m = 0.003, max_m = 0.015;  ///< from its anchor; ≥ 3 mm from every item
  double bridge_m = 0.003;              ///< from the grasp zone of an item off the table
};

/// Puts `it` against a random item on the table (`anchors` of them, from the front of
/// `items`), as `gaps` say; false when 400 tries fail.
bool placeLoose(Uniform& u, const Frame& frame, std::vector<Item>& items, Item it, int anchors,
                const LooseGaps& gaps = {}) {
  for (int attempt = 0; attempt < 400; ++attempt) {
    const Footprint& anchor = items[static_cast<size_t>(u.index(anchors))].fp;
    const Eigen::Vector2d dir = along(u(-M_PI, M_PI));
    if (!it.cylinder) it.fp.yaw = u(-M_PI, M_PI);
    it.fp.center =
        anchor.center + contactDistance(it.fp, anchor, dir, u(gaps.min_m, gaps.max_m)) * dir;
    const bool clear = std::none_of(items.begin(), items.end(), [&](const Item& o) {
      return overlap(it.fp, o.fp, 0.003) ||
             (o.bottom > 0.0 && overlap(it.fp, graspZone(o), gaps.bridge_m));
    });
    if (frame.holds(it) && clear) {
      items.push_back(it);
      return true;
    }
  }
  return false;
}

/// Pushes `it` when it is in the frame and keeps `gap` from every item so far.
bool accept(const Frame& frame, std::vector<Item>& items, const Item& it, double gap) {
  if (!frame.holds(it) || !clearOfAll(it, items, gap)) return false;
  items.push_back(it);
  return true;
}

bool looseObjects(Uniform& u, const Frame& frame, std::vector<Item>& items, int count,
                  const Eigen::Vector4d& avoid) {
  const int anchors = static_cast<int>(items.size());
  for (int i = 0; i < count; ++i) {
    if (!placeLoose(u, frame, items, looseItem(u, colourUnlike(u, avoid)), anchors)) return false;
  }
  return true;
}

Eigen::Vector2d regionMiddle(const Frame& f) { return 0.5 * (f.lo + f.hi); }

// ---- packed-block -------------------------------------------------------------------------

bool packedBlock(Uniform& u, const Frame& frame, std::vector<Item>& items) {
  // 0: 2×3 and 0–2 loose; 1: 2×4; 2: 3×3 less a corner; 3: 2×3 less a corner and 0–1 loose.
  const int kind = u.index(4);
  const int rows = kind == 2 ? 3 : 2, cols = kind == 1 ? 4 : 3;
  const bool less_corner = kind >= 2;
  const int loose = kind == 0 ? u.index(3) : kind == 3 ? u.index(2) : 0;
  const Eigen::Vector3d size(u(0.04, 0.065), u(0.04, 0.065), u(0.03, 0.05));
  const double gap = u(0.0025, 0.003), yaw = u(-M_PI, M_PI);
  const Eigen::Vector4d colour = randomColour(u);
  const Eigen::Vector2d mid = regionMiddle(frame) + Eigen::Vector2d(u(-0.05, 0.05), u(-0.05, 0.05));
  const Eigen::Matrix2d rot = Footprint{mid, size.head<2>(), yaw}.axes();
  const int skipped = u.index(4);  // which corner goes
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const bool corner = (r == 0 || r == rows - 1) && (c == 0 || c == cols - 1);
      const int corner_id = (r == 0 ? 0 : 2) + (c == 0 ? 0 : 1);
      if (less_corner && corner && corner_id == skipped) continue;
      const Eigen::Vector2d local((c - 0.5 * (cols - 1)) * (size.x() + gap),
                                  (r - 0.5 * (rows - 1)) * (size.y() + gap));
      const Eigen::Vector2d jitter(u(-0.00025, 0.00025), u(-0.00025, 0.00025));
      const Item it = box(size, mid + rot * local + jitter, yaw + u(-0.002, 0.002), 0.0, colour);
      if (!accept(frame, items, it, 0.0015)) return false;
    }
  }
  return looseObjects(u, frame, items, loose, colour);
}

// ---- long-across --------------------------------------------------------------------------

/// A bridge (long box) at `c`, yaw `yaw`, on two supports of one height, 3 items; false when
/// one leaves the frame or meets an earlier item.
bool bridge(Uniform& u, const Frame& frame, std::vector<Item>& items, const Eigen::Vector2d& c,
            double yaw) {
  const double length = u(0.18, 0.25), across = u(0.04, 0.05);
  const double support_h = u(0.03, 0.06);
  const Eigen::Vector2d e = along(yaw);
  std::vector<Item> group;
  for (double side : {-1.0, 1.0}) {
    // Along the bridge, across it: ≥ 7.5 mm of the support shows either side of the bridge.
    // (≤ 6.5 cm: a support half hidden can measure wider than it is, and the gripper opens 7.)
    const double a = u(0.04, 0.055), b = u(across + 0.015, 0.065);
    // The bridge's end covers the support's middle (its weight between the two middles) and
    // leaves 1–2.7 cm of it in view beyond its end.
    const double cover = u(0.5 * a + 0.003, 0.5 * a + 0.01);
    const Eigen::Vector2d sc = c + side * (0.5 * length - cover + 0.5 * a) * e;
    group.push_back(box({a, b, support_h}, sc, yaw + u(-0.35, 0.35), 0.0, randomColour(u)));
  }
  // The bridge: local x along its length.
  group.push_back(box({length, across, 0.03}, c, yaw, support_h, randomColour(u)));
  for (const Item& it : group) {
    // 5 cm between a bridge's grasp zone and the other bridge, so that neither blocks the
    // other's grasp.
    const bool clear = std::none_of(items.begin(), items.end(), [&](const Item& o) {
      if (it.bottom > 0.0 && o.bottom > 0.0)
        return overlap(graspZone(it), o.fp, 0.05) || overlap(it.fp, graspZone(o), 0.05);
      return overlap(it.fp, o.fp, 0.004);
    });
    if (!frame.holds(it) || !clear) return false;
  }
  items.insert(items.end(), group.begin(), group.end());
  return true;
}

bool longAcross(Uniform& u, const Frame& frame, std::vector<Item>& items) {
  const int bridges = 1 + u.index(2);
  const int loose = bridges == 1 ? 2 + u.index(2) : u.index(3);  // 5–6 or 6–8 objects
  const Eigen::Vector2d mid = regionMiddle(frame) + Eigen::Vector2d(u(-0.05, 0.05), u(-0.08, 0.08));
  const double yaw = u(-M_PI, M_PI);
  if (!bridge(u, frame, items, mid, yaw)) return false;
  if (bridges == 2) {
    const Eigen::Vector2d n = along(yaw + M_PI_2);
    const Eigen::Vector2d c2 =
        mid + (u(0, 1) < 0.5 ? -1 : 1) * u(0.11, 0.14) * n + u(-0.03, 0.03) * along(yaw);
    if (!bridge(u, frame, items, c2, yaw + u(-0.15, 0.15))) return false;
  }
  // Loose objects go 1.5–3 cm from the supports or each other (the hard part here is the
  // bridge, not clutter around it), 5 cm clear of a bridge's middle: its grasp is free from
  // the start (a loose object at its side would block it, and the bridge would
  // block every push of that object: no plan).
  for (int i = 0; i < loose; ++i) {
    std::vector<Item> table;
    for (const Item& it : items) {
      if (it.bottom == 0.0) table.push_back(it);
    }
    std::vector<Item> all = table;
    for (const Item& it : items) {
      if (it.bottom > 0.0) all.push_back(it);
    }
    if (!placeLoose(u, frame, all, looseItem(u, randomColour(u)), static_cast<int>(table.size()),
                    LooseGaps{0.015, 0.03, 0.05}))
      return false;
    items.push_back(all.back());
  }
  return true;
}

// ---- near-edge ----------------------------------------------------------------------------

bool nearEdge(Uniform& u, const Frame& frame, std::vector<Item>& items, double edge_y,
              const DesignedSceneOptions& o) {
  const int n = 5 + u.index(4);
  const double max_gap = n >= 7 ? 0.005 : 0.008;
  const double budget = (frame.hi.x() - frame.lo.x() - (n - 1) * max_gap) / n - 0.002;
  double cursor = frame.lo.x() + u(0.0, 0.01);
  for (int i = 0; i < n; ++i) {
    // ≥ 3.6 cm: seen from above a 3 cm object measures 2.8 and the gripper closes to 3.
    const double across = u(0.036, std::clamp(budget, 0.036, 0.06));
    Item it;
    if (u(0, 1) < 0.3) {
      it = box({across, across, u(0.05, 0.10)}, Eigen::Vector2d::Zero(), 0.0, 0.0, randomColour(u));
      it.cylinder = true;
    } else {  // local y (the long side) towards the edge, turned a little
      it = box({across, u(std::max(0.04, across), 0.10), u(0.03, std::min(across, 0.05))},
               Eigen::Vector2d::Zero(), u(-0.12, 0.12), 0.0, randomColour(u));
    }
    double min_x = 1e9, max_x = -1e9, max_y = -1e9;
    for (const Eigen::Vector2d& c : corners(it.fp)) {
      min_x = std::min(min_x, c.x()), max_x = std::max(max_x, c.x()),
      max_y = std::max(max_y, c.y());
    }
    const double to_edge = u(o.edge_gap_min_m, o.edge_gap_max_m);
    it.fp.center = Eigen::Vector2d(cursor - min_x, edge_y - to_edge - max_y);
    cursor += max_x - min_x + u(0.002, max_gap);
    if (!accept(frame, items, it, 0.0015)) return false;
  }
  return true;
}

// ---- colliding-pair -----------------------------------------------------------------------

bool collidingPair(Uniform& u, const Frame& frame, std::vector<Item>& items) {
  const int pairs = 2 + u.index(2), flankers = 1 + u.index(2);
  // The row runs along e (about the y axis); each box's length is across the row.
  const double yaw = M_PI_2 + u(-0.35, 0.35);
  const Eigen::Vector2d e = along(yaw);
  std::vector<Item> row;
  auto endObject = [&] {
    Item it = looseItem(u, randomColour(u));
    it.fp.yaw = yaw + (it.fp.half.x() > it.fp.half.y() ? M_PI_2 : 0.0);
    return it;
  };
  if (flankers == 2) row.push_back(endObject());
  for (int p = 0; p < pairs; ++p) {
    for (int k = 0; k < 2; ++k) {
      row.push_back(box({u(0.035, 0.045), u(0.08, 0.12), u(0.03, 0.045)}, Eigen::Vector2d::Zero(),
                        yaw, 0.0, randomColour(u)));
    }
  }
  row.push_back(endObject());
  // Widths along e, then the gaps: 1–3 mm inside a pair, 4–8 mm elsewhere.
  double width = 0.0;
  std::vector<double> offsets;
  const int first_pair = flankers == 2 ? 1 : 0;
  for (size_t i = 0; i < row.size(); ++i) {
    double lo = 1e9, hi = -1e9;
    for (const Eigen::Vector2d& c : corners(row[i].fp)) {
      lo = std::min(lo, c.dot(e)), hi = std::max(hi, c.dot(e));
    }
    if (i > 0) {
      const int j = static_cast<int>(i) - first_pair;  // index inside the pairs
      const bool partners = j >= 1 && j < 2 * pairs && j % 2 == 1;
      width += partners ? u(0.001, 0.003) : u(0.004, 0.008);
    }
    offsets.push_back(width - lo);
    width += hi - lo;
  }
  const Eigen::Vector2d start = Eigen::Vector2d(u(0.5, 0.62), u(-0.03, 0.03)) - 0.5 * width * e +
                                u(-0.01, 0.01) * along(yaw + M_PI_2);
  for (size_t i = 0; i < row.size(); ++i) {
    row[i].fp.center = start + offsets[i] * e;
    if (!accept(frame, items, row[i], 0.0008)) return false;
  }
  return true;
}

double massOf(const Item& it) {
  const double volume = it.cylinder ? M_PI * it.fp.half.x() * it.fp.half.x() * it.height
                                    : 4 * it.fp.half.x() * it.fp.half.y() * it.height;
  return std::clamp(700.0 * volume, 0.05, 0.3);
}

SceneObject toObject(const Item& it, int index) {
  SceneObject obj;
  obj.name = "obj" + std::to_string(index);
  obj.rgba = it.rgba;
  obj.mass = massOf(it);
  const double drop = it.bottom > 0.0 ? 2 * kDropM : kDropM;
  const Eigen::Vector3d centre(it.fp.center.x(), it.fp.center.y(),
                               it.bottom + drop + 0.5 * it.height);
  if (it.cylinder) {
    obj.shape = ShapeType::kCylinder;
    obj.radius = it.fp.half.x();
    obj.length = it.height;
    obj.pose = poseFromXyzRpy(centre, Eigen::Vector3d::Zero());
  } else {
    obj.shape = ShapeType::kBox;
    obj.size = Eigen::Vector3d(2 * it.fp.half.x(), 2 * it.fp.half.y(), it.height);
    obj.pose = poseFromXyzRpy(centre, Eigen::Vector3d(0, 0, it.fp.yaw));
  }
  return obj;
}

/// One layout of `a`; false when it does not fit (the caller tries again).
bool layout(Arrangement a, Uniform& u, const Scene& scene, const DesignedSceneOptions& o,
            std::vector<Item>& items) {
  if (a == Arrangement::kNearEdge) {
    const double edge_y = scene.table.center.y() + 0.5 * scene.table.size.y();
    const Frame frame({0.21, edge_y - 0.2}, {0.56, edge_y - o.edge_gap_min_m + 1e-9},
                      o.near_edge_camera, o);
    return nearEdge(u, frame, items, edge_y, o);
  }
  const Frame frame(o.region_min, o.region_max, o.camera, o);
  switch (a) {
    case Arrangement::kPackedBlock:
      return packedBlock(u, frame, items);
    case Arrangement::kLongAcross:
      return longAcross(u, frame, items);
    default:
      return collidingPair(u, frame, items);
  }
}

}  // namespace

const char* arrangementName(Arrangement arrangement) {
  return kNames[static_cast<size_t>(arrangement)];
}

Arrangement arrangementFromName(const std::string& name) {
  for (size_t i = 0; i < kNames.size(); ++i) {
    if (name == kNames[i]) return static_cast<Arrangement>(i);
  }
  throw InvalidArgument("unknown arrangement '" + name +
                        "' (expected packed-block, long-across, near-edge or colliding-pair)");
}

std::vector<Arrangement> allArrangements() {
  return {Arrangement::kPackedBlock, Arrangement::kLongAcross, Arrangement::kNearEdge,
          Arrangement::kCollidingPair};
}

void DesignedSceneOptions::validate() const {
  auto bad = [](const std::string& what) {
    throw InvalidArgument("DesignedSceneOptions: " + what);
  };
  if (!((region_min.array() < region_max.array()).all()))
    bad("region_min must be below region_max");
  if (!(reach_radius_m > 0.0))
    bad("reach_radius_m must be > 0, got " + std::to_string(reach_radius_m));
  if (!(edge_gap_min_m > 0.0 && edge_gap_min_m <= edge_gap_max_m))
    bad("need 0 < edge_gap_min_m <= edge_gap_max_m, got " + std::to_string(edge_gap_min_m) +
        " and " + std::to_string(edge_gap_max_m));
  if (!(view_margin_px >= 0.0))
    bad("view_margin_px must be >= 0, got " + std::to_string(view_margin_px));
  if (max_layouts < 1) bad("max_layouts must be >= 1, got " + std::to_string(max_layouts));
}

Scene generateDesignedScene(Arrangement arrangement, std::uint32_t seed,
                            const DesignedSceneOptions& o) {
  o.validate();
  Scene scene;
  scene.name =
      std::string("designed_") + arrangementName(arrangement) + "_seed" + std::to_string(seed);
  scene.camera = arrangement == Arrangement::kNearEdge ? o.near_edge_camera : o.camera;
  Uniform u(seed);
  std::vector<Item> items;
  for (int tries = 0; tries < o.max_layouts; ++tries) {
    items.clear();
    if (!layout(arrangement, u, scene, o, items)) continue;
    for (const Item& it : items)
      scene.objects.push_back(toObject(it, static_cast<int>(scene.objects.size())));
    return scene;
  }
  throw std::runtime_error("generateDesignedScene: no " +
                           std::string(arrangementName(arrangement)) + " layout fits after " +
                           std::to_string(o.max_layouts) + " tries (seed " + std::to_string(seed) +
                           ")");
}

}  // namespace tableclear
