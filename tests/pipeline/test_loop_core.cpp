// The loop core with backends of the caller's own (issue 31, item 2): this executable links
// tableclear::loop only — no perception, motion planning or physics library — and runs the
// closed loop with a hand-written environment, ground-truth perception, an action checker and
// an outcome predictor, as a user with their own robot stack (MoveIt, a learned push model)
// would.

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scene_builder.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/pipeline/backends.hpp"
#include "tableclear/pipeline/loop.hpp"

namespace tableclear::pipeline {
namespace {

using test::box;
using test::sceneOf;

/// A table that takes a grasped object away and leaves everything else where it is; with
/// `shove`, a push moves every object on it by the push's planned displacement (the pushed one
/// takes them all along).
class GraspingTable : public Environment {
 public:
  explicit GraspingTable(Scene scene, bool shove = false)
      : shove_(shove), scene_(std::move(scene)) {}
  DepthFrame observe() override { return {}; }  // ground-truth perception needs no pixels
  std::optional<Scene> groundTruth() const override { return scene_; }
  ExecutionReport execute(const symbolic::Action& action, const ObjectModel& target,
                          const std::vector<geometry::Waypoint>& waypoints,
                          const ActionReach& plan) override {
    ExecutionReport r;
    executed.push_back(target.name);
    waypoints_seen = waypoints.size();
    planned_segments = plan.segments.size();
    if (action.kind == symbolic::Action::Kind::kPush && shove_ && waypoints.size() >= 4) {
      // pushing → final is the object's travel plus the gripper's 5 cm start-off.
      const Eigen::Vector3d travel =
          waypoints[3].pose.translation() - waypoints[1].pose.translation();
      const Eigen::Vector3d moved =
          travel * (1.0 - geometry::StateOptions{}.pushing_offset_m / travel.norm());
      for (SceneObject& o : scene_.objects) {
        o.pose.translation() += moved;
        r.moved.push_back(o.name);
      }
      return r;
    }
    if (action.kind != symbolic::Action::Kind::kGrasp) return r;  // pushes move nothing here
    const auto it = std::find_if(scene_.objects.begin(), scene_.objects.end(),
                                 [&](const SceneObject& o) { return o.name == target.name; });
    if (it == scene_.objects.end()) return r;
    scene_.objects.erase(it);
    r.grasp_succeeded = true;
    r.moved = {target.name};
    r.removed = {target.name};
    return r;
  }
  std::vector<std::string> executed;
  std::size_t waypoints_seen = 0;
  std::size_t planned_segments = 0;

 private:
  bool shove_;
  Scene scene_;
};

/// An oracle that answers every query with `reachable(name)` and a one-segment "motion".
class NamedOracle : public ActionOracle {
 public:
  NamedOracle(const geometry::StateResult& state, std::vector<std::string> unreachable, int* asked)
      : state_(state), unreachable_(std::move(unreachable)), asked_(asked) {}
  bool reachable(const symbolic::State& state, const symbolic::Action& action,
                 std::string* why) override {
    ++*asked_;
    const std::string& name = state.objects[static_cast<std::size_t>(action.object)].name;
    last_ = {};
    last_.reachable =
        std::find(unreachable_.begin(), unreachable_.end(), name) == unreachable_.end();
    if (last_.reachable) {
      last_.segments.push_back({MotionSegment::Kind::kFree, "home", "approach", {}, "mine", 0.0});
    } else if (why) {
      *why = "no_ik: my planner says " + name + " is out of reach";
    }
    (void)state_;
    return last_.reachable;
  }
  const ActionReach& last() const override { return last_; }
  double ikTimeMs() const override { return 0.0; }

 private:
  const geometry::StateResult& state_;
  std::vector<std::string> unreachable_;
  int* asked_;
  ActionReach last_;
};

class NamedChecker : public ActionChecker {
 public:
  explicit NamedChecker(std::vector<std::string> unreachable = {})
      : unreachable_(std::move(unreachable)) {}
  std::unique_ptr<ActionOracle> oracleFor(const ActionCheckRequest& request) override {
    ++oracles;
    return std::make_unique<NamedOracle>(*request.state, unreachable_, &queries);
  }
  void setStop(const Termination& stop) override {
    (void)stop;
    ++stop_calls;
  }
  int oracles = 0;
  int queries = 0;
  int stop_calls = 0;  ///< the loop hands each step its condition, and clears it after

 private:
  std::vector<std::string> unreachable_;
};

Scene threeApart() {
  return sceneOf({box("a", 0.5, 0.2, {0.05, 0.05, 0.08}), box("b", 0.6, 0.0, {0.05, 0.05, 0.08}),
                  box("c", 0.5, -0.2, {0.05, 0.05, 0.08})});
}

LoopOptions groundTruth() {
  LoopOptions o;
  o.perception_source = PerceptionSource::kGroundTruth;
  return o;
}

TEST(LoopCore, ClearsATableWithTheCallersChecker) {
  GraspingTable table(threeApart());
  NamedChecker checker;
  const auto robot = kinematics::RobotModel::barrettWam();
  const RunResult run = runLoop(table, robot, Backends{nullptr, &checker, nullptr}, groundTruth());
  EXPECT_TRUE(run.success);
  EXPECT_EQ(run.stop, StopReason::kCleared);
  EXPECT_EQ(run.grasps, 3);
  EXPECT_EQ(table.executed.size(), 3u);
  EXPECT_GE(checker.oracles, 3);  // one per state planned on
  EXPECT_GE(checker.queries, 3);
  EXPECT_GE(checker.stop_calls, 2 * 3);  // set and cleared in every step
  EXPECT_EQ(checker.stop_calls % 2, 0);
  // What the environment was handed is the checker's answer (its segment) and the loop's
  // waypoints (approach, grasp, post-grasp).
  EXPECT_EQ(table.planned_segments, 1u);
  EXPECT_EQ(table.waypoints_seen, 3u);
}

TEST(LoopCore, WhatTheCheckerRefusesStaysOnTheTable) {
  GraspingTable table(threeApart());
  NamedChecker checker({"b"});
  const auto robot = kinematics::RobotModel::barrettWam();
  const RunResult run = runLoop(table, robot, Backends{nullptr, &checker, nullptr}, groundTruth());
  EXPECT_FALSE(run.cleared);
  EXPECT_EQ(run.stop, StopReason::kNothingActionable);
  EXPECT_EQ(run.grasps, 2);
  EXPECT_EQ(std::count(table.executed.begin(), table.executed.end(), "b"), 0);
  bool refused = false;
  for (const IterationRecord& r : run.records)
    for (const symbolic::Backtrack& b : r.backtracks)
      refused = refused || b.reason.find("my planner says b") != std::string::npos;
  EXPECT_TRUE(refused) << "the checker's reason reaches the record";
}

TEST(LoopCore, BackendsItNeedsAreRequired) {
  GraspingTable table(threeApart());
  const auto robot = kinematics::RobotModel::barrettWam();
  NamedChecker checker;
  EXPECT_THROW(Loop(table, robot, Backends{}, groundTruth()), tableclear::InvalidArgument);
  // Point-cloud perception without a perceiver.
  const LoopOptions point_cloud;  // named: GCC 12 warns on a temporary's std::function
  EXPECT_THROW(Loop(table, robot, Backends{nullptr, &checker, nullptr}, point_cloud),
               tableclear::InvalidArgument);
}

/// A perceiver that sees the environment's truth (as if segmentation were perfect) and counts.
class TruthPerceiver : public Perceiver {
 public:
  explicit TruthPerceiver(const Environment& env) : env_(env) {}
  Segmentation perceive(const std::vector<const DepthFrame*>& frames, bool) override {
    frames_ += frames.size();
    Segmentation s;
    PerfectPerceptionResult seen = perceiveGroundTruth(*env_.groundTruth());
    s.table = std::move(seen.table);
    s.objects = std::move(seen.models);
    for (std::size_t i = 0; i < s.objects.size(); ++i) s.objects[i].name = "o" + std::to_string(i);
    return s;
  }
  std::size_t frames_ = 0;

 private:
  const Environment& env_;
};

/// Every push is certain to knock something off the table.
class EveryPushLoses : public OutcomePredictor {
 public:
  struct Outcomes : PushOutcomes {
    explicit Outcomes(int* counter) : asked(counter) {}
    PushPrediction predict(symbolic::ObjectId object, symbolic::DirectionId dir) override {
      ++*asked;
      PushPrediction p;
      p.push = symbolic::Action::push(object, dir);
      p.rollouts = 1;
      p.p_fell = p.risk = 1.0;
      return p;
    }
    int* asked;
  };
  std::unique_ptr<PushOutcomes> forView(const PredictionRequest& request) override {
    EXPECT_NE(request.goal, nullptr);
    return std::make_unique<Outcomes>(&asked);
  }
  int asked = 0;
};

/// Two touching boxes side by side: neither is graspable before a push (test_loop's pair).
Scene touchingPair() {
  return sceneOf({box("left", 0.55, 0.0325, {0.08, 0.06, 0.05}),
                  box("right", 0.55, -0.0325, {0.08, 0.06, 0.07})});
}

TEST(LoopCore, TheCallersPredictorDecidesThePushes) {
  GraspingTable table(touchingPair());
  TruthPerceiver perceiver(table);
  NamedChecker checker;
  EveryPushLoses predictor;
  const auto robot = kinematics::RobotModel::barrettWam();
  LoopOptions options;              // point-cloud perception: the perceiver's
  options.push_view_border_px = 0;  // the frames have no image to stay in
  options.max_iterations = 2;
  Loop loop(table, robot, Backends{&perceiver, &checker, &predictor}, options);
  const Loop::Step step = loop.step();
  ASSERT_NE(step.record, nullptr);
  EXPECT_GE(perceiver.frames_, 1u);
  EXPECT_GE(predictor.asked, 1) << "the planner's first action was a push: it was predicted";
  const Lookahead& look = step.record->lookahead;
  EXPECT_TRUE(look.used);
  ASSERT_FALSE(look.predictions.empty());
  EXPECT_TRUE(look.predictions.front().risky(options.lookahead.risk_threshold));
  // Every push is risky: the plan's own first action is kept, and the record says why.
  EXPECT_FALSE(look.changed);
  EXPECT_FALSE(look.message.empty());
}

// Issue 32, missed pushes: the table's pushes move nothing. The next view shows the pushed
// object where it was — a missed push, "no_contact" — and that push is not made again from the
// unchanged view; the cycle rule is off, so only the missed-push rule can bar it. Without the
// rule the same push is repeated.
std::vector<IterationRecord> pushesThatMoveNothing(double missed_push_fraction,
                                                   bool shove = false) {
  GraspingTable table(touchingPair(), shove);
  NamedChecker checker;
  const auto robot = kinematics::RobotModel::barrettWam();
  LoopOptions options = groundTruth();
  options.revisit_tolerance_m = 0.0;
  options.missed_push_fraction = missed_push_fraction;
  options.max_iterations = 2;
  return runLoop(table, robot, Backends{nullptr, &checker, nullptr}, options).records;
}

TEST(LoopCore, AMissedPushIsRecordedAndNotRepeatedUnchanged) {
  const std::vector<IterationRecord> without = pushesThatMoveNothing(0.0);
  ASSERT_EQ(without.size(), 2u);
  ASSERT_EQ(without[0].action_text.rfind("(push", 0), 0u) << without[0].action_text;
  EXPECT_EQ(without[1].action_text, without[0].action_text) << "the rule off: repeated";
  EXPECT_FALSE(without[1].missed_push);

  const std::vector<IterationRecord> with = pushesThatMoveNothing(0.5);
  ASSERT_EQ(with.size(), 2u);
  EXPECT_FALSE(with[0].missed_push);
  ASSERT_TRUE(with[1].missed_push);
  const MissedPush& m = *with[1].missed_push;
  EXPECT_EQ(m.iteration, 1);
  EXPECT_EQ(m.action, with[0].action_text);
  EXPECT_GT(m.planned_m, 0.0);
  EXPECT_NEAR(m.moved_m, 0.0, 1e-9);
  EXPECT_EQ(m.why, "no_contact");
  EXPECT_NE(with[1].action_text, with[0].action_text);
  // The barred push is infeasible with its reason, in the geometric and the symbolic state.
  const symbolic::Action& first = *with[0].action;
  const auto o = static_cast<std::size_t>(first.object);
  const auto d = static_cast<std::size_t>(first.dir);
  EXPECT_EQ(with[1].geometry[o].pushes[d].status, geometry::PushStatus::kMissedBefore);
  EXPECT_FALSE(with[1].state.objects[o].push_feasible[d]);
}

// A push that takes its neighbour along moved its length but did not move away from it:
// "shoved_along", and that push is not made again from the view it left.
TEST(LoopCore, APushThatShovesItsNeighbourAlongIsNotRepeated) {
  const std::vector<IterationRecord> with = pushesThatMoveNothing(0.5, /*shove=*/true);
  ASSERT_EQ(with.size(), 2u);
  ASSERT_EQ(with[0].action_text.rfind("(push", 0), 0u) << with[0].action_text;
  ASSERT_TRUE(with[1].missed_push);
  EXPECT_EQ(with[1].missed_push->why, "shoved_along");
  EXPECT_NEAR(with[1].missed_push->moved_m, with[1].missed_push->planned_m, 1e-6);
  EXPECT_NE(with[1].action_text, with[0].action_text);
  const std::vector<IterationRecord> without = pushesThatMoveNothing(0.0, /*shove=*/true);
  ASSERT_EQ(without.size(), 2u);
  EXPECT_EQ(without[1].action_text, without[0].action_text) << "the rule off: repeated";
}

}  // namespace
}  // namespace tableclear::pipeline
