#pragma once
// The environments `tableclear run` can act in.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/pose.hpp"
#include "tableclear/core/scene.hpp"
#include "tableclear/pipeline/faults.hpp"
#include "tableclear/pipeline/loop.hpp"

namespace tableclear::cli {

/// "mujoco", "kinematic".
std::vector<std::string> environmentKinds();

/// `--faults none|default|SPEC` and `--fault-seed` (pipeline/faults.hpp).
/// \throws InputError kUsage naming the bad part of the spec.
pipeline::FaultOptions faultsFromArgs(const std::string& spec, unsigned seed);
/// The help text of `--faults`, shared by run and bench.
extern const char* const kFaultsHelp;

/// \param[in] noise the camera's noise model (its seed included)
/// \param[in] arm the arm to simulate (null: the floating gripper)
/// \param[in] camera_pose the camera pose perception is told (`run --camera-pose-file`: a
///   calibrated estimate; SimEnvironment::setReportedCameraPose), or nullopt for the true one.
///   \throws InputError kUsage with the kinematic world (its ray caster has no such option).
std::unique_ptr<pipeline::Environment> makeEnvironment(
    const std::string& kind, const Scene& scene, const DepthNoiseOptions& noise, bool quiet,
    std::shared_ptr<const kinematics::RobotModel> arm = nullptr,
    const std::optional<Pose>& camera_pose = std::nullopt,
    const pipeline::FaultOptions& faults = {});

/// `run --sensor stereo`: the rig of pipeline/stereo_sim_environment.hpp on the MuJoCo world.
struct StereoSensorArgs {
  std::string calib_dir;  ///< empty: calibrate from rendered chessboard views first
  std::string algo = "sgbm";
  int downscale = 2;
  int views = 12;  ///< rendered chessboard views when calibrating
};

/// \param[in] seed seeds the chessboard poses (and, through noise, nothing else: stereo depth
///   has no noise model, its errors are the matcher's)
/// \param[in] camera_pose camera 1's pose in the scene (the rig's mounting, e.g. from a hand-eye
///   calibration), or nullopt for the scene camera's true pose
std::unique_ptr<pipeline::Environment> makeStereoEnvironment(
    const Scene& scene, const DepthNoiseOptions& noise, const StereoSensorArgs& args, unsigned seed,
    bool quiet, std::shared_ptr<const kinematics::RobotModel> arm = nullptr,
    const std::optional<Pose>& camera_pose = std::nullopt);

}  // namespace tableclear::cli
