#include <cstdio>
#include <exception>
#include <string>
#include <utility>

#include <fmt/core.h>

#include "commands.hpp"
#include "tableclear/core/error.hpp"

namespace tableclear::cli {
namespace {

constexpr const char* kExitCodes = R"(Exit codes:
  0   done                      10  no plan exists / nothing actionable left
  11  run: no progress          12  run: iteration limit    13  run: no table seen
  20  deadline or limit reached (run --time-limit, --step-deadline)
  21  interrupted (Ctrl-C, SIGTERM): run, bench write what they have, marked so
  30  bad command line          31  input file missing or unreadable
  32  malformed input file      33  invalid content (missing key, bad value)
  34  cannot write output       40  internal error (a bug: please report it)
Nothing is written when a command fails.)";

}  // namespace

const std::vector<DispatchedCommand>& dispatchedCommands() {
  static const std::vector<DispatchedCommand> commands = {
      {"run", "tableclear-sim",
       "Clear a simulated table: observe, perceive, plan, check reach, act, repeat (the main job)"},
      {"perceive", "tableclear-perceive",
       "Table plane and object models (tableclear-objects/1) from a depth observation: statistical "
       "outlier "
       "removal, RANSAC table, polygonal prism, supervoxels + LCCP"},
      {"perception-bench", "tableclear-perceive",
       "Perception benchmark: generated scenes (touching same-colour boxes, tall, toppled, stacks, "
       "leaning, mixed) seen from overhead and oblique cameras, scored against ground truth "
       "(precision, recall, over/under-segmentation, facts, stability, time); writes results.csv, "
       "results.md, summary.json"},
      {"bench", "tableclear-sim",
       "Run every scene x strategy through the closed loop in parallel; write results.csv, "
       "results.md "
       "(Table 7.1 with the baselines), completion.svg, actions.svg and per-run traces under "
       "runs/"},
      {"render", "tableclear-render",
       "Draw a scene, perceived objects or a state from above (SVG or PNG): facts, pushes, grasps, "
       "plan"},
      {"stereo", "tableclear-sim",
       "Stereo rig as a depth source: calibrate, match, simulate, compare"},
      {"calibrate", "tableclear-sim",
       "Camera-to-robot (hand-eye) calibration from images of a gripper-held chessboard and the "
       "tool poses; or simulate such images with the WAM"},
  };
  return commands;
}

const char* describe(const char* name) {
  for (const auto& c : dispatchedCommands()) {
    if (std::string(c.name) == name) return c.description;
  }
  return "";
}

int runCli(int argc, char** argv, const std::vector<AddCommand>& commands,
           const std::vector<DispatchedCommand>& dispatched) {
  using tableclear::ExitCode;
  CLI::App app{"tableclear: plans pushes and grasps that clear a cluttered table", "tableclear"};
  app.footer(kExitCodes);
  app.require_subcommand(1);
  app.set_version_flag("--version", "tableclear 0.1.0");
  std::vector<std::pair<CLI::App*, Command>> registered;
  for (AddCommand add : commands) {
    const std::size_t before = app.get_subcommands({}).size();
    Command run = add(app);
    registered.emplace_back(app.get_subcommands({})[before], std::move(run));
  }
  for (const auto& d : dispatched) app.add_subcommand(d.name, d.description)->allow_extras();

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return static_cast<int>(ExitCode::kUsage);
  }

  try {
    for (auto& [sub, run] : registered) {
      if (sub->parsed()) return run();
    }
    return static_cast<int>(ExitCode::kUsage);
  } catch (const tableclear::InputError& e) {
    fmt::print(stderr, "tableclear: error: {}\n", e.what());
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    fmt::print(stderr, "tableclear: internal error: {}\n", e.what());
    return static_cast<int>(ExitCode::kInternal);
  }
}

}  // namespace tableclear::cli
