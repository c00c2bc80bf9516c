// The loop's decision without any environment (pipeline/decision.hpp): the stop rule, the
// strategy switch, the stall and cycle rules over a hand-made view and memory; and the Loop
// stepper against runLoop, with cancellation.

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scene_builder.hpp"
#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/pipeline/decision.hpp"
#include "tableclear/pipeline/faults.hpp"
#include "tableclear/pipeline/kinematic_environment.hpp"
#include "tableclear/pipeline/loop.hpp"
#include "tableclear/pipeline/standard_backends.hpp"
#include "tableclear/pipeline/trace.hpp"

namespace tableclear::pipeline {
namespace {

using test::box;
using test::sceneOf;

/// decide() with the standard backends of `options` (the checker is the arm's).
Decision decide(const PerceivedView& view, const LoopMemory& memory,
                const kinematics::RobotModel& robot, const StandardLoopOptions& options) {
  StandardBackends backends(robot, options);
  return pipeline::decide(view, memory, robot, options, backends.backends());
}

/// Two touching boxes (test_loop.cpp's pair): each blocks the other's grasp, one must be pushed.
Scene touchingPair() {
  return sceneOf({box("left", 0.55, 0.0325, {0.08, 0.06, 0.05}),
                  box("right", 0.55, -0.0325, {0.08, 0.06, 0.07})});
}

/// What perfect perception sees of `scene`: a view with no camera constraint.
PerceivedView viewOf(const Scene& scene) {
  PerfectPerceptionResult seen = perceiveGroundTruth(scene);
  PerceivedView view;
  view.table = seen.table;
  view.objects = seen.models;
  return view;
}

StandardLoopOptions groundTruthOptions() {
  StandardLoopOptions options;
  options.perception_source = PerceptionSource::kGroundTruth;
  options.turned_grasps = false;
  return options;
}

LoopMemory firstIteration() {
  LoopMemory memory;
  memory.iteration = 1;
  return memory;
}

const kinematics::RobotModel& wam() {
  static const kinematics::RobotModel robot = kinematics::RobotModel::barrettWam();
  return robot;
}

/// Two 8 x 5 x 5 cm boxes side by side across their 5 cm sides, each open gripper 6 mm from
/// the other box: both grasps blocked at the first rung's 7.5 mm, neither gripper touching.
Scene tightPair() {
  return sceneOf(
      {box("a", 0.55, 0.0, {0.08, 0.05, 0.05}), box("b", 0.55, 0.096, {0.08, 0.05, 0.05})});
}

TEST(Decide, ATightGraspThatRollsOutCleanIsTakenWithoutAPush) {
  StandardLoopOptions options = groundTruthOptions();
  options.grasp_rollouts.enabled = false;
  const Decision blocked = decide(viewOf(tightPair()), firstIteration(), wam(), options);
  ASSERT_TRUE(blocked.action);
  EXPECT_EQ(blocked.action->kind, symbolic::Action::Kind::kPush) << blocked.action_text;
  EXPECT_TRUE(blocked.grasp_checks.empty());

  options.grasp_rollouts.enabled = true;
  const Decision d = decide(viewOf(tightPair()), firstIteration(), wam(), options);
  ASSERT_TRUE(d.action);
  EXPECT_EQ(d.action->kind, symbolic::Action::Kind::kGrasp) << d.action_text;
  EXPECT_EQ(d.rung, 0);
  ASSERT_EQ(d.grasp_checks.size(), 2u);  // both rolled out
  int taken = 0;
  for (const GraspCheck& c : d.grasp_checks) {
    EXPECT_TRUE(c.prediction.error.empty()) << c.object << ": " << c.prediction.error;
    EXPECT_EQ(c.prediction.rollouts, options.prediction.rollouts) << c.object;
    EXPECT_GT(c.clearance_m, 0.0025) << c.object;
    EXPECT_LT(c.clearance_m, options.ladder.front().grasp_clearance_m) << c.object;
    ASSERT_EQ(c.blockers.size(), 1u);
    // Taken exactly when every rollout was clean (min_p_clean = 1), and then unblocked.
    EXPECT_EQ(c.unblocked, c.prediction.p_clean >= 1.0) << c.object;
    const auto id = static_cast<symbolic::ObjectId>(c.object == "a" ? 0 : 1);
    const bool blocked_now =
        std::any_of(d.planned.state.block_grasp.begin(), d.planned.state.block_grasp.end(),
                    [id](const symbolic::BlockGrasp& f) { return f.blocked == id; });
    EXPECT_EQ(blocked_now, !c.unblocked) << c.object;
    if (c.unblocked) {
      ++taken;
      EXPECT_EQ(d.action_text, "(grasp " + c.object + ")");
    }
  }
  EXPECT_GE(taken, 1);
  EXPECT_GT(d.grasp_check_ms, 0.0);

  // A gripper closer to its neighbour than min_clearance_m is not rolled out: it stays blocked.
  options.grasp_rollouts.min_clearance_m = 0.0075;
  const Decision untouched = decide(viewOf(tightPair()), firstIteration(), wam(), options);
  EXPECT_TRUE(untouched.grasp_checks.empty());
  ASSERT_TRUE(untouched.action);
  EXPECT_EQ(untouched.action->kind, symbolic::Action::Kind::kPush);
}

TEST(Decide, ASingleFreeObjectIsGrasped) {
  const Decision d = decide(viewOf(sceneOf({box("a", 0.55, 0.1, {0.05, 0.05, 0.08})})),
                            firstIteration(), wam(), groundTruthOptions());
  ASSERT_TRUE(d.action.has_value());
  EXPECT_EQ(d.action->kind, symbolic::Action::Kind::kGrasp);
  EXPECT_EQ(d.action_text, "(grasp a)");
  EXPECT_EQ(d.rung, 0);
  EXPECT_FALSE(d.waypoints.empty());
  EXPECT_EQ(d.joints.size(), d.waypoints.size());
}

TEST(Decide, TheTouchingPairIsPushedApartFirst) {
  const Decision d = decide(viewOf(touchingPair()), firstIteration(), wam(), groundTruthOptions());
  ASSERT_TRUE(d.action.has_value());
  EXPECT_EQ(d.action->kind, symbolic::Action::Kind::kPush);
  // Only the five push waypoints are executed (the grasp at the new pose was checked).
  EXPECT_EQ(d.waypoints.size(), 5u);
  EXPECT_EQ(d.joints.size(), 5u);
  EXPECT_GT(d.checked_joints.size(), d.joints.size());
}

TEST(Decide, GraspOnlyMarksEveryPushNotAllowedInBothViews) {
  StandardLoopOptions options = groundTruthOptions();
  options.strategy = Strategy::kGraspOnly;
  const Decision d = decide(viewOf(touchingPair()), firstIteration(), wam(), options);
  EXPECT_FALSE(d.action.has_value());  // each blocks the other's grasp, and no push exists
  ASSERT_EQ(d.state.objects.size(), 2u);
  for (std::size_t o = 0; o < 2; ++o) {
    for (std::size_t dir = 0; dir < symbolic::kNumDirections; ++dir) {
      EXPECT_EQ(d.state.objects[o].pushes[dir].status, geometry::PushStatus::kNotAllowed);
      EXPECT_FALSE(d.state.objects[o].pushes[dir].feasible());
      EXPECT_FALSE(d.planned.state.objects[o].push_feasible[dir]);
    }
  }
  EXPECT_TRUE(d.planned.state.block_push.empty());
}

TEST(Decide, TheGraspOnlyTracePrintsNoPushAsFeasible) {
  // The bug this guards against: grasp-only cleared State::push_feasible only, and the trace
  // (which prints geometry's PushInfo::status) showed the pushes as feasible.
  KinematicEnvironment env(touchingPair());
  StandardLoopOptions options = groundTruthOptions();
  options.strategy = Strategy::kGraspOnly;
  const RunResult run = runLoop(env, wam(), options);
  ASSERT_FALSE(run.records.empty());
  const std::string line = traceLine(run.records.front());
  EXPECT_EQ(line.find("\"status\":\"feasible\""), std::string::npos) << line;
  EXPECT_NE(line.find("\"status\":\"not_allowed\""), std::string::npos) << line;
}

TEST(Decide, TheStallRulesRungIsWherePlanningStarts) {
  LoopMemory memory = firstIteration();
  memory.first_rung = 2;
  const Decision d = decide(viewOf(touchingPair()), memory, wam(), groundTruthOptions());
  ASSERT_TRUE(d.action.has_value());
  EXPECT_GE(d.rung, 2);
}

TEST(Decide, APushMadeFromThisViewBeforeIsBarred) {
  const PerceivedView view = viewOf(touchingPair());
  const StandardLoopOptions options = groundTruthOptions();
  const Decision first = decide(view, firstIteration(), wam(), options);
  ASSERT_TRUE(first.action.has_value());
  ASSERT_EQ(first.action->kind, symbolic::Action::Kind::kPush);

  // The loop made that push at iteration 1, and the objects came back to where they were.
  LoopMemory memory;
  memory.iteration = 2;
  LoopMemory::PushedView earlier;
  earlier.iteration = 1;
  for (const auto& o : view.objects) earlier.centroids.push_back(o.centroid);
  earlier.object = static_cast<std::size_t>(first.action->object);
  earlier.direction = first.state.objects[earlier.object]
                          .pushes[static_cast<std::size_t>(first.action->dir)]
                          .direction;
  memory.pushed_views.push_back(earlier);

  const Decision again = decide(view, memory, wam(), options);
  EXPECT_EQ(again.revisits, (std::vector<int>{1}));
  EXPECT_NE(std::find(again.barred_pushes.begin(), again.barred_pushes.end(), first.action_text),
            again.barred_pushes.end());
  ASSERT_TRUE(again.action.has_value());
  EXPECT_NE(again.action_text, first.action_text);
  EXPECT_EQ(again.state.objects[earlier.object]
                .pushes[static_cast<std::size_t>(first.action->dir)]
                .status,
            geometry::PushStatus::kRepeatsACycle);

  // Objects elsewhere: no revisit, nothing barred.
  memory.pushed_views.front().centroids.front().x() += 0.05;
  const Decision moved = decide(view, memory, wam(), options);
  EXPECT_TRUE(moved.revisits.empty());
  EXPECT_TRUE(moved.barred_pushes.empty());
  EXPECT_EQ(moved.action_text, first.action_text);
}

TEST(StopBeforePlanning, RulesInOrder) {
  const StandardLoopOptions options;
  PerceivedView view = viewOf(touchingPair());
  LoopMemory memory = firstIteration();
  EXPECT_FALSE(stopBeforePlanning(view, false, memory, options).has_value());
  EXPECT_EQ(stopBeforePlanning(view, true, memory, options), StopReason::kCleared);
  memory.iteration = options.max_iterations + 1;
  EXPECT_EQ(stopBeforePlanning(view, true, memory, options),
            StopReason::kCleared);  // cleared comes first
  EXPECT_EQ(stopBeforePlanning(view, false, memory, options), StopReason::kMaxIterations);
  memory.iteration = 2;
  memory.idle_actions = options.no_progress_limit;
  EXPECT_EQ(stopBeforePlanning(view, false, memory, options), StopReason::kNoProgress);
  memory.idle_actions = 0;
  view.status = perception::PerceptionStatus::kNoTable;
  EXPECT_EQ(stopBeforePlanning(view, false, memory, options), StopReason::kPerceptionFailed);
  view.status = perception::PerceptionStatus::kOk;
  view.objects.clear();
  EXPECT_EQ(stopBeforePlanning(view, false, memory, options), StopReason::kNothingActionable);
}

TEST(Remember, PushesThatRemoveNothingMoveTheFirstRungDownAndARemovalResetsIt) {
  StandardLoopOptions options;
  options.stall_pushes = 2;
  const Decision d = decide(viewOf(touchingPair()), firstIteration(), wam(), groundTruthOptions());
  ASSERT_TRUE(d.action.has_value());
  IterationRecord push;
  push.iteration = 1;
  push.action = d.action;
  push.rung = 1;
  push.objects = viewOf(touchingPair()).objects;
  push.geometry = d.state.objects;
  push.outcome.moved = {"left"};
  LoopMemory memory;
  remember(memory, push, options);
  EXPECT_EQ(memory.stalled_pushes, 1);
  EXPECT_EQ(memory.first_rung, 0u);
  EXPECT_EQ(memory.idle_actions, 0);
  ASSERT_EQ(memory.pushed_views.size(), 1u);
  EXPECT_EQ(memory.pushed_views[0].object, static_cast<std::size_t>(d.action->object));
  remember(memory, push, options);
  EXPECT_EQ(memory.stalled_pushes, 0);
  EXPECT_EQ(memory.first_rung, 2u);  // one below the rung of the last push
  push.outcome.moved.clear();
  remember(memory, push, options);
  EXPECT_EQ(memory.idle_actions, 1);  // moved nothing
  IterationRecord grasp = push;
  grasp.action = symbolic::Action::grasp(0);
  grasp.outcome.removed = {"left"};
  remember(memory, grasp, options);
  EXPECT_EQ(memory.first_rung, 0u);
  EXPECT_EQ(memory.idle_actions, 0);
  EXPECT_EQ(memory.pushed_views.size(), 3u);  // grasps leave no view
}

TEST(Remember, ASlippedGraspIsNeitherProgressNorIdleAndHasABoundOfItsOwn) {
  StandardLoopOptions options;
  options.no_progress_limit = 3;
  options.slipped_grasp_limit = 4;
  IterationRecord grasp;
  grasp.iteration = 1;
  grasp.action = symbolic::Action::grasp(0);
  grasp.objects = viewOf(touchingPair()).objects;
  IterationRecord slipped = grasp;
  slipped.outcome.fault = kFaultGraspSlip;
  IterationRecord idle = grasp;  // the grasp closed on nothing, and the environment did not say
  LoopMemory memory = firstIteration();
  remember(memory, idle, options);
  remember(memory, slipped, options);
  remember(memory, slipped, options);
  EXPECT_EQ(memory.idle_actions, 1);  // the slips left the count as it was
  EXPECT_EQ(memory.slipped_grasps, 2);
  const PerceivedView view = viewOf(touchingPair());
  EXPECT_FALSE(stopBeforePlanning(view, false, memory, options).has_value());
  remember(memory, slipped, options);
  remember(memory, slipped, options);
  EXPECT_EQ(stopBeforePlanning(view, false, memory, options), StopReason::kNoProgress);
  IterationRecord removed = grasp;
  removed.outcome.removed = {"left"};
  remember(memory, removed, options);
  EXPECT_EQ(memory.idle_actions, 0);
  EXPECT_EQ(memory.slipped_grasps, 0);
}

TEST(LoopStepper, StepsGiveTheSameRunAsRunLoop) {
  const Scene scene = sceneOf({box("a", 0.45, 0.2, {0.05, 0.10, 0.06}),
                               box("left", 0.55, 0.0325, {0.08, 0.06, 0.05}),
                               box("right", 0.55, -0.0325, {0.08, 0.06, 0.07})});
  std::string by_steps;
  {
    KinematicEnvironment env(scene);
    const StandardLoopOptions options;
    StandardLoop loop(env, wam(), options);
    int steps = 0;
    while (!loop.done()) {
      const Loop::Step s = loop.step();
      ++steps;
      if (s.record) by_steps += timingFreeJson(traceLine(*s.record)) + "\n";
      if (!s.stop) {
        ASSERT_NE(s.record, nullptr);
        EXPECT_EQ(s.record->iteration, steps);
        EXPECT_TRUE(s.record->action.has_value());
      }
    }
    EXPECT_EQ(loop.run().stop, StopReason::kCleared);
    EXPECT_EQ(loop.step().stop, StopReason::kCleared);  // done: the stop again, nothing run
    EXPECT_EQ(loop.run().iterations, steps - 1);
  }
  std::string by_run;
  {
    KinematicEnvironment env(scene);
    const StandardLoopOptions options;
    for (const auto& r : runLoop(env, wam(), options).records)
      by_run += timingFreeJson(traceLine(r)) + "\n";
  }
  EXPECT_EQ(by_steps, by_run);
}

TEST(LoopStepper, ATerminationConditionStopsTheLoop) {
  KinematicEnvironment env(touchingPair());
  // Says stop once the first iteration is recorded: it is checked throughout a step (loop.hpp),
  // so the loop ends right after that iteration, which stays recorded.
  bool one_done = false;
  StandardLoopOptions options;
  options.on_iteration = [&one_done](const IterationRecord&) { one_done = true; };
  const RunResult run = runLoop(env, wam(), options, [&one_done] { return one_done; });
  EXPECT_EQ(run.stop, StopReason::kCancelled);
  EXPECT_EQ(run.actions, 1);  // the first iteration ran whole, the second never started
  EXPECT_EQ(run.records.size(), 1u);
  EXPECT_FALSE(run.cleared);
  EXPECT_STREQ(stopReasonName(StopReason::kCancelled), "cancelled");

  KinematicEnvironment env2(touchingPair());
  const RunResult at_once = runLoop(env2, wam(), options, deadlineAfter(0.0));
  EXPECT_EQ(at_once.stop, StopReason::kCancelled);
  EXPECT_EQ(at_once.actions, 0);
}

// The singulation push (issue 17): a 10 × 9 cm segment (one box standing in for two touching
// ones, as perfect perception models each object alone) is singulated, not given up; the
// memory's singulations at its place bound how often.
TEST(Decide, ASegmentTooWideToGraspIsSingulated) {
  const PerceivedView view = viewOf(sceneOf({box("pair", 0.6, 0.15, {0.10, 0.09, 0.06})}));
  const Decision d = decide(view, firstIteration(), wam(), groundTruthOptions());
  ASSERT_TRUE(d.action.has_value());
  EXPECT_EQ(d.action->kind, symbolic::Action::Kind::kSingulate);
  EXPECT_EQ(d.action_text, "(singulate pair)");
  EXPECT_EQ(d.waypoints.size(), 5u);
  EXPECT_EQ(d.joints.size(), 5u);
  EXPECT_TRUE(d.state.objects[0].ambiguous);
  // Grasp-only (no push at all): no singulation either, and nothing to do.
  StandardLoopOptions grasp_only = groundTruthOptions();
  grasp_only.strategy = Strategy::kGraspOnly;
  const Decision g = decide(view, firstIteration(), wam(), grasp_only);
  EXPECT_FALSE(g.action.has_value());
  EXPECT_EQ(g.state.objects[0].singulation.push.status, geometry::PushStatus::kNotAllowed);
  // max_singulations 0: state generation as docs/design.md, the segment merely too wide.
  StandardLoopOptions off = groundTruthOptions();
  off.max_singulations = 0;
  const Decision o = decide(view, firstIteration(), wam(), off);
  EXPECT_FALSE(o.action.has_value());
  EXPECT_FALSE(o.state.objects[0].ambiguous);
}

TEST(Decide, ASegmentSingulatedTwiceAtItsPlaceIsOneObjectAfterAll) {
  const StandardLoopOptions options = groundTruthOptions();
  const PerceivedView view = viewOf(sceneOf({box("pair", 0.6, 0.15, {0.10, 0.09, 0.06})}));
  LoopMemory memory = firstIteration();
  // Two singulations of a segment of that size, the last 12 cm away (it moved whole).
  LoopMemory::Singulation s;
  s.centroid = Eigen::Vector3d(0.6, 0.03, 0.03);
  s.extents = Eigen::Vector2d(0.10, 0.09);
  s.length_m = 0.13;
  s.count = 1;
  memory.singulations.push_back(s);
  EXPECT_EQ(singulationsAt(memory, view.objects[0], options), 1);
  ASSERT_TRUE(decide(view, memory, wam(), options).action.has_value());  // once more
  s.count = 2;
  memory.singulations.push_back(s);
  EXPECT_EQ(singulationsAt(memory, view.objects[0], options), 2);
  const Decision d = decide(view, memory, wam(), options);
  EXPECT_FALSE(d.action.has_value());
  EXPECT_FALSE(d.state.objects[0].ambiguous);
  EXPECT_EQ(d.state.objects[0].singulation.push.status, geometry::PushStatus::kTooManySingulations);
  EXPECT_EQ(d.dropped_from_goal, std::vector<std::string>{"pair"});
  // A segment of another size there (the parts of a split pair) does not count them.
  const PerceivedView part = viewOf(sceneOf({box("part", 0.6, 0.15, {0.05, 0.09, 0.06})}));
  EXPECT_EQ(singulationsAt(memory, part.objects[0], options), 0);
  // Nor one far away.
  const PerceivedView far = viewOf(sceneOf({box("pair", 0.6, -0.3, {0.10, 0.09, 0.06})}));
  EXPECT_EQ(singulationsAt(memory, far.objects[0], options), 0);
}

}  // namespace
}  // namespace tableclear::pipeline
