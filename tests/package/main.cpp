// The package test's program: a little of every layer, through the installed headers and
// libraries only. Prints one line per step; consume.cmake checks them.

#include <cstdio>
#include <string>

#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/kinematics/robot_model.hpp"
#include "tableclear/pipeline/kinematic_environment.hpp"
#include "tableclear/pipeline/loop.hpp"
#include "tableclear/pipeline/standard_backends.hpp"
#include "tableclear/report/top_view.hpp"
#include "tableclear/symbolic/planner.hpp"

int main() {
  namespace tc = tableclear;
  const tc::Scene scene = tc::defaultScene();
  const tc::PerfectPerceptionResult seen = tc::perceiveGroundTruth(scene);
  const tc::geometry::StateResult state = tc::geometry::generateState(seen.models, seen.table);
  const tc::symbolic::PlanResult plan = tc::symbolic::plan(state.state);
  std::printf("plan: %s, %zu actions, cost %d\n", tc::symbolic::planStatusName(plan.status),
              plan.plan.size(), plan.cost);

  const std::string svg =
      tc::report::renderSvg(tc::report::stateView(seen.models, seen.table, state));
  std::printf("svg: %zu bytes\n", svg.size());

  // The closed loop without physics or point clouds: milliseconds.
  tc::pipeline::KinematicEnvironment env(scene);
  tc::pipeline::StandardLoopOptions options;
  options.perception_source = tc::pipeline::PerceptionSource::kGroundTruth;
  const auto robot = tc::kinematics::RobotModel::barrettWam(
      tc::poseFromXyzRpy(scene.robot.base_xyz, scene.robot.base_rpy));
  const tc::pipeline::RunResult run = tc::pipeline::runLoop(env, robot, options);
  std::printf("loop: %s after %d actions\n", tc::pipeline::stopReasonName(run.stop), run.actions);
  return plan.status == tc::symbolic::PlanStatus::kSolved && run.cleared ? 0 : 1;
}
