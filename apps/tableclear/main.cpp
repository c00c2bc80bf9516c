// tableclear: the command-line interface's dispatcher. It runs the commands that need only the
// light modules (state, plan, reach, scene) itself, and hands each other command to the program
// of its group (commands.hpp), found beside this executable or in ../libexec/tableclear — so
// that `tableclear plan` or `--version` never load PCL, VTK, MuJoCo, OSMesa or OpenCV
// (218 shared libraries and 0.75 s when it was one binary; docs/cli.md, "Start-up").

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "commands.hpp"
#include "tableclear/core/error.hpp"

namespace {

/// The folder of this executable (from /proc/self/exe; argv[0] as a fallback).
std::string selfDir(const char* argv0) {
  std::vector<char> buf(4096);
  const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  std::string self =
      n > 0 ? std::string(buf.data(), static_cast<std::size_t>(n)) : std::string(argv0);
  const std::size_t slash = self.rfind('/');
  return slash == std::string::npos ? std::string(".") : self.substr(0, slash);
}

/// Where the group programs may be, in order: $TABLECLEAR_EXEC_PATH, beside this executable
/// (the build tree), ../libexec/tableclear (an installed prefix).
std::vector<std::string> programDirs(const char* argv0) {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("TABLECLEAR_EXEC_PATH"); env && *env) dirs.emplace_back(env);
  const std::string self = selfDir(argv0);
  dirs.push_back(self);
  dirs.push_back(self + "/../libexec/tableclear");
  return dirs;
}

/// Replaces this process by `program` with the same arguments; returns only on failure.
int dispatch(const tableclear::cli::DispatchedCommand& command, char** argv) {
  const std::vector<std::string> dirs = programDirs(argv[0]);
  for (const std::string& dir : dirs) {
    const std::string path = dir + "/" + command.program;
    if (::access(path.c_str(), X_OK) != 0) continue;
    ::execv(path.c_str(), argv);
    fmt::print(stderr, "tableclear: internal error: cannot run {}: {}\n", path,
               std::strerror(errno));
    return static_cast<int>(tableclear::ExitCode::kInternal);
  }
  std::string searched;
  for (const std::string& dir : dirs) searched += (searched.empty() ? "" : ", ") + dir;
  fmt::print(stderr,
             "tableclear: internal error: the '{}' command is in the program {}, not found in {} "
             "(a partial install? set TABLECLEAR_EXEC_PATH to its folder)\n",
             command.name, command.program, searched);
  return static_cast<int>(tableclear::ExitCode::kInternal);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace tableclear::cli;
  if (argc >= 2) {
    for (const DispatchedCommand& c : dispatchedCommands()) {
      if (std::strcmp(argv[1], c.name) == 0) return dispatch(c, argv);
    }
  }
  return runCli(argc, argv, {addStateCommand, addPlanCommand, addReachCommand, addSceneCommand},
                dispatchedCommands());
}
