#include "run_environment.hpp"

#include <cstdio>

#include "tableclear/core/error.hpp"
#include "tableclear/pipeline/experiment.hpp"
#include "tableclear/pipeline/sim_environment.hpp"
#include "tableclear/pipeline/stereo_sim_environment.hpp"
#include "tableclear/stereo/stereo.hpp"

namespace tableclear::cli {

std::vector<std::string> environmentKinds() {
  return {pipeline::physicsName(pipeline::PhysicsKind::kMujoco),
          pipeline::physicsName(pipeline::PhysicsKind::kKinematic)};
}

const char* const kFaultsHelp =
    "inject faults (docs/loop.md#faults): none, default (camera=0.01,1;depth=2;drop=0.1;"
    "slip=0.2;stall=0.2;ik_timeout=0.05), or a spec of those parts: camera=METRES,DEGREES "
    "(reported camera pose off by up to), depth=SCALE (noise sigma times), drop=P (empty frame "
    "per observation), slip=P (per grasp), stall=P (push stops at midway), ik_timeout=P (per "
    "reachability query)";

pipeline::FaultOptions faultsFromArgs(const std::string& spec, unsigned seed) {
  pipeline::FaultOptions faults;
  try {
    faults = pipeline::parseFaultSpec(spec);
  } catch (const InvalidArgument& e) {
    throw InputError(ExitCode::kUsage, std::string("--faults: ") + e.what());
  }
  faults.seed = seed;
  return faults;
}

std::unique_ptr<pipeline::Environment> makeEnvironment(
    const std::string& kind, const Scene& scene, const DepthNoiseOptions& noise, bool quiet,
    std::shared_ptr<const kinematics::RobotModel> arm, const std::optional<Pose>& camera_pose,
    const pipeline::FaultOptions& faults) {
  pipeline::PhysicsKind physics;
  try {
    physics = pipeline::physicsFromName(kind);
  } catch (const InvalidArgument&) {
    throw InputError(ExitCode::kUsage, "physics '" + kind + "' is not available in this build");
  }
  std::unique_ptr<pipeline::Environment> env =
      pipeline::makeEnvironment(physics, scene, noise, std::move(arm), faults);
  auto* sim_env = dynamic_cast<pipeline::SimEnvironment*>(env.get());
  if (camera_pose) {
    if (!sim_env) {
      throw InputError(ExitCode::kUsage,
                       "--camera-pose-file needs --physics mujoco (the kinematic world's camera "
                       "always reports its true pose)");
    }
    sim_env->setReportedCameraPose(*camera_pose);
  }
  if (sim_env && !quiet) {
    for (const auto& note : sim_env->world().notes()) std::printf("sim: %s\n", note.c_str());
  }
  return env;
}

std::unique_ptr<pipeline::Environment> makeStereoEnvironment(
    const Scene& scene, const DepthNoiseOptions& noise, const StereoSensorArgs& args, unsigned seed,
    bool quiet, std::shared_ptr<const kinematics::RobotModel> arm,
    const std::optional<Pose>& camera_pose) {
  const pipeline::StereoRigOptions rig;
  stereo::StereoCalibration calibration;
  if (!args.calib_dir.empty()) {
    calibration = stereo::loadCalibration(args.calib_dir);
    // The rig stands where the scene's camera is (camera 1 = Scene::camera).
    calibration.camera1_to_scene = cameraPose(scene.camera);
  } else {
    const stereo::CalibrationResult r =
        pipeline::calibrateSimRig(scene, rig, stereo::ChessboardOptions{}, args.views, seed);
    if (!r.ok())
      throw InputError(ExitCode::kInvalidContent,
                       "stereo: calibration of the simulated rig failed: " + r.message);
    calibration = r.calibration;
  }
  // Where the rig stands, as perception is told: the truth, or a hand-eye calibration's estimate
  // (the images are rendered from the true pose either way).
  if (camera_pose) calibration.camera1_to_scene = *camera_pose;
  if (!quiet) {
    std::printf(
        "stereo: %s rig, baseline %.4f m, %d chessboard views, reprojection error %.3f px%s\n",
        calibration.vertical() ? "vertical" : "horizontal", calibration.baselineM(),
        calibration.views, calibration.rms_px,
        args.calib_dir.empty() ? " (calibrated from rendered views)" : "");
  }
  stereo::MatchOptions match;
  match.algorithm = stereo::algorithmFromName(args.algo);
  match.downscale = args.downscale;
  sim::SimOptions options;
  options.camera.noise = noise;
  options.arm.robot = std::move(arm);
  auto env =
      std::make_unique<pipeline::StereoSimEnvironment>(scene, options, rig, calibration, match);
  if (!quiet) {
    for (const auto& note : env->world().notes()) std::printf("sim: %s\n", note.c_str());
  }
  return env;
}

}  // namespace tableclear::cli
