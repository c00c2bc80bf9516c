#pragma once
// Subcommands of the tableclear CLI. Each registers its options on the app and returns the
// function that runs it (returning the process exit code).
//
// The CLI is one dispatcher and a few programs (docs/cli.md, "Start-up"): `tableclear` itself
// runs the commands that need no perception, simulation or rendering libraries (state, plan,
// reach, scene) and hands the others to the program of their group, as git does:
// tableclear-perceive (PCL: perceive, perception-bench), tableclear-render (OpenCV), tableclear-sim
// (MuJoCo, OSMesa, PCL, OpenCV: run, bench, stereo, calibrate). Each program loads only what its
// commands need.

#include <functional>
#include <vector>

#include <CLI/CLI.hpp>

namespace tableclear::cli {

using Command = std::function<int()>;
using AddCommand = Command (*)(CLI::App& app);

Command addStateCommand(CLI::App& app);
Command addPlanCommand(CLI::App& app);
Command addReachCommand(CLI::App& app);
Command addRunCommand(CLI::App& app);
Command addPerceiveCommand(CLI::App& app);
Command addPerceptionBenchCommand(CLI::App& app);
Command addSceneCommand(CLI::App& app);
Command addBenchCommand(CLI::App& app);
Command addRenderCommand(CLI::App& app);
Command addStereoCommand(CLI::App& app);
Command addCalibrateCommand(CLI::App& app);

/// A command that runs in another program of the CLI: its name, the program, and the line
/// `tableclear --help` shows for it.
struct DispatchedCommand {
  const char* name;
  const char* program;
  const char* description;
};
/// perceive, perception-bench, render, run, bench, stereo, calibrate.
const std::vector<DispatchedCommand>& dispatchedCommands();
/// The description `tableclear --help` shows for `name` (also what the program registers).
const char* describe(const char* name);

/// The CLI's main for one program: registers `commands` on an app named "tableclear" (the
/// version flag, the exit codes footer), parses, runs the chosen one and maps exceptions to exit
/// codes. `dispatched` are listed in --help (run by the dispatcher before parsing, never here).
int runCli(int argc, char** argv, const std::vector<AddCommand>& commands,
           const std::vector<DispatchedCommand>& dispatched = {});

}  // namespace tableclear::cli
