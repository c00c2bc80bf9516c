#pragma once
/// \file benchmark_scenes.hpp
/// The perception benchmark's scenes (issue 17): labelled, generated scenes of 3–10 objects in
/// the categories that make segmentation hard, and the camera poses they are seen from. The
/// scoring is perception/evaluation.hpp; this part needs no PCL.
///
/// Every scene uses the default table (centre (0.75, 0), 1.2 × 1.0 m). Every object lies in the
/// region x 0.4–0.85, y ±0.25 and every corner of its bounding box projects at least
/// view_margin_px inside the image of every benchmark camera, at least min_range_m from it (the
/// Kinect-like noise model gives no depth nearer than 0.4 m: from the overhead camera, 0.7 m up,
/// that caps objects at 25 cm tall). Colours are random and distinct (their rgb at least 0.25
/// apart) except where a category says one colour. Deterministic per seed on every platform (own
/// random numbers, no standard distributions).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/scene.hpp"

namespace tableclear {

/// A camera pose of the benchmark, by name.
struct BenchmarkCamera {
  std::string name;
  Camera camera;  ///< 640×480, 45° vertical field of view
};

/// "overhead": 0.7 m above (0.6, 0), looking straight down (the default camera until issue 16).
/// "oblique": the default Camera of scene.hpp, the thesis's Kinect: 22° off vertical, 0.8 m
/// from (0.6, 0). "far_oblique": 1.3 m from (0.6, 0), 45° off vertical, from beyond the table's
/// far edge (+x).
const std::vector<BenchmarkCamera>& perceptionBenchmarkCameras();
/// One of the above. \throws InvalidArgument for an unknown name, listing the known ones.
const BenchmarkCamera& perceptionBenchmarkCamera(const std::string& name);

/// The categories, in the order the scenes cycle through them:
///  - touching_same_colour: one or two pairs or rows of three boxes of one colour and one height,
///    touching side by side (no gap), and others around them;
///  - tall: two to four tall objects — boxes and cartons 10–25 cm tall, bottles and cans as
///    standing cylinders of radius 3–5 cm and height 10–25 cm — among short ones;
///  - toppled: one to three cylinders (radius 2–4 cm, 8–20 cm long) lying on their side;
///  - stacks: one or two stacks, a box on a larger box (inside its top, 1 cm in from its edges);
///  - leaning: a 6 × 15 × 7 cm box tilted 30° about its width axis, the edge of its low end on
///    the table and its bottom face resting on the near top edge of a 6 cm tall support box;
///  - mixed: random clutter of flat boxes and standing cylinders, now and then a toppled
///    cylinder or a stack.
const std::vector<std::string>& perceptionBenchmarkCategories();

struct BenchmarkSceneOptions {
  int min_objects = 3;  ///< every scene has min..max objects (uniform)
  int max_objects = 10;
  Eigen::Vector2d region_min{0.4, -0.25};  ///< every footprint corner inside [min, max]
  Eigen::Vector2d region_max{0.85, 0.25};
  double view_margin_px = 12.0;  ///< perception drops objects within 8 px of the image border
  double min_range_m = 0.45;     ///< every object corner at least this far from every camera
  double min_gap_m = 0.003;      ///< between footprints of objects not meant to touch (no contact)
  double max_gap_m = 0.03;       ///< each new group is put this close (or closer) to an earlier one
  int max_attempts = 400;        ///< per group; a group that does not fit is left out
  /// Throws InvalidArgument naming the first bad field.
  void validate() const;
};

struct BenchmarkScene {
  int index = 0;           ///< position in the benchmark (its category is categories[index % 6])
  std::string category;    ///< one of perceptionBenchmarkCategories()
  std::uint32_t seed = 0;  ///< the scene's own seed (derived from the benchmark seed and index)
  Scene scene;             ///< named "<category>_<index>_seed<benchmark seed>"; objects obj0, …
};

/// One scene of `category` from its own seed. Objects: min..max as options say, fewer only when
/// there is no room left (rare; the scene is still valid).
/// \throws InvalidArgument for an unknown category or invalid options.
Scene perceptionBenchmarkScene(const std::string& category, std::uint32_t seed,
                               const BenchmarkSceneOptions& options = {});

/// The benchmark: scene i (0 ≤ i < count) is of category categories[i % 6], from seed
/// mix(seed, i). The first `count` scenes of a larger benchmark of the same seed are the same.
/// \throws InvalidArgument for count < 0 or invalid options.
std::vector<BenchmarkScene> perceptionBenchmarkScenes(int count, std::uint32_t seed,
                                                      const BenchmarkSceneOptions& options = {});

}  // namespace tableclear
