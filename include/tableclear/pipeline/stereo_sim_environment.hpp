#pragma once
/// \file stereo_sim_environment.hpp
/// The simulated stereo rig of the thesis (§ 4.2): two cameras 0.13 m apart, one above the
/// other (a vertical rig), rendered by MuJoCo with textured table and objects; chessboard views
/// to calibrate it; and the loop's Environment whose observations come from stereo matching
/// instead of the Kinect-like camera.
///
/// Rig geometry. Camera 1 (the reference) is the scene's camera (Scene::camera: pose, image
/// size, field of view), so both depth sources see the table from the same place. Camera 2 has
/// the same orientation and intrinsics and stands `baseline_m` from camera 1 along camera 1's
/// image up (−y of its optical frame; vertical rig) or image right (+x; horizontal rig).

#include <cstdint>
#include <optional>
#include <vector>

#include "tableclear/core/scene.hpp"
#include "tableclear/pipeline/sim_environment.hpp"
#include "tableclear/sim/world.hpp"
#include "tableclear/stereo/stereo.hpp"

namespace tableclear::pipeline {

struct StereoRigOptions {
  double baseline_m = 0.13;  ///< thesis's rig
  bool vertical = true;      ///< thesis's rig: camera 2 above camera 1 in the image
  void validate() const;
};

/// The two cameras of the rig (optical frames, scene frame; image size and fovy of Scene::camera).
sim::ViewCamera rigCamera1(const Scene& scene);
sim::ViewCamera rigCamera2(const Scene& scene, const StereoRigOptions& rig);

/// The rig's exact calibration: what the renderer does (pinhole of Scene::camera, the two
/// cameras' poses), no estimation — the reference a chessboard calibration is measured against.
stereo::StereoCalibration exactRigCalibration(const Scene& scene, const StereoRigOptions& rig);

stereo::Image toStereoImage(const sim::RgbImage& image);

struct StereoPair {
  stereo::Image image1;
  stereo::Image image2;
};
/// Renders both cameras of the rig in `world` (textures are the world's: build it with
/// SimOptions::textured for matching).
StereoPair renderPair(sim::World& world, const Scene& scene, const StereoRigOptions& rig);

/// Chessboard views for calibration: a world with no table, no objects and the scene's camera,
/// the board at `views` seeded poses (distance chosen so that the board fills about half of the
/// rig's common field of view, tilted up to ±25° about its axes and turned up to ±15° in the
/// image), each fully visible to both cameras.
/// \throws InvalidArgument for invalid options or views < 1.
std::vector<StereoPair> renderCalibrationViews(const Scene& scene, const StereoRigOptions& rig,
                                               const stereo::ChessboardOptions& board, int views,
                                               std::uint32_t seed);

/// renderCalibrationViews + stereo::calibrate, with camera1_to_scene set to the scene camera's
/// pose (the rig's mounting, which a chessboard cannot tell).
stereo::CalibrationResult calibrateSimRig(const Scene& scene, const StereoRigOptions& rig,
                                          const stereo::ChessboardOptions& board, int views,
                                          std::uint32_t seed);

/// Perception's image thinning (PerceptionOptions::decimation, tuned for a 640×480 frame) for a
/// stereo frame matched at `downscale`: kept up to downscale 2 (measured: thinning a 320×240
/// frame less buys 0.02–0.05 IoU for 4× the perception time), 1 from downscale 4 on, where a
/// 160×120 frame thinned by 2 leaves points 1 cm apart, coarser than the 5 mm supervoxels,
/// and no object is found.
inline int stereoPerceptionDecimation(int decimation, int downscale) {
  return downscale >= 4 ? 1 : decimation;
}

/// SimEnvironment whose observe() renders the rig's two cameras and matches them. The world is
/// textured (SimOptions::textured is forced on); physics is that of SimEnvironment.
class StereoSimEnvironment : public SimEnvironment {
 public:
  /// \throws as SimEnvironment and stereo::StereoMatcher; InvalidArgument when the
  ///   calibration's image size is not the scene camera's.
  StereoSimEnvironment(const Scene& scene, sim::SimOptions options, const StereoRigOptions& rig,
                       const stereo::StereoCalibration& calibration,
                       const stereo::MatchOptions& match);

  DepthFrame observe() override;

  /// Times of the last observe(): rendering both cameras, and matching.
  double lastRenderMs() const { return render_ms_; }
  const stereo::MatchTimes& lastMatchTimes() const { return match_times_; }
  const stereo::StereoMatcher& matcher() const { return matcher_; }
  /// The last rendered pair (for reports and evaluation).
  const StereoPair& lastPair() const { return pair_; }

 private:
  Scene scene_;
  StereoRigOptions rig_;
  stereo::StereoMatcher matcher_;
  StereoPair pair_;
  double render_ms_ = 0.0;
  stereo::MatchTimes match_times_;
};

}  // namespace tableclear::pipeline
