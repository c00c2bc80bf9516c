// The reactive baseline (pipeline/reactive.hpp) on hand-built symbolic states with scripted
// oracles, and the three strategies of the loop on the kinematic environment: the reactive one
// clears what it should, grasp-only fails where a push is needed, the ladder is shared.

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
#include "tableclear/pipeline/reactive.hpp"
#include "tableclear/pipeline/standard_backends.hpp"
#include "tableclear/pipeline/trace.hpp"

namespace tableclear::pipeline {
namespace {

using symbolic::Action;
using symbolic::ObjectInfo;
using symbolic::State;
using test::box;
using test::cylinder;
using test::sceneOf;

const std::string kData = TABLECLEAR_DATA_DIR;

class ScriptedOracle : public symbolic::ReachabilityOracle {
 public:
  explicit ScriptedOracle(std::function<bool(const Action&)> ok =
                              [](const Action&) { return true; })
      : ok_(std::move(ok)) {}
  bool reachable(const State& state, const Action& action, std::string* why) override {
    asked.push_back(action);
    if (ok_(action)) return true;
    if (why) *why = "scripted: " + symbolic::toString(action, state) + " out of reach";
    return false;
  }
  std::vector<Action> asked;

 private:
  std::function<bool(const Action&)> ok_;
};

State objects(int n) {
  State s;
  for (int i = 0; i < n; ++i) s.objects.push_back(ObjectInfo{"o" + std::to_string(i)});
  return s;
}

TEST(Reactive, GraspsAnUnblockedObjectAtOnce) {
  State s = objects(2);
  s.block_grasp = {{0, 1}};  // o0 blocks o1; o0 itself is free
  ScriptedOracle oracle;
  const symbolic::BacktrackingResult r = reactiveDecision(s, oracle);
  ASSERT_EQ(r.result.status, symbolic::PlanStatus::kSolved);
  ASSERT_EQ(r.result.plan.size(), 1u);
  EXPECT_EQ(r.result.plan.front(), Action::grasp(0));
  EXPECT_EQ(r.result.cost, 1);
  EXPECT_EQ(oracle.asked.size(), 1u);
  EXPECT_TRUE(r.backtracks.empty());
}

TEST(Reactive, TargetIsTheLeastBlockedAndItsBlockerIsPushedCheapestFirst) {
  // o1 has one blocker (o0); o0 has two (o1, o2); o2 has two (o0, o1).
  State s = objects(3);
  s.block_grasp = {{0, 1}, {1, 0}, {2, 0}, {0, 2}, {1, 2}};
  s.objects[0].push_cost = {7, 3, 2, 9};
  s.objects[1].push_cost = {1, 1, 1, 1};  // cheap, but o1 is the target, not a blocker of it
  s.canonicalize();
  EXPECT_EQ(graspBlockers(s, 1), (std::vector<int>{0}));
  EXPECT_EQ(reactiveTargets(s, 1).front(), 1);
  ScriptedOracle oracle;
  const auto r = reactiveDecision(s, oracle);
  ASSERT_EQ(r.result.plan.size(), 1u);
  EXPECT_EQ(r.result.plan.front(), Action::push(0, 2));  // dir3, cost 2
  EXPECT_EQ(r.result.cost, 2);
}

TEST(Reactive, BlockedPushesOfTheBlockerAreSkipped) {
  State s = objects(3);
  s.block_grasp = {{0, 1}, {1, 0}, {2, 0}, {0, 2}, {1, 2}};
  s.objects[0].push_cost = {7, 3, 2, 9};
  s.block_push = {{2, 0, 2}};  // o2 is in the way of push(o0, dir3)
  s.canonicalize();
  ScriptedOracle oracle;
  EXPECT_EQ(reactiveDecision(s, oracle).result.plan.front(), Action::push(0, 1));  // next cheapest
}

TEST(Reactive, WhenNoBlockerCanBePushedTheTargetPushesItself) {
  // o0 has one blocker, o1, which cannot be pushed at all; o1 and o2 have two each.
  State s = objects(3);
  s.block_grasp = {{1, 0}, {0, 1}, {2, 1}, {0, 2}, {1, 2}};
  s.objects[1].push_feasible = {false, false, false, false};
  s.objects[0].push_cost = {4, 8, 3, 5};
  s.canonicalize();
  ASSERT_EQ(reactiveTargets(s, 1).front(), 0);
  ScriptedOracle oracle;
  const auto r = reactiveDecision(s, oracle);
  ASSERT_EQ(r.result.plan.size(), 1u);
  EXPECT_EQ(r.result.plan.front(), Action::push(0, 2));
}

TEST(Reactive, AnUnreachableGraspIsFlaggedAndTheDecisionStartsAgain) {
  State s = objects(1);
  s.objects[0].push_cost = {5, 2, 9, 9};
  ScriptedOracle oracle([](const Action& a) { return a.kind == Action::Kind::kPush; });
  const auto r = reactiveDecision(s, oracle);
  ASSERT_EQ(r.backtracks.size(), 1u);
  EXPECT_EQ(r.backtracks.front().action, Action::grasp(0));
  EXPECT_NE(r.backtracks.front().reason.find("out of reach"), std::string::npos);
  EXPECT_EQ(r.state.ik_unfeasible_grasp, (std::vector<int>{0}));
  // Pushing it deletes the flag (docs/design.md), so the push is what makes it graspable.
  ASSERT_EQ(r.result.plan.size(), 1u);
  EXPECT_EQ(r.result.plan.front(), Action::push(0, 1));
}

TEST(Reactive, AnUnreachableTargetGivesWayToTheNextOne) {
  State s = objects(2);
  ScriptedOracle oracle([](const Action& a) { return a.object == 1; });
  // Whichever object the seed puts first, o1 is grasped in the end: o0's grasp and all its pushes
  // are out of reach.
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    const auto r = reactiveDecision(s, oracle, ReactiveOptions{seed, 1000});
    ASSERT_EQ(r.result.plan.size(), 1u);
    EXPECT_EQ(r.result.plan.front(), Action::grasp(1)) << seed;
  }
}

TEST(Reactive, TiesAreBrokenBySeed) {
  const State s = objects(4);  // nothing blocks anything: all four tie
  std::set<int> firsts;
  for (std::uint32_t seed = 1; seed <= 40; ++seed) {
    ScriptedOracle oracle;
    const auto r = reactiveDecision(s, oracle, ReactiveOptions{seed, 1000});
    ASSERT_EQ(r.result.plan.size(), 1u);
    firsts.insert(r.result.plan.front().object);
    ScriptedOracle again;
    EXPECT_EQ(reactiveDecision(s, again, ReactiveOptions{seed, 1000}).result.plan.front(),
              r.result.plan.front());
  }
  EXPECT_GE(firsts.size(), 3u);
}

TEST(Reactive, WhatStandsOnAnObjectCountsAsItsBlocker) {
  State s = objects(2);
  s.on = {{1, 0}};  // o1 on o0
  EXPECT_EQ(graspBlockers(s, 0), (std::vector<int>{1}));
  ScriptedOracle oracle;
  EXPECT_EQ(reactiveDecision(s, oracle).result.plan.front(), Action::grasp(1));
}

TEST(Reactive, NothingPossibleDropsTheRestLikeThePlanner) {
  State s = objects(2);
  s.objects[0].grasp_feasible = false;
  s.objects[0].push_feasible = {false, false, false, false};
  s.block_grasp = {{0, 1}};  // o1 blocked by an object that can never move
  s.objects[1].push_feasible = {false, false, false, false};
  ScriptedOracle oracle;
  const auto r = reactiveDecision(s, oracle);
  EXPECT_EQ(r.result.status, symbolic::PlanStatus::kSolved);
  EXPECT_TRUE(r.result.plan.empty());
  EXPECT_EQ(r.unactionable, (std::vector<int>{0}));
  EXPECT_EQ(r.uncleared, (std::vector<int>{1}));
  EXPECT_TRUE(oracle.asked.empty());
}

TEST(StrategyNames, RoundTrip) {
  for (Strategy s : {Strategy::kPlanner, Strategy::kGraspOnly, Strategy::kReactive}) {
    EXPECT_EQ(strategyFromName(strategyName(s)), s);
  }
  EXPECT_THROW(strategyFromName("greedy"), tableclear::InvalidArgument);
}

// --- the loop with each strategy (kinematic environment, point-cloud perception)

struct LoopRun {
  RunResult result;
  std::string trace;
};

LoopRun runWith(const Scene& scene, Strategy strategy, std::uint32_t seed = 1,
                const std::function<void(StandardLoopOptions&)>& adjust = {}) {
  KinematicEnvironment env(scene);
  StandardLoopOptions options;
  if (adjust) adjust(options);
  options.strategy = strategy;
  options.seed = seed;
  options.max_iterations = 20;
  LoopRun run;
  options.on_iteration = [&](const IterationRecord& r) { run.trace += traceLine(r) + "\n"; };
  run.result = runLoop(env, kinematics::RobotModel::barrettWam(), options);
  return run;
}

// tests/pipeline/test_loop.cpp's pair: side by side, 5 mm apart, each grasped across y.
Scene touchingPair() {
  return sceneOf({box("left", 0.55, 0.0325, {0.08, 0.06, 0.05}),
                  box("right", 0.55, -0.0325, {0.08, 0.06, 0.07})});
}

TEST(ReactiveLoop, ClearsSeparatedObjectsWithOneGraspEach) {
  const Scene scene = sceneOf({box("a", 0.45, 0.2, {0.05, 0.10, 0.06}),
                               box("b", 0.6, -0.2, {0.04, 0.12, 0.05}, 0.4),
                               cylinder("c", 0.7, 0.05, 0.025, 0.08)});
  const LoopRun run = runWith(scene, Strategy::kReactive);
  EXPECT_TRUE(run.result.cleared) << run.trace;
  EXPECT_EQ(run.result.grasps, 3);
  EXPECT_EQ(run.result.pushes, 0);
}

TEST(ReactiveLoop, ClearsTheTouchingPairWithAPush) {
  const LoopRun run = runWith(touchingPair(), Strategy::kReactive);
  EXPECT_TRUE(run.result.cleared) << run.trace;
  EXPECT_GE(run.result.pushes, 1);
  EXPECT_EQ(run.result.grasps, 2);
  ASSERT_FALSE(run.result.records.empty());
  ASSERT_TRUE(run.result.records.front().action.has_value());
  EXPECT_EQ(run.result.records.front().action->kind, Action::Kind::kPush);
}

TEST(ReactiveLoop, GraspOnlyStrategyCannotClearTheTouchingPair) {
  const LoopRun run = runWith(touchingPair(), Strategy::kGraspOnly);
  EXPECT_FALSE(run.result.cleared) << run.trace;
  EXPECT_EQ(run.result.pushes, 0);
  EXPECT_EQ(run.result.grasps, 0);
  EXPECT_EQ(run.result.stop, StopReason::kNothingActionable);
  // While the planner strategy, on the same scene, does.
  EXPECT_TRUE(runWith(touchingPair(), Strategy::kPlanner).result.cleared);
}

TEST(ReactiveLoop, AStackIsClearedTopFirst) {
  const Scene scene = sceneOf({box("bottom", 0.6, 0.0, {0.06, 0.06, 0.05}),
                               box("top", 0.6, 0.0, {0.04, 0.04, 0.04}, 0.0, 0.05)});
  const LoopRun run = runWith(scene, Strategy::kReactive);
  EXPECT_TRUE(run.result.cleared) << run.trace;
  ASSERT_EQ(run.result.removed.size(), 2u);
  EXPECT_EQ(run.result.removed.front(), "top");
}

TEST(ReactiveLoop, UsesTheSameRelaxationLadder) {
  // simple5_1 seen from straight above is deadlocked at the strictest rung under the grasp
  // rules of before issue 32 (2 cm clearance, the principal grasps only): no action at all there.
  Scene scene = readScene(kData + "/scenes/thesis/simple5_1.json");
  scene.camera = test::overheadCamera();
  const LoopRun run = runWith(scene, Strategy::kReactive, 1, test::graspRulesBeforeIssue32);
  EXPECT_TRUE(run.result.cleared) << run.trace;
  ASSERT_FALSE(run.result.records.empty());
  EXPECT_GT(run.result.records.front().rung, 0);
}

TEST(ReactiveLoop, SameSeedSameTrace) {
  const Scene scene = readScene(kData + "/scenes/thesis/simple4_1.json");
  const std::string a = timingFreeJson(runWith(scene, Strategy::kReactive, 7).trace);
  EXPECT_EQ(a, timingFreeJson(runWith(scene, Strategy::kReactive, 7).trace));
}

}  // namespace
}  // namespace tableclear::pipeline
