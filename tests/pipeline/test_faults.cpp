// Faults injected into the loop (issue 20, pipeline/faults.hpp): each fires where it should,
// is named in the trace, repeats for a seed, and the loop survives it — a dropped frame makes
// it look again, a slipped grasp is grasped again, a stalled push moves the object about half,
// an IK timeout makes the planner backtrack. Mostly on the kinematic environment; one floating
// gripper push and one arm grasp in MuJoCo show the simulated faults' physics.

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "scene_builder.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/pipeline/experiment.hpp"
#include "tableclear/pipeline/faults.hpp"
#include "tableclear/pipeline/kinematic_environment.hpp"
#include "tableclear/pipeline/loop.hpp"
#include "tableclear/pipeline/sim_environment.hpp"
#include "tableclear/pipeline/standard_backends.hpp"
#include "tableclear/pipeline/trace.hpp"

namespace tableclear::pipeline {
namespace {

using test::box;
using test::sceneOf;

kinematics::RobotModel robotOf(const Scene& scene) {
  return kinematics::RobotModel::barrettWam(
      poseFromXyzRpy(scene.robot.base_xyz, scene.robot.base_rpy));
}

Scene threeBoxes() {
  return sceneOf({box("a", 0.45, 0.15, {0.05, 0.10, 0.06}),
                  box("b", 0.6, -0.15, {0.04, 0.12, 0.05}, 0.4),
                  box("c", 0.7, 0.1, {0.05, 0.05, 0.05})});
}

struct FaultRun {
  RunResult result;
  std::string trace;
};

FaultRun runKinematic(const Scene& scene, const FaultOptions& faults, StandardLoopOptions options) {
  KinematicEnvironment env(scene, DepthNoiseOptions{}, geometry::StateOptions{}.pushing_offset_m,
                           faults);
  applyLoopFaults(options, faults);
  options.max_iterations = 25;
  FaultRun run;
  options.on_iteration = [&](const IterationRecord& r) { run.trace += traceLine(r) + "\n"; };
  run.result = runLoop(env, robotOf(scene), options);
  return run;
}

FaultRun runKinematic(const Scene& scene, const FaultOptions& faults) {
  return runKinematic(scene, faults, StandardLoopOptions());
}

/// Two boxes 5 mm apart (one must be pushed before either can be grasped) and one apart.
Scene pushAndGrasps() {
  return sceneOf({box("left", 0.55, 0.0325, {0.08, 0.06, 0.05}),
                  box("right", 0.55, -0.0325, {0.08, 0.06, 0.07}),
                  box("c", 0.7, 0.2, {0.05, 0.05, 0.05})});
}

/// The first seed whose draws 0 … pattern.size() − 1 of `kind` at probability p are `pattern`.
std::uint32_t seedWith(const char* kind, double p, const std::vector<bool>& pattern) {
  for (std::uint32_t seed = 1; seed < 100000; ++seed) {
    bool all = true;
    for (std::size_t i = 0; i < pattern.size() && all; ++i)
      all = faultFires(seed, kind, i, p) == pattern[i];
    if (all) return seed;
  }
  throw std::logic_error("no seed with that pattern");
}

int count(const std::vector<std::string>& v, const std::string& s) {
  return static_cast<int>(std::count(v.begin(), v.end(), s));
}

TEST(FaultOptions, DefaultsAreOffAndValidationNamesTheField) {
  EXPECT_FALSE(FaultOptions{}.any());
  EXPECT_NO_THROW(FaultOptions{}.validate());
  EXPECT_TRUE(FaultOptions::defaults().any());
  FaultOptions f;
  f.slip_probability = 1.5;
  try {
    f.validate();
    FAIL() << "accepted a probability of 1.5";
  } catch (const tableclear::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("slip_probability"), std::string::npos) << e.what();
  }
  f = {};
  f.depth_noise_scale = 0.5;
  EXPECT_THROW(f.validate(), tableclear::InvalidArgument);
  f = {};
  f.camera_offset_m = -0.01;
  EXPECT_THROW(f.validate(), tableclear::InvalidArgument);
  f = {};
  f.ik_timeout_probability = std::nan("");
  EXPECT_THROW(f.validate(), tableclear::InvalidArgument);
}

TEST(FaultOptions, SpecsParseAndRoundTrip) {
  EXPECT_FALSE(parseFaultSpec("none").any());
  EXPECT_EQ(faultSpec(parseFaultSpec("none")), "none");
  const FaultOptions d = parseFaultSpec("default");
  EXPECT_EQ(faultSpec(d), "camera=0.01,1;depth=2;drop=0.1;slip=0.2;stall=0.2;ik_timeout=0.05");
  EXPECT_EQ(faultSpec(parseFaultSpec(faultSpec(d))), faultSpec(d));
  const FaultOptions s = parseFaultSpec("slip=0.3;drop=0.05");
  EXPECT_DOUBLE_EQ(s.slip_probability, 0.3);
  EXPECT_DOUBLE_EQ(s.drop_probability, 0.05);
  EXPECT_EQ(s.stall_probability, 0.0);
  EXPECT_THROW(parseFaultSpec("slip"), tableclear::InvalidArgument);
  EXPECT_THROW(parseFaultSpec("slip=x"), tableclear::InvalidArgument);
  EXPECT_THROW(parseFaultSpec("wobble=0.1"), tableclear::InvalidArgument);
  EXPECT_THROW(parseFaultSpec("camera=0.01"), tableclear::InvalidArgument);
  EXPECT_THROW(parseFaultSpec("drop=2"), tableclear::InvalidArgument);
}

TEST(FaultOptions, DrawsAreSeededAndAtTheirRate) {
  int fired = 0;
  for (std::uint64_t i = 0; i < 20000; ++i) fired += faultFires(7, kFaultGraspSlip, i, 0.2) ? 1 : 0;
  EXPECT_NEAR(fired / 20000.0, 0.2, 0.015);
  for (std::uint64_t i = 0; i < 100; ++i) {
    EXPECT_EQ(faultFires(7, kFaultGraspSlip, i, 0.5), faultFires(7, kFaultGraspSlip, i, 0.5));
    EXPECT_FALSE(faultFires(7, kFaultGraspSlip, i, 0.0));
    EXPECT_TRUE(faultFires(7, kFaultGraspSlip, i, 1.0));
  }
  int same = 0;  // another kind, or another seed, draws differently
  for (std::uint64_t i = 0; i < 100; ++i)
    same += faultFires(7, kFaultGraspSlip, i, 0.5) == faultFires(8, kFaultGraspSlip, i, 0.5);
  EXPECT_LT(same, 80);
}

TEST(FaultOptions, TheCameraPoseIsOffByAtMostItsBoundsFixedBySeed) {
  const Pose truth = cameraPose(Scene{}.camera);
  FaultOptions f;
  f.camera_offset_m = 0.01;
  f.camera_offset_deg = 1.0;
  double largest_m = 0.0, largest_deg = 0.0;
  for (std::uint32_t seed = 1; seed <= 200; ++seed) {
    f.seed = seed;
    const Pose p = faultyCameraPose(truth, f);
    const double m = (p.translation() - truth.translation()).norm();
    const double deg =
        Eigen::AngleAxisd(p.linear().transpose() * truth.linear()).angle() * 180.0 / M_PI;
    EXPECT_LE(m, 0.01 + 1e-12);
    EXPECT_LE(deg, 1.0 + 1e-9);
    largest_m = std::max(largest_m, m);
    largest_deg = std::max(largest_deg, deg);
    EXPECT_TRUE(faultyCameraPose(truth, f).isApprox(p));
  }
  EXPECT_GT(largest_m, 0.008);
  EXPECT_GT(largest_deg, 0.8);
  EXPECT_TRUE(faultyCameraPose(truth, FaultOptions{}).isApprox(truth));
}

/// The mean height above z = 0 of the first iteration's perceived table contact points.
double perceivedTableHeight(const RunResult& run) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const ObjectModel& m : run.records.front().objects) {
    for (const Eigen::Vector3d& p : m.projected_points) sum += p.z();
    n += m.projected_points.size();
  }
  return n == 0 ? NAN : sum / static_cast<double>(n);
}

TEST(KinematicFaults, TableRegistrationPutsAPoseErrorsTableBackAtItsHeight) {
  FaultOptions f;
  f.camera_offset_m = 0.01;
  f.camera_offset_deg = 1.0;
  StandardLoopOptions unregistered;
  StandardLoopOptions registered = unregistered;
  registered.table_height_m = 0.0;
  int seen = 0;
  for (std::uint32_t seed = 1; seed <= 40 && seen < 3; ++seed) {
    f.seed = seed;
    const FaultRun off = runKinematic(threeBoxes(), f, unregistered);
    ASSERT_FALSE(off.result.records.empty()) << off.trace;
    const double off_height = perceivedTableHeight(off.result);
    if (std::abs(off_height) < 0.004) continue;  // a pose error that hardly moves the table
    ++seen;
    const FaultRun on = runKinematic(threeBoxes(), f, registered);
    ASSERT_FALSE(on.result.records.empty()) << on.trace;
    const IterationRecord& first = on.result.records.front();
    EXPECT_TRUE(first.table_registration.applied) << on.trace;
    EXPECT_NEAR(first.table_registration.offset_m, off_height, 0.004);
    EXPECT_LE(first.table_registration.tilt_deg, 1.5);
    EXPECT_LT(std::abs(perceivedTableHeight(on.result)), 0.002) << "seed " << seed;
    EXPECT_NE(on.trace.find("\"table_registration\""), std::string::npos);
  }
  EXPECT_EQ(seen, 3) << "no pose error of 1 cm / 1° moved the table 4 mm";
  // Without a pose error the table is where it is known to be: nothing to correct.
  const FaultRun clean = runKinematic(threeBoxes(), FaultOptions{}, registered);
  ASSERT_FALSE(clean.result.records.empty());
  EXPECT_FALSE(clean.result.records.front().table_registration.applied) << clean.trace;
}

TEST(KinematicFaults, DroppedFramesHaveNoDepthAndAreNamed) {
  FaultOptions f;
  f.drop_probability = 1.0;
  KinematicEnvironment env(threeBoxes(), DepthNoiseOptions{}, 0.02, f);
  const DepthFrame frame = env.observe();
  EXPECT_EQ(env.lastObservationFault(), kFaultDroppedFrame);
  EXPECT_FALSE(frame.depth_m.empty());
  for (float d : frame.depth_m) ASSERT_FALSE(std::isfinite(d));
  KinematicEnvironment clean(threeBoxes());
  clean.observe();
  EXPECT_EQ(clean.lastObservationFault(), "");
}

TEST(KinematicFaults, TheLoopLooksAgainAfterDroppedFrames) {
  // The first two observations dropped, the third fine: the run goes on and clears.
  FaultOptions f;
  f.drop_probability = 0.5;
  f.seed = seedWith(kFaultDroppedFrame, 0.5, {true, true, false, false, false, false});
  const FaultRun run = runKinematic(threeBoxes(), f);
  EXPECT_TRUE(run.result.cleared) << run.trace;
  ASSERT_FALSE(run.result.records.empty());
  EXPECT_EQ(run.result.records.front().perception_retries, 2) << run.trace;
  EXPECT_EQ(count(run.result.records.front().faults, kFaultDroppedFrame), 2);
  EXPECT_EQ(run.result.faults.at(kFaultDroppedFrame), 2);
  EXPECT_NE(run.trace.find("\"faults\":[\"dropped_frame\",\"dropped_frame\"]"), std::string::npos);

  // The old rule (no retries): the first dropped frame ends the run.
  StandardLoopOptions no_retries;
  no_retries.perception_retries = 0;
  const FaultRun stopped = runKinematic(threeBoxes(), f, no_retries);
  EXPECT_EQ(stopped.result.stop, StopReason::kPerceptionFailed);
  EXPECT_EQ(stopped.result.actions, 0);
}

TEST(KinematicFaults, EveryFrameDroppedStopsAsPerceptionFailedAfterTheRetries) {
  FaultOptions f;
  f.drop_probability = 1.0;
  const FaultRun run = runKinematic(threeBoxes(), f);
  EXPECT_EQ(run.result.stop, StopReason::kPerceptionFailed);
  EXPECT_EQ(run.result.faults.at(kFaultDroppedFrame), 1 + StandardLoopOptions{}.perception_retries);
}

TEST(KinematicFaults, AStalledPushMovesTheObjectHalfAsFar) {
  const Scene scene = sceneOf({box("a", 0.55, 0.0, {0.06, 0.06, 0.06})});
  ObjectModel target;
  target.centroid = Eigen::Vector3d(0.55, 0.0, 0.03);
  target.top_centroid = Eigen::Vector3d(0.55, 0.0, 0.06);
  symbolic::Action push;
  push.kind = symbolic::Action::Kind::kPush;
  auto at = [](double x) {
    Pose p = Pose::Identity();
    p.translation() = Eigen::Vector3d(x, 0.0, 0.03);
    return p;
  };
  const std::vector<geometry::Waypoint> waypoints = {{"pre-push", at(0.49)},
                                                     {"pushing", at(0.49)},
                                                     {"midway", at(0.54)},
                                                     {"final", at(0.59)},
                                                     {"post-push", at(0.59)}};
  auto shiftWith = [&](double stall, std::string* fault) {
    FaultOptions f;
    f.stall_probability = stall;
    KinematicEnvironment env(scene, DepthNoiseOptions{}, 0.02, f);
    const ExecutionReport r = env.execute(push, target, waypoints, {});
    *fault = r.fault;
    return env.groundTruth()->objects.front().pose.translation().x() - 0.55;
  };
  std::string fault;
  const double full = shiftWith(0.0, &fault);
  EXPECT_EQ(fault, "");
  const double stalled = shiftWith(1.0, &fault);
  EXPECT_EQ(fault, kFaultPushStall);
  EXPECT_NEAR(full, 0.08, 1e-9);
  EXPECT_NEAR(stalled, 0.5 * full, 1e-9);
}

TEST(KinematicFaults, ASlippedGraspLeavesTheObjectAndTheLoopGraspsItAgain) {
  FaultOptions f;
  f.slip_probability = 0.5;
  f.seed = seedWith(kFaultGraspSlip, 0.5, {true, false, false, false});
  const Scene scene = sceneOf({box("a", 0.55, 0.1, {0.05, 0.05, 0.06})});
  const FaultRun run = runKinematic(scene, f);
  EXPECT_TRUE(run.result.cleared) << run.trace;
  EXPECT_EQ(run.result.grasps, 2) << run.trace;
  EXPECT_EQ(run.result.failed_grasps, 1);
  ASSERT_GE(run.result.records.size(), 2u);
  const IterationRecord& first = run.result.records[0];
  EXPECT_EQ(first.outcome.fault, kFaultGraspSlip);
  EXPECT_FALSE(first.outcome.grasp_succeeded);
  EXPECT_EQ(first.outcome.message.rfind("fault grasp_slip: ", 0), 0u) << first.outcome.message;
  EXPECT_EQ(count(first.faults, kFaultGraspSlip), 1);
  EXPECT_EQ(run.result.records[1].outcome.fault, "");
  EXPECT_EQ(run.result.removed, (std::vector<std::string>{"a"}));
  EXPECT_NE(run.trace.find("\"fault\":\"grasp_slip\""), std::string::npos);
}

TEST(LoopFaults, AnIkTimeoutMakesThePlannerBacktrack) {
  FaultOptions f;
  f.ik_timeout_probability = 1.0;  // every query: nothing is ever reachable …
  const FaultRun never = runKinematic(threeBoxes(), f);
  EXPECT_EQ(never.result.stop, StopReason::kNothingActionable) << never.trace;
  EXPECT_EQ(never.result.actions, 0);
  EXPECT_GT(never.result.faults.at(kFaultIkTimeout), 0);

  // … and the first query of the first iteration only, timed out on its try and its retry
  // (LoopOptions::ik_timeout_retries 1): the planner backtracks, then acts.
  f.ik_timeout_probability = 0.5;
  StandardLoopOptions o;
  ASSERT_EQ(o.ik_timeout_retries, 1);
  const std::uint64_t first_draw = std::uint64_t{1} << 32;  // iteration 1, rung try 0, query 0
  auto seedWhere = [&](int fired) {  // the first `fired` draws time out, the next does not
    for (std::uint32_t s = 1; s < 10000; ++s) {
      bool ok = !faultFires(s, kFaultIkTimeout, first_draw + fired, 0.5);
      for (int k = 0; k < fired; ++k)
        ok = ok && faultFires(s, kFaultIkTimeout, first_draw + k, 0.5);
      if (ok) return s;
    }
    return 0u;
  };
  f.seed = seedWhere(2);
  ASSERT_NE(f.seed, 0u);
  const FaultRun run = runKinematic(threeBoxes(), f, o);
  EXPECT_TRUE(run.result.cleared) << run.trace;
  ASSERT_FALSE(run.result.records.empty());
  const IterationRecord& first = run.result.records.front();
  ASSERT_FALSE(first.backtracks.empty()) << run.trace;
  EXPECT_EQ(first.backtracks.front().reason.rfind("ik_timeout", 0), 0u)
      << first.backtracks.front().reason;
  EXPECT_GE(count(first.faults, kFaultIkTimeout), 2);
  EXPECT_TRUE(first.action.has_value());

  // One timeout, then an answer: the retry asks IK, no backtrack for it.
  f.seed = seedWhere(1);
  ASSERT_NE(f.seed, 0u);
  const FaultRun retried = runKinematic(threeBoxes(), f, o);
  ASSERT_FALSE(retried.result.records.empty());
  const IterationRecord& first_retried = retried.result.records.front();
  EXPECT_GE(count(first_retried.faults, kFaultIkTimeout), 1);
  ASSERT_TRUE(first_retried.backtracks.empty() ||
              first_retried.backtracks.front().reason.rfind("ik_timeout", 0) != 0)
      << retried.trace;
}

std::string timingFreeTrace(const Scene& scene, const FaultOptions& f) {
  const FaultRun run = runKinematic(scene, f);
  RunInfo info{scene.name, static_cast<int>(scene.objects.size()), "planner", "point_cloud", 1};
  info.faults = faultSpec(f);
  return timingFreeJson(run.trace) + timingFreeJson(summaryJson(run.result, info));
}

TEST(LoopFaults, TheSameFaultSeedGivesTheSameTrace) {
  const Scene scene = pushAndGrasps();
  FaultOptions f = FaultOptions::defaults();
  f.seed = 11;
  const std::string a = timingFreeTrace(scene, f);
  EXPECT_EQ(a, timingFreeTrace(scene, f));
  EXPECT_NE(a.find("\"faults\":\"camera=0.01,1;depth=2;"), std::string::npos);
  f.seed = 12;
  EXPECT_NE(a, timingFreeTrace(scene, f));
}

TEST(LoopFaults, NoFaultsLeaveTheTraceAsBefore) {
  // FaultOptions{} is what every caller had before faults existed: the same trace as an
  // environment built without them, and no fault keys in it.
  const Scene scene = pushAndGrasps();
  KinematicEnvironment env(scene);
  StandardLoopOptions options;
  std::string before;
  options.on_iteration = [&](const IterationRecord& r) { before += traceLine(r) + "\n"; };
  const RunResult run = runLoop(env, robotOf(scene), options);
  RunInfo info{scene.name, 3, "planner", "point_cloud", 1};
  const std::string a = timingFreeJson(before) + timingFreeJson(summaryJson(run, info));
  EXPECT_EQ(a, timingFreeTrace(scene, FaultOptions{}));
  EXPECT_EQ(a.find("fault"), std::string::npos);
  EXPECT_EQ(a.find("perception_retries"), std::string::npos);
}

TEST(LoopFaults, DefaultFaultsOnClutterEndByAStopRuleAndAreCounted) {
  // Generated scenes of 3 and 6 objects with every fault on: each run ends by a stop rule (no
  // hang, no throw), and the faults counted in the result are the ones the records name.
  int fired = 0;
  for (int n : {3, 6}) {
    const std::vector<ExperimentScene> scenes = generatedScenes({n}, 1, 5);
    for (const ExperimentScene& s : scenes) {
      FaultOptions f = FaultOptions::defaults();
      f.seed = runFaultSeed(3, s.id);
      const FaultRun run = runKinematic(s.scene, f);
      std::map<std::string, int> named;
      for (const IterationRecord& r : run.result.records)
        for (const std::string& name : r.faults) ++named[name];
      for (const auto& [name, k] : named) EXPECT_LE(k, run.result.faults.at(name)) << name;
      for (const auto& [name, k] : run.result.faults) fired += k;
      EXPECT_LE(run.result.iterations, 25);
    }
  }
  EXPECT_GT(fired, 0);
}

// --- MuJoCo

TEST(SimFaults, AStalledPushOfTheFloatingGripperMovesTheBoxAboutHalf) {
  const Scene scene = sceneOf({box("a", 0.55, 0.0, {0.06, 0.06, 0.06})});
  ObjectModel target;
  target.centroid = Eigen::Vector3d(0.55, 0.0, 0.03);
  target.top_centroid = Eigen::Vector3d(0.55, 0.0, 0.06);
  symbolic::Action push;
  push.kind = symbolic::Action::Kind::kPush;
  // As the state generator poses a push along +x (gripper frame: x back, y across, z down),
  // its closing point 3.75 cm up, 5 cm short of the box: a push of 10 cm.
  auto at = [](double x, double z) {
    Pose p = Pose::Identity();
    p.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
    p.translation() = Eigen::Vector3d(x, 0.0, z);
    return p;
  };
  const std::vector<geometry::Waypoint> waypoints = {{"pre-push", at(0.44, 0.15)},
                                                     {"pushing", at(0.44, 0.0375)},
                                                     {"midway", at(0.515, 0.0375)},
                                                     {"final", at(0.59, 0.0375)},
                                                     {"post-push", at(0.59, 0.15)}};
  auto shiftWith = [&](double stall, ExecutionReport* report) {
    FaultOptions f;
    f.stall_probability = stall;
    SimEnvironment env(scene, sim::SimOptions{}, DepthNoiseOptions{}, f);
    *report = env.execute(push, target, waypoints, {});
    return env.groundTruth()->objects.front().pose.translation().x() - 0.55;
  };
  ExecutionReport r;
  const double full = shiftWith(0.0, &r);
  EXPECT_EQ(r.fault, "");
  const double stalled = shiftWith(1.0, &r);
  EXPECT_EQ(r.fault, kFaultPushStall);
  EXPECT_EQ(r.message.rfind("fault push_stall: ", 0), 0u) << r.message;
  EXPECT_GT(full, 0.07) << "the full push moved the box " << full << " m";
  EXPECT_GT(stalled, 0.3 * full) << stalled << " of " << full;
  EXPECT_LT(stalled, 0.7 * full) << stalled << " of " << full;
}

TEST(SimFaults, ASlippedArmGraspDropsTheObjectOnTheTableAndItIsGraspedAgain) {
  const Scene scene = sceneOf({box("a", 0.55, 0.1, {0.05, 0.05, 0.06})});
  const kinematics::RobotModel robot = sceneRobot(scene);
  FaultOptions f;
  f.slip_probability = 0.5;
  f.seed = seedWith(kFaultGraspSlip, 0.5, {true, false, false, false});
  std::unique_ptr<Environment> env =
      makeEnvironment(PhysicsKind::kMujoco, scene, DepthNoiseOptions{},
                      std::make_shared<const kinematics::RobotModel>(robot), f);
  RunSettings settings;
  settings.max_iterations = 6;
  StandardLoopOptions options = loopOptionsFor(settings, scene);
  std::string trace;
  options.on_iteration = [&](const IterationRecord& r) { trace += traceLine(r) + "\n"; };
  const RunResult run = runLoop(*env, robot, options);
  EXPECT_TRUE(run.success) << trace;
  ASSERT_GE(run.records.size(), 2u) << trace;
  const ExecutionReport& first = run.records[0].outcome;
  EXPECT_EQ(first.fault, kFaultGraspSlip);
  EXPECT_FALSE(first.grasp_succeeded);
  EXPECT_TRUE(first.removed.empty());
  ASSERT_EQ(first.on_table_after.size(), 1u) << trace;  // fell back onto the table
  EXPECT_LT((first.on_table_after[0].xyz.head<2>() - Eigen::Vector2d(0.55, 0.1)).norm(), 0.1);
  EXPECT_EQ(run.grasps, 2) << trace;
  EXPECT_EQ(run.removed, (std::vector<std::string>{"a"}));
}

}  // namespace
}  // namespace tableclear::pipeline
