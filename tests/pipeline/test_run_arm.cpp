// The loop with the arm (issue 16), real MuJoCo and real OMPL, no mocks: each action's motion
// planned collision-free against the table, the bin, the camera mount and the perceived
// objects, executed joint by joint by the simulated WAM.

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scene_builder.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/pipeline/experiment.hpp"
#include "tableclear/pipeline/kinematic_environment.hpp"
#include "tableclear/pipeline/loop.hpp"
#include "tableclear/pipeline/standard_backends.hpp"
#include "tableclear/pipeline/trace.hpp"

namespace tableclear::pipeline {
namespace {

using test::box;
using test::sceneOf;

const std::string kData = TABLECLEAR_DATA_DIR;

struct ArmRun {
  RunResult result;
  std::string trace;
  std::string summary;
};

ArmRun runArm(const Scene& scene, PerceptionSource perception = PerceptionSource::kPointCloud,
              unsigned seed = 1, PhysicsKind physics = PhysicsKind::kMujoco,
              RunSettings settings = {},
              const std::function<void(StandardLoopOptions&)>& adjust = {}) {
  const kinematics::RobotModel robot = sceneRobot(scene);
  DepthNoiseOptions noise;
  noise.seed = seed;
  std::unique_ptr<Environment> env =
      makeEnvironment(physics, scene, noise, std::make_shared<const kinematics::RobotModel>(robot));
  settings.arm = ArmKind::kWam;
  settings.perception = perception;
  settings.seed = seed;
  settings.max_iterations = 25;
  StandardLoopOptions options = loopOptionsFor(settings, scene);
  if (adjust) adjust(options);
  ArmRun run;
  options.on_iteration = [&](const IterationRecord& r) { run.trace += traceLine(r) + "\n"; };
  run.result = runLoop(*env, robot, options);
  RunInfo info{scene.name, static_cast<int>(scene.objects.size()), "planner", "point_cloud", seed};
  info.arm = "wam7";
  run.summary = summaryJson(run.result, info);
  return run;
}

/// Every executed action was planned as a motion and executed by the arm without touching
/// anything but its target.
void expectArmClean(const ArmRun& run) {
  EXPECT_TRUE(run.result.arm);
  EXPECT_EQ(run.result.unplanned_arm_contacts, 0) << run.trace;
  EXPECT_GT(run.result.motion.paths_planned, 0);
  for (const IterationRecord& r : run.result.records) {
    if (!r.action) continue;
    EXPECT_FALSE(r.segments.empty()) << "iteration " << r.iteration;
    EXPECT_TRUE(r.outcome.arm.used) << "iteration " << r.iteration;
    EXPECT_TRUE(r.outcome.arm.contacts.empty())
        << "iteration " << r.iteration << ": " << r.outcome.arm.contacts.front();
  }
}

void printFigures(const char* name, const ArmRun& run) {
  std::printf(
      "[ figures ] %s with the arm: cleared %d, %zu removed, %d actions, %zu fell, %d paths "
      "planned (%d failed), path planning %.1f ms per action (median), robot motion %.1f s, %d "
      "unplanned arm contacts\n",
      name, run.result.cleared, run.result.removed.size(), run.result.actions,
      run.result.fell_off_table.size(), run.result.motion.paths_planned,
      run.result.motion.path_failures, medianPathPlanningMs(run.result), run.result.arm_motion_s,
      run.result.unplanned_arm_contacts);
}

// A 45 cm box in front of the base, between it and a target at the far right, seen exactly
// (ground truth: it stands at the image border). The straight joint interpolation from home
// to the target's first IK solution sweeps the upper arm through it (tests/reach); the
// planned motion does not touch it. Grasp-only, and the box (8 cm) too wide for the gripper:
// the target's grasp is the one action, the box stays.
TEST(RunArm, ATallObjectBetweenTheBaseAndTheTargetIsNotTouched) {
  const Scene scene = sceneOf(
      {box("tall", 0.2, 0.0, {0.08, 0.08, 0.45}), box("target", 0.75, -0.3, {0.05, 0.05, 0.08})});
  RunSettings settings;
  settings.strategy = Strategy::kGraspOnly;
  const ArmRun run =
      runArm(scene, PerceptionSource::kGroundTruth, 1, PhysicsKind::kMujoco, settings);
  printFigures("tall object", run);
  ASSERT_FALSE(run.result.records.empty());
  const IterationRecord& first = run.result.records.front();
  EXPECT_EQ(first.action_text, "(grasp target)") << run.trace;
  EXPECT_TRUE(first.outcome.grasp_succeeded) << run.trace;
  for (const std::string& name : first.outcome.moved) EXPECT_NE(name, "tall") << run.trace;
  EXPECT_EQ(run.result.removed, std::vector<std::string>{"target"}) << run.trace;
  expectArmClean(run);
}

// A grasp whose every path is blocked (a small box beside a 50 cm one too wide to grasp, so
// that the gripper over the small one would be inside the tall one) is backtracked with the
// reason path_blocked, and the rest of the table is cleared. Kinematic physics: the motion is
// planned, the outcome decreed, so only the reasoning is tested.
TEST(RunArm, AnActionWhosePathsAreAllBlockedIsBacktracked) {
  const Scene scene = sceneOf({box("tall", 0.45, 0.2, {0.08, 0.08, 0.50}),
                               box("small", 0.45, 0.29, {0.05, 0.05, 0.05}),
                               box("free", 0.7, -0.2, {0.05, 0.05, 0.05})});
  RunSettings settings;
  settings.strategy = Strategy::kGraspOnly;
  const ArmRun run =
      runArm(scene, PerceptionSource::kGroundTruth, 1, PhysicsKind::kKinematic, settings);
  EXPECT_EQ(run.result.removed, std::vector<std::string>{"free"}) << run.trace;
  bool blocked = false;
  for (const IterationRecord& r : run.result.records)
    for (const auto& b : r.backtracks)
      blocked =
          blocked || (b.action.object >= 0 &&
                      r.state.objects[static_cast<std::size_t>(b.action.object)].name == "small" &&
                      b.reason.rfind("path_blocked: ", 0) == 0);
  EXPECT_TRUE(blocked) << run.trace;
  EXPECT_NE(run.trace.find("\"reason\":\"path_blocked\""), std::string::npos);
  EXPECT_EQ(run.result.dropped_from_goal, (std::vector<std::string>{"small", "tall"})) << run.trace;
}

TEST(RunArm, TheDefaultSceneIsClearedWithTheArm) {
  const ArmRun run = runArm(defaultScene());
  printFigures("default scene", run);
  EXPECT_TRUE(run.result.cleared) << run.trace;
  EXPECT_TRUE(run.result.fell_off_table.empty()) << run.trace;
  expectArmClean(run);
  // The summary's arm block.
  EXPECT_NE(run.summary.find("\"model\": \"wam7\""), std::string::npos) << run.summary;
  EXPECT_NE(run.summary.find("\"motion_planning\""), std::string::npos) << run.summary;
  // The trace has each segment's (subsampled) joint path.
  EXPECT_NE(run.trace.find("\"motion\":[{\"kind\""), std::string::npos);
}

TEST(RunArm, SameSeedSameTrace) {
  const Scene scene = readScene(kData + "/scenes/thesis/simple3_1.json");
  const ArmRun a = runArm(scene, PerceptionSource::kPointCloud, 3);
  const ArmRun b = runArm(scene, PerceptionSource::kPointCloud, 3);
  EXPECT_EQ(timingFreeJson(a.trace), timingFreeJson(b.trace));
  EXPECT_EQ(timingFreeJson(a.summary), timingFreeJson(b.summary));
}

/// Where `name` is on the table after iteration `record` (the simulator's truth), or null.
const Eigen::Vector3d* afterwards(const IterationRecord& record, const std::string& name) {
  for (const auto& o : record.outcome.on_table_after)
    if (o.name == name) return &o.xyz;
  return nullptr;
}

// Issue 32: a 30 cm box under a camera mount 0.7 m above the table. Lifted the fixed 0.30 m of
// before, the arm's wrist is in the mount at the post-grasp pose, and the grasp is backtracked;
// lifted the lowest that clears its neighbours (it has none: min_lift_m), it is binned.
TEST(RunArm, ATallObjectUnderTheCameraMountIsLiftedAndBinned) {
  Scene scene = sceneOf({box("tall", 0.6, 0.1, {0.05, 0.06, 0.30})});
  scene.camera = test::overheadCamera();
  const ArmRun run = runArm(scene);
  printFigures("30 cm object", run);
  EXPECT_TRUE(run.result.success) << run.trace;
  EXPECT_EQ(run.result.grasps, 1) << run.trace;
  EXPECT_EQ(run.result.backtracks, 0) << run.trace;
  expectArmClean(run);
  ASSERT_FALSE(run.result.records.empty());
  const IterationRecord& first = run.result.records.front();
  ASSERT_EQ(first.waypoints.size(), 3u);
  const double lift =
      first.waypoints[2].pose.translation().z() - first.waypoints[1].pose.translation().z();
  EXPECT_NEAR(lift, geometry::WaypointOptions{}.min_lift_m, 1e-6);

  const ArmRun fixed = runArm(scene, PerceptionSource::kPointCloud, 1, PhysicsKind::kMujoco, {},
                              [](StandardLoopOptions& o) { o.waypoints.min_lift_m = 0.30; });
  EXPECT_FALSE(fixed.result.cleared) << fixed.trace;
  EXPECT_NE(fixed.trace.find("vs camera"), std::string::npos) << fixed.trace;
}

// Issue 32: a grasp with 1 cm between the open fingers and a neighbour, which the old 2 cm
// rule blocked (a preparatory push first), is taken directly and leaves the neighbour where it
// was (the clearance was measured: docs/experiments/grasp-clearance).
TEST(RunArm, AGraspWithACentimetreToSpareIsTakenWithoutAPush) {
  // The target is grasped across its 5 cm: the open fingers' outer faces are 6.5 cm from its
  // centre line, the neighbour's face 7.5 cm.
  // The neighbour, a 2 cm wall, is too thin to grasp (or push): it stays, and the target
  // must be taken beside it.
  const Scene scene = sceneOf({box("target", 0.55, 0.0, {0.08, 0.05, 0.06}),
                               box("neighbour", 0.55, 0.085, {0.12, 0.02, 0.10})});
  const ArmRun run = runArm(scene);
  printFigures("1 cm to spare", run);
  EXPECT_EQ(run.result.removed, std::vector<std::string>{"target"}) << run.trace;
  EXPECT_EQ(run.result.pushes, 0) << run.trace;
  EXPECT_EQ(run.result.grasps, 1) << run.trace;
  expectArmClean(run);
  ASSERT_FALSE(run.result.records.empty());
  const IterationRecord& first = run.result.records.front();
  ASSERT_EQ(first.outcome.removed, std::vector<std::string>{"target"}) << run.trace;
  const Eigen::Vector3d* left = afterwards(first, "neighbour");
  ASSERT_NE(left, nullptr);
  EXPECT_LT((left->head<2>() - Eigen::Vector2d(0.55, 0.085)).norm(), 0.005) << "unmoved";
  // The old rule: 2 cm around the open gripper, on the same perceived objects.
  geometry::StateOptions old_rule;
  old_rule.grasp_clearance_m = 0.02;
  const geometry::StateResult old_state =
      geometry::generateState(first.objects, TablePlane{}, old_rule);  // the table top: z = 0
  EXPECT_FALSE(old_state.state.block_grasp.empty()) << "the 2 cm rule blocked a grasp here";
}

// Issue 32: a 25 cm box whose grasp a 30 cm wall 5 mm beside it blocks is pushed away from
// the wall low, the gripper leaning back, and moves its planned length (±30 %), upright.
TEST(RunArm, ATallBoxIsPushedItsPlannedLength) {
  const Scene scene = sceneOf(
      {box("tall", 0.5, 0.12, {0.05, 0.06, 0.25}), box("wall", 0.5, 0.165, {0.14, 0.02, 0.30})});
  const ArmRun run = runArm(scene);
  printFigures("tall box push", run);
  int checked = 0;
  Eigen::Vector3d before(0.5, 0.12, 0.125);
  for (const IterationRecord& r : run.result.records) {
    const Eigen::Vector3d* after = afterwards(r, "tall");
    if (r.action && r.action->kind == symbolic::Action::Kind::kPush && after &&
        r.outcome.moved.size() >= 1) {
      const geometry::PushInfo& push = r.geometry[static_cast<std::size_t>(r.action->object)]
                                           .pushes[static_cast<std::size_t>(r.action->dir)];
      const double moved = (*after - before).dot(push.direction);
      std::printf("[ figures ] push of %.3f m moved the 25 cm box %.3f m along it\n", push.length_m,
                  moved);
      EXPECT_NEAR(moved, push.length_m, 0.3 * push.length_m) << run.trace;
      EXPECT_LT(std::abs(after->z() - 0.125), 0.01) << "upright";
      ++checked;
    }
    if (after) before = *after;
  }
  EXPECT_GE(checked, 1) << "the box was pushed: " << run.trace;
  EXPECT_EQ(run.result.unplanned_arm_contacts, 0) << run.trace;
}

class ThesisSceneWithArm : public ::testing::TestWithParam<const char*> {};

TEST_P(ThesisSceneWithArm, IsClearedWithoutUnplannedContact) {
  const Scene scene = readScene(kData + "/scenes/thesis/" + GetParam() + ".json");
  const ArmRun run = runArm(scene);
  printFigures(GetParam(), run);
  EXPECT_TRUE(run.result.cleared) << run.trace;
  expectArmClean(run);
}

INSTANTIATE_TEST_SUITE_P(All, ThesisSceneWithArm,
                         ::testing::Values("simple3_1", "simple4_1", "simple5_1", "comparison1"));

}  // namespace
}  // namespace tableclear::pipeline
