#pragma once
/// \file perfect_perception.hpp
/// "Perfect perception": ObjectModels from a scene's ground truth, by the same recipe that
/// perception applies to real points. A camera far above the table is emulated by vertical rays
/// on a regular grid; the first object each ray hits gets that surface point. So stacked objects
/// occlude the ones below, and a hidden object is reported as unseen, exactly as a camera would.

#include <string>
#include <vector>

#include "tableclear/core/object_model.hpp"
#include "tableclear/core/scene.hpp"

namespace tableclear {

struct PerfectPerceptionOptions {
  double grid_step_m =
      0.002;           ///< spacing of the vertical rays (a 640×480 camera 0.7 m up: ≈ 1.2 mm)
  int min_points = 8;  ///< objects with fewer visible points are unseen
  /// Throws InvalidArgument naming the bad field.
  void validate() const;
};

struct PerfectPerceptionResult {
  TablePlane table;                 ///< z = 0, with the table rectangle as outline
  std::vector<ObjectModel> models;  ///< in scene order, unseen objects left out
  std::vector<int> model_to_scene;  ///< models[i] is scene object model_to_scene[i]
  std::vector<std::string> unseen;  ///< objects hidden from above or degenerate, with reason
};

PerfectPerceptionResult perceiveGroundTruth(const Scene& scene,
                                            const PerfectPerceptionOptions& options = {});

}  // namespace tableclear
