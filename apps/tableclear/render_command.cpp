// `tableclear render`: a top view of a scene, perceived objects or a state (SVG or PNG), with
// the facts as arrows and the plan's first action highlighted.

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/core.h>

#include "commands.hpp"
#include "scene_state.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/core/objects_json.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/geometry/state_json.hpp"
#include "tableclear/report/documents.hpp"
#include "tableclear/report/top_view.hpp"
#include "tableclear/symbolic/plan_json.hpp"

namespace tableclear::cli {
namespace {

struct RenderArgs {
  std::string input;
  std::string plan_path;
  std::string out;
  double pixels_per_m = report::TopViewOptions{}.pixels_per_m;
  bool no_legend = false;
  bool quiet = false;
};

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

int runRender(const RenderArgs& args) {
  // Check the output's kind before any work, so that a typo costs nothing.
  const std::string ext = lowerExtension(args.out);
  if (ext != ".svg" && ext != ".png") {
    throw InputError(ExitCode::kUsage,
                     "--out " + args.out + ": expected a file ending in .svg or .png");
  }
  const std::string text = readTextFile(args.input);
  const std::string format = report::documentFormat(text, args.input);
  report::StateView view;
  if (format == "tableclear-scene/1") {
    const SceneState ss = sceneState(args.input);
    view = report::stateView(ss.seen.models, ss.seen.table, ss.result);
    view.title = fmt::format(
        "scene '{}': {} objects seen from above{}", ss.scene.name, ss.seen.models.size(),
        ss.seen.unseen.empty() ? "" : fmt::format(", {} unseen", ss.seen.unseen.size()));
  } else if (format == "tableclear-objects/1") {
    const ObjectsDocument po = objectsFromJson(text, args.input);
    const geometry::StateResult result = geometry::generateState(po.objects, po.table);
    view = report::stateView(po.objects, po.table, result);
    view.title =
        fmt::format("perceived objects ({}): {} objects",
                    std::filesystem::path(args.input).filename().string(), po.objects.size());
  } else if (format == "tableclear-state/1") {
    view = report::stateView(geometry::stateFromJson(text, args.input), args.input);
  } else {
    throw InputError(ExitCode::kInvalidContent,
                     args.input +
                         ": format: expected \"tableclear-scene/1\", \"tableclear-objects/1\" or "
                         "\"tableclear-state/1\", got \"" +
                         format + "\"");
  }
  if (!args.plan_path.empty()) {
    const symbolic::PlanDocument plan =
        symbolic::planFromJson(readTextFile(args.plan_path), args.plan_path, view.state);
    view.plan = plan.plan;
    if (plan.status != symbolic::PlanStatus::kSolved) {
      view.plan_note = symbolic::planStatusName(plan.status);
    } else if (plan.plan.empty()) {
      view.plan_note = "nothing to do";
    }
  } else {
    report::planView(view);  // facts only: the optimal plan, no reachability check
  }

  report::TopViewOptions options;
  options.pixels_per_m = args.pixels_per_m;
  options.legend = !args.no_legend;
  if (ext == ".svg") {
    writeFileAtomically(args.out, report::renderSvg(view, options));
  } else {
    const std::vector<std::uint8_t> png = report::renderPng(view, options);
    writeFileAtomically(args.out, std::string(png.begin(), png.end()));
  }
  if (!args.quiet) {
    const auto& s = view.state;
    fmt::print(
        "{}: {} objects, {} on, {} block_grasp, {} block_push; first action {}\n", args.out,
        view.objects.size(), s.on.size(), s.block_grasp.size(), s.block_push.size(),
        view.plan.empty()
            ? "(none" + (view.plan_note.empty() ? std::string() : ": " + view.plan_note) + ")"
            : symbolic::toString(view.plan.front(), s));
  }
  return static_cast<int>(ExitCode::kOk);
}

}  // namespace

Command addRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", describe("render"));
  cmd->add_option("input", args->input,
                  "a tableclear-scene/1, tableclear-objects/1 (perceive --json) or "
                  "tableclear-state/1 (state --json) "
                  "file")
      ->required();
  cmd->add_option(
      "--plan", args->plan_path,
      "a tableclear-plan/1 file (plan --json) whose first action is highlighted (default: plan the "
      "state's facts)");
  cmd->add_option("--out", args->out, "the picture: FILE.svg or FILE.png")->required();
  cmd->add_option("--pixels-per-m", args->pixels_per_m,
                  "scale (reduced so that no side exceeds 1100 px)")
      ->capture_default_str()
      ->check(CLI::Range(10.0, 20000.0));
  cmd->add_flag("--no-legend", args->no_legend,
                "the picture only, without the colour key and caption");
  cmd->add_flag("-q,--quiet", args->quiet, "print nothing on success");
  return [args] { return runRender(*args); };
}

}  // namespace tableclear::cli
