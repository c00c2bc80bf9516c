#pragma once
// Subcommands of the tableclear CLI. Each registers its options on the app and returns the
// function that runs it (returning the process exit code).

#include <functional>

#include <CLI/CLI.hpp>

namespace tableclear::cli {

using Command = std::function<int()>;

Command addStateCommand(CLI::App& app);
Command addPlanCommand(CLI::App& app);
Command addReachCommand(CLI::App& app);
Command addRunCommand(CLI::App& app);
Command addPerceiveCommand(CLI::App& app);
Command addSceneCommand(CLI::App& app);
Command addBenchCommand(CLI::App& app);
Command addRenderCommand(CLI::App& app);
Command addStereoCommand(CLI::App& app);

}  // namespace tableclear::cli
