// `tableclear run`: the closed loop (observe, perceive, state, plan, reach, execute, repeat) on
// a simulated table — the main job.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <fmt/core.h>
#include <Eigen/Geometry>

#include "camera_pose_file.hpp"
#include "commands.hpp"
#include "interrupt.hpp"
#include "run_environment.hpp"
#include "scene_state.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/pipeline/experiment.hpp"
#include "tableclear/pipeline/loop.hpp"
#include "tableclear/pipeline/sim_environment.hpp"
#include "tableclear/pipeline/standard_backends.hpp"
#include "tableclear/pipeline/stereo_sim_environment.hpp"
#include "tableclear/pipeline/trace.hpp"
#include "tableclear/report/run_report.hpp"

namespace tableclear::cli {
namespace {

const pipeline::RunSettings kRunDefaults;  // the loop's defaults are the CLI's

struct RunArgs {
  std::string scene_path;
  std::string out_dir = "out/run";
  unsigned seed = 1;
  int max_iterations = kRunDefaults.max_iterations;
  std::string prediction = kRunDefaults.prediction ? "on" : "off";
  int rollouts = kRunDefaults.rollouts;
  std::string grasp_rollouts = "on";
  int no_progress = kRunDefaults.no_progress_limit;
  double grasp_clearance_m = 0.0;  // 0 = the ladder's
  std::string strategy = "planner";
  std::string perception = "point-cloud";
  std::string physics = "mujoco";
  std::string arm = "wam";  // wam (motion planned, joints simulated) or floating
  bool no_noise = false;
  std::string sensor = "depth";  // depth (Kinect-like camera) or stereo (the thesis's rig)
  StereoSensorArgs stereo;
  double time_limit_s = 0.0;     // 0 = none; stops the step in progress
  double step_deadline_s = 0.0;  // 0 = none (LoopOptions::step_deadline_s)
  bool report = false;           // also DIR/report.html
  bool quiet = false;
  RobotArgs robot;
  std::string camera_pose_file;  // perception is told this camera pose (a calibration's)
  std::string faults = "none";   // injected faults (pipeline/faults.hpp)
  unsigned fault_seed = 1;
};

int exitCodeOf(const pipeline::RunResult& run) {
  switch (run.stop) {
    case pipeline::StopReason::kCleared:
      return static_cast<int>(run.success ? ExitCode::kOk : ExitCode::kObjectsFell);
    case pipeline::StopReason::kNothingActionable:
      return static_cast<int>(ExitCode::kNoSolution);
    case pipeline::StopReason::kNoProgress:
      return static_cast<int>(ExitCode::kNoProgress);
    case pipeline::StopReason::kMaxIterations:
      return static_cast<int>(ExitCode::kIterationLimit);
    case pipeline::StopReason::kPerceptionFailed:
      return static_cast<int>(ExitCode::kPerceptionFailed);
    case pipeline::StopReason::kCancelled:
    case pipeline::StopReason::kStepDeadline:
      return static_cast<int>(ExitCode::kLimitReached);
  }
  return static_cast<int>(ExitCode::kInternal);
}

// --sensor stereo works with neither injected faults nor kinematic physics.
void requireSensorOptionsAgree(const RunArgs& args, const pipeline::FaultOptions& faults) {
  if (args.sensor == "stereo" && faults.any()) {
    throw InputError(ExitCode::kUsage,
                     "--faults needs --sensor depth (the stereo rig has no fault injection)");
  }
  if (args.sensor == "stereo" && args.physics != "mujoco") {
    throw InputError(ExitCode::kUsage,
                     "--sensor stereo needs --physics mujoco (the rig's images are rendered)");
  }
}

// The simulated world the loop observes and acts on: the depth camera (MuJoCo or kinematic
// physics) or the stereo rig. With --camera-pose-file, says how far that pose is from the truth.
std::unique_ptr<pipeline::Environment> makeRunEnvironment(
    const RunArgs& args, const Scene& scene, std::shared_ptr<const kinematics::RobotModel> arm,
    const std::optional<Pose>& camera_pose, const pipeline::FaultOptions& faults) {
  DepthNoiseOptions noise;
  noise.enabled = !args.no_noise;
  noise.seed = args.seed;
  std::unique_ptr<pipeline::Environment> env =
      args.sensor == "stereo"
          ? makeStereoEnvironment(scene, noise, args.stereo, args.seed, args.quiet, arm,
                                  camera_pose)
          : makeEnvironment(args.physics, scene, noise, args.quiet, arm, camera_pose, faults);
  if (camera_pose && !args.quiet) {
    const Pose truth = cameraPose(scene.camera);
    fmt::print("camera pose from {}: {:.1f} mm and {:.3f} deg from the simulator's true pose\n",
               args.camera_pose_file,
               1000.0 * (camera_pose->translation() - truth.translation()).norm(),
               Eigen::AngleAxisd(camera_pose->linear().transpose() * truth.linear()).angle() *
                   180.0 / EIGEN_PI);
  }
  return env;
}

// The loop's options from the command's (on_iteration is left to the caller).
pipeline::StandardLoopOptions runLoopOptions(const RunArgs& args, const Scene& scene,
                                             pipeline::ArmKind arm_kind,
                                             const pipeline::FaultOptions& faults) {
  pipeline::RunSettings settings;
  settings.strategy = pipeline::strategyFromName(args.strategy);
  settings.perception = pipeline::perceptionSourceFromName(args.perception);
  settings.seed = args.seed;
  settings.max_iterations = args.max_iterations;
  settings.no_progress_limit = args.no_progress;
  settings.grasp_clearance_m = args.grasp_clearance_m;
  settings.arm = arm_kind;
  // The kinematic world moves a pushed object alone, by decree: nothing for physics to predict.
  settings.prediction = args.prediction == "on" && args.physics == "mujoco";
  settings.rollouts = args.rollouts;
  settings.grasp_rollouts = args.grasp_rollouts == "on";
  pipeline::StandardLoopOptions options = pipeline::loopOptionsFor(settings, scene);
  pipeline::applyLoopFaults(options, faults);
  options.step_deadline_s = args.step_deadline_s;
  // A stereo frame is already downscaled: perception may have to thin it less.
  if (args.sensor == "stereo") {
    options.perception.decimation =
        pipeline::stereoPerceptionDecimation(options.perception.decimation, args.stereo.downscale);
  }
  return options;
}

// One line per iteration on stdout: what was seen, planned and done, and how long it took.
void printIteration(const pipeline::IterationRecord& r) {
  std::string what = r.action ? r.action_text : std::string("(nothing to do)");
  std::string outcome;
  if (r.action) {
    if (!r.outcome.removed.empty()) outcome += " removed " + r.outcome.removed.front();
    if (r.action->kind == symbolic::Action::Kind::kGrasp && !r.outcome.grasp_succeeded)
      outcome += " GRASP FAILED";
    if (!r.outcome.fell_off_table.empty())
      outcome += " — fell off the table: " + r.outcome.fell_off_table.front();
    if (outcome.empty())
      outcome = r.outcome.moved.empty() ? " nothing moved"
                                        : " moved " + std::to_string(r.outcome.moved.size());
  }
  fmt::print(
      "[{:>2}] {} objects seen, rung {}, plan {} actions (cost {}), {} backtracks → {}{}  "
      "| decide {:.0f} ms, act {:.1f} s sim\n",
      r.iteration, r.objects.size(), r.rung, r.plan.plan.size(), r.plan.cost, r.backtracks.size(),
      what, outcome, r.times.decisionMs(), r.times.execution_sim_s);
  std::fflush(stdout);
}

// --report: the camera's view before each observation, collected with every iteration into
// `run_report` (which must outlive the loop), after what `options.on_iteration` already does.
void collectReport(std::optional<report::RunReport>& run_report, const Scene& scene,
                   pipeline::Environment& env, pipeline::StandardLoopOptions& options) {
  run_report.emplace(scene);
  auto* sim_env = dynamic_cast<pipeline::SimEnvironment*>(&env);
  auto capture = [&run_report, sim_env] {
    // Rendering colour changes neither the physics nor the depth noise sequence
    // (sim/world_rendering.cpp).
    if (sim_env) run_report->addCameraImage(sim_env->world().renderRgb());
  };
  capture();
  options.on_iteration = [&run_report, capture, sim_env,
                          print = options.on_iteration](const pipeline::IterationRecord& r) {
    if (print) print(r);
    run_report->addIteration(r);
    if (sim_env && r.action && sim_env->lastActionImage())
      run_report->addActionImage(*sim_env->lastActionImage());
    capture();
  };
}

// The closing lines on stdout: the outcome, the counts, the time per stage, the arm's motion.
void printRunSummary(const pipeline::RunResult& run, const Scene& scene,
                     const std::filesystem::path& out) {
  fmt::print(
      "\n{}: {} of {} objects removed in {} actions ({} pushes, {}{} grasps, {} failed), {} "
      "backtracks, "
      "{} iterations{}\n",
      run.success   ? "CLEARED"
      : run.cleared ? fmt::format("FAILED: {} on the floor", run.on_floor.size())
                    : fmt::format("NOT CLEARED ({})", pipeline::stopReasonName(run.stop)),
      run.removed.size(), scene.objects.size(), run.actions, run.pushes,
      run.singulations > 0 ? fmt::format("{} singulations, ", run.singulations) : "", run.grasps,
      run.failed_grasps, run.backtracks, run.iterations,
      run.looks_again > 0 ? fmt::format(", looked again {} times", run.looks_again) : "");
  if (!run.fell_off_table.empty()) {
    std::string names;
    for (const auto& n : run.fell_off_table) names += " " + n;
    fmt::print("fell off the table:{}\n", names);
  }
  if (!run.dropped_from_goal.empty()) {
    std::string names;
    for (const auto& n : run.dropped_from_goal) names += " " + n;
    fmt::print("dropped from the goal (last plan):{}\n", names);
  }
  const double n = std::max<std::size_t>(1, run.records.size());
  fmt::print(
      "time per iteration: perception {:.0f} ms, state {:.1f} ms, planning {:.2f} ms, "
      "reachability {:.1f} ms "
      "(decision {:.0f} ms); simulated {:.1f} s in {:.1f} s wall\n",
      run.times.perception_ms / n, run.times.state_ms / n, run.times.planning_ms / n,
      run.times.reachability_ms / n, run.times.decisionMs() / n, run.times.execution_sim_s,
      run.times.execution_ms / 1000.0);
  if (run.arm) {
    fmt::print(
        "arm: {} paths planned ({} without a path), path planning {:.1f} ms per action "
        "(median); robot motion {:.1f} s ({:.1f} s per action); {} unplanned arm contacts\n",
        run.motion.paths_planned, run.motion.path_failures, pipeline::medianPathPlanningMs(run),
        run.arm_motion_s, run.arm_motion_s / std::max(1, run.actions), run.unplanned_arm_contacts);
  }
  fmt::print("wrote {} and {}\n", (out / "summary.json").string(), (out / "trace.jsonl").string());
}

// The run's identity in summary.json and the report.
pipeline::RunInfo runInfo(const RunArgs& args, const Scene& scene, bool with_arm,
                          const pipeline::FaultOptions& faults) {
  pipeline::RunInfo info;
  info.scene = scene.name;
  info.objects_total = static_cast<int>(scene.objects.size());
  info.strategy = args.strategy;
  info.perception = args.perception == "ground-truth" ? "ground_truth" : "point_cloud";
  info.seed = args.seed;
  info.arm = with_arm ? std::string("wam7") : std::string("floating");
  info.faults = pipeline::faultSpec(faults);
  return info;
}

// Steps: read and check the inputs (scene, robot, camera pose, output folder, options), set up
// the environment and the loop, run it printing each iteration, write trace, summary (and report).
int runRun(const RunArgs& args) {
  const Scene scene = args.scene_path.empty() ? defaultScene() : readScene(args.scene_path);
  const kinematics::RobotModel robot = sceneRobot(scene, args.robot);
  pipeline::requireArmReachesTable(robot, scene);
  std::optional<Pose> camera_pose;
  if (!args.camera_pose_file.empty()) camera_pose = readPoseFile(args.camera_pose_file);
  // Fail on an unwritable output folder before spending minutes in simulation.
  // The folder is removed again if it is still empty when the command fails.
  std::filesystem::path out(args.out_dir);
  const OutputFolder out_folder(args.out_dir);

  const pipeline::FaultOptions faults = faultsFromArgs(args.faults, args.fault_seed);
  requireSensorOptionsAgree(args, faults);
  const pipeline::ArmKind arm_kind = pipeline::armFromName(args.arm);
  if (arm_kind == pipeline::ArmKind::kWam) robot.requireCollisionGeometry();
  const auto arm = arm_kind == pipeline::ArmKind::kWam && args.physics == "mujoco"
                       ? std::make_shared<const kinematics::RobotModel>(robot)
                       : nullptr;
  std::unique_ptr<pipeline::Environment> env =
      makeRunEnvironment(args, scene, arm, camera_pose, faults);

  pipeline::StandardLoopOptions options = runLoopOptions(args, scene, arm_kind, faults);
  std::string trace;
  options.on_iteration = [&trace, &args](const pipeline::IterationRecord& r) {
    trace += pipeline::traceLine(r) + "\n";
    if (!args.quiet) printIteration(r);
  };

  if (!args.quiet) {
    fmt::print(
        "scene '{}': {} objects; physics {}, sensor {}, perception {}, strategy {}, seed {}\n",
        scene.name, scene.objects.size(), args.physics, args.sensor, args.perception, args.strategy,
        args.seed);
  }
  std::optional<report::RunReport> run_report;
  if (args.report) collectReport(run_report, scene, *env, options);
  // Ctrl-C (or SIGTERM) and --time-limit stop the step in progress; the files are written all
  // the same, the summary marked "interrupted" after a signal (exit 21).
  const InterruptGuard interrupt_guard;
  const Termination stop =
      InterruptGuard::termination() |
      (args.time_limit_s > 0 ? Termination::afterSeconds(args.time_limit_s) : Termination());
  const pipeline::RunResult run =
      pipeline::runLoop(*env, robot, options, [&stop] { return stop(); });

  pipeline::RunInfo info = runInfo(args, scene, arm != nullptr, faults);
  info.interrupted = InterruptGuard::interrupted();
  const std::string summary = pipeline::summaryJson(run, info);
  writeFileAtomically((out / "trace.jsonl").string(), trace);
  writeFileAtomically((out / "summary.json").string(), summary);
  if (run_report) {
    run_report->setResult(run, info);
    run_report->writeHtml((out / "report.html").string());
    if (!args.quiet) fmt::print("wrote {}\n", (out / "report.html").string());
  }
  if (!args.quiet) printRunSummary(run, scene, out);
  if (info.interrupted) {
    std::fflush(stdout);
    fmt::print(stderr, "tableclear run: interrupted (stop '{}'); wrote {}\n",
               pipeline::stopReasonName(run.stop), out.string());
    return static_cast<int>(ExitCode::kInterrupted);
  }
  return exitCodeOf(run);
}

}  // namespace

Command addRunCommand(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", describe("run"));
  cmd->add_option("scene", args->scene_path,
                  "tableclear-scene/1 file (default: the embedded 7-object scene)");
  cmd->add_option("--out", args->out_dir, "folder for summary.json and trace.jsonl")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed,
                  "seeds the camera noise, the IK restarts and the reactive tie-breaking")
      ->capture_default_str();
  cmd->add_option("--max-iterations", args->max_iterations, "stop after this many iterations")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  cmd->add_option("--prediction", args->prediction,
                  "on: the planner chooses its first action on push outcomes predicted by MuJoCo "
                  "rollouts (docs/loop.md#predicted-push-outcomes); off: the plan's first action")
      ->capture_default_str()
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--rollouts", args->rollouts, "rollouts per predicted push or checked grasp")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  cmd->add_option("--grasp-rollouts", args->grasp_rollouts,
                  "on (with --prediction on): a grasp the clearance blocks though the gripper "
                  "touches no neighbour is rolled out and taken when every rollout lifts it and "
                  "leaves the neighbours in place (docs/loop.md#tight-grasps-checked-by-physics)")
      ->capture_default_str()
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--no-progress", args->no_progress,
                  "stop after this many consecutive actions that moved nothing")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  cmd->add_option("--grasp-clearance", args->grasp_clearance_m,
                  "metres between the open gripper and a neighbour below which the neighbour "
                  "blocks the grasp, at every rung of the relaxation ladder (0 = the ladder's: "
                  "7.5 mm, relaxed to 5 mm; docs/loop.md#grasp-candidates)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.1));
  cmd->add_option("--strategy", args->strategy,
                  "planner (pushes and grasps), grasp-only, or reactive (one target at a time, the "
                  "thesis's baseline)")
      ->capture_default_str()
      ->check(CLI::IsMember({"planner", "grasp-only", "reactive"}));
  cmd->add_option("--perception", args->perception,
                  "point-cloud (segment the depth image) or ground-truth (perfect object models)")
      ->capture_default_str()
      ->check(CLI::IsMember({"point-cloud", "ground-truth"}));
  cmd->add_option(
         "--physics", args->physics,
         "mujoco (contacts, slips, collateral pushes) or kinematic (objects moved by decree, fast)")
      ->capture_default_str()
      ->check(CLI::IsMember(environmentKinds()));
  cmd->add_option("--arm", args->arm,
                  "wam (the arm: each action's motion planned collision-free against the "
                  "table, the bin, the camera mount and the perceived objects, then simulated "
                  "joint by joint) or floating (a gripper without an arm follows the waypoints; "
                  "IK checked only: faster)")
      ->capture_default_str()
      ->check(CLI::IsMember({"wam", "floating"}));
  cmd->add_option("--time-limit", args->time_limit_s,
                  "stop (exit 20, stop 'cancelled') once this many seconds of wall time have "
                  "passed: the step in progress stops at once, a simulated action where it is "
                  "(0 = no limit)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--step-deadline", args->step_deadline_s,
                  "stop (exit 20, stop 'step_deadline') when one iteration takes longer than this "
                  "many seconds of wall time: its planning, IK, motion planning, rollouts and "
                  "action stop at once (0 = no limit)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--camera-pose-file", args->camera_pose_file,
                  "perception uses this camera pose (e.g. `calibrate hand-eye --out`) instead of "
                  "the simulator's true one; the camera still renders from its true pose");
  cmd->add_flag("--no-noise", args->no_noise, "exact depth (no Kinect-like noise)");
  cmd->add_option("--faults", args->faults, kFaultsHelp)->capture_default_str();
  cmd->add_option("--fault-seed", args->fault_seed, "seeds every injected fault's random choices")
      ->capture_default_str();
  cmd->add_option("--sensor", args->sensor,
                  "depth (the Kinect-like camera) or stereo (two cameras 0.13 m apart, matched; "
                  "docs/stereo.md)")
      ->capture_default_str()
      ->check(CLI::IsMember({"depth", "stereo"}));
  cmd->add_option("--calib", args->stereo.calib_dir,
                  "with --sensor stereo: calibration folder (default: calibrate from rendered "
                  "chessboard views)");
  cmd->add_option("--stereo-algo", args->stereo.algo, "with --sensor stereo: sgbm or bm")
      ->capture_default_str()
      ->check(CLI::IsMember({"sgbm", "bm"}));
  cmd->add_option("--downscale", args->stereo.downscale,
                  "with --sensor stereo: match images shrunk by this factor")
      ->capture_default_str()
      ->check(CLI::Range(1, 16));
  cmd->add_flag("--report", args->report,
                "also write DIR/report.html: camera images, states, plans and timings in one "
                "self-contained page");
  cmd->add_flag("-q,--quiet", args->quiet, "print nothing on success");
  addRobotOptions(cmd, args->robot);
  return [args] { return runRun(*args); };
}

}  // namespace tableclear::cli
