// The closed loop's logic on the kinematic environment (objects moved by decree, ray-cast
// camera): stop rules, pushes where grasps are blocked, stacks, reach limits, the clearance
// ladder and determinism. Physics is tested with the MuJoCo environment in tests/sim.

#include <algorithm>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "grasp_rules.hpp"
#include "scene_builder.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/pipeline/kinematic_environment.hpp"
#include "tableclear/pipeline/loop.hpp"
#include "tableclear/pipeline/standard_backends.hpp"
#include "tableclear/pipeline/trace.hpp"

namespace tableclear::pipeline {
namespace {

using test::box;
using test::cylinder;
using test::sceneOf;

const std::string kData = TABLECLEAR_DATA_DIR;

struct LoopRun {
  RunResult result;
  std::vector<std::string> actions;  // executed, as text
  std::string trace;                 // trace.jsonl, for failure messages
};

LoopRun runOn(const Scene& scene, PerceptionSource source, bool allow_pushes = true,
              const std::function<void(StandardLoopOptions&)>& adjust = {}) {
  KinematicEnvironment env(scene);
  StandardLoopOptions options;
  if (adjust) adjust(options);
  options.perception_source = source;
  options.allow_pushes = allow_pushes;
  options.max_iterations = 20;
  LoopRun run;
  const auto robot = kinematics::RobotModel::barrettWam(
      poseFromXyzRpy(scene.robot.base_xyz, scene.robot.base_rpy));
  run.result = runLoop(env, robot, options);
  for (const auto& r : run.result.records) {
    if (r.action) run.actions.push_back(r.action_text);
    run.trace += traceLine(r) + "\n";
  }
  return run;
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += s + " ";
  return out;
}

class LoopRuns : public ::testing::TestWithParam<PerceptionSource> {};

TEST_P(LoopRuns, SeparatedObjectsAreClearedWithOneGraspEach) {
  const Scene scene = sceneOf({box("a", 0.45, 0.2, {0.05, 0.10, 0.06}),
                               box("b", 0.6, -0.2, {0.04, 0.12, 0.05}, 0.4),
                               cylinder("c", 0.7, 0.05, 0.025, 0.08)});
  const LoopRun run = runOn(scene, GetParam());
  EXPECT_TRUE(run.result.cleared) << run.trace;
  EXPECT_EQ(run.result.stop, StopReason::kCleared);
  EXPECT_EQ(run.result.grasps, 3);
  EXPECT_EQ(run.result.pushes, 0);
  EXPECT_EQ(run.result.removed.size(), 3u);
  EXPECT_EQ(run.result.iterations, 3);
}

// Two boxes side by side, 5 mm apart, each to be grasped across y: a finger would have to go
// into the gap, so each blocks the other's grasp even at plain collision and one must be
// pushed away first; without pushes the table cannot be cleared. Different heights keep them
// apart for the segmentation (two flat tops at one height 5 mm apart merge into one). 8 cm
// long: too long for the 7 cm opening, so neither can be grasped turned a quarter either
// (StateOptions::turned_grasps; at 7 cm the turned grasp takes them at the 5 mm rung).
Scene touchingPair() {
  return sceneOf({box("left", 0.55, 0.0325, {0.08, 0.06, 0.05}),
                  box("right", 0.55, -0.0325, {0.08, 0.06, 0.07})});
}

TEST_P(LoopRuns, TouchingBoxesNeedAPush) {
  const LoopRun run = runOn(touchingPair(), GetParam());
  EXPECT_TRUE(run.result.cleared) << run.trace;
  EXPECT_GE(run.result.pushes, 1) << joined(run.actions);
  EXPECT_EQ(run.result.grasps, 2);
  ASSERT_FALSE(run.actions.empty());
  EXPECT_EQ(run.actions.front().rfind("(push", 0), 0u) << joined(run.actions);
}

TEST_P(LoopRuns, WithoutPushesTheTouchingBoxesStay) {
  const LoopRun run = runOn(touchingPair(), GetParam(), /*allow_pushes=*/false);
  EXPECT_FALSE(run.result.cleared) << run.trace;
  EXPECT_EQ(run.result.pushes, 0);
  // Not even the last rungs of the ladder (5 mm) let a finger into a 5 mm gap.
  EXPECT_EQ(run.result.stop, StopReason::kNothingActionable);
  EXPECT_EQ(run.result.grasps, 0);
}

TEST_P(LoopRuns, AStackIsClearedTopFirst) {
  const Scene scene = sceneOf({box("bottom", 0.6, 0.0, {0.06, 0.06, 0.05}),
                               box("top", 0.6, 0.0, {0.04, 0.04, 0.04}, 0.0, 0.05)});
  const LoopRun run = runOn(scene, GetParam());
  EXPECT_TRUE(run.result.cleared) << run.trace;
  ASSERT_EQ(run.result.removed.size(), 2u);
  EXPECT_EQ(run.result.removed.front(), "top");
}

TEST_P(LoopRuns, AnObjectBeyondReachIsDroppedAndTheRestCleared) {
  // The arm mounted 0.2 m behind the scene origin: "far" is in the camera's view, but a
  // downward grasp needs the wrist 1.0 m from the shoulder, beyond the WAM's 0.86 m.
  Scene scene =
      sceneOf({box("near", 0.4, 0.1, {0.05, 0.12, 0.05}), box("far", 0.8, 0.1, {0.05, 0.12, 0.05}),
               box("mid", 0.5, -0.15, {0.05, 0.10, 0.05}, 0.5)});
  scene.robot.base_xyz = Eigen::Vector3d(-0.2, 0.0, 0.0);
  const LoopRun run = runOn(scene, GetParam());
  EXPECT_FALSE(run.result.cleared) << run.trace;
  EXPECT_EQ(run.result.stop, StopReason::kNothingActionable);
  EXPECT_EQ(run.result.removed, (std::vector<std::string>{"near", "mid"})) << run.trace;
  EXPECT_EQ(run.result.dropped_from_goal.size(), 1u) << run.trace;
  EXPECT_GE(run.result.backtracks, 1);
}

INSTANTIATE_TEST_SUITE_P(BothPerceptions, LoopRuns,
                         ::testing::Values(PerceptionSource::kGroundTruth,
                                           PerceptionSource::kPointCloud),
                         [](const auto& param_info) {
                           return param_info.param == PerceptionSource::kGroundTruth ? "GroundTruth"
                                                                                     : "PointCloud";
                         });

TEST(LoopClipped, AnObjectCutByTheImageBorderIsActedOnWhenNothingElseIsLeft) {
  // The overhead camera sees y ±0.27 m at the top of a 4 cm box: a 12 x 4 cm box lying along x
  // at y = 0.27 reaches past the image's edge by half. Perception drops it as seen in part;
  // with nothing else on the table the loop perceives again keeping it and grasps it.
  Scene scene = sceneOf({box("edge", 0.6, 0.27, {0.12, 0.04, 0.04})});
  scene.camera = test::overheadCamera();
  auto run = [&](bool act_on_clipped) {
    KinematicEnvironment env(scene);
    StandardLoopOptions options;
    options.act_on_clipped_objects = act_on_clipped;
    options.max_iterations = 5;
    return runLoop(env, kinematics::RobotModel::barrettWam(), options);
  };
  const RunResult off = run(false);
  EXPECT_EQ(off.stop, StopReason::kNothingActionable);
  EXPECT_EQ(off.actions, 0);
  EXPECT_NE(off.final_perception.find("image's edge dropped"), std::string::npos)
      << off.final_perception;
  const RunResult on = run(true);
  EXPECT_TRUE(on.cleared) << on.final_perception;
  EXPECT_EQ(on.removed, (std::vector<std::string>{"edge"}));
  ASSERT_FALSE(on.records.empty());
  EXPECT_EQ(on.records.front().objects.size(), 1u);
}

TEST(LoopLadder, DeadlockedThesisSceneIsClearedByRelaxingTheClearance) {
  // simple5_1 under the grasp rules of before issue 32: every object blocks another and no plan
  // exists at all; the ladder relaxes the clearance until one does.
  const Scene scene = readScene(kData + "/scenes/thesis/simple5_1.json");
  const LoopRun run =
      runOn(scene, PerceptionSource::kGroundTruth, true, test::graspRulesBeforeIssue32);
  EXPECT_TRUE(run.result.cleared) << run.trace;
  ASSERT_FALSE(run.result.records.empty());
  EXPECT_GT(run.result.records.front().rung, 0);
  EXPECT_LT(run.result.records.front().grasp_clearance_m, 0.02);
  // With the measured clearance (7.5 mm) and the grasp candidates it is no deadlock at all.
  const LoopRun measured = runOn(scene, PerceptionSource::kGroundTruth);
  EXPECT_TRUE(measured.result.cleared) << measured.trace;
  ASSERT_FALSE(measured.result.records.empty());
  EXPECT_EQ(measured.result.records.front().rung, 0) << measured.trace;
}

TEST(LoopTrace, SameSeedSameTrace) {
  const Scene scene = readScene(kData + "/scenes/thesis/simple4_1.json");
  auto trace = [&] {
    KinematicEnvironment env(scene);
    StandardLoopOptions options;
    std::string lines;
    options.on_iteration = [&](const IterationRecord& r) { lines += traceLine(r) + "\n"; };
    const RunResult run = runLoop(env, kinematics::RobotModel::barrettWam(), options);
    return timingFreeJson(lines) +
           timingFreeJson(summaryJson(run, RunInfo{scene.name, 4, "planner", "point_cloud", 1}));
  };
  const std::string a = trace();
  EXPECT_EQ(a, trace());
  EXPECT_NE(a.find("\"iteration\":1"), std::string::npos);
  EXPECT_EQ(a.find("times_ms"), std::string::npos);
}

/// Pushes that seem to work but change nothing: the pushed object is reported moved and stays
/// where it was (two touching objects pushed together, back and forth, in simulation).
class StuckPushEnvironment : public Environment {
 public:
  explicit StuckPushEnvironment(Scene scene) : inner_(std::move(scene)) {}
  DepthFrame observe() override { return inner_.observe(); }
  std::optional<Scene> groundTruth() const override { return inner_.groundTruth(); }
  ExecutionReport execute(const symbolic::Action& action, const ObjectModel& target,
                          const std::vector<geometry::Waypoint>& waypoints,
                          const pipeline::ActionReach& plan) override {
    if (action.kind == symbolic::Action::Kind::kGrasp)
      return inner_.execute(action, target, waypoints, plan);
    ExecutionReport report;
    report.moved.push_back(target.name);
    return report;
  }

 private:
  KinematicEnvironment inner_;
};

TEST(LoopStall, PushesThatRemoveNothingRelaxTheLadder) {
  auto rungsOfPushes = [](int stall_pushes) {
    StuckPushEnvironment env(touchingPair());
    StandardLoopOptions options;
    options.perception_source = PerceptionSource::kGroundTruth;
    options.turned_grasps = false;
    options.max_iterations = 9;
    options.stall_pushes = stall_pushes;
    options.revisit_tolerance_m = 0.0;  // the stall rule alone (the cycle rule is tested below)
    std::vector<int> rungs;
    for (const auto& r : runLoop(env, kinematics::RobotModel::barrettWam(), options).records) {
      if (r.action && r.action->kind == symbolic::Action::Kind::kPush) rungs.push_back(r.rung);
    }
    return rungs;
  };
  const std::vector<int> without = rungsOfPushes(0);
  ASSERT_EQ(without.size(), 9u);
  EXPECT_TRUE(std::all_of(without.begin(), without.end(), [&](int r) { return r == without[0]; }));
  const std::vector<int> with = rungsOfPushes(3);
  ASSERT_GE(with.size(), 7u);
  // The first rung with a plan (here 1: at rung 0 the gripper's path blocks every push).
  EXPECT_EQ(with[0], without[0]);
  EXPECT_EQ(with[2], without[0]);
  EXPECT_GT(with[3], with[2]);  // three pushes that removed nothing: one rung down
  EXPECT_GT(with[6], with[3]);  // three more: another
  EXPECT_TRUE(std::is_sorted(with.begin(), with.end()));
}

TEST(LoopCycle, APushThatLedBackToTheSameViewIsNotRepeated) {
  // Every push changes nothing, so every view repeats the first: without the cycle rule the loop
  // makes the same push again and again; with it, each push made from this view is barred from
  // it, and no push is made twice.
  auto pushesMade = [](double tolerance_m, int iterations = 6) {
    StuckPushEnvironment env(touchingPair());
    StandardLoopOptions options;
    options.perception_source = PerceptionSource::kGroundTruth;
    options.turned_grasps = false;
    options.max_iterations = iterations;
    options.stall_pushes = 0;
    options.missed_push_fraction = 0.0;  // the cycle rule alone (missed pushes: test_loop_core)
    options.revisit_tolerance_m = tolerance_m;
    return runLoop(env, kinematics::RobotModel::barrettWam(), options);
  };
  const RunResult without = pushesMade(0.0);
  ASSERT_GE(without.records.size(), 2u);
  EXPECT_EQ(without.records[1].action_text, without.records[0].action_text);
  EXPECT_TRUE(without.records[1].revisits.empty());

  const RunResult with = pushesMade(0.02);
  ASSERT_GE(with.records.size(), 2u);
  EXPECT_TRUE(with.records[0].revisits.empty());
  EXPECT_EQ(with.records[1].revisits, (std::vector<int>{1}));
  const auto& barred = with.records[1].barred_pushes;
  EXPECT_NE(std::find(barred.begin(), barred.end(), with.records[0].action_text), barred.end());
  std::set<std::string> made;
  for (const auto& r : with.records) {
    if (!r.action || r.action->kind != symbolic::Action::Kind::kPush) continue;
    EXPECT_TRUE(made.insert(r.action_text).second) << "repeated " << r.action_text;
    for (const auto& o : r.geometry) {
      for (const auto& p : o.pushes) {
        if (p.status == geometry::PushStatus::kRepeatsACycle) {
          EXPECT_FALSE(p.feasible());
        }
      }
    }
  }
  EXPECT_GE(made.size(), 2u);
  // The trace says so.
  EXPECT_NE(traceLine(with.records[1]).find("\"repeats_iterations\":[1]"), std::string::npos);

  // Once every push is barred and nothing else is actionable, the barred pushes are allowed
  // again rather than stopping with the objects on the table: pushes repeat only from then on.
  const RunResult longer = pushesMade(0.02, 30);
  EXPECT_EQ(longer.stop, StopReason::kMaxIterations);
  std::set<std::string> before_release;
  bool released = false;
  for (const auto& r : longer.records) {
    if (r.barred_pushes_released) {
      released = true;
      EXPECT_FALSE(r.barred_pushes.empty());
      ASSERT_TRUE(r.action.has_value());
      EXPECT_TRUE(before_release.count(r.action_text)) << r.action_text << " was not barred";
      EXPECT_NE(traceLine(r).find("\"released\":true"), std::string::npos);
      break;
    }
    if (r.action && r.action->kind == symbolic::Action::Kind::kPush) {
      EXPECT_TRUE(before_release.insert(r.action_text).second) << "repeated " << r.action_text;
    }
  }
  EXPECT_TRUE(released);
}

TEST(LoopOptionsTest, BadOptionsThrow) {
  StandardLoopOptions options;
  options.ladder = {{0.01, true, false}, {0.02, true, false}};
  EXPECT_THROW(options.validate(), tableclear::InvalidArgument);
  options.ladder = {{0.01, false, false}, {0.01, true, false}};
  EXPECT_THROW(options.validate(), tableclear::InvalidArgument);
  options.ladder = {};
  EXPECT_THROW(options.validate(), tableclear::InvalidArgument);
  StandardLoopOptions iterations;
  iterations.max_iterations = 0;
  EXPECT_THROW(iterations.validate(), tableclear::InvalidArgument);
  StandardLoopOptions stall;
  stall.stall_pushes = -1;
  EXPECT_THROW(stall.validate(), tableclear::InvalidArgument);
  StandardLoopOptions cycle;
  cycle.revisit_tolerance_m = -0.01;
  EXPECT_THROW(cycle.validate(), tableclear::InvalidArgument);
  StandardLoopOptions inner;
  inner.push_workspace_min_radius_m = 0.8;  // beyond the outer radius
  EXPECT_THROW(inner.validate(), tableclear::InvalidArgument);
}

TEST(LoopStop, MaxIterations) {
  KinematicEnvironment env(touchingPair());
  StandardLoopOptions options;
  options.perception_source = PerceptionSource::kGroundTruth;
  options.max_iterations = 1;
  const RunResult run = runLoop(env, kinematics::RobotModel::barrettWam(), options);
  EXPECT_EQ(run.stop, StopReason::kMaxIterations);
  EXPECT_EQ(run.iterations, 1);
  EXPECT_EQ(run.actions, 1);
}

}  // namespace
}  // namespace tableclear::pipeline
