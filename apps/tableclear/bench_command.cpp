// `tableclear bench`: every scene × strategy through the closed loop, in parallel, and the
// thesis's Table 7.1 with the baselines beside it (results.csv, results.md, two SVG plots).
//
// Threads: each run builds its own environment (and so its own MuJoCo World and OSMesa context)
// and its own arm model inside the worker thread that runs it; nothing is shared between runs
// but the read-only scenes. OSMesa contexts are made current per render call on the calling
// thread, and MuJoCo's model loading and error handlers are already thread-safe
// (src/sim/mujoco_errors.cpp), so runs render concurrently; the CLI tests check that --jobs 2
// gives the same rows (timings aside) as --jobs 1 in MuJoCo.

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/core.h>

#include "bench_report.hpp"
#include "commands.hpp"
#include "run_environment.hpp"
#include "scene_state.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/core/random_scene.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/pipeline/loop.hpp"
#include "tableclear/pipeline/trace.hpp"

namespace tableclear::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct BenchArgs {
  std::string scenes_dir;
  int random = 0;
  std::string objects = "3..10";
  std::string strategies = "planner,grasp-only,reactive";
  int jobs = 0;  // 0 = one per hardware thread
  std::string out_dir = "out/bench";
  std::string physics = "mujoco";
  std::string perception = "point-cloud";
  std::uint32_t seed = 1;
  double stack_fraction = 0.1;
  double min_across_m = ClutterSceneOptions{}.across_min_m;
  int max_iterations = 40;
  bool no_noise = false;
  bool quiet = false;
};

struct BenchScene {
  Scene scene;
  std::string id;  ///< unique, file-system safe: names runs/<id>__<strategy>/
};

/// "A..B", "N", or a comma-separated list of those ("3..7,10"), each 1 ≤ A ≤ B ≤ 64: the object
/// counts, ascending, each once.
std::vector<int> parseCounts(const std::string& text) {
  auto bad = [&] {
    return InputError(ExitCode::kUsage,
                      "--objects: expected A..B, N or a list such as 3..7,10 (1 <= A <= B <= 64), got '" + text + "'");
  };
  auto number = [&](const std::string& s) {
    if (s.empty() || s.size() > 3 || s.find_first_not_of("0123456789") != std::string::npos) throw bad();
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

std::vector<std::string> parseStrategies(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      pipeline::strategyFromName(item);
    } catch (const std::invalid_argument& e) {
      throw InputError(ExitCode::kUsage, std::string("--strategies: ") + e.what());
    }
    if (std::find(out.begin(), out.end(), item) != out.end()) {
      throw InputError(ExitCode::kUsage, "--strategies: '" + item + "' is listed twice");
    }
    out.push_back(item);
  }
  if (out.empty() || text.back() == ',') {
    throw InputError(ExitCode::kUsage, "--strategies: expected a comma-separated list of planner, grasp-only, reactive");
  }
  return out;
}

std::string safeId(const std::string& name) {
  std::string out;
  for (char c : name) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  return out.empty() ? std::string("scene") : out;
}

/// The seed of the i-th generated scene with n objects: S·10⁶ + n·10³ + i, readable in its name.
std::uint32_t sceneSeed(std::uint32_t seed, int n, int i) {
  return seed * 1000000u + static_cast<std::uint32_t>(n) * 1000u + static_cast<std::uint32_t>(i);
}

/// Every scene, read or generated before any run starts, so that bad input leaves nothing behind.
std::vector<BenchScene> loadScenes(const BenchArgs& args) {
  std::vector<BenchScene> scenes;
  if (!args.scenes_dir.empty()) {
    std::error_code ec;
    if (!fs::is_directory(args.scenes_dir, ec)) {
      throw InputError(ExitCode::kFileNotFound, "--scenes: " + args.scenes_dir + " is not a folder");
    }
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(args.scenes_dir, ec)) {
      if (entry.is_regular_file() && entry.path().extension() == ".json") files.push_back(entry.path());
    }
    if (ec) throw InputError(ExitCode::kFileNotFound, "--scenes: cannot list " + args.scenes_dir + ": " + ec.message());
    std::sort(files.begin(), files.end());
    if (files.empty()) throw InputError(ExitCode::kFileNotFound, "--scenes: no .json scene files in " + args.scenes_dir);
    for (const auto& f : files) scenes.push_back({readScene(f.string()), ""});
  } else {
    for (int n : parseCounts(args.objects)) {
      for (int i = 0; i < args.random; ++i) {
        ClutterSceneOptions options;
        options.objects = n;
        options.stack_fraction = args.stack_fraction;
        options.across_min_m = args.min_across_m;
        try {
          scenes.push_back({generateClutteredScene(sceneSeed(args.seed, n, i), options), ""});
        } catch (const std::exception& e) {
          throw InputError(ExitCode::kUsage, std::string("--random: ") + e.what());
        }
      }
    }
  }
  std::set<std::string> used;
  for (auto& s : scenes) {
    if (s.scene.objects.empty()) throw InputError(ExitCode::kInvalidContent, "scene '" + s.scene.name + "' has no objects");
    std::string id = safeId(s.scene.name);
    for (int k = 2; used.count(id); ++k) id = safeId(s.scene.name) + "_" + std::to_string(k);
    used.insert(id);
    s.id = id;
  }
  return scenes;
}

std::string duration(double s) {
  const long t = std::lround(std::max(0.0, s));
  return t >= 3600 ? fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60)
                   : fmt::format("{}:{:02}", t / 60, t % 60);
}

/// The progress bar on stderr: redrawn in place on a terminal, one line per run otherwise.
class Progress {
 public:
  Progress(std::size_t total, bool quiet) : total_(total), quiet_(quiet), tty_(::isatty(2) != 0), start_(Clock::now()) {
    draw("");
  }
  void done(const std::string& what) {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    draw(what);
    if (done_ == total_ && tty_ && !quiet_) std::fputc('\n', stderr);
  }

 private:
  void draw(const std::string& what) {
    if (quiet_) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const int width = 30;
    const int filled = total_ ? static_cast<int>(width * done_ / total_) : width;
    const std::string eta = done_ ? duration(elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_)) : "?";
    const std::string bar = std::string(static_cast<std::size_t>(filled), '#') + std::string(static_cast<std::size_t>(width - filled), '.');
    if (tty_) {
      fmt::print(stderr, "\r[{}] {}/{} runs  elapsed {}  ETA {}  {:<40.40}", bar, done_, total_, duration(elapsed), eta, what);
    } else if (done_ > 0) {
      fmt::print(stderr, "[{}] {}/{} runs  elapsed {}  ETA {}  {}\n", bar, done_, total_, duration(elapsed), eta, what);
    }
    std::fflush(stderr);
  }

  std::mutex mutex_;
  std::size_t total_;
  std::size_t done_ = 0;
  bool quiet_;
  bool tty_;
  Clock::time_point start_;
};

BenchRow runOne(const BenchScene& bs, const std::string& strategy, const BenchArgs& args, const fs::path& runs_dir) {
  const auto t0 = Clock::now();
  const Scene& scene = bs.scene;
  BenchRow row;
  row.scene = scene.name;
  row.strategy = strategy;
  row.objects = static_cast<int>(scene.objects.size());

  const kinematics::RobotModel robot = sceneRobot(scene);
  DepthNoiseOptions noise;
  noise.enabled = !args.no_noise;
  noise.seed = args.seed;
  std::unique_ptr<pipeline::Environment> env = makeEnvironment(args.physics, scene, noise, /*quiet=*/true);

  pipeline::LoopOptions options;
  options.perception_source = args.perception == "ground-truth" ? pipeline::PerceptionSource::kGroundTruth
                                                                : pipeline::PerceptionSource::kPointCloud;
  options.strategy = pipeline::strategyFromName(strategy);
  options.seed = args.seed;
  options.max_iterations = args.max_iterations;
  options.reach.ik.seed = args.seed;
  std::string trace;
  options.on_iteration = [&](const pipeline::IterationRecord& r) { trace += pipeline::traceLine(r) + "\n"; };
  const pipeline::RunResult run = pipeline::runLoop(*env, robot, options);

  row.cleared = run.cleared;
  row.actions = run.actions;
  row.pushes = run.pushes;
  row.grasps = run.grasps;
  row.failed_grasps = run.failed_grasps;
  row.backtracks = run.backtracks;
  row.iterations = run.iterations;
  row.fell_off = static_cast<int>(run.fell_off_table.size());
  row.removed = static_cast<int>(run.removed.size());
  row.perception_s = (run.times.observe_ms + run.times.perception_ms) / 1000.0;
  row.state_s = run.times.state_ms / 1000.0;
  row.planning_s = run.times.planning_ms / 1000.0;
  row.reachability_s = run.times.reachability_ms / 1000.0;
  row.execution_sim_s = run.times.execution_sim_s;
  row.stop = pipeline::stopReasonName(run.stop);

  pipeline::RunInfo info;
  info.scene = scene.name;
  info.objects_total = row.objects;
  info.strategy = strategy;
  info.perception = args.perception == "ground-truth" ? "ground_truth" : "point_cloud";
  info.seed = args.seed;
  const fs::path dir = runs_dir / (bs.id + "__" + strategy);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(ExitCode::kOutputError, "cannot create " + dir.string() + ": " + ec.message());
  writeFileAtomically((dir / "trace.jsonl").string(), trace);
  writeFileAtomically((dir / "summary.json").string(), pipeline::summaryJson(run, info));
  row.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return row;
}

std::string commandLine(const BenchArgs& a, int jobs) {
  std::string c = "tableclear bench";
  if (!a.scenes_dir.empty()) {
    c += " --scenes " + a.scenes_dir;
  } else {
    c += fmt::format(" --random {} --objects {} --stack-fraction {:g}", a.random, a.objects, a.stack_fraction);
    if (a.min_across_m != ClutterSceneOptions{}.across_min_m) c += fmt::format(" --min-across {:g}", a.min_across_m);
  }
  c += fmt::format(" --strategies {} --jobs {} --out {} --physics {} --perception {} --seed {} --max-iterations {}",
                   a.strategies, jobs, a.out_dir, a.physics, a.perception, a.seed, a.max_iterations);
  if (a.no_noise) c += " --no-noise";
  return c;
}

int runBench(const BenchArgs& args) {
  if (args.scenes_dir.empty() == (args.random == 0)) {
    throw InputError(ExitCode::kUsage, "give either --scenes DIR or --random N (with --objects A..B), not both");
  }
  const std::vector<std::string> strategies = parseStrategies(args.strategies);
  const std::vector<BenchScene> scenes = loadScenes(args);
  const int jobs = args.jobs > 0 ? args.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

  const fs::path out(args.out_dir);
  std::error_code ec;
  fs::create_directories(out / "runs", ec);
  if (ec || !fs::is_directory(out / "runs")) {
    throw InputError(ExitCode::kOutputError, "cannot create the output folder " + args.out_dir);
  }

  struct Job {
    std::size_t scene;
    std::string strategy;
  };
  std::vector<Job> work;
  for (std::size_t s = 0; s < scenes.size(); ++s) {
    for (const auto& st : strategies) work.push_back({s, st});
  }
  if (!args.quiet) {
    fmt::print(stderr, "bench: {} scenes x {} strategies = {} runs, physics {}, {} worker threads\n", scenes.size(),
               strategies.size(), work.size(), args.physics, jobs);
  }
  std::vector<BenchRow> rows(work.size());
  std::vector<std::string> errors(work.size());
  std::atomic<std::size_t> next{0};
  Progress progress(work.size(), args.quiet);
  const auto t0 = Clock::now();
  auto worker = [&] {
    for (std::size_t i = next++; i < work.size(); i = next++) {
      const BenchScene& bs = scenes[work[i].scene];
      std::string what;
      try {
        rows[i] = runOne(bs, work[i].strategy, args, out / "runs");
        what = fmt::format("{} {}: {}", bs.id, work[i].strategy, rows[i].cleared ? "cleared" : rows[i].stop);
      } catch (const std::exception& e) {
        rows[i].scene = bs.scene.name;
        rows[i].strategy = work[i].strategy;
        rows[i].objects = static_cast<int>(bs.scene.objects.size());
        rows[i].stop = std::string("error: ") + e.what();
        errors[i] = fmt::format("{} {}: {}", bs.id, work[i].strategy, e.what());
        what = errors[i];
      }
      progress.done(what);
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < std::min<int>(jobs, static_cast<int>(work.size())); ++t) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  const double wall_s = std::chrono::duration<double>(Clock::now() - t0).count();

  BenchInfo info;
  info.command = commandLine(args, jobs);
  info.physics = args.physics;
  info.perception = args.perception;
  info.scenes = args.scenes_dir.empty()
                    ? fmt::format("{} generated per object count {} (seed of scene i with n objects = {}·10⁶ + n·10³ + i, "
                                  "stack fraction {:g}, objects {:g}-7 cm across)",
                                  args.random, args.objects, args.seed, args.stack_fraction, 100 * args.min_across_m)
                    : fmt::format("{} files from {}", scenes.size(), args.scenes_dir);
  info.jobs = jobs;
  info.wall_s = wall_s;
  writeFileAtomically((out / "results.csv").string(), resultsCsv(rows));
  writeFileAtomically((out / "results.md").string(), resultsMarkdown(rows, strategies, info));
  writeFileAtomically((out / "completion.svg").string(), completionSvg(rows, strategies));
  writeFileAtomically((out / "actions.svg").string(), actionsSvg(rows, strategies));

  int failed = 0;
  for (const auto& e : errors) {
    if (e.empty()) continue;
    ++failed;
    fmt::print(stderr, "tableclear: internal error in run {}\n", e);
  }
  if (!args.quiet) {
    std::map<std::string, std::pair<int, int>> cleared;  // strategy → (cleared, runs)
    for (const auto& r : rows) {
      cleared[r.strategy].first += r.cleared ? 1 : 0;
      cleared[r.strategy].second += 1;
    }
    for (const auto& s : strategies) {
      fmt::print("{:<11} cleared {:>4} of {:>4} scenes\n", s, cleared[s].first, cleared[s].second);
    }
    fmt::print("{} runs in {}; wrote {}, results.md, completion.svg, actions.svg and runs/\n", rows.size(),
               duration(wall_s), (out / "results.csv").string());
  }
  return failed ? static_cast<int>(ExitCode::kInternal) : static_cast<int>(ExitCode::kOk);
}

}  // namespace

Command addBenchCommand(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Run every scene x strategy through the closed loop in parallel; write results.csv, results.md "
               "(Table 7.1 with the baselines), completion.svg, actions.svg and per-run traces under runs/");
  cmd->add_option("--scenes", args->scenes_dir, "folder of tableclear-scene/1 files (*.json)");
  cmd->add_option("--random", args->random, "instead: N generated scenes per object count of --objects")
      ->check(CLI::Range(1, 999));
  cmd->add_option("--objects", args->objects, "object counts of the generated scenes: A..B, N, or a list such as 3..7,10")->capture_default_str();
  cmd->add_option("--stack-fraction", args->stack_fraction, "share of generated objects stacked on another (0 to 0.5)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.5));
  cmd->add_option("--min-across", args->min_across_m,
                  "smallest width (box) / diameter (cylinder) of generated objects, m (up to 0.07)")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 0.07));
  cmd->add_option("--strategies", args->strategies, "comma-separated: planner, grasp-only, reactive")
      ->capture_default_str();
  cmd->add_option("--jobs", args->jobs, "worker threads (default: one per hardware thread)")->check(CLI::Range(1, 256));
  cmd->add_option("--out", args->out_dir, "output folder")->capture_default_str();
  cmd->add_option("--physics", args->physics, "mujoco or kinematic (objects moved by decree, fast)")
      ->capture_default_str()
      ->check(CLI::IsMember(environmentKinds()));
  cmd->add_option("--perception", args->perception, "point-cloud or ground-truth")
      ->capture_default_str()
      ->check(CLI::IsMember({"point-cloud", "ground-truth"}));
  cmd->add_option("--seed", args->seed, "seeds the generated scenes, the camera noise, IK and reactive tie-breaking")
      ->capture_default_str();
  cmd->add_option("--max-iterations", args->max_iterations, "per run")->capture_default_str()->check(CLI::Range(1, 10000));
  cmd->add_flag("--no-noise", args->no_noise, "exact depth (no Kinect-like noise)");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress bar, no summary");
  return [args] { return runBench(*args); };
}

}  // namespace tableclear::cli
