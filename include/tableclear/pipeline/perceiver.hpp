#pragma once
/// \file perceiver.hpp
/// From a depth frame to the table and its objects: the loop's contract with perception. The
/// loop core links no point-cloud library; the standard perceiver (PCL and OpenCV) is
/// pipeline::PointCloudPerceiver (standard_backends.hpp). A user with their own segmentation
/// implements Perceiver. Ground-truth perception (PerceptionSource::kGroundTruth) needs none.

#include <cstddef>
#include <string>
#include <vector>

#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/object_model.hpp"
#include "tableclear/core/perception_status.hpp"
#include "tableclear/core/termination.hpp"

namespace tableclear::pipeline {

/// What a perceiver made of its frames.
struct Segmentation {
  PerceptionStatus status = PerceptionStatus::kOk;
  std::string message;               ///< a one-line summary for the trace
  TablePlane table;                  ///< scene frame
  std::vector<ObjectModel> objects;  ///< scene frame, named o0, o1, …
  /// Objects left out because the image border cuts them (seen in part, modelled badly).
  std::size_t dropped_at_image_border = 0;
};

class Perceiver {
 public:
  virtual ~Perceiver() = default;
  /// Segments the table and its objects seen in `frames`, in the scene frame (each frame's
  /// camera_to_scene, already corrected by table registration). One frame normally; two for
  /// the loop's look again (LoopOptions::look_again), to be fused into one view first.
  /// `keep_clipped`: keep objects cut by the image border (the loop asks when they are all that
  /// is left: LoopOptions::act_on_clipped_objects). Bad input is a status, not a throw.
  virtual Segmentation perceive(const std::vector<const DepthFrame*>& frames,
                                bool keep_clipped) = 0;
  /// Objects within this many pixels of the image border are dropped (0: none): a push's
  /// predicted outcome loses an object from view there (the lookahead).
  virtual int imageBorderPx() const { return 0; }
  /// The termination condition of the step in progress (set by the loop before perceiving,
  /// cleared after): a perceiver that can stop between stages returns PerceptionStatus::kStopped.
  virtual void setStop(const Termination& stop) { (void)stop; }
};

}  // namespace tableclear::pipeline
