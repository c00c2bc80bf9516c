// tableclear: the command-line interface. Subcommands live in *_command.cpp.

#include <cstdio>
#include <exception>
#include <stdexcept>

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include "commands.hpp"
#include "tableclear/core/error.hpp"

namespace {

constexpr const char* kExitCodes = R"(Exit codes:
  0   done                      10  no plan exists / nothing actionable left
  11  run: no progress          12  run: iteration limit    13  run: no table seen
  20  deadline or limit reached
  30  bad command line          31  input file missing or unreadable
  32  malformed input file      33  invalid content (missing key, bad value)
  34  cannot write output       40  internal error (a bug: please report it)
Nothing is written when a command fails.)";

}  // namespace

int main(int argc, char** argv) {
  using tableclear::ExitCode;
  CLI::App app{"tableclear: plans pushes and grasps that clear a cluttered table"};
  app.footer(kExitCodes);
  app.require_subcommand(1);
  app.set_version_flag("--version", "tableclear 0.1.0");
  tableclear::cli::Command state = tableclear::cli::addStateCommand(app);
  tableclear::cli::Command plan = tableclear::cli::addPlanCommand(app);
  tableclear::cli::Command reach = tableclear::cli::addReachCommand(app);
  tableclear::cli::Command run = tableclear::cli::addRunCommand(app);
  tableclear::cli::Command perceive = tableclear::cli::addPerceiveCommand(app);
  tableclear::cli::Command scene = tableclear::cli::addSceneCommand(app);
  tableclear::cli::Command bench = tableclear::cli::addBenchCommand(app);
  tableclear::cli::Command render = tableclear::cli::addRenderCommand(app);
  tableclear::cli::Command stereo = tableclear::cli::addStereoCommand(app);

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
    if (app.got_subcommand("state")) return state();
    if (app.got_subcommand("plan")) return plan();
    if (app.got_subcommand("reach")) return reach();
    if (app.got_subcommand("run")) return run();
    if (app.got_subcommand("perceive")) return perceive();
    if (app.got_subcommand("scene")) return scene();
    if (app.got_subcommand("bench")) return bench();
    if (app.got_subcommand("render")) return render();
    if (app.got_subcommand("stereo")) return stereo();
    return static_cast<int>(ExitCode::kUsage);
  } catch (const tableclear::InputError& e) {
    fmt::print(stderr, "tableclear: error: {}\n", e.what());
    return static_cast<int>(e.code());
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "tableclear: error: {}\n", e.what());
    return static_cast<int>(ExitCode::kUsage);
  } catch (const std::exception& e) {
    fmt::print(stderr, "tableclear: internal error: {}\n", e.what());
    return static_cast<int>(ExitCode::kInternal);
  }
}
