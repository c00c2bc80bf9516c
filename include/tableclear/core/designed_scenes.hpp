#pragma once
/// \file designed_scenes.hpp
/// Designed benchmark scenes (issue 18): arrangements built to defeat a strategy that looks at
/// one object at a time, yet solvable by grasps and pushes. Deterministic for a seed on every
/// platform (own random numbers, no standard distributions, as generateClutteredScene).
///
/// Conventions as ClutterSceneOptions (random_scene.hpp): scene frame, metres, the arm's J1 axis
/// at (0, 0); every footprint corner inside the region and within reach_radius_m of (0, 0);
/// every corner of every object (bottom and top) projects into the camera's image at least
/// view_margin_px from its border; objects graspable across (≤ 7 cm; the gripper opens 7 cm);
/// masses from 700 kg/m³ clamped to [0.05, 0.3] kg; objects named obj0, obj1, …; 5–8 objects,
/// the count varying with the seed. Near-edge alone uses its own region and camera (below).
/// Every object starts 0.3 mm above what it stands on (a bridge 0.6 mm above the table's
/// level plus its supports' height) and drops there when the simulation settles: boxes exactly
/// face on face with the table trip MuJoCo 2.2.2's box–box contact (designed_scenes.cpp).

#include <cstdint>
#include <string>
#include <vector>

#include "tableclear/core/scene.hpp"

namespace tableclear {

/// What each arrangement is (and why a greedy strategy fails on it: docs/loop.md,
/// "Designed scenes").
enum class Arrangement {
  /// A 2×3, 2×4 or 3×3-less-a-corner grid of identical boxes of one colour (4–6.5 cm, 2–4 mm
  /// apart, a common yaw, ±0.3 mm jitter); with a 2×3 grid 0–2 loose objects beside it. No box
  /// is graspable at first: a finger cannot enter a 3 mm gap.
  kPackedBlock,
  /// One or two long boxes (0.18–0.25 m × 4–5 cm × 3 cm), each a bridge resting on two equal
  /// supports (boxes 4–5.5 × 5.5–6.5 cm, 3–6 cm high, turned up to ±0.35 rad against it, showing
  /// beside and
  /// beyond its ends), plus 2–3 (one bridge) or 0–2 (two) loose objects. The
  /// supports can be neither grasped nor pushed until their bridge is gone; loose objects keep
  /// 5 cm from a bridge, so that its grasp is free.
  kLongAcross,
  /// A row of 5–8 objects (3.6–6 cm wide along the row, up to 10 cm long towards the edge)
  /// along the table's left edge (y = table max), each 2–5 cm from it, 2–8 mm apart: a push
  /// towards the edge or along the row shoves something off the table or into its neighbour.
  kNearEdge,
  /// Two or three pairs of long boxes (8–12 cm long: graspable only across), the partners side
  /// by side 1–3 mm apart, the pairs in a row 4–8 mm apart, one or two end objects flanking the
  /// row: pushing an object away from its partner drives it into the next pair, and towards its
  /// partner into the partner.
  kCollidingPair,
};

/// "packed-block", "long-across", "near-edge", "colliding-pair".
const char* arrangementName(Arrangement arrangement);
/// The inverse of arrangementName. \throws InvalidArgument naming `name` and the valid
/// names.
Arrangement arrangementFromName(const std::string& name);
/// All four, in enum order (the order of bench reports).
std::vector<Arrangement> allArrangements();

struct DesignedSceneOptions {
  /// Every footprint corner inside [region_min, region_max] (all arrangements but near-edge).
  Eigen::Vector2d region_min{0.35, -0.25};
  Eigen::Vector2d region_max{0.85, 0.25};
  double reach_radius_m = 0.75;  ///< every footprint corner this close to (0, 0)
  /// The scene's camera (all arrangements but near-edge): as ClutterSceneOptions::camera.
  Camera camera{Eigen::Vector3d(0.6, 0.0, 0.85), Eigen::Vector3d(0.6, 0.0, 0.0)};
  /// Near-edge: the objects lie in the strip x 0.21–0.56 m along the table's left edge (+y;
  /// the reach circle ends the strip at 0.56) and this camera stands straight above it: its
  /// view on the table spans x ≈ −0.07…0.87, y ≈ −0.07…0.63, the strip and the edge with margin.
  Camera near_edge_camera{Eigen::Vector3d(0.40, 0.28, 0.85), Eigen::Vector3d(0.40, 0.28, 0.0)};
  /// Near-edge: each object's nearest point this far from the table's edge, in [min, max].
  double edge_gap_min_m = 0.02, edge_gap_max_m = 0.05;
  double view_margin_px = 8.0;
  int max_layouts = 200;  ///< layouts tried before giving up (std::runtime_error)
  /// Throws InvalidArgument naming the first bad field and its value.
  void validate() const;
};

/// One scene of `arrangement`, named "designed_<name>_seed<seed>", on the default table.
/// \throws InvalidArgument for invalid options; std::runtime_error when max_layouts
///   layouts fail (only with options that leave no room).
Scene generateDesignedScene(Arrangement arrangement, std::uint32_t seed,
                            const DesignedSceneOptions& options = {});

}  // namespace tableclear
