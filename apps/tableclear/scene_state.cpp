#include "scene_state.hpp"

#include <chrono>

#include "tableclear/core/error.hpp"
#include "tableclear/core/scene_io.hpp"

namespace tableclear::cli {

SceneState sceneState(const std::string& path, const PerfectPerceptionOptions& perception) {
  SceneState s;
  s.scene = path.empty() ? defaultScene() : readScene(path);
  const auto t0 = std::chrono::steady_clock::now();
  s.seen = perceiveGroundTruth(s.scene, perception);
  s.models_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  s.result = geometry::generateState(s.seen.models, s.seen.table);
  return s;
}

void addRobotOptions(CLI::App* cmd, RobotArgs& args) {
  cmd->add_option("--urdf", args.urdf, "the arm's URDF instead of the embedded Barrett WAM")
      ->group("Robot");
  cmd->add_option("--base-link", args.base_link, "first link of the chain (with --urdf)")
      ->group("Robot");
  cmd->add_option("--tip-link", args.tip_link, "last link of the chain (with --urdf)")
      ->group("Robot");
  cmd->add_option(
         "--tcp", args.tcp,
         "tool centre point in the tip link: x y z roll pitch yaw (m, rad); +z = approach, "
         "+y = closing")
      ->expected(6)
      ->capture_default_str()
      ->group("Robot");
}

kinematics::RobotModel sceneRobot(const Scene& scene, const RobotArgs& args) {
  const Pose mount = poseFromXyzRpy(scene.robot.base_xyz, scene.robot.base_rpy);
  const Pose tool = poseFromXyzRpy(Eigen::Vector3d(args.tcp[0], args.tcp[1], args.tcp[2]),
                                   Eigen::Vector3d(args.tcp[3], args.tcp[4], args.tcp[5]));
  if (args.urdf.empty()) {
    if (!args.base_link.empty() || !args.tip_link.empty()) {
      throw InputError(ExitCode::kUsage, "--base-link and --tip-link need --urdf");
    }
    const RobotArgs defaults;
    if (args.tcp == defaults.tcp) return kinematics::RobotModel::barrettWam(mount);
    return kinematics::RobotModel::fromUrdfString(kinematics::RobotModel::wamUrdfText(),
                                                  "<embedded wam7.urdf>", "wam_base",
                                                  "wam_tool_plate", tool, mount)
        .withHome(kinematics::RobotModel::wamHome());
  }
  if (args.base_link.empty() || args.tip_link.empty()) {
    throw InputError(ExitCode::kUsage, "--urdf needs --base-link and --tip-link");
  }
  return kinematics::RobotModel::fromUrdfFile(args.urdf, args.base_link, args.tip_link, tool,
                                              mount);
}

}  // namespace tableclear::cli
