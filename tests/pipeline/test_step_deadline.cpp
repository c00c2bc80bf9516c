// The loop's one termination condition (issue 31, item 3): LoopOptions::step_deadline_s and the
// caller's condition stop a step in the middle — the planner, IK, OMPL, the rollouts and the
// simulated action each honour it (their own tests: test_termination, PushPrediction.
// TheCallersStopEndsTheRollouts, SimPush.TheCallersStopEndsThePushWhereItIs) — and the loop
// reports how it ended. Shown by the result's status, never by wall time (printed only).

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "tableclear/core/error.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/pipeline/experiment.hpp"
#include "tableclear/pipeline/loop.hpp"
#include "tableclear/pipeline/standard_backends.hpp"

namespace tableclear::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

/// The main job's setting on the embedded scene: MuJoCo, the floating gripper (faster to
/// build), point-cloud perception, the planner with predicted pushes.
struct MainJob {
  Scene scene = defaultScene();
  kinematics::RobotModel robot = sceneRobot(scene);
  std::unique_ptr<Environment> env =
      makeEnvironment(PhysicsKind::kMujoco, scene, DepthNoiseOptions{}, nullptr, FaultOptions{});
  StandardLoopOptions options = [this] {
    RunSettings settings;
    settings.arm = ArmKind::kFloating;
    return loopOptionsFor(settings, scene);
  }();
};

TEST(StepDeadline, AStepPastItsDeadlineStopsAndExecutesNothing) {
  MainJob job;
  job.options.step_deadline_s = 0.05;  // less than one perception and decision of this scene
  job.env->observe();  // the renderer's first frame sets up OpenGL (about a second), once
  const auto t0 = Clock::now();
  StandardLoop loop(*job.env, job.robot, job.options);
  const Loop::Step s = loop.step();
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  std::printf("[ figures ] a step with a 50 ms deadline returned after %.0f ms\n", ms);
  ASSERT_TRUE(s.stop.has_value());
  EXPECT_EQ(*s.stop, StopReason::kStepDeadline);
  EXPECT_STREQ(stopReasonName(*s.stop), "step_deadline");
  EXPECT_EQ(loop.run().actions, 0);
  EXPECT_TRUE(loop.done());
}

TEST(StepDeadline, TheCallersConditionStopsAStepInTheMiddle) {
  MainJob job;
  // Says stop on its 4th call: the 1st is before the step, the others are the checks the
  // step's work makes (after perceiving, in the planner, IK, OMPL, rollouts, the action).
  std::atomic<int> calls{0};  // the rollouts' workers may call it too
  StandardLoop loop(*job.env, job.robot, job.options);
  const Loop::Step s = loop.step([&calls] { return ++calls >= 4; });
  ASSERT_TRUE(s.stop.has_value());
  EXPECT_EQ(*s.stop, StopReason::kCancelled);
  EXPECT_GE(calls, 4);
  EXPECT_EQ(loop.run().actions, 0) << "stopped before its action began";
}

TEST(StepDeadline, ADeadlineLongEnoughChangesNothing) {
  MainJob a, b;
  b.options.step_deadline_s = 3600;
  const RunResult ra = runLoop(*a.env, a.robot, a.options);
  const RunResult rb = runLoop(*b.env, b.robot, b.options);
  EXPECT_EQ(ra.stop, rb.stop);
  EXPECT_EQ(ra.actions, rb.actions);
  EXPECT_EQ(ra.removed, rb.removed);
}

TEST(StepDeadline, IsValidated) {
  MainJob job;
  job.options.step_deadline_s = -1;
  EXPECT_THROW(StandardLoop(*job.env, job.robot, job.options), tableclear::InvalidArgument);
  job.options.step_deadline_s = std::nan("");
  EXPECT_THROW(StandardLoop(*job.env, job.robot, job.options), tableclear::InvalidArgument);
}

}  // namespace
}  // namespace tableclear::pipeline
