#pragma once
/// \file experiment.hpp
/// Experiments: every scene × strategy through the closed loop, in parallel, each run giving one
/// row (ExperimentRow) and its trace and summary — what `tableclear bench` prints and writes
/// (the tables and plots of the rows are report/experiment_report.hpp). Also the one place a
/// run's LoopOptions come from (`loopOptionsFor`), for the CLI's `run` as for every bench run.
///
/// Threads: each run builds its own environment (and so its own MuJoCo World and OSMesa
/// context) and its own arm model inside the worker thread that runs it; nothing is shared
/// between runs but the read-only scenes. OSMesa contexts are made current per render call on
/// the calling thread, and MuJoCo's model loading and error handlers are thread-safe
/// (src/sim/mujoco_errors.cpp), so runs render concurrently; rows do not depend on the number
/// of threads (timings aside; tested).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/designed_scenes.hpp"
#include "tableclear/core/random_scene.hpp"
#include "tableclear/core/scene.hpp"
#include "tableclear/kinematics/robot_model.hpp"
#include "tableclear/pipeline/environment.hpp"
#include "tableclear/pipeline/faults.hpp"
#include "tableclear/pipeline/loop.hpp"
#include "tableclear/pipeline/standard_backends.hpp"

namespace tableclear::pipeline {

/// Which simulated world a run acts on.
enum class PhysicsKind {
  kMujoco,     ///< contacts: slips, collateral pushes, falls (sim_environment.hpp)
  kKinematic,  ///< a grasp removes the object, a push translates it (kinematic_environment.hpp)
};
/// "mujoco", "kinematic".
const char* physicsName(PhysicsKind kind);
/// \throws InvalidArgument for another name.
PhysicsKind physicsFromName(const std::string& name);

/// "point-cloud", "ground-truth" (as the CLI spells them).
const char* perceptionSourceName(PerceptionSource source);
/// \throws InvalidArgument for another name.
PerceptionSource perceptionSourceFromName(const std::string& name);

/// What executes the actions (issue 16).
enum class ArmKind {
  kWam,       ///< the 7-DoF WAM, its motion planned collision-free and simulated joint by joint
  kFloating,  ///< a gripper without an arm that follows the waypoints (IK checked, not moved)
};
/// "wam", "floating".
const char* armName(ArmKind kind);
/// \throws InvalidArgument for another name.
ArmKind armFromName(const std::string& name);

/// The robot of `scene`: the WAM mounted at Scene::robot.
kinematics::RobotModel sceneRobot(const Scene& scene);

/// \throws InputError (kInvalidContent) when no point of the table top is within the arm's
///   reach (RobotModel::reachRadius() of its shoulder): a chain too short, or mounted too far,
///   for any action — said at once, rather than found by planning that nothing is reachable.
void requireArmReachesTable(const kinematics::RobotModel& robot, const Scene& scene);

/// The environment of `kind` on `scene`, its camera noised by `noise` (its seed included),
/// with the arm `arm` simulated (MuJoCo only: the kinematic environment moves objects by
/// decree); null: the floating gripper; `faults` the environment's injected faults (faults.hpp;
/// the IK timeout is the loop's: applyLoopFaults).
std::unique_ptr<Environment> makeEnvironment(
    PhysicsKind kind, const Scene& scene, const DepthNoiseOptions& noise,
    std::shared_ptr<const kinematics::RobotModel> arm = nullptr, const FaultOptions& faults = {});

/// The handful of settings that tell one run from another; everything else is LoopOptions'
/// defaults.
struct RunSettings {
  Strategy strategy = Strategy::kPlanner;
  PerceptionSource perception = PerceptionSource::kPointCloud;
  /// Seeds the reactive strategy's tie-breaking and the IK restarts (and, in makeEnvironment's
  /// caller, the camera noise).
  std::uint32_t seed = 1;
  int max_iterations = kDefaultMaxIterations;
  int no_progress_limit = kDefaultNoProgressLimit;
  /// > 0: every rung of the relaxation ladder takes this grasp clearance (LoopOptions::ladder;
  /// the relaxation then relaxes the push rules only). 0: the ladder's own (7.5 mm … 5 mm).
  double grasp_clearance_m = 0.0;
  /// kWam: the reachability check plans the whole motion against the scene's table, bin and
  /// camera mount (reach::motionOptionsFor) and the perceived objects.
  ArmKind arm = ArmKind::kWam;
  /// The planner's lookahead on predicted push outcomes (LoopOptions::lookahead) and its
  /// rollouts per push.
  bool prediction = true;
  int rollouts = PredictionOptions{}.rollouts;
  /// Tight grasps checked by rollouts (LoopOptions::grasp_rollouts), with `prediction` only.
  bool grasp_rollouts = true;
};

/// StandardLoopOptions' defaults with `settings` applied: the one place a run's options are
/// assembled.
StandardLoopOptions loopOptionsFor(const RunSettings& settings, const Scene& scene);

/// One scene of an experiment.
struct ExperimentScene {
  Scene scene;
  std::string id;  ///< unique, file-system safe: names runs/<id>__<strategy>/
  /// The report's column for its runs: an arrangement's name ("packed-block") for a designed
  /// scene; empty for any other (grouped by object count).
  std::string group;
};

/// Every `.json` scene file of `folder`, sorted by name, with unique ids.
/// \throws InputError (kFileNotFound) for a missing or empty folder; the scene reader's errors.
std::vector<ExperimentScene> sceneFolder(const std::string& folder);

/// "A..B", "N", or a comma-separated list of those ("3..7,10"), each 1 ≤ A ≤ B ≤ 64: object
/// counts, ascending, each once. \throws InputError (kUsage) naming the text otherwise.
std::vector<int> parseObjectCounts(const std::string& text);

/// The seed of the i-th generated scene with n objects: S·10⁶ + n·10³ + i, readable in its name.
std::uint32_t generatedSceneSeed(std::uint32_t seed, int n, int i);

/// `per_count` generated cluttered scenes for each object count, seeded by generatedSceneSeed.
/// \throws InputError (kUsage) when the generator cannot place the objects.
std::vector<ExperimentScene> generatedScenes(const std::vector<int>& counts, int per_count,
                                             std::uint32_t seed, ClutterSceneOptions options = {});

/// The seed of the i-th designed scene of `arrangement`: S·10⁶ + (100 + k)·10³ + i, k its
/// place in enum order (packed-block 0 … colliding-pair 3); readable in its name, and apart
/// from every generatedSceneSeed (counts are ≤ 64).
std::uint32_t designedSceneSeed(std::uint32_t seed, Arrangement arrangement, int i);

/// `per_arrangement` designed scenes (core/designed_scenes.hpp) of each arrangement, in the
/// order given, seeded by designedSceneSeed, each with its arrangement's name as its group.
/// \throws InputError (kUsage) when the generator fails.
std::vector<ExperimentScene> designedScenes(const std::vector<Arrangement>& arrangements,
                                            int per_arrangement, std::uint32_t seed);

/// One run of one strategy on one scene. Times are sums over the run's iterations, in seconds.
struct ExperimentRow {
  std::string scene;
  std::string strategy;
  int objects = 0;       ///< in the scene at the start
  bool cleared = false;  ///< no object left on the table (RunResult::cleared)
  bool success = false;  ///< cleared with every object in the bin (RunResult::success)
  int actions = 0;
  int pushes = 0;
  int grasps = 0;
  int failed_grasps = 0;
  int backtracks = 0;
  int iterations = 0;
  int fell_off = 0;           ///< objects on the floor at the end (RunResult::on_floor)
  double perception_s = 0.0;  ///< observation (rendering) + segmentation
  double state_s = 0.0;
  double planning_s = 0.0;
  double reachability_s = 0.0;
  double prediction_s = 0.0;      ///< the lookahead's rollouts (StageTimes::prediction_ms)
  int pushes_predicted = 0;       ///< pushes rolled out (RunResult::pushes_predicted)
  int first_actions_changed = 0;  ///< by the lookahead (RunResult::first_actions_changed)
  double execution_sim_s = 0.0;   ///< simulated time of the actions
  double wall_s = 0.0;            ///< the whole run
  int removed = 0;                ///< objects that ended in the bin
  std::string stop;               ///< the loop's stop reason, or "error: …"
  std::string group;              ///< ExperimentScene::group
  std::string faults = "none";    ///< the injected faults' spec (faultSpec), "none" without
  /// How often each fired, "dropped_frame:2 grasp_slip:1" (RunResult::faults); empty: none did.
  std::string faults_fired;
};

struct ExperimentOptions {
  std::vector<Strategy> strategies = {Strategy::kPlanner, Strategy::kGraspOnly,
                                      Strategy::kReactive};
  PhysicsKind physics = PhysicsKind::kMujoco;
  ArmKind arm = ArmKind::kWam;
  PerceptionSource perception = PerceptionSource::kPointCloud;
  std::uint32_t seed = 1;      ///< every run's seed (RunSettings::seed and the camera noise)
  bool prediction = true;      ///< RunSettings::prediction
  bool grasp_rollouts = true;  ///< RunSettings::grasp_rollouts
  int rollouts = PredictionOptions{}.rollouts;  ///< RunSettings::rollouts
  int max_iterations = kDefaultMaxIterations;
  bool noise = true;  ///< Kinect-like depth noise
  int jobs = 1;       ///< worker threads
  /// Where each run's trace.jsonl and summary.json go (runs/<id>__<strategy>/); empty: nowhere.
  std::string runs_dir;
  /// Shard K of N (`bench --shard K/N`, for a cluster): only the cells of inShard(…) run. Every
  /// other option is the whole bench's, so a cell's row is the one the unsharded run gives.
  int shard_index = 1;  ///< K, 1 ≤ K ≤ shard_count
  int shard_count = 1;  ///< N ≥ 1
  /// Injected faults (faults.hpp; off by default). Each run's fault seed is runFaultSeed(
  /// faults.seed, "<scene id>__<strategy>"): runs differ, and a run repeats in any shard.
  FaultOptions faults;
  /// When to stop the bench (core/termination.hpp; `bench` sets it on Ctrl-C): runs in
  /// progress stop at once (stop "cancelled", their files written), runs not yet begun do not
  /// run (stop "not_run", no files). Default: never.
  Termination stop;
  /// Throws InvalidArgument naming the bad field.
  void validate() const;
};

/// What one run gave, for progress lines: its row and, when it failed, why.
struct RunDone {
  const ExperimentScene* scene = nullptr;
  Strategy strategy = Strategy::kPlanner;
  const ExperimentRow* row = nullptr;
  std::string error;  ///< empty when the run ended by a stop rule
};

/// Whether cell `cell` of the grid (index in its fixed order: scene-major, strategies in the order
/// given) belongs to shard K of N: cell mod N == K − 1. Round robin rather than blocks, so that
/// every shard gets a mix of scenes (object counts, arrangements) and strategies, and the shards
/// take about as long as one another.
bool inShard(std::size_t cell, int shard_index, int shard_count);

/// The grid's cells in shard K of N, ascending.
std::vector<std::size_t> shardCells(std::size_t cells, int shard_index, int shard_count);

struct ExperimentResult {
  /// Scene-major, strategies in the order given: the shard's cells only (all of them unsharded).
  std::vector<ExperimentRow> rows;
  std::vector<std::size_t> cells;   ///< rows[i]'s index in the whole grid
  std::vector<std::string> errors;  ///< "<id> <strategy>: what" for runs that threw
  int not_run = 0;                  ///< runs ExperimentOptions::stop kept from starting
  double wall_s = 0.0;
};

/// One run: the loop on a fresh environment of `scene`, its trace and summary written under
/// options.runs_dir when set. \throws what the environment or the loop throws.
ExperimentRow runExperimentScene(const ExperimentScene& scene, Strategy strategy,
                                 const ExperimentOptions& options);

/// Every scene × strategy (those of options' shard) on options.jobs threads. `on_run` (may be
/// empty) is called after each run, from the worker thread that ran it, one call at a time. A run
/// that throws gives a row with stop "error: …" and an entry in `errors`; the others go on.
ExperimentResult runExperiment(const std::vector<ExperimentScene>& scenes,
                               const ExperimentOptions& options,
                               const std::function<void(const RunDone&)>& on_run = {});

}  // namespace tableclear::pipeline
