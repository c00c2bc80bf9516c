// `tableclear perception-bench`: the perception benchmark (perception/evaluation.hpp) — generated
// scenes seen from the benchmark camera poses, two noisy frames each, perceived and scored —
// and, with --real, the real captures whose object counts are known. Writes results.csv,
// results.md and summary.json; prints the headline table.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include <fmt/core.h>

#include "commands.hpp"
#include "progress.hpp"
#include "tableclear/core/benchmark_scenes.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/perception/evaluation.hpp"
#include "tableclear/perception/perceive.hpp"

namespace tableclear::cli {
namespace {

namespace fs = std::filesystem;

struct PerceptionBenchArgs {
  int scenes = 100;
  std::uint32_t seed = 1;
  std::string cameras = "overhead,oblique";
  std::string categories;
  int frames = 2;
  int threads = 0;
  std::string config_path;
  std::vector<std::string> set;
  std::string out_dir = "out/perception-bench";
  std::string real_dir;
  std::string debug_dir;
  bool quiet = false;
};

std::vector<std::string> splitList(const std::string& text, const std::string& option) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) throw InputError(ExitCode::kUsage, option + ": empty item in '" + text + "'");
    out.push_back(item);
  }
  if (!text.empty() && text.back() == ',')
    throw InputError(ExitCode::kUsage, option + ": empty item in '" + text + "'");
  return out;
}

/// The options, from the arguments; every check that can fail is made here, before any output.
perception::BenchmarkOptions benchmarkOptions(const PerceptionBenchArgs& args) {
  perception::BenchmarkOptions o;
  o.scenes = args.scenes;
  o.seed = args.seed;
  o.cameras = splitList(args.cameras, "--cameras");
  o.categories = splitList(args.categories, "--categories");
  o.frames = args.frames;
  o.threads = args.threads;
  if (!args.config_path.empty()) {
    o.perception =
        perception::perceptionOptionsFromJson(readTextFile(args.config_path), args.config_path);
  }
  for (const auto& kv : args.set) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos)
      throw InputError(ExitCode::kUsage, "--set expects KEY=VALUE, got '" + kv + "'");
    perception::setPerceptionOption(&o.perception, kv.substr(0, eq), kv.substr(eq + 1));
  }
  try {
    o.validate();
  } catch (const InvalidArgument& e) {
    throw InputError(ExitCode::kUsage, e.what());
  }
  return o;
}

std::string commandLine(const PerceptionBenchArgs& a, int threads) {
  std::string c =
      fmt::format("tableclear perception-bench --scenes {} --seed {} --cameras {} --frames {}",
                  a.scenes, a.seed, a.cameras, a.frames);
  if (!a.categories.empty()) c += " --categories " + a.categories;
  if (!a.config_path.empty()) c += " --config " + a.config_path;
  for (const auto& kv : a.set) c += " --set " + kv;
  if (!a.real_dir.empty()) c += " --real " + a.real_dir;
  if (!a.debug_dir.empty()) c += " --debug " + a.debug_dir;
  return c + fmt::format(" --threads {} --out {}", threads, a.out_dir);
}

/// "<CPU model>, N hardware threads" (the model from /proc/cpuinfo where there is one).
std::string machine() {
  std::string model;
  std::ifstream cpu("/proc/cpuinfo");
  for (std::string line; model.empty() && std::getline(cpu, line);) {
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos)
      model = line.substr(line.find(':') + 2);
  }
  const std::string threads =
      fmt::format("{} hardware threads", std::thread::hardware_concurrency());
  return model.empty() ? threads : model + ", " + threads;
}

int runPerceptionBench(const PerceptionBenchArgs& args) {
  perception::BenchmarkOptions options = benchmarkOptions(args);
  std::error_code ec;
  if (!args.real_dir.empty() && !fs::is_directory(args.real_dir, ec)) {
    throw InputError(ExitCode::kFileNotFound, "--real: " + args.real_dir + ": no such folder");
  }
  const fs::path out(args.out_dir);
  // Removed again if still empty after a failure.
  std::optional<OutputFolder> out_folder;
  std::optional<OutputFolder> debug_folder;
  if (!args.out_dir.empty()) out_folder.emplace(args.out_dir);
  if (!args.debug_dir.empty()) debug_folder.emplace(args.debug_dir);
  options.debug_dir = args.debug_dir;
  const int threads = options.threads > 0
                          ? options.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  // The scenes the category filter keeps, for the progress bar.
  int total = 0;
  for (int i = 0; i < options.scenes; ++i) {
    const auto& cat = perceptionBenchmarkCategories()[static_cast<std::size_t>(i) % 6];
    total += options.categories.empty() ||
             std::find(options.categories.begin(), options.categories.end(), cat) !=
                 options.categories.end();
  }
  if (!args.quiet) {
    fmt::print(stderr, "perception-bench: {} scenes x {} cameras x {} frames, {} worker threads\n",
               total, options.cameras.size(), options.frames, threads);
  }
  Progress progress(static_cast<std::size_t>(total), "scenes", args.quiet);
  const perception::BenchmarkResult result = perception::runPerceptionBenchmark(
      options, [&](int, int, const std::vector<perception::BenchmarkFrame>& frames) {
        std::string what = frames.empty() ? "" : frames.front().scene + ":";
        for (const auto& f : frames) {
          what += fmt::format(" {}{}/{}", f.frame == 0 ? f.camera + " " : "", f.score.matched,
                              f.score.truth);
        }
        progress.done(what);
      });
  std::vector<perception::RealCaptureResult> real;
  if (!args.real_dir.empty())
    real = perception::perceiveRealCaptures(args.real_dir, options.perception);

  perception::BenchmarkReportInfo info;
  info.command = commandLine(args, threads);
  info.machine = machine();
  const std::string csv = perception::benchmarkCsv(result);
  const std::string md = perception::benchmarkMarkdown(result, real, info);
  const std::string json = perception::benchmarkSummaryJson(result, real, info);
  std::vector<fs::path> written;
  try {
    for (const auto& [name, text] :
         {std::pair<const char*, const std::string*>{"results.csv", &csv},
          {"results.md", &md},
          {"summary.json", &json}}) {
      writeFileAtomically((out / name).string(), *text);
      written.push_back(out / name);
    }
  } catch (...) {
    for (const auto& p : written) fs::remove(p, ec);
    throw;
  }
  if (!args.quiet) {
    fmt::print("{}", perception::benchmarkHeadline(result));
    for (const auto& r : real) {
      fmt::print("real {}: {} objects, expected {}: {}\n", r.capture.file, r.perceived,
                 r.capture.objects, r.right ? "right" : "WRONG");
    }
    fmt::print("{} frames in {}; wrote {}, results.md, summary.json\n", result.frames.size(),
               duration(result.wall_s), (out / "results.csv").string());
  }
  return 0;
}

}  // namespace

Command addPerceptionBenchCommand(CLI::App& app) {
  auto args = std::make_shared<PerceptionBenchArgs>();
  CLI::App* cmd = app.add_subcommand("perception-bench", describe("perception-bench"));
  cmd->add_option("--scenes", args->scenes,
                  "generated scenes (scene i is of category i mod 6: touching_same_colour, tall, "
                  "toppled, stacks, leaning, mixed)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", args->seed, "seeds the scenes and the camera noise")
      ->capture_default_str();
  cmd->add_option("--cameras", args->cameras, "comma-separated: overhead, oblique, far_oblique")
      ->capture_default_str();
  cmd->add_option("--categories", args->categories,
                  "only the generated scenes of these categories (comma-separated; default all)");
  cmd->add_option("--frames", args->frames,
                  "noisy frames per scene and camera (stability compares the first two)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  cmd->add_option("--config", args->config_path,
                  "JSON object of perception options (field names as --set)");
  std::string names;
  for (const auto& n : perception::perceptionOptionNames())
    names += (names.empty() ? "" : ", ") + n;
  cmd->add_option("--set", args->set,
                  "set one perception option, KEY=JSON_VALUE (repeatable). Keys: " + names);
  cmd->add_option("--real", args->real_dir,
                  "also perceive the real captures with known object counts found in this folder "
                  "(e.g. data/captures)");
  cmd->add_option("--debug", args->debug_dir,
                  "write a top-down picture of every frame that missed or added an object, and "
                  "its scene file, into this folder");
  cmd->add_option("--threads", args->threads, "worker threads (default: one per hardware thread)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--out", args->out_dir, "output folder")->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "no progress, no summary");
  return [args] { return runPerceptionBench(*args); };
}

}  // namespace tableclear::cli
