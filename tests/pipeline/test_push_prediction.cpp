// Push outcomes predicted by physics (issue 18, pipeline/push_prediction.hpp): the rollout world
// is the perceived models; a touching neighbour moves along with the pushed object; a push that
// shoves a neighbour off the table is risky and the lookahead does not take it; predictions
// repeat for a seed, whatever the number of threads.

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "scene_builder.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/pipeline/kinematic_environment.hpp"
#include "tableclear/pipeline/loop.hpp"
#include "tableclear/pipeline/push_prediction.hpp"
#include "tableclear/pipeline/standard_backends.hpp"
#include "tableclear/pipeline/trace.hpp"
#include "tableclear/sim/world.hpp"

namespace tableclear::pipeline {
namespace {

using test::box;
using test::sceneOf;

/// A view of `scene`: ground-truth models seen from above, and its state at the ladder's last
/// rung (pushes may shove others: nothing in a push's path blocks it).
struct View {
  Scene scene;
  std::vector<ObjectModel> objects;
  TablePlane table;
  geometry::StateOptions state_options;
  geometry::StateResult state;
};

View viewOf(const Scene& scene) {
  View v;
  v.scene = scene;
  PerfectPerceptionResult seen = perceiveGroundTruth(scene);
  v.objects = std::move(seen.models);
  v.table = std::move(seen.table);
  v.state_options.path_blocks_push = false;
  v.state_options.gripper_path_blocks_push = false;
  v.state = geometry::generateState(v.objects, v.table, v.state_options);
  return v;
}

std::size_t indexOf(const View& v, const std::string& name) {
  for (std::size_t i = 0; i < v.objects.size(); ++i)
    if (v.objects[i].name == name) return i;
  ADD_FAILURE() << "no object " << name;
  return 0;
}

/// Sets push `dir` of `object` to move it `length_m` along `direction` (unit, on the table),
/// the gripper starting 2 cm behind its footprint: a push the test controls.
void setPush(View& v, std::size_t object, std::size_t dir, const Eigen::Vector3d& direction,
             double length_m) {
  geometry::PushInfo& p = v.state.objects[object].pushes[dir];
  const ObjectModel& m = v.objects[object];
  double behind = 0.0;
  for (const auto& c : m.footprint) behind = std::max(behind, -(c - m.centroid).dot(direction));
  p.direction = direction;
  p.status = geometry::PushStatus::kFeasible;
  p.length_m = length_m;
  Pose start = v.state.objects[object].grasp.pose;  // the grasp's orientation, closed gripper
  start.translation() = m.centroid - (behind + 0.02) * direction;
  start.translation().z() = 0.02;
  p.pushing_pose = start;
  p.final_pose = start;
  p.final_pose.translation() += (length_m + 0.02) * direction;
  v.state.state.objects[object].push_feasible[dir] = true;
}

/// Two 5 cm cubes touching (1 mm apart) along x, and a third far away.
Scene touchingPair() {
  return sceneOf(
      {box("rear", 0.55, 0.0, {0.05, 0.05, 0.05}), box("front", 0.601, 0.0, {0.05, 0.05, 0.05}),
       box("far", 0.6, -0.2, {0.04, 0.06, 0.04})},
      "touching_pair");
}

TEST(PushPrediction, RolloutWorldIsThePerceivedModels) {
  const View v = viewOf(touchingPair());
  PredictionOptions options;
  options.footprint_inflation_m = 0.0;
  std::vector<std::vector<Eigen::Vector3d>> prisms;
  const Scene world = rolloutScene(v.objects, v.table, {-1, -1, -1}, options, 7, 0, &prisms);
  ASSERT_EQ(world.objects.size(), v.objects.size());
  ASSERT_EQ(prisms.size(), v.objects.size());
  for (std::size_t i = 0; i < v.objects.size(); ++i) {
    const ObjectModel& m = v.objects[i];
    // Footprints: the prism's base ring against the perceived footprint — area and centre.
    auto area = [](const std::vector<Eigen::Vector3d>& ring, std::size_t n) {
      double a = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        const Eigen::Vector3d& p = ring[k];
        const Eigen::Vector3d& q = ring[(k + 1) % n];
        a += p.x() * q.y() - p.y() * q.x();
      }
      return 0.5 * std::abs(a);
    };
    const std::size_t ring = prisms[i].size() / 2;
    const double perceived = area(m.footprint, m.footprint.size());
    const double rolled = area(prisms[i], ring);
    // A box's footprint is its bounding rectangle: at most 1 / 0.88 of the perceived one.
    EXPECT_GT(rolled / perceived, 0.97) << m.name;
    EXPECT_LT(rolled / perceived, 1.14) << m.name;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < ring; ++k) c += prisms[i][k];
    c /= static_cast<double>(ring);
    EXPECT_LT((c - m.centroid).head<2>().norm(), 0.004) << m.name;
    // Heights: from the table to the model's top.
    EXPECT_NEAR(prisms[i][0].z(), 0.0, 1e-9);
    EXPECT_NEAR(prisms[i][ring].z(), m.box.pose.translation().z() + 0.5 * m.box.size.z(), 0.003)
        << m.name;
  }
  // And the world rests: the prisms stay where they were put.
  sim::World sim(world);
  for (const sim::ObjectPose& o : sim.objects()) {
    const auto it = std::find_if(world.objects.begin(), world.objects.end(),
                                 [&o](const SceneObject& s) { return s.name == o.name; });
    ASSERT_NE(it, world.objects.end());
    EXPECT_LT((o.pose.translation() - it->pose.translation()).norm(), 0.003) << o.name;
    EXPECT_EQ(o.placement, sim::Placement::kOnTable);
  }
}

TEST(PushPrediction, ATouchingNeighbourMovesAlong) {
  View v = viewOf(touchingPair());
  const std::size_t rear = indexOf(v, "rear"), front = indexOf(v, "front"), far = indexOf(v, "far");
  setPush(v, rear, 0, Eigen::Vector3d::UnitX(), 0.05);
  PredictionOptions options;
  PushPredictor predictor(v.objects, v.table, v.state, v.state_options, {}, options, 11);
  const PushPrediction p = predictor.predict(static_cast<int>(rear), 0);
  ASSERT_TRUE(p.error.empty()) << p.error;
  ASSERT_EQ(p.rollouts, options.rollouts);
  EXPECT_GE(p.p_moved[rear], 0.99);
  EXPECT_GE(p.p_moved[front], 0.99) << "the front cube is pushed along";
  EXPECT_GT(p.mean_displacement[front].x(), 0.03);
  EXPECT_LT(p.p_moved[far], 0.01);
  EXPECT_LT(p.risk, 0.01);
  // The predicted states have both moved.
  for (const auto& models : p.predicted) {
    ASSERT_EQ(models.size(), 3u);
    EXPECT_GT(models[front].centroid.x() - v.objects[front].centroid.x(), 0.01);
    EXPECT_GT(models[rear].centroid.x() - v.objects[rear].centroid.x(), 0.01);
  }
}

// PredictionOptions::stop (core/termination.hpp): no rollout starts once it says stop, and a
// rollout running when it says so stops mid-push (sim::World::setStop); either way the push has
// no prediction. "Mid-push" without wall time: a predicate that says stop on its 2nd call — the
// 1st is the check before the rollouts, the 2nd one inside the rollout's physics steps.
TEST(PushPrediction, TheCallersStopEndsTheRollouts) {
  View v = viewOf(touchingPair());
  const std::size_t rear = indexOf(v, "rear");
  setPush(v, rear, 0, Eigen::Vector3d::UnitX(), 0.05);
  PredictionOptions options;
  options.rollouts = 1;
  options.threads = 1;
  options.stop = Termination::afterSeconds(0);
  PushPredictor before(v.objects, v.table, v.state, v.state_options, {}, options, 11);
  const PushPrediction a = before.predict(static_cast<int>(rear), 0);
  EXPECT_EQ(a.error, kStoppedByTheCaller);
  EXPECT_TRUE(a.predicted.empty());

  int calls = 0;
  options.stop = Termination::when([&calls] { return ++calls >= 2; });
  PushPredictor during(v.objects, v.table, v.state, v.state_options, {}, options, 11);
  const PushPrediction b = during.predict(static_cast<int>(rear), 0);
  EXPECT_EQ(b.error, kStoppedByTheCaller);
  EXPECT_EQ(calls, 2) << "checked once before the rollout and once during it";

  options.stop = Termination();  // never: the same push is predicted
  PushPredictor never(v.objects, v.table, v.state, v.state_options, {}, options, 11);
  EXPECT_TRUE(never.predict(static_cast<int>(rear), 0).error.empty());
}

TEST(PushPrediction, SameSeedSamePredictionsWhateverTheThreads) {
  View v = viewOf(touchingPair());
  const std::size_t rear = indexOf(v, "rear");
  setPush(v, rear, 0, Eigen::Vector3d::UnitX(), 0.05);
  PredictionOptions one;
  one.threads = 1;
  PredictionOptions two;
  two.threads = 2;
  PushPredictor a(v.objects, v.table, v.state, v.state_options, {}, one, 5);
  PushPredictor b(v.objects, v.table, v.state, v.state_options, {}, two, 5);
  const PushPrediction pa = a.predict(static_cast<int>(rear), 0);
  const PushPrediction pb = b.predict(static_cast<int>(rear), 0);
  ASSERT_EQ(pa.p_moved.size(), pb.p_moved.size());
  for (std::size_t i = 0; i < pa.p_moved.size(); ++i) {
    EXPECT_EQ(pa.p_moved[i], pb.p_moved[i]);
    EXPECT_EQ(pa.mean_displacement[i], pb.mean_displacement[i]);
  }
  EXPECT_EQ(pa.expected_cost_to_go, pb.expected_cost_to_go);
  // Another seed perturbs the worlds otherwise.
  PushPredictor c(v.objects, v.table, v.state, v.state_options, {}, one, 6);
  const PushPrediction pc = c.predict(static_cast<int>(rear), 0);
  EXPECT_NE(pa.mean_displacement[rear], pc.mean_displacement[rear]);
}

/// A cube with a small box just beyond it, 1.5 cm from the table's edge (y = 0.5), and a free
/// side towards the middle of the table.
Scene nearTheEdge() {
  return sceneOf({box("target", 0.6, 0.42, {0.05, 0.05, 0.05}),
                  box("neighbour", 0.6, 0.4655, {0.05, 0.04, 0.05}),
                  box("other", 0.6, 0.2, {0.04, 0.06, 0.04})},
                 "near_the_edge");
}

TEST(PushPrediction, APushThatShovesANeighbourOffTheTableIsNotTaken) {
  View v = viewOf(nearTheEdge());
  const auto target = static_cast<int>(indexOf(v, "target"));
  const auto t = static_cast<std::size_t>(target);
  // Push 0: towards the edge (the neighbour goes over it); push 1: towards the middle. The
  // symbolic model prefers the first (cost 1 against 3) and knows nothing of the neighbour's
  // fate; the target is not graspable before a push.
  setPush(v, t, 0, Eigen::Vector3d::UnitY(), 0.06);
  setPush(v, t, 1, -Eigen::Vector3d::UnitY(), 0.06);
  symbolic::State s = v.state.state;
  for (std::size_t d = 2; d < symbolic::kNumDirections; ++d) s.objects[t].push_feasible[d] = false;
  s.objects[t].push_cost = {1, 3, 1, 1};
  for (auto& o : s.objects) o.in_goal = o.name == "target";
  s.block_grasp.push_back({static_cast<int>(indexOf(v, "neighbour")), target});
  s.block_push.clear();
  const symbolic::PlanResult symbolic_plan = symbolic::plan(s);
  ASSERT_EQ(symbolic_plan.status, symbolic::PlanStatus::kSolved);
  ASSERT_FALSE(symbolic_plan.plan.empty());
  const symbolic::Action risky = symbolic::Action::push(target, 0);
  ASSERT_EQ(symbolic_plan.plan.front(), risky) << "the test needs the risky push cheapest";

  PredictionOptions options;
  options.seed = 0;  // PhysicsPredictor's seed is then the request's
  PhysicsPredictor predictor(options);
  PredictionRequest request;
  request.objects = &v.objects;
  request.table = &v.table;
  request.state = &v.state;
  request.state_options = v.state_options;
  request.goal = &s;
  request.seed = 3;
  const LookaheadOptions lookahead_options;
  const Lookahead look = lookahead(request, risky, lookahead_options, predictor, ReachCheck{});
  ASSERT_GE(look.predictions.size(), 1u);
  const PushPrediction& first = look.predictions.front();
  EXPECT_EQ(first.push, risky);
  EXPECT_GE(first.p_fell, 0.75) << "the neighbour goes over the edge";
  EXPECT_TRUE(first.risky(lookahead_options.risk_threshold));
  ASSERT_GE(look.chosen, 0);
  const symbolic::Action chosen = look.candidates[static_cast<std::size_t>(look.chosen)].action;
  EXPECT_NE(chosen, risky);
  EXPECT_TRUE(look.changed);
  // Its choice was predicted as well, and safe.
  const auto& c = look.candidates[static_cast<std::size_t>(look.chosen)];
  if (chosen.kind == symbolic::Action::Kind::kPush) {
    ASSERT_GE(c.prediction, 0);
    EXPECT_LT(look.predictions[static_cast<std::size_t>(c.prediction)].risk, 0.25);
  }
  EXPECT_GT(look.rollouts, 0);
}

/// A 8 x 5 x 5 cm box grasped across its 5 cm side, and a neighbour beside it across the
/// fingers' closing axis: `gap_m` between the open finger's outer face (3.5 + 3 cm from the
/// centre) and the neighbour's face; negative when the finger lands on the neighbour.
Scene graspBeside(double gap_m) {
  const double neighbour_y = 0.065 + gap_m + 0.025;
  return sceneOf({box("target", 0.55, 0.0, {0.08, 0.05, 0.05}),
                  box("neighbour", 0.55, neighbour_y, {0.08, 0.05, 0.05})},
                 "grasp_beside");
}

TEST(GraspPrediction, AGraspWithMillimetresToSpareLiftsCleanAndOneOntoANeighbourDoesNot) {
  PredictionOptions options;
  {
    // 6 mm: blocked at the first rung's 7.5 mm. (At 4 mm the floating gripper of the rollouts
    // moves the neighbour 5–10 mm: they are more cautious than the clearance sweep's arm.)
    View v = viewOf(graspBeside(0.006));
    const std::size_t target = indexOf(v, "target");
    // The state sees the gap: the gripper clears the neighbour by about 6 mm.
    EXPECT_NEAR(v.state.objects[target].grasp.clearance_m, 0.006, 0.0015);
    PushPredictor predictor(v.objects, v.table, v.state, v.state_options, {}, options, 5);
    const GraspPrediction p = predictor.predictGrasp(static_cast<int>(target));
    ASSERT_TRUE(p.error.empty()) << p.error;
    EXPECT_EQ(p.rollouts, options.rollouts);
    EXPECT_DOUBLE_EQ(p.p_lifted, 1.0);
    EXPECT_DOUBLE_EQ(p.p_clean, 1.0);
    EXPECT_LT(p.max_neighbour_moved_m, options.grasp_neighbour_tolerance_m);
    EXPECT_EQ(predictor.rollouts(), options.rollouts);
  }
  {
    View v = viewOf(graspBeside(-0.01));  // the finger comes down 1 cm onto the neighbour
    const std::size_t target = indexOf(v, "target");
    PushPredictor predictor(v.objects, v.table, v.state, v.state_options, {}, options, 5);
    const GraspPrediction p = predictor.predictGrasp(static_cast<int>(target));
    ASSERT_TRUE(p.error.empty()) << p.error;
    EXPECT_DOUBLE_EQ(p.p_clean, 0.0);
    EXPECT_GT(p.max_neighbour_moved_m, options.grasp_neighbour_tolerance_m);
  }
}

TEST(GraspPrediction, AnObjectTheGripperDoesNotFitIsNotRolledOut) {
  View v = viewOf(sceneOf({box("wide", 0.55, 0.0, {0.09, 0.09, 0.05})}));
  PushPredictor predictor(v.objects, v.table, v.state, v.state_options, {}, PredictionOptions{}, 5);
  const GraspPrediction p = predictor.predictGrasp(0);
  EXPECT_NE(p.error.find("does not fit"), std::string::npos) << p.error;
  EXPECT_EQ(p.rollouts, 0);
  EXPECT_FALSE(predictor.predictGrasp(7).error.empty());  // no such object: an error, no throw
}

TEST(PushPrediction, OptionsAreValidated) {
  PredictionOptions o;
  EXPECT_NO_THROW(o.validate());
  o.rollouts = 0;
  EXPECT_THROW(o.validate(), tableclear::InvalidArgument);
  LookaheadOptions l;
  EXPECT_NO_THROW(l.validate());
  l.risk_threshold = 1.5;
  EXPECT_THROW(l.validate(), tableclear::InvalidArgument);
}

}  // namespace
}  // namespace tableclear::pipeline

// --- In the loop.

namespace tableclear::pipeline {
namespace {

/// Two touching boxes, neither graspable before a push (test_loop's pair).
Scene loopPair() {
  return sceneOf({box("left", 0.55, 0.0325, {0.08, 0.06, 0.05}),
                  box("right", 0.55, -0.0325, {0.08, 0.06, 0.07})});
}

RunResult runWith(Environment& env, bool prediction, std::string* trace) {
  StandardLoopOptions options;
  options.perception_source = PerceptionSource::kGroundTruth;
  options.max_iterations = 8;
  options.lookahead.enabled = prediction;
  options.on_iteration = [trace](const IterationRecord& r) { *trace += traceLine(r) + "\n"; };
  return runLoop(env, kinematics::RobotModel::barrettWam(), options);
}

TEST(PushPredictionLoop, ThePlannerPredictsItsPushesAndTheTraceSaysSo) {
  KinematicEnvironment env(loopPair());
  std::string trace;
  const RunResult run = runWith(env, true, &trace);
  EXPECT_TRUE(run.success) << trace;
  ASSERT_GE(run.pushes, 1);
  EXPECT_GE(run.pushes_predicted, 1);
  EXPECT_EQ(run.rollouts,
            (run.pushes_predicted + run.grasps_checked) * PredictionOptions{}.rollouts);
  const auto first_push =
      std::find_if(run.records.begin(), run.records.end(), [](const IterationRecord& r) {
        return r.action && r.action->kind == symbolic::Action::Kind::kPush;
      });
  ASSERT_NE(first_push, run.records.end());
  EXPECT_TRUE(first_push->lookahead.used);
  ASSERT_FALSE(first_push->lookahead.predictions.empty());
  EXPECT_GT(first_push->times.prediction_ms, 0.0);
  EXPECT_NE(trace.find("\"lookahead\""), std::string::npos);
  EXPECT_NE(trace.find("\"expected_cost_to_go\""), std::string::npos);
  const std::string summary = summaryJson(run, RunInfo{"pair", 2, "planner", "ground_truth", 1});
  EXPECT_NE(summary.find("\"pushes_predicted\""), std::string::npos);

  KinematicEnvironment off_env(loopPair());
  std::string off_trace;
  const RunResult off = runWith(off_env, false, &off_trace);
  EXPECT_EQ(off.pushes_predicted, 0);
  EXPECT_EQ(off_trace.find("\"lookahead\""), std::string::npos);
}

/// The kinematic world, except that the first grasped object is dropped on the floor on its
/// way to the bin.
class DroppingEnvironment : public Environment {
 public:
  explicit DroppingEnvironment(Scene scene) : inner_(std::move(scene)) {}
  DepthFrame observe() override { return inner_.observe(); }
  std::optional<Scene> groundTruth() const override { return inner_.groundTruth(); }
  ExecutionReport execute(const symbolic::Action& action, const ObjectModel& target,
                          const std::vector<geometry::Waypoint>& waypoints,
                          const pipeline::ActionReach& plan) override {
    ExecutionReport report = inner_.execute(action, target, waypoints, plan);
    if (!dropped_ && !report.removed.empty()) {
      dropped_ = true;
      report.fell_off_table = report.removed;
      report.removed.clear();
      report.grasp_succeeded = false;
    }
    return report;
  }

 private:
  KinematicEnvironment inner_;
  bool dropped_ = false;
};

TEST(StrictSuccess, AnObjectOnTheFloorIsAFailureNotAClearedTable) {
  const Scene scene =
      sceneOf({box("a", 0.5, 0.1, {0.04, 0.05, 0.05}), box("b", 0.6, -0.1, {0.04, 0.05, 0.05})});
  DroppingEnvironment env(scene);
  std::string trace;
  const RunResult run = runWith(env, true, &trace);
  EXPECT_TRUE(run.cleared) << "no object is left on the table";
  EXPECT_FALSE(run.success) << "but one is on the floor";
  EXPECT_EQ(run.fell_off_table.size(), 1u);
  EXPECT_EQ(run.on_floor, run.fell_off_table) << "and stayed there";
  const std::string summary = summaryJson(run, RunInfo{"drop", 2, "planner", "ground_truth", 1});
  EXPECT_NE(summary.find("\"cleared\": true"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"success\": false"), std::string::npos) << summary;

  KinematicEnvironment fine(scene);
  const RunResult ok = runWith(fine, true, &trace);
  EXPECT_TRUE(ok.cleared);
  EXPECT_TRUE(ok.success);
}

}  // namespace
}  // namespace tableclear::pipeline
