// `tableclear bench`: every scene × strategy through the closed loop, in parallel, and the
// thesis's Table 7.1 with the baselines beside it (results.csv, results.md, two SVG plots).
// The harness is pipeline/experiment.hpp, the tables and plots report/experiment_report.hpp:
// this file parses the arguments, draws the progress bar and prints the summary. `--shard K/N`
// runs one shard of the grid for a cluster; bench_merge.cpp joins the shards.

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include <fmt/core.h>

#include "bench.hpp"
#include "commands.hpp"
#include "interrupt.hpp"
#include "progress.hpp"
#include "run_environment.hpp"
#include "tableclear/core/designed_scenes.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/core/random_scene.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/pipeline/experiment.hpp"
#include "tableclear/report/experiment_report.hpp"

namespace tableclear::cli {
namespace {

namespace fs = std::filesystem;

struct BenchArgs {
  std::string scenes_dir;
  int random = 0;
  int designed = 0;  ///< designed scenes per arrangement of `arrangements`
  std::string arrangements = "packed-block,long-across,near-edge,colliding-pair";
  std::string objects = "3..10";
  std::string strategies = "planner,grasp-only,reactive";
  int jobs = 0;  // 0 = one per hardware thread
  std::string out_dir = "out/bench";
  std::string physics = "mujoco";
  std::string arm = "wam";
  std::string perception = "point-cloud";
  std::uint32_t seed = 1;
  double stack_fraction = 0.1;
  double min_across_m = ClutterSceneOptions{}.across_min_m;
  int max_iterations = pipeline::kDefaultMaxIterations;
  std::string prediction = "on";
  std::string grasp_rollouts = "on";
  int rollouts = pipeline::PredictionOptions{}.rollouts;
  bool no_noise = false;
  bool quiet = false;
  std::string faults = "none";  ///< injected faults (pipeline/faults.hpp)
  std::uint32_t fault_seed = 1;
  std::string shard;         ///< "K/N"
  bool shard_given = false;  ///< false: the whole grid
};

/// `--shard K/N` → {K, N}. \throws InputError (kUsage) naming the text unless 1 ≤ K ≤ N.
std::pair<int, int> parseShard(const std::string& text) {
  const auto bad = [&text](const std::string& why) {
    return InputError(ExitCode::kUsage,
                      "--shard: expected K/N with 1 <= K <= N (shard K of N), "
                      "got '" +
                          text + "'" + why);
  };
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) throw bad("");
  int k = 0, n = 0;
  const auto number = [](const std::string& part, int& value) {
    const char* end = part.data() + part.size();
    const auto [ptr, ec] = std::from_chars(part.data(), end, value);
    return !part.empty() && ec == std::errc() && ptr == end;
  };
  if (!number(text.substr(0, slash), k) || !number(text.substr(slash + 1), n)) throw bad("");
  if (n < 1) throw bad(": N must be at least 1");
  if (k < 1 || k > n) throw bad(fmt::format(": K must be 1 to {}", n));
  return {k, n};
}

std::vector<pipeline::Strategy> parseStrategies(const std::string& text) {
  std::vector<pipeline::Strategy> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    pipeline::Strategy st;
    try {
      st = pipeline::strategyFromName(item);
    } catch (const InvalidArgument& e) {
      throw InputError(ExitCode::kUsage, std::string("--strategies: ") + e.what());
    }
    if (std::find(out.begin(), out.end(), st) != out.end()) {
      throw InputError(ExitCode::kUsage, "--strategies: '" + item + "' is listed twice");
    }
    out.push_back(st);
  }
  if (out.empty() || text.back() == ',') {
    throw InputError(
        ExitCode::kUsage,
        "--strategies: expected a comma-separated list of planner, grasp-only, reactive");
  }
  return out;
}

std::vector<Arrangement> parseArrangements(const std::string& text) {
  std::vector<Arrangement> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    Arrangement a;
    try {
      a = arrangementFromName(item);
    } catch (const InvalidArgument& e) {
      throw InputError(ExitCode::kUsage, std::string("--arrangements: ") + e.what());
    }
    if (std::find(out.begin(), out.end(), a) != out.end())
      throw InputError(ExitCode::kUsage, "--arrangements: '" + item + "' is listed twice");
    out.push_back(a);
  }
  if (out.empty() || text.back() == ',')
    throw InputError(ExitCode::kUsage, "--arrangements: expected a comma-separated list of " +
                                           BenchArgs{}.arrangements);
  return out;
}

/// Every scene, read or generated before any run starts, so that bad input leaves nothing behind:
/// the folder's, or the random ones and then the designed ones.
std::vector<pipeline::ExperimentScene> loadScenes(const BenchArgs& args) {
  if (!args.scenes_dir.empty()) return pipeline::sceneFolder(args.scenes_dir);
  std::vector<pipeline::ExperimentScene> scenes;
  if (args.random > 0) {
    ClutterSceneOptions options;
    options.stack_fraction = args.stack_fraction;
    options.across_min_m = args.min_across_m;
    scenes = pipeline::generatedScenes(pipeline::parseObjectCounts(args.objects), args.random,
                                       args.seed, options);
  }
  if (args.designed > 0) {
    for (auto& s :
         pipeline::designedScenes(parseArrangements(args.arrangements), args.designed, args.seed))
      scenes.push_back(std::move(s));
  }
  return scenes;
}

/// What results.md says of where the scenes came from.
std::string scenesText(const BenchArgs& args, std::size_t scene_count) {
  if (!args.scenes_dir.empty())
    return fmt::format("{} files from {}", scene_count, args.scenes_dir);
  std::string text;
  if (args.random > 0) {
    text = fmt::format(
        "{} generated per object count {} (seed of scene i with n objects = {}·10⁶ + n·10³ + i, "
        "stack fraction {:g}, objects {:g}-7 cm across)",
        args.random, args.objects, args.seed, args.stack_fraction, 100 * args.min_across_m);
  }
  if (args.designed > 0) {
    text += fmt::format(
        "{}{} designed per arrangement of {} (seed of scene i of the arrangement with place k in "
        "packed-block, long-across, near-edge, colliding-pair = {}·10⁶ + (100 + k)·10³ + i)",
        text.empty() ? "" : "; ", args.designed, args.arrangements, args.seed);
  }
  return text;
}

/// The command that gives these rows, without `--out` (appended by the caller) and `--shard`: the
/// shards' common command, which `bench merge` completes with its own `--out`.
std::string commandLine(const BenchArgs& a, int jobs) {
  std::string c = "tableclear bench";
  if (!a.scenes_dir.empty()) {
    c += " --scenes " + a.scenes_dir;
  } else if (a.random > 0) {
    c += fmt::format(" --random {} --objects {} --stack-fraction {:g}", a.random, a.objects,
                     a.stack_fraction);
    if (a.min_across_m != ClutterSceneOptions{}.across_min_m)
      c += fmt::format(" --min-across {:g}", a.min_across_m);
  }
  if (a.designed > 0)
    c += fmt::format(" --designed {} --arrangements {}", a.designed, a.arrangements);
  c += fmt::format(
      " --strategies {} --jobs {} --physics {} --arm {} --perception {} --seed {} "
      "--max-iterations {}",
      a.strategies, jobs, a.physics, a.arm, a.perception, a.seed, a.max_iterations);
  if (a.no_noise) c += " --no-noise";
  if (a.prediction != "on") c += " --prediction " + a.prediction;
  if (a.grasp_rollouts != "on") c += " --grasp-rollouts " + a.grasp_rollouts;
  if (a.rollouts != pipeline::PredictionOptions{}.rollouts)
    c += fmt::format(" --rollouts {}", a.rollouts);
  if (a.faults != "none")
    c += fmt::format(" --faults '{}' --fault-seed {}", a.faults, a.fault_seed);
  return c;
}

/// What decides the rows, for the shards' manifests: every option but --jobs, --out, -q and
/// --shard, the scene ids and a digest of the scenes themselves (a folder edited between shards
/// gives a different digest). The digest is std::hash: the same for the same build, which is
/// what shards of one bench run; a different build may give a different digest, and a refusal.
std::map<std::string, std::string> benchFingerprint(
    const BenchArgs& a, const std::vector<pipeline::ExperimentScene>& scenes) {
  std::string ids, all;
  for (const auto& s : scenes) {
    ids += (ids.empty() ? "" : ",") + s.id;
    all += sceneToJson(s.scene);
  }
  std::map<std::string, std::string> fingerprint{
      {"scenes", a.scenes_dir},
      {"random", std::to_string(a.random)},
      {"objects", a.random > 0 ? a.objects : ""},
      {"stack_fraction", fmt::format("{}", a.stack_fraction)},
      {"min_across_m", fmt::format("{}", a.min_across_m)},
      {"designed", std::to_string(a.designed)},
      {"arrangements", a.designed > 0 ? a.arrangements : ""},
      {"strategies", a.strategies},
      {"physics", a.physics},
      {"arm", a.arm},
      {"perception", a.perception},
      {"seed", std::to_string(a.seed)},
      {"max_iterations", std::to_string(a.max_iterations)},
      {"prediction", a.prediction},
      {"grasp_rollouts", a.grasp_rollouts},
      {"rollouts", std::to_string(a.rollouts)},
      {"noise", a.no_noise ? "off" : "on"},
      {"scene_ids", ids},
      {"scene_digest", fmt::format("{:016x}", std::hash<std::string>{}(all))}};
  if (a.faults != "none") {  // absent without faults: older manifests still match
    fingerprint["faults"] = a.faults;
    fingerprint["fault_seed"] = std::to_string(a.fault_seed);
  }
  return fingerprint;
}

/// The progress line of one finished run: how it ended.
std::string progressLine(const pipeline::RunDone& done) {
  const pipeline::ExperimentRow& row = *done.row;
  if (!done.error.empty())
    return fmt::format("{} {}: {}", done.scene->id, row.strategy, done.error);
  return fmt::format("{} {}: {}", done.scene->id, row.strategy,
                     !row.cleared ? row.stop
                     : row.success
                         ? "cleared, all in the bin"
                         : fmt::format("cleared, but {} on the floor: failed", row.fell_off));
}

int runBench(const BenchArgs& args) {
  if (args.scenes_dir.empty() == (args.random == 0 && args.designed == 0)) {
    throw InputError(ExitCode::kUsage,
                     "give either --scenes DIR or --random N (with --objects A..B) and/or "
                     "--designed N, not both");
  }
  pipeline::ExperimentOptions options;
  options.strategies = parseStrategies(args.strategies);
  options.physics = pipeline::physicsFromName(args.physics);
  options.arm = pipeline::armFromName(args.arm);
  options.perception = pipeline::perceptionSourceFromName(args.perception);
  options.seed = args.seed;
  options.max_iterations = args.max_iterations;
  options.prediction = args.prediction == "on";
  options.grasp_rollouts = args.grasp_rollouts == "on";
  options.rollouts = args.rollouts;
  options.noise = !args.no_noise;
  options.faults = faultsFromArgs(args.faults, args.fault_seed);
  options.jobs = args.jobs > 0 ? args.jobs
                               : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  if (args.shard_given) std::tie(options.shard_index, options.shard_count) = parseShard(args.shard);
  const std::vector<pipeline::ExperimentScene> scenes = loadScenes(args);

  const fs::path out(args.out_dir);
  // Removed again, with its parents this command made, if the bench fails before writing.
  const OutputFolder out_folder((out / "runs").string());
  options.runs_dir = (out / "runs").string();

  const std::size_t cells = scenes.size() * options.strategies.size();
  const std::size_t runs =
      pipeline::shardCells(cells, options.shard_index, options.shard_count).size();
  if (!args.quiet) {
    fmt::print(stderr,
               "bench: {} scenes x {} strategies = {} runs{}, physics {}, {} worker threads\n",
               scenes.size(), options.strategies.size(), cells,
               !args.shard_given ? std::string()
                                 : fmt::format(", {} of them in shard {}", runs, args.shard),
               args.physics, options.jobs);
  }
  Progress progress(runs, "runs", args.quiet);
  // Ctrl-C (or SIGTERM): the runs in progress stop, the others do not start; what ran is
  // written, marked interrupted (exit 21). No shard.json: a partial shard must not be merged.
  const InterruptGuard interrupt_guard;
  options.stop = InterruptGuard::termination();
  const pipeline::ExperimentResult result = pipeline::runExperiment(
      scenes, options,
      [&progress](const pipeline::RunDone& done) { progress.done(progressLine(done)); });
  const std::vector<pipeline::ExperimentRow>& rows = result.rows;
  std::vector<std::string> strategies;
  for (pipeline::Strategy st : options.strategies) strategies.push_back(pipeline::strategyName(st));

  report::ExperimentInfo info;
  info.command = commandLine(args, options.jobs);
  info.physics = args.physics + (args.physics == "mujoco" ? ", arm " + args.arm : "");
  info.perception = args.perception;
  info.scenes = scenesText(args, scenes.size());
  info.jobs = options.jobs;
  info.wall_s = result.wall_s;
  const bool interrupted = InterruptGuard::interrupted();
  info.interrupted = interrupted;
  info.not_run = result.not_run;
  report::ExperimentInfo shown = info;
  shown.command += " --out " + args.out_dir + (args.shard_given ? " --shard " + args.shard : "");
  writeBenchResults(out.string(), rows, strategies, shown);
  if (args.shard_given && !interrupted) {
    report::ShardManifest shard;
    shard.index = options.shard_index;
    shard.count = options.shard_count;
    shard.bench = benchFingerprint(args, scenes);
    shard.cells = cells;
    shard.strategies = strategies;
    shard.info = info;
    shard.rows = rows;
    shard.row_cells = result.cells;
    shard.errors = result.errors;
    writeFileAtomically((out / "shard.json").string(), report::shardJson(shard));
  }

  for (const auto& e : result.errors)
    fmt::print(stderr, "tableclear: internal error in run {}\n", e);
  if (!args.quiet) {
    printBenchTally(rows, strategies);
    fmt::print("{} runs in {}; wrote {}, results.md, completion.svg, actions.svg{} and runs/\n",
               rows.size(), duration(result.wall_s), (out / "results.csv").string(),
               args.shard_given ? ", shard.json" : "");
  }
  if (interrupted) {
    std::fflush(stdout);
    fmt::print(stderr, "tableclear bench: interrupted: {} of {} runs did not run; wrote {}{}\n",
               result.not_run, rows.size(), out.string(),
               args.shard_given ? " (no shard.json: a partial shard is not merged)" : "");
    return static_cast<int>(ExitCode::kInterrupted);
  }
  return result.errors.empty() ? static_cast<int>(ExitCode::kOk)
                               : static_cast<int>(ExitCode::kInternal);
}

}  // namespace

void writeBenchResults(const std::string& out_dir, const std::vector<pipeline::ExperimentRow>& rows,
                       const std::vector<std::string>& strategies,
                       const report::ExperimentInfo& info) {
  const fs::path out(out_dir);
  writeFileAtomically((out / "results.csv").string(), report::resultsCsv(rows));
  writeFileAtomically((out / "results.md").string(),
                      report::resultsMarkdown(rows, strategies, info));
  writeFileAtomically((out / "completion.svg").string(), report::completionSvg(rows, strategies));
  writeFileAtomically((out / "actions.svg").string(), report::actionsSvg(rows, strategies));
}

void printBenchTally(const std::vector<pipeline::ExperimentRow>& rows,
                     const std::vector<std::string>& strategies) {
  struct Tally {
    int success = 0, runs = 0, fell_off = 0, objects = 0;
  };
  std::map<std::string, Tally> tally;
  for (const auto& r : rows) {
    Tally& t = tally[r.strategy];
    t.success += r.success ? 1 : 0;
    t.runs += 1;
    t.fell_off += r.fell_off;
    t.objects += r.objects;
  }
  for (const auto& s : strategies) {
    const Tally& t = tally[s];
    fmt::print(
        "{:<11} cleared {:>4} of {:>4} scenes with every object in the bin; {} of {} "
        "objects on the floor\n",
        s, t.success, t.runs, t.fell_off, t.objects);
  }
}

Command addBenchCommand(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand("bench", describe("bench"));
  cmd->add_option("--scenes", args->scenes_dir, "folder of tableclear-scene/1 files (*.json)");
  cmd->add_option("--random", args->random,
                  "instead: N generated scenes per object count of --objects")
      ->check(CLI::Range(1, 999));
  cmd->add_option("--designed", args->designed,
                  "N designed scenes per arrangement of --arrangements (with or without "
                  "--random); reported in columns of their own")
      ->check(CLI::Range(1, 999));
  cmd->add_option("--arrangements", args->arrangements,
                  "comma-separated designed arrangements: packed-block, long-across, near-edge, "
                  "colliding-pair")
      ->capture_default_str();
  cmd->add_option("--objects", args->objects,
                  "object counts of the generated scenes: A..B, N, or a list such as 3..7,10")
      ->capture_default_str();
  cmd->add_option("--stack-fraction", args->stack_fraction,
                  "share of generated objects stacked on another (0 to 0.5)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.5));
  cmd->add_option("--min-across", args->min_across_m,
                  "smallest width (box) / diameter (cylinder) of generated objects, m (up to 0.07)")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 0.07));
  cmd->add_option("--strategies", args->strategies,
                  "comma-separated: planner, grasp-only, reactive")
      ->capture_default_str();
  cmd->add_option("--jobs", args->jobs, "worker threads (default: one per hardware thread)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--out", args->out_dir, "output folder")->capture_default_str();
  cmd->add_option("--physics", args->physics, "mujoco or kinematic (objects moved by decree, fast)")
      ->capture_default_str()
      ->check(CLI::IsMember(environmentKinds()));
  cmd->add_option("--arm", args->arm,
                  "wam (motion planned and simulated joint by joint) or floating (a gripper "
                  "without an arm; faster)")
      ->capture_default_str()
      ->check(CLI::IsMember({"wam", "floating"}));
  cmd->add_option("--perception", args->perception, "point-cloud or ground-truth")
      ->capture_default_str()
      ->check(CLI::IsMember({"point-cloud", "ground-truth"}));
  cmd->add_option("--seed", args->seed,
                  "seeds the generated scenes, the camera noise, IK and reactive tie-breaking")
      ->capture_default_str();
  cmd->add_option("--max-iterations", args->max_iterations, "per run")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  cmd->add_option("--prediction", args->prediction,
                  "the planner's lookahead on predicted push outcomes: on or off")
      ->capture_default_str()
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option(
         "--grasp-rollouts", args->grasp_rollouts,
         "the planner's tight grasps checked by rollouts (with --prediction on): on or off")
      ->capture_default_str()
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--rollouts", args->rollouts, "rollouts per predicted push")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  cmd->add_flag("--no-noise", args->no_noise, "exact depth (no Kinect-like noise)");
  cmd->add_option("--faults", args->faults, kFaultsHelp)->capture_default_str();
  cmd->add_option("--fault-seed", args->fault_seed,
                  "seeds the injected faults (each run's from it and the run's name)")
      ->capture_default_str();
  CLI::Option* shard = cmd->add_option(
      "--shard", args->shard,
      "K/N: run only shard K of N of the scene x strategy grid (cells i with i mod N "
      "= K-1), and write shard.json for `bench merge`");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress bar, no summary");
  const Command merge = addBenchMergeCommand(*cmd);
  CLI::App* merge_cmd = cmd->get_subcommand("merge");
  return [args, shard, merge, merge_cmd] {
    if (merge_cmd->parsed()) return merge();
    args->shard_given = shard->count() > 0;
    return runBench(*args);
  };
}

}  // namespace tableclear::cli
