#pragma once
/// \file random_scene.hpp
/// Random cluttered scenes for benchmarks and property tests. Deterministic for a seed.

#include <cstdint>

#include "tableclear/core/depth_camera.hpp"

#include "tableclear/core/scene.hpp"

namespace tableclear {

struct RandomSceneOptions {
  /// Clutter: the objects are dropped in a square whose area is this many m² per object
  /// (0.011 ≈ a 10.5 cm cell each), centred at `center`.
  double area_per_object_m2 = 0.011;
  Eigen::Vector2d center{0.6, 0.0};
  double min_gap_m = 0.003;        ///< objects on the table keep at least this apart
  double stack_probability = 0.1;  ///< chance that an object is put on top of an earlier one
  double cylinder_probability = 0.2;
  int max_attempts = 2000;  ///< per object; an object that does not fit is left out
};

/// A scene of up to `count` boxes and standing cylinders, graspable sizes (4–7 cm across), on
/// the default table. Fewer objects only when `max_attempts` runs out (then the name says so).
Scene randomClutteredScene(int count, std::uint32_t seed, const RandomSceneOptions& options = {});

/// The benchmark scenes (`tableclear scene generate`, `tableclear bench --random`): the thesis's
/// kinds of objects packed into a cluster in front of the arm, most of them touching or nearly
/// touching a neighbour. Lengths in metres; the region is in the scene frame (the arm's J1 axis
/// at the origin), inside the view of `camera` below.
///
/// Layout. Boxes lie flat (height 3 cm up to their width), cylinders stand; a box's footprint is
/// `across` × `length` (across ≤ length), a cylinder's diameter is `across` and its height
/// `length`. The first table object goes near the middle of the region; each next one is put
/// against a random earlier one, in a random direction, at a random gap in [min_gap_m,
/// max_gap_m], with a random yaw, and is kept only if its oriented footprint (a cylinder's
/// circumscribed square) keeps min_gap_m from every other footprint, lies inside the region
/// and the reach circle, and is in the camera's view. Then round(stack_fraction · objects) of them
/// are instead put on top of a box on the table that carries nothing yet (a smaller box, its
/// footprint inside the base's top, same yaw); when no base is wide enough the object goes on the
/// table. Masses come from a density of 700 kg/m³ clamped to [mass_min_kg, mass_max_kg]. Objects
/// are named obj0, obj1, ….
struct ClutterSceneOptions {
  int objects = 5;
  double stack_fraction = 0.0;  ///< in [0, 0.5]: share of the objects stacked on another
  double cylinder_probability = 0.3;
  double across_min_m = 0.03, across_max_m = 0.07;  ///< box width / cylinder diameter
  double length_min_m = 0.04, length_max_m = 0.15;  ///< box length / cylinder height
  double mass_min_kg = 0.05, mass_max_kg = 0.3;
  double min_gap_m =
      0.001;                ///< no two footprints closer (no interpenetration, no contact at start)
  double max_gap_m = 0.02;  ///< each new object this close (or closer) to the one it is put against
  Eigen::Vector2d region_min{0.35, -0.25};  ///< every footprint corner inside [min, max]
  Eigen::Vector2d region_max{0.85, 0.25};
  /// Every footprint corner at most this far from the arm's J1 axis (0, 0) in the table plane:
  /// the loop's push workspace (LoopOptions::push_workspace_radius_m), within the WAM's reach.
  double reach_radius_m = 0.75;
  /// Every corner of every object (its top included: a tall object near the edge of the region
  /// can leave the view at its top) projects into this camera's image, at least
  /// view_margin_px from its border. The scene gets this camera: the default camera of
  /// scene.hpp raised from 0.7 to 0.85 m, so that the view (x 0.13–1.07, y ±0.35 on the table)
  /// ends 10 cm beyond the region's sides. At 0.7 m (y ±0.29) it ends 4 cm beyond them, and in
  /// the 20-scene bench objects shoved there by a pushed neighbour were cut by the image border,
  /// dropped by perception and never cleared (10 of the planner's 22 failures).
  Camera camera{Eigen::Vector3d(0.6, 0.0, 0.85), Eigen::Vector3d(0.6, 0.0, 0.0)};
  double view_margin_px = 8.0;
  int max_attempts = 2000;  ///< per object, before the whole layout starts again
  /// Throws InvalidArgument naming the first bad field.
  void validate() const;
};

/// A scene of exactly `options.objects` objects as described above, named
/// "clutter<N>_seed<seed>" (with "_stack<percent>" when stack_fraction > 0, "_min<mm>mm" when
/// across_min_m is not the default). Deterministic for
/// a seed on every platform (its own random numbers, no standard distributions).
/// 	hrows InvalidArgument for invalid options; std::runtime_error when 20 layouts in a
///   row fail (only with options that leave no room).
Scene generateClutteredScene(std::uint32_t seed, const ClutterSceneOptions& options = {});

}  // namespace tableclear
