#pragma once
// The environments `tableclear run` can act in.

#include <memory>
#include <string>
#include <vector>

#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/scene.hpp"
#include "tableclear/pipeline/loop.hpp"

namespace tableclear::cli {

/// "mujoco", "kinematic".
std::vector<std::string> environmentKinds();

/// \param[in] noise the camera's noise model (its seed included)
/// \param[in] arm the arm to simulate (null: the floating gripper)
std::unique_ptr<pipeline::Environment> makeEnvironment(
    const std::string& kind, const Scene& scene, const DepthNoiseOptions& noise, bool quiet,
    std::shared_ptr<const kinematics::RobotModel> arm = nullptr);

/// `run --sensor stereo`: the rig of pipeline/stereo_sim_environment.hpp on the MuJoCo world.
struct StereoSensorArgs {
  std::string calib_dir;  ///< empty: calibrate from rendered chessboard views first
  std::string algo = "sgbm";
  int downscale = 2;
  int views = 12;  ///< rendered chessboard views when calibrating
};

/// \param[in] seed seeds the chessboard poses (and, through noise, nothing else: stereo depth
///   has no noise model, its errors are the matcher's)
std::unique_ptr<pipeline::Environment> makeStereoEnvironment(
    const Scene& scene, const DepthNoiseOptions& noise, const StereoSensorArgs& args, unsigned seed,
    bool quiet, std::shared_ptr<const kinematics::RobotModel> arm = nullptr);

}  // namespace tableclear::cli
