#include "tableclear/pipeline/experiment.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <locale>
#include <mutex>
#include <set>
#include <sstream>

#include "tableclear/core/error.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/core/parallel.hpp"
#include "tableclear/core/pose.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/pipeline/kinematic_environment.hpp"
#include "tableclear/pipeline/sim_environment.hpp"
#include "tableclear/pipeline/trace.hpp"

namespace tableclear::pipeline {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string safeId(const std::string& name) {
  std::string out;
  for (char c : name)
    out +=
        (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  return out.empty() ? std::string("scene") : out;
}

/// Gives each scene a unique, file-system safe id from its name; refuses empty scenes.
void assignIds(std::vector<ExperimentScene>& scenes) {
  std::set<std::string> used;
  for (auto& s : scenes) {
    if (s.scene.objects.empty())
      throw InputError(ExitCode::kInvalidContent, "scene '" + s.scene.name + "' has no objects");
    std::string id = safeId(s.scene.name);
    for (int k = 2; used.count(id); ++k) id = safeId(s.scene.name) + "_" + std::to_string(k);
    used.insert(id);
    s.id = id;
  }
}

ExperimentRow rowOf(const Scene& scene, Strategy strategy, const RunResult& run) {
  ExperimentRow row;
  row.scene = scene.name;
  row.strategy = strategyName(strategy);
  row.objects = static_cast<int>(scene.objects.size());
  row.cleared = run.cleared;
  row.success = run.success;
  row.actions = run.actions;
  row.pushes = run.pushes;
  row.grasps = run.grasps;
  row.failed_grasps = run.failed_grasps;
  row.backtracks = run.backtracks;
  row.iterations = run.iterations;
  row.fell_off = static_cast<int>(run.on_floor.size());
  row.removed = static_cast<int>(run.removed.size());
  row.perception_s = (run.times.observe_ms + run.times.perception_ms) / 1000.0;
  row.state_s = run.times.state_ms / 1000.0;
  row.planning_s = run.times.planning_ms / 1000.0;
  row.reachability_s = run.times.reachability_ms / 1000.0;
  row.prediction_s = run.times.prediction_ms / 1000.0;
  row.pushes_predicted = run.pushes_predicted;
  row.first_actions_changed = run.first_actions_changed;
  row.execution_sim_s = run.times.execution_sim_s;
  row.stop = stopReasonName(run.stop);
  return row;
}

}  // namespace

const char* physicsName(PhysicsKind kind) {
  return kind == PhysicsKind::kMujoco ? "mujoco" : "kinematic";
}

PhysicsKind physicsFromName(const std::string& name) {
  if (name == "mujoco") return PhysicsKind::kMujoco;
  if (name == "kinematic") return PhysicsKind::kKinematic;
  throw InvalidArgument("unknown physics '" + name + "' (expected mujoco or kinematic)");
}

const char* perceptionSourceName(PerceptionSource source) {
  return source == PerceptionSource::kGroundTruth ? "ground-truth" : "point-cloud";
}

PerceptionSource perceptionSourceFromName(const std::string& name) {
  if (name == "point-cloud") return PerceptionSource::kPointCloud;
  if (name == "ground-truth") return PerceptionSource::kGroundTruth;
  throw InvalidArgument("unknown perception '" + name + "' (expected point-cloud or ground-truth)");
}

const char* armName(ArmKind kind) { return kind == ArmKind::kWam ? "wam" : "floating"; }

ArmKind armFromName(const std::string& name) {
  if (name == "wam") return ArmKind::kWam;
  if (name == "floating") return ArmKind::kFloating;
  throw InvalidArgument("unknown arm '" + name + "' (expected wam or floating)");
}

kinematics::RobotModel sceneRobot(const Scene& scene) {
  return kinematics::RobotModel::barrettWam(
      poseFromXyzRpy(scene.robot.base_xyz, scene.robot.base_rpy));
}

void requireArmReachesTable(const kinematics::RobotModel& robot, const Scene& scene) {
  const Eigen::Vector3d shoulder = robot.shoulder();
  const Eigen::Vector2d half = 0.5 * scene.table.size;
  const Eigen::Vector2d nearest =
      shoulder.head<2>().cwiseMax(scene.table.center - half).cwiseMin(scene.table.center + half);
  const double distance = (Eigen::Vector3d(nearest.x(), nearest.y(), 0.0) - shoulder).norm();
  if (distance > robot.reachRadius()) {
    std::ostringstream s;
    s.imbue(std::locale::classic());
    s.precision(3);
    s << "the arm (" << robot.source() << ", " << robot.baseLink() << " -> " << robot.tipLink()
      << ") cannot reach the table: its tool reaches at most " << robot.reachRadius()
      << " m from its shoulder at (" << shoulder.x() << ", " << shoulder.y() << ", " << shoulder.z()
      << "), the nearest point of the table top is " << distance << " m away";
    throw InputError(ExitCode::kInvalidContent, s.str());
  }
}

std::unique_ptr<Environment> makeEnvironment(PhysicsKind kind, const Scene& scene,
                                             const DepthNoiseOptions& noise,
                                             std::shared_ptr<const kinematics::RobotModel> arm,
                                             const FaultOptions& faults) {
  if (kind == PhysicsKind::kKinematic) {
    return std::make_unique<KinematicEnvironment>(
        scene, noise, geometry::StateOptions{}.pushing_offset_m, faults);
  }
  sim::SimOptions options;
  options.arm.robot = std::move(arm);
  return std::make_unique<SimEnvironment>(scene, options, noise, faults);
}

StandardLoopOptions loopOptionsFor(const RunSettings& settings, const Scene& scene) {
  StandardLoopOptions options;
  options.perception_source = settings.perception;
  options.strategy = settings.strategy;
  options.seed = settings.seed;
  options.max_iterations = settings.max_iterations;
  options.no_progress_limit = settings.no_progress_limit;
  if (settings.grasp_clearance_m > 0.0) {
    // One clearance: the rungs that then differ only in it collapse into one.
    std::vector<LoopOptions::Rung> ladder;
    for (LoopOptions::Rung rung : options.ladder) {
      rung.grasp_clearance_m = settings.grasp_clearance_m;
      if (ladder.empty() || rung.path_blocks_push != ladder.back().path_blocks_push ||
          rung.gripper_path_blocks_push != ladder.back().gripper_path_blocks_push) {
        ladder.push_back(rung);
      }
    }
    options.ladder = std::move(ladder);
  }
  options.reach.ik.seed = settings.seed;
  options.lookahead.enabled = settings.prediction;
  options.grasp_rollouts.enabled = settings.prediction && settings.grasp_rollouts;
  options.prediction.rollouts = settings.rollouts;
  options.prediction.seed = settings.seed;
  // The scene's table top is z = 0 (scene_io.hpp): the plane perception should find.
  if (settings.perception == PerceptionSource::kPointCloud) options.table_height_m = 0.0;
  if (settings.arm == ArmKind::kWam) {
    options.reach.motion = reach::motionOptionsFor(scene, sim::SimOptions{}.bin_wall_m);
    options.reach.motion.path.seed = settings.seed;
  }
  return options;
}

std::vector<ExperimentScene> sceneFolder(const std::string& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw InputError(ExitCode::kFileNotFound, "--scenes: " + folder + " is not a folder");
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".json")
      files.push_back(entry.path());
  }
  if (ec)
    throw InputError(ExitCode::kFileNotFound,
                     "--scenes: cannot list " + folder + ": " + ec.message());
  std::sort(files.begin(), files.end());
  if (files.empty())
    throw InputError(ExitCode::kFileNotFound, "--scenes: no .json scene files in " + folder);
  std::vector<ExperimentScene> scenes;
  for (const auto& f : files) scenes.push_back({readScene(f.string()), "", ""});
  assignIds(scenes);
  return scenes;
}

std::vector<int> parseObjectCounts(const std::string& text) {
  auto bad = [&] {
    return InputError(
        ExitCode::kUsage,
        "--objects: expected A..B, N or a list such as 3..7,10 (1 <= A <= B <= 64), got '" + text +
            "'");
  };
  auto number = [&](const std::string& s) {
    if (s.empty() || s.size() > 3 || s.find_first_not_of("0123456789") != std::string::npos)
      throw bad();
    return std::stoi(s);
  };
  std::set<int> counts;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const std::size_t dots = item.find("..");
    const int a = number(dots == std::string::npos ? item : item.substr(0, dots));
    const int b = dots == std::string::npos ? a : number(item.substr(dots + 2));
    if (a < 1 || b < a || b > 64) throw bad();
    for (int n = a; n <= b; ++n) counts.insert(n);
  }
  if (counts.empty() || text.back() == ',') throw bad();
  return {counts.begin(), counts.end()};
}

std::uint32_t generatedSceneSeed(std::uint32_t seed, int n, int i) {
  return seed * 1000000u + static_cast<std::uint32_t>(n) * 1000u + static_cast<std::uint32_t>(i);
}

std::vector<ExperimentScene> generatedScenes(const std::vector<int>& counts, int per_count,
                                             std::uint32_t seed, ClutterSceneOptions options) {
  std::vector<ExperimentScene> scenes;
  for (int n : counts) {
    for (int i = 0; i < per_count; ++i) {
      options.objects = n;
      try {
        scenes.push_back({generateClutteredScene(generatedSceneSeed(seed, n, i), options), "", ""});
      } catch (const std::exception& e) {
        throw InputError(ExitCode::kUsage, std::string("--random: ") + e.what());
      }
    }
  }
  assignIds(scenes);
  return scenes;
}

std::uint32_t designedSceneSeed(std::uint32_t seed, Arrangement arrangement, int i) {
  return seed * 1000000u + (100u + static_cast<std::uint32_t>(arrangement)) * 1000u +
         static_cast<std::uint32_t>(i);
}

std::vector<ExperimentScene> designedScenes(const std::vector<Arrangement>& arrangements,
                                            int per_arrangement, std::uint32_t seed) {
  std::vector<ExperimentScene> scenes;
  for (Arrangement a : arrangements) {
    for (int i = 0; i < per_arrangement; ++i) {
      try {
        scenes.push_back(
            {generateDesignedScene(a, designedSceneSeed(seed, a, i)), "", arrangementName(a)});
      } catch (const std::exception& e) {
        throw InputError(ExitCode::kUsage, std::string("--designed: ") + e.what());
      }
    }
  }
  assignIds(scenes);
  return scenes;
}

void ExperimentOptions::validate() const {
  faults.validate();
  if (strategies.empty()) throw InvalidArgument("ExperimentOptions::strategies is empty");
  for (std::size_t i = 0; i < strategies.size(); ++i) {
    if (std::find(strategies.begin(), strategies.begin() + static_cast<std::ptrdiff_t>(i),
                  strategies[i]) != strategies.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw InvalidArgument(std::string("ExperimentOptions::strategies: '") +
                            strategyName(strategies[i]) + "' is listed twice");
    }
  }
  if (max_iterations < 1) throw InvalidArgument("ExperimentOptions::max_iterations must be >= 1");
  if (jobs < 1) throw InvalidArgument("ExperimentOptions::jobs must be >= 1");
  if (shard_count < 1 || shard_index < 1 || shard_index > shard_count) {
    throw InvalidArgument("ExperimentOptions: shard " + std::to_string(shard_index) + "/" +
                          std::to_string(shard_count) + " is not 1 <= K <= N");
  }
}

bool inShard(std::size_t cell, int shard_index, int shard_count) {
  return cell % static_cast<std::size_t>(shard_count) == static_cast<std::size_t>(shard_index - 1);
}

std::vector<std::size_t> shardCells(std::size_t cells, int shard_index, int shard_count) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < cells; ++i) {
    if (inShard(i, shard_index, shard_count)) out.push_back(i);
  }
  return out;
}

ExperimentRow runExperimentScene(const ExperimentScene& es, Strategy strategy,
                                 const ExperimentOptions& options) {
  const auto t0 = Clock::now();
  const Scene& scene = es.scene;
  const kinematics::RobotModel robot = sceneRobot(scene);
  requireArmReachesTable(robot, scene);
  DepthNoiseOptions noise;
  noise.enabled = options.noise;
  noise.seed = options.seed;
  FaultOptions faults = options.faults;
  faults.seed = runFaultSeed(options.faults.seed, es.id + "__" + strategyName(strategy));
  std::unique_ptr<Environment> env = makeEnvironment(
      options.physics, scene, noise,
      options.arm == ArmKind::kWam ? std::make_shared<const kinematics::RobotModel>(robot)
                                   : nullptr,
      faults);

  RunSettings settings;
  settings.strategy = strategy;
  settings.perception = options.perception;
  settings.seed = options.seed;
  settings.max_iterations = options.max_iterations;
  settings.arm = options.arm;
  // The kinematic world moves a pushed object alone, by decree: nothing for physics to predict.
  settings.prediction = options.prediction && options.physics == PhysicsKind::kMujoco;
  settings.rollouts = options.rollouts;
  settings.grasp_rollouts = options.grasp_rollouts;
  StandardLoopOptions loop_options = loopOptionsFor(settings, scene);
  applyLoopFaults(loop_options, faults);
  std::string trace;
  loop_options.on_iteration = [&](const IterationRecord& r) { trace += traceLine(r) + "\n"; };
  const Termination& stop = options.stop;
  const RunResult run = runLoop(*env, robot, loop_options, [&stop] { return stop(); });
  ExperimentRow row = rowOf(scene, strategy, run);
  row.group = es.group;
  row.faults = faultSpec(options.faults);
  for (const auto& [name, count] : run.faults)
    row.faults_fired += (row.faults_fired.empty() ? "" : " ") + name + ":" + std::to_string(count);

  if (!options.runs_dir.empty()) {
    RunInfo info;
    info.scene = scene.name;
    info.objects_total = row.objects;
    info.strategy = row.strategy;
    info.perception =
        options.perception == PerceptionSource::kGroundTruth ? "ground_truth" : "point_cloud";
    info.seed = options.seed;
    info.faults = row.faults;
    info.arm = options.physics == PhysicsKind::kMujoco && options.arm == ArmKind::kWam ? "wam7"
                                                                                       : "floating";
    const fs::path dir = fs::path(options.runs_dir) / (es.id + "__" + row.strategy);
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec)
      throw InputError(ExitCode::kOutputError,
                       "cannot create " + dir.string() + ": " + ec.message());
    writeFileAtomically((dir / "trace.jsonl").string(), trace);
    writeFileAtomically((dir / "summary.json").string(), summaryJson(run, info));
  }
  row.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return row;
}

ExperimentResult runExperiment(const std::vector<ExperimentScene>& scenes,
                               const ExperimentOptions& options,
                               const std::function<void(const RunDone&)>& on_run) {
  options.validate();
  struct Job {
    std::size_t scene;
    Strategy strategy;
  };
  std::vector<Job> work;
  ExperimentResult result;
  for (std::size_t s = 0, cell = 0; s < scenes.size(); ++s) {
    for (Strategy st : options.strategies) {
      if (inShard(cell, options.shard_index, options.shard_count)) {
        work.push_back({s, st});
        result.cells.push_back(cell);
      }
      ++cell;
    }
  }
  result.rows.resize(work.size());
  std::vector<std::string> errors(work.size());
  std::mutex report_mutex;
  const auto t0 = Clock::now();
  parallelFor(work.size(), options.jobs, [&](std::size_t i) {
    const ExperimentScene& es = scenes[work[i].scene];
    ExperimentRow& row = result.rows[i];
    if (options.stop()) {  // stopped: the runs not begun are left out, not run short
      row.scene = es.scene.name;
      row.strategy = strategyName(work[i].strategy);
      row.objects = static_cast<int>(es.scene.objects.size());
      row.stop = "not_run";
      row.group = es.group;
      return;
    }
    try {
      row = runExperimentScene(es, work[i].strategy, options);
    } catch (const std::exception& e) {
      row.scene = es.scene.name;
      row.strategy = strategyName(work[i].strategy);
      row.objects = static_cast<int>(es.scene.objects.size());
      row.stop = std::string("error: ") + e.what();
      row.group = es.group;
      errors[i] = es.id + " " + row.strategy + ": " + e.what();
    }
    if (on_run) {
      const std::lock_guard<std::mutex> lock(report_mutex);
      on_run(RunDone{&es, work[i].strategy, &row, errors[i]});
    }
  });
  result.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  for (const ExperimentRow& row : result.rows) result.not_run += row.stop == "not_run" ? 1 : 0;
  for (auto& e : errors) {
    if (!e.empty()) result.errors.push_back(std::move(e));
  }
  return result;
}

}  // namespace tableclear::pipeline
