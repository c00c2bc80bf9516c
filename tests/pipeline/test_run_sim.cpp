// The closed loop in MuJoCo (no mocks): rendered depth with noise → perception → state → plan →
// IK → physical execution, until the table is clear.

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scene_builder.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/perception/cloud.hpp"
#include "tableclear/perception/perceive.hpp"
#include "tableclear/pipeline/loop.hpp"
#include "tableclear/pipeline/sim_environment.hpp"
#include "tableclear/pipeline/standard_backends.hpp"
#include "tableclear/pipeline/trace.hpp"

namespace tableclear::pipeline {
namespace {

using test::box;
using test::sceneOf;

const std::string kData = TABLECLEAR_DATA_DIR;

struct SimRun {
  RunResult result;
  std::string trace;    // trace.jsonl
  std::string summary;  // summary.json
};

SimRun runSim(const Scene& scene, bool allow_pushes = true, unsigned seed = 1) {
  DepthNoiseOptions noise;
  noise.seed = seed;
  SimEnvironment env(scene, sim::SimOptions{}, noise);
  StandardLoopOptions options;
  options.allow_pushes = allow_pushes;
  options.max_iterations = 25;
  options.reach.ik.seed = seed;
  SimRun run;
  options.on_iteration = [&](const IterationRecord& r) { run.trace += traceLine(r) + "\n"; };
  const auto robot = kinematics::RobotModel::barrettWam(
      poseFromXyzRpy(scene.robot.base_xyz, scene.robot.base_rpy));
  run.result = runLoop(env, robot, options);
  run.summary = summaryJson(run.result,
                            RunInfo{scene.name, static_cast<int>(scene.objects.size()),
                                    allow_pushes ? "planner" : "grasp-only", "point_cloud", seed});
  return run;
}

TEST(RunSim, TheSimulatedCameraGivesDepthAndRegisteredColour) {
  const Scene scene = sceneOf({box("a", 0.55, 0.0, {0.05, 0.10, 0.06})});
  SimEnvironment env(scene, sim::SimOptions{}, DepthNoiseOptions{});
  const DepthFrame frame = env.observe();
  const std::size_t pixels =
      static_cast<std::size_t>(frame.intrinsics.width) * frame.intrinsics.height;
  ASSERT_EQ(frame.depth_m.size(), pixels);
  ASSERT_EQ(frame.rgb.size(), 3 * pixels);
  const perception::Cloud cloud = perception::cloudFromDepthFrame(frame);
  ASSERT_EQ(cloud.rgb.size(), pixels);
  std::set<std::array<std::uint8_t, 3>> colours(cloud.rgb.begin(), cloud.rgb.end());
  EXPECT_GT(colours.size(), 2u);  // the table, the box, shading: not a blank image
}

// Two boxes of one height side by side, touching: their tops are one plane, which LCCP keeps
// as one segment 12 cm across — no gripper takes it. Their colours tell them apart.
TEST(RunSim, TouchingBoxesOfOneHeightAreToldApartByColour) {
  Scene scene = sceneOf(
      {box("red", 0.55, 0.03, {0.10, 0.06, 0.04}), box("blue", 0.55, -0.03, {0.10, 0.06, 0.04})});
  scene.objects[0].rgba = {0.9, 0.15, 0.1, 1.0};
  scene.objects[1].rgba = {0.15, 0.3, 0.9, 1.0};
  SimEnvironment env(scene, sim::SimOptions{}, DepthNoiseOptions{});
  const DepthFrame frame = env.observe();
  const perception::Cloud cloud = perception::cloudFromDepthFrame(frame);
  perception::PerceptionInput input;
  input.cloud = &cloud;
  input.frame = perception::FrameSource::kCameraPose;
  input.camera_to_scene = frame.camera_to_scene;
  const perception::PerceptionResult two = perception::perceive(input);
  ASSERT_EQ(two.objects.size(), 2u) << two.message;
  for (const auto& o : two.objects) {
    std::printf("%s: centroid (%.3f %.3f) size %.3f x %.3f\n", o.name.c_str(), o.centroid.x(),
                o.centroid.y(), o.box.size.x(), o.box.size.y());
    EXPECT_NEAR(std::abs(o.centroid.y()), 0.03, 0.015)
        << o.name;  // one box each, either side of y = 0
    EXPECT_NEAR(o.centroid.x(), 0.55, 0.015) << o.name;
  }
  EXPECT_LT(two.objects[0].centroid.y() * two.objects[1].centroid.y(), 0.0);
  perception::PerceptionOptions off;
  off.color_split_width_m = 0.0;
  EXPECT_EQ(perception::perceive(input, off).objects.size(), 1u);  // what LCCP alone sees
}

TEST(RunSim, SeparatedObjectsAreClearedWithThreeGrasps) {
  const Scene scene = sceneOf({box("a", 0.45, 0.15, {0.05, 0.10, 0.06}),
                               box("b", 0.6, -0.15, {0.04, 0.12, 0.05}, 0.4),
                               box("c", 0.7, 0.1, {0.05, 0.05, 0.05})});
  const SimRun run = runSim(scene);
  EXPECT_TRUE(run.result.cleared) << run.trace;
  EXPECT_EQ(run.result.grasps, 3) << run.trace;
  EXPECT_EQ(run.result.pushes, 0);
  EXPECT_EQ(run.result.removed.size(), 3u);
  EXPECT_TRUE(run.result.fell_off_table.empty());
}

TEST(RunSim, AToppledThinCylinderIsGraspedAtTheFirstTry) {
  // A 3.3 cm cylinder lying on its side. With the fingers closing 2.25 cm below its top (as
  // docs/design.md fixes), their tips were aimed 1.35 cm into the table, the arm stopped on it and
  // the cylinder was squeezed out; the grasp now keeps the fingertips above the table.
  SceneObject lying = test::cylinder("lying", 0.55, 0.0, 0.0165, 0.10);
  lying.pose = poseFromXyzRpy({0.55, 0.0, 0.0165}, {M_PI / 2, 0.0, 1.0});
  const SimRun run = runSim(sceneOf({lying}));
  EXPECT_TRUE(run.result.cleared) << run.trace;
  EXPECT_EQ(run.result.grasps, 1) << run.trace;
  EXPECT_EQ(run.result.failed_grasps, 0);
  EXPECT_EQ(run.result.removed, (std::vector<std::string>{"lying"}));
}

// Issue 32: a block 4.8 cm long and 2.1 cm wide is too narrow for the closed gripper across its
// principal axis; it is grasped across its 4.8 cm side, lifted and binned — not left on the table
// as nothing_actionable.
TEST(RunSim, ANarrowBlockIsGraspedAcrossItsWideSide) {
  const SimRun run = runSim(sceneOf({box("block", 0.55, 0.0, {0.048, 0.021, 0.06})}));
  EXPECT_TRUE(run.result.success) << run.trace;
  EXPECT_EQ(run.result.grasps, 1) << run.trace;
  EXPECT_EQ(run.result.pushes, 0) << run.trace;
  ASSERT_FALSE(run.result.records.empty());
  const geometry::ObjectState& seen = run.result.records.front().geometry.front();
  EXPECT_TRUE(seen.grasp.turned);
  EXPECT_GT(seen.grasp.width_m, 0.035) << "across the wide side";
}

// Side by side, 5 mm apart, each grasped across y: a finger would have to enter the gap.
Scene touchingPair() {
  return sceneOf({box("left", 0.55, 0.0325, {0.08, 0.06, 0.05}),
                  box("right", 0.55, -0.0325, {0.08, 0.06, 0.07})},
                 "touching");
}

TEST(RunSim, TouchingBoxesAreClearedWithAPush) {
  const SimRun run = runSim(touchingPair());
  EXPECT_TRUE(run.result.cleared) << run.trace;
  EXPECT_GE(run.result.pushes, 1) << run.trace;
  EXPECT_EQ(run.result.removed.size(), 2u) << run.trace;
}

TEST(RunSim, TouchingBoxesWithoutPushesAreNotCleared) {
  const SimRun run = runSim(touchingPair(), /*allow_pushes=*/false);
  EXPECT_FALSE(run.result.cleared) << run.trace;
  EXPECT_EQ(run.result.pushes, 0);
  EXPECT_EQ(run.result.stop, StopReason::kNothingActionable);
  EXPECT_TRUE(run.result.removed.empty()) << run.trace;
}

TEST(RunSim, AStackedPairIsClearedTopFirst) {
  const Scene scene = sceneOf({box("bottom", 0.6, 0.0, {0.06, 0.06, 0.05}),
                               box("top", 0.6, 0.0, {0.04, 0.04, 0.04}, 0.0, 0.05)});
  const SimRun run = runSim(scene);
  EXPECT_TRUE(run.result.cleared) << run.trace;
  ASSERT_EQ(run.result.removed.size(), 2u) << run.trace;
  EXPECT_EQ(run.result.removed.front(), "top") << run.trace;
}

TEST(RunSim, AnObjectBeyondReachIsDroppedAndTheRestCleared) {
  Scene scene =
      sceneOf({box("near", 0.4, 0.1, {0.05, 0.12, 0.05}), box("far", 0.8, 0.1, {0.05, 0.12, 0.05}),
               box("mid", 0.5, -0.15, {0.05, 0.10, 0.05}, 0.5)});
  scene.robot.base_xyz = Eigen::Vector3d(-0.2, 0.0, 0.0);  // "far" is out of the arm's reach
  const SimRun run = runSim(scene);
  EXPECT_FALSE(run.result.cleared);
  EXPECT_EQ(run.result.stop, StopReason::kNothingActionable) << run.trace;
  EXPECT_EQ(run.result.removed.size(), 2u) << run.trace;
  EXPECT_EQ(run.result.dropped_from_goal.size(), 1u) << run.trace;
}

TEST(RunSim, SameSeedSameSummaryAndTrace) {
  const Scene scene = readScene(kData + "/scenes/thesis/simple3_1.json");
  const SimRun a = runSim(scene, true, 5);
  const SimRun b = runSim(scene, true, 5);
  EXPECT_EQ(timingFreeJson(a.summary), timingFreeJson(b.summary));
  EXPECT_EQ(timingFreeJson(a.trace), timingFreeJson(b.trace));
  EXPECT_FALSE(a.trace.empty());
}

class ThesisScene : public ::testing::TestWithParam<const char*> {};

TEST_P(ThesisScene, IsCleared) {
  const Scene scene = readScene(kData + "/scenes/thesis/" + GetParam() + ".json");
  const SimRun run = runSim(scene);
  std::printf(
      "[ figures ] %s: cleared %d, %zu of %zu removed, %d actions (%d pushes, %d grasps, %d "
      "failed), "
      "%zu fell, %d iterations, decision %.0f ms per iteration\n",
      GetParam(), run.result.cleared, run.result.removed.size(), scene.objects.size(),
      run.result.actions, run.result.pushes, run.result.grasps, run.result.failed_grasps,
      run.result.fell_off_table.size(), run.result.iterations,
      run.result.times.decisionMs() / std::max<std::size_t>(1, run.result.records.size()));
  EXPECT_TRUE(run.result.cleared) << run.trace;
}

INSTANTIATE_TEST_SUITE_P(All, ThesisScene,
                         ::testing::Values("simple3_1", "simple4_1", "simple5_1", "comparison1"));

}  // namespace
}  // namespace tableclear::pipeline
