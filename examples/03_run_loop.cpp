// Example 3: the closed loop — observe, perceive, plan, check reach, act, repeat.
//
//   ./build/examples/03_run_loop
//
// Clears the 7-object scene compiled into the library, on the kinematic environment: objects
// are moved by decree (a grasp removes the object, a push translates it) and the camera is a
// ray-cast depth camera with Kinect-like noise. No physics, so it runs in about a second; swap
// in pipeline::SimEnvironment (sim_environment.hpp) for MuJoCo's contacts and slips, or your
// own Environment for a real arm. Each Loop::step() is one iteration of thesis Algorithm 1.

#include <cstdio>
#include <exception>

#include "tableclear/core/scene_io.hpp"
#include "tableclear/kinematics/robot_model.hpp"
#include "tableclear/pipeline/kinematic_environment.hpp"
#include "tableclear/pipeline/loop.hpp"
#include "tableclear/pipeline/standard_backends.hpp"

int main() {
  namespace tc = tableclear;
  namespace pipeline = tc::pipeline;
  try {
    const tc::Scene scene = tc::defaultScene();

    // The world the loop acts on, and the arm: a Barrett WAM mounted where the scene says.
    pipeline::KinematicEnvironment environment(scene);
    const tc::kinematics::RobotModel robot = tc::kinematics::RobotModel::barrettWam(
        tc::poseFromXyzRpy(scene.robot.base_xyz, scene.robot.base_rpy));

    // Every rule of the loop (strategy, relaxation ladder, stop rules) is a LoopOptions field;
    // the defaults are the system's. Perception segments the depth image (kPointCloud).
    pipeline::LoopOptions options;
    options.max_iterations = 30;

    // The backends: how the loop segments a depth image, checks that the arm can do an action,
    // and predicts what a push will do. These are the standard ones (PCL; IK and OMPL; MuJoCo
    // rollouts); bring your own by implementing pipeline/backends.hpp's interfaces.
    pipeline::PointCloudPerceiver perceiver;
    tc::reach::ArmChecker checker(robot);
    pipeline::PhysicsPredictor predictor;

    // The environment, the robot and the backends must outlive the loop (it keeps references).
    pipeline::Loop loop(environment, robot, {&perceiver, &checker, &predictor}, options);
    while (!loop.done()) {
      const pipeline::Loop::Step step = loop.step();
      if (step.record == nullptr) continue;  // stopped before planning (e.g. the table is clear)
      const pipeline::IterationRecord& r = *step.record;
      std::printf("[%2d] %zu objects seen, plan of %zu actions → %s (removed %zu, moved %zu)\n",
                  r.iteration, r.objects.size(), r.plan.plan.size(),
                  r.action ? r.action_text.c_str() : "nothing to do", r.outcome.removed.size(),
                  r.outcome.moved.size());
    }

    // The summary: why it stopped and what it took.
    const pipeline::RunResult& run = loop.run();
    std::printf("stopped: %s; %zu of %zu objects removed\n", pipeline::stopReasonName(run.stop),
                run.removed.size(), scene.objects.size());
    std::printf("%d actions (%d pushes, %d grasps), %d backtracks\n", run.actions, run.pushes,
                run.grasps, run.backtracks);
    std::printf("time per iteration to decide: %.0f ms\n",
                run.iterations > 0 ? run.times.decisionMs() / run.iterations : 0.0);
    return run.cleared ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
