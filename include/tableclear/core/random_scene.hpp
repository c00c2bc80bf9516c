#pragma once
/// \file random_scene.hpp
/// Random cluttered scenes for benchmarks and property tests. Deterministic for a seed.

#include <cstdint>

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

}  // namespace tableclear
