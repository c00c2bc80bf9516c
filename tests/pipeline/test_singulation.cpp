// The singulation push end to end (issue 17, item 4): real MuJoCo, the simulated WAM, point-cloud
// perception. Two touching boxes of one colour and one height are seen as one segment too wide
// for the gripper; it is singulated instead of the loop stopping as nothing_actionable, and the
// table is cleared. A really big single box is singulated at most LoopOptions::max_singulations
// times and then given up as nothing_actionable.

#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "scene_builder.hpp"
#include "tableclear/pipeline/experiment.hpp"
#include "tableclear/pipeline/loop.hpp"
#include "tableclear/pipeline/standard_backends.hpp"
#include "tableclear/pipeline/trace.hpp"

namespace tableclear::pipeline {
namespace {

using test::box;
using test::sceneOf;

struct LoopRun {
  RunResult result;
  std::string trace;
  std::string summary;
};

LoopRun runScene(const Scene& scene, Strategy strategy = Strategy::kPlanner,
                 PhysicsKind physics = PhysicsKind::kMujoco) {
  const kinematics::RobotModel robot = sceneRobot(scene);
  DepthNoiseOptions noise;
  noise.seed = 1;
  std::unique_ptr<Environment> env =
      makeEnvironment(physics, scene, noise, std::make_shared<const kinematics::RobotModel>(robot));
  RunSettings settings;
  settings.arm = ArmKind::kWam;
  settings.seed = 1;
  settings.strategy = strategy;
  settings.max_iterations = 12;
  StandardLoopOptions options = loopOptionsFor(settings, scene);
  LoopRun r;
  options.on_iteration = [&](const IterationRecord& rec) { r.trace += traceLine(rec) + "\n"; };
  r.result = runLoop(*env, robot, options);
  r.summary = summaryJson(r.result, RunInfo{scene.name, static_cast<int>(scene.objects.size()),
                                            strategyName(strategy), "point_cloud", 1, "wam7"});
  return r;
}

/// Two 5 × 9 × 6 cm boxes of one colour touching along their 9 cm sides: a 10 × 9 cm segment
/// (with the default camera, the thesis's pose, perception merges them).
Scene samePair() {
  SceneObject left = box("left", 0.575, 0.15, {0.05, 0.09, 0.06});
  SceneObject right = box("right", 0.625, 0.15, {0.05, 0.09, 0.06});
  left.rgba = right.rgba = Eigen::Vector4d(0.8, 0.3, 0.2, 1.0);
  left.mass = right.mass = 0.2;
  return sceneOf({left, right}, "same_colour_pair");
}

TEST(Singulation, TouchingSameColourBoxesAreSingulatedThenCleared) {
  const LoopRun r = runScene(samePair());
  ASSERT_FALSE(r.result.records.empty());
  // Perception sees one segment too wide to grasp: ambiguous, and singulated first.
  const IterationRecord& first = r.result.records.front();
  ASSERT_EQ(first.objects.size(), 1u) << r.trace;
  EXPECT_GT(first.geometry[0].grasp.width_m, 0.07) << r.trace;
  EXPECT_TRUE(first.geometry[0].ambiguous) << r.trace;
  // Before singulating, the loop looked again (LoopOptions::look_again): the second camera,
  // from the side, fused with the first, cannot split two flush boxes of one colour either.
  EXPECT_TRUE(first.look_again.taken) << r.trace;
  EXPECT_EQ(first.look_again.ambiguous_before, 1u);
  EXPECT_EQ(first.look_again.objects_after, 1u);
  EXPECT_GT(first.look_again.points, 100000u);
  EXPECT_NE(r.trace.find("\"look_again\""), std::string::npos);
  EXPECT_GE(r.result.looks_again, 1);
  EXPECT_NE(r.summary.find("\"looks_again\""), std::string::npos);
  ASSERT_TRUE(first.action.has_value());
  EXPECT_EQ(first.action->kind, symbolic::Action::Kind::kSingulate) << r.trace;
  EXPECT_EQ(first.action_text, "(singulate o0)");
  EXPECT_EQ(first.waypoints.size(), 5u);
  EXPECT_TRUE(first.outcome.arm.contacts.empty()) << r.trace;
  // The trace and the summary say so; the table is cleared, both boxes in the bin.
  EXPECT_NE(r.trace.find("\"kind\":\"singulate\""), std::string::npos);
  EXPECT_NE(r.trace.find("\"ambiguous\":true"), std::string::npos);
  EXPECT_TRUE(r.result.cleared) << r.trace;
  EXPECT_EQ(r.result.stop, StopReason::kCleared);
  EXPECT_EQ(r.result.removed.size(), 2u) << r.trace;
  EXPECT_TRUE(r.result.fell_off_table.empty()) << r.trace;
  EXPECT_GE(r.result.singulations, 1);
  EXPECT_EQ(r.result.pushes + r.result.singulations + r.result.grasps, r.result.actions);
  EXPECT_NE(r.summary.find("\"singulations\": " + std::to_string(r.result.singulations)),
            std::string::npos)
      << r.summary;
  EXPECT_EQ(r.result.unplanned_arm_contacts, 0) << r.trace;
}

TEST(Singulation, GraspOnlyDoesNotSingulate) {
  const LoopRun r = runScene(samePair(), Strategy::kGraspOnly, PhysicsKind::kKinematic);
  EXPECT_EQ(r.result.singulations, 0) << r.trace;
  EXPECT_EQ(r.result.stop, StopReason::kNothingActionable) << r.trace;
  EXPECT_EQ(r.summary.find("\"singulations\""), std::string::npos) << r.summary;
}

TEST(Singulation, TheReactiveBaselineSingulatesToo) {
  const LoopRun r = runScene(samePair(), Strategy::kReactive);
  ASSERT_FALSE(r.result.records.empty());
  ASSERT_TRUE(r.result.records.front().action.has_value());
  EXPECT_EQ(r.result.records.front().action->kind, symbolic::Action::Kind::kSingulate) << r.trace;
  EXPECT_TRUE(r.result.cleared) << r.trace;
}

// A 14 × 12 cm box is one object, but too wide to be one the gripper could take: singulated
// twice (LoopOptions::max_singulations), moving whole each time, then given up. A 20 × 20 cm
// one cannot even be singulated without leaving the camera's view.
TEST(Singulation, ABigSingleBoxEndsAsNothingActionable) {
  const StandardLoopOptions defaults;
  for (const Eigen::Vector3d& size :
       {Eigen::Vector3d(0.14, 0.12, 0.05), Eigen::Vector3d(0.20, 0.20, 0.05)}) {
    const LoopRun r = runScene(sceneOf({box("big", 0.6, 0.0, size)}, "big_box"));
    EXPECT_EQ(r.result.stop, StopReason::kNothingActionable) << r.trace;
    EXPECT_LE(r.result.singulations, defaults.max_singulations) << r.trace;
    EXPECT_TRUE(r.result.removed.empty());
    ASSERT_FALSE(r.result.records.empty());
    const IterationRecord& last = r.result.records.back();
    EXPECT_FALSE(last.action.has_value());
    ASSERT_EQ(last.geometry.size(), 1u) << r.trace;
    if (r.result.singulations == defaults.max_singulations) {
      EXPECT_FALSE(last.geometry[0].ambiguous) << r.trace;
      EXPECT_NE(r.trace.find("too_many_singulations"), std::string::npos) << r.trace;
    }
  }
}

}  // namespace
}  // namespace tableclear::pipeline
