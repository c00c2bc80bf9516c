// `tableclear state`: the symbolic state of a scene (ground-truth object models).

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/core.h>

#include "commands.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/core/objects_json.hpp"
#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/core/random_scene.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/geometry/state_json.hpp"
#include "tableclear/symbolic/pddl.hpp"

namespace tableclear::cli {
namespace {

struct StateArgs {
  std::string scene_path;
  std::string objects_path;  // tableclear-objects/1 (perceived) instead of a scene
  std::string json_out;
  std::string pddl_dir;
  int random_count = 0;
  unsigned seed = 1;
  double grid_step_m = PerfectPerceptionOptions{}.grid_step_m;
  bool quiet = false;
};

std::string joinFacts(const std::vector<std::string>& items) {
  if (items.empty()) return "  (none)\n";
  std::string out;
  std::string line = " ";
  for (const auto& item : items) {
    if (line.size() + item.size() + 1 > 96) {
      out += line + "\n";
      line = " ";
    }
    line += " " + item;
  }
  return out + line + "\n";
}

void printSummary(const std::string& scene_name, const std::vector<ObjectModel>& models,
                  const geometry::StateResult& r, const std::vector<std::string>& unseen,
                  double models_ms) {
  const auto& s = r.state;
  auto name = [&](int i) { return s.objects[static_cast<size_t>(i)].name; };
  fmt::print("scene '{}': {} objects modelled, {} unseen\n", scene_name, models.size(),
             unseen.size());
  for (const auto& u : unseen) fmt::print("  unseen: {}\n", u);
  fmt::print("\n{:<20} {:>7} {:>6}  {}\n", "object", "width", "grasp",
             "push dir1..dir4 (length m / cost, or why infeasible)");
  for (size_t i = 0; i < models.size(); ++i) {
    const auto& o = r.objects[i];
    std::string pushes;
    for (const auto& p : o.pushes) {
      pushes += p.feasible() ? fmt::format("{:>5.2f}/{:<4}", p.length_m, p.cost)
                             : fmt::format("{:<11}", geometry::pushStatusName(p.status));
      pushes += " ";
    }
    fmt::print("{:<20} {:>7.3f} {:>6}  {}\n", models[i].name, o.grasp.width_m,
               o.grasp.fits ? "fits" : "no", pushes);
  }
  std::vector<std::string> on, bg, bp;
  for (const auto& f : s.on) on.push_back(fmt::format("(on {} {})", name(f.top), name(f.bottom)));
  for (const auto& f : s.block_grasp) {
    bg.push_back(fmt::format("(block_grasp {} {})", name(f.blocker), name(f.blocked)));
  }
  for (const auto& f : s.block_push) {
    bp.push_back(fmt::format("(block_push {} {} {})", name(f.blocker), name(f.pushed),
                             symbolic::directionName(f.dir)));
  }
  fmt::print("\non: {} facts\n{}", on.size(), joinFacts(on));
  fmt::print("block_grasp: {} facts\n{}", bg.size(), joinFacts(bg));
  fmt::print("block_push: {} facts\n{}", bp.size(), joinFacts(bp));
  fmt::print(
      "\ntime (ms): models {:.2f}, on {:.2f}, block_grasp {:.2f}, block_push {:.2f}, "
      "total {:.2f}\n",
      models_ms, r.timings.on_ms, r.timings.block_grasp_ms, r.timings.block_push_ms,
      models_ms + r.timings.total_ms);
}

int runState(const StateArgs& args) {
  if (args.random_count > 0 && !args.scene_path.empty()) {
    throw InputError(ExitCode::kUsage, "give either a scene file or --random, not both");
  }
  if (!args.objects_path.empty() && (args.random_count > 0 || !args.scene_path.empty())) {
    throw InputError(ExitCode::kUsage,
                     "give either a scene (file or --random) or --objects, not both");
  }
  const Scene scene = !args.objects_path.empty() ? Scene{}
                      : args.random_count > 0   ? randomClutteredScene(args.random_count, args.seed)
                      : args.scene_path.empty() ? defaultScene()
                                                : readScene(args.scene_path);
  PerfectPerceptionOptions perception;
  perception.grid_step_m = args.grid_step_m;
  try {
    perception.validate();
  } catch (const InvalidArgument& e) {
    throw InputError(ExitCode::kUsage, std::string("--grid-step: ") + e.what());
  }

  const auto t0 = std::chrono::steady_clock::now();
  PerfectPerceptionResult seen;
  std::string scene_name = scene.name;
  if (!args.objects_path.empty()) {
    // Perceived objects: rebuild their models from the surface points the document carries.
    ObjectsDocument perceived =
        objectsFromJson(readTextFile(args.objects_path), args.objects_path, &seen.unseen);
    seen.table = std::move(perceived.table);
    seen.models = std::move(perceived.objects);
    scene_name = std::filesystem::path(args.objects_path).stem().string();
  } else {
    seen = perceiveGroundTruth(scene, perception);
  }
  const double models_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const geometry::StateResult result = geometry::generateState(seen.models, seen.table);

  // Render every output before writing any, so a failure leaves nothing behind.
  std::string json_text, domain_text, problem_text;
  if (!args.json_out.empty()) {
    json_text = geometry::stateToJson(
        geometry::stateDocument(scene_name, seen.models, result, seen.unseen, models_ms));
  }
  if (!args.pddl_dir.empty()) {
    domain_text = symbolic::writeDomain();
    problem_text = symbolic::writeProblem(result.state, scene_name);
    std::error_code ec;
    std::filesystem::create_directories(args.pddl_dir, ec);
    if (ec) {
      throw InputError(ExitCode::kOutputError,
                       "cannot create --pddl-dir " + args.pddl_dir + ": " + ec.message());
    }
  }
  if (!args.quiet) printSummary(scene_name, seen.models, result, seen.unseen, models_ms);
  if (!args.json_out.empty()) writeFileAtomically(args.json_out, json_text);
  if (!args.pddl_dir.empty()) {
    const std::filesystem::path dir(args.pddl_dir);
    writeFileAtomically((dir / "domain.pddl").string(), domain_text);
    writeFileAtomically((dir / "problem.pddl").string(), problem_text);
  }
  if (!args.quiet) {
    if (!args.json_out.empty()) fmt::print("wrote {}\n", args.json_out);
    if (!args.pddl_dir.empty())
      fmt::print("wrote {}/domain.pddl, {}/problem.pddl\n", args.pddl_dir, args.pddl_dir);
  }
  return 0;
}

}  // namespace

Command addStateCommand(CLI::App& app) {
  auto args = std::make_shared<StateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "state",
      "Symbolic state (on, block_grasp, block_push, push lengths and costs) of a scene, from its "
      "ground truth seen from above");
  cmd->add_option("scene", args->scene_path,
                  "tableclear-scene/1 JSON file (default: the embedded 7-object scene)");
  cmd->add_option("--json", args->json_out, "write the tableclear-state/1 document to this file");
  cmd->add_option("--pddl-dir", args->pddl_dir,
                  "write domain.pddl and problem.pddl (Fast Downward input) into this folder");
  cmd->add_option("--objects", args->objects_path,
                  "instead of a scene, the perceived objects of `tableclear perceive --json` "
                  "(tableclear-objects/1)");
  cmd->add_option("--random", args->random_count,
                  "instead of a scene file, a random cluttered scene of N objects")
      ->check(CLI::Range(1, 200));
  cmd->add_option("--seed", args->seed, "seed of --random")->capture_default_str();
  cmd->add_option("--grid-step", args->grid_step_m,
                  "spacing of the simulated top-down camera rays, m")
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "print nothing on success");
  return [args] { return runState(*args); };
}

}  // namespace tableclear::cli
