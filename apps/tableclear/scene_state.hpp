#pragma once
// Shared by the subcommands that start from a scene: perfect perception, then the state.

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/core/scene.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/kinematics/robot_model.hpp"

namespace tableclear::cli {

struct SceneState {
  Scene scene;
  PerfectPerceptionResult seen;
  geometry::StateResult result;
  double models_ms = 0.0;
};

/// Reads `path` (empty = the embedded default scene), models its objects from above and
/// generates the state.
SceneState sceneState(const std::string& path, const PerfectPerceptionOptions& perception = {});

/// Which arm: the embedded Barrett WAM, or any revolute chain of a URDF.
struct RobotArgs {
  std::string urdf;       ///< empty = the embedded WAM
  std::string base_link;  ///< with urdf
  std::string tip_link;   ///< with urdf
  /// TCP in the tip link's frame: x y z (m) roll pitch yaw (rad, URDF convention). Its frame
  /// must be the gripper frame: +z the approach direction, +y the closing direction.
  std::vector<double> tcp = {0.0, 0.0, kinematics::kWamTcpOffsetM, 0.0, 0.0, 0.0};
};

/// Registers --urdf, --base-link, --tip-link and --tcp on `cmd`.
void addRobotOptions(CLI::App* cmd, RobotArgs& args);

/// The arm of `args`, mounted where the scene says (`robot.base_xyz`, `base_rpy`).
/// \throws InputError for a bad URDF or missing link names.
kinematics::RobotModel sceneRobot(const Scene& scene, const RobotArgs& args = {});

}  // namespace tableclear::cli
