#pragma once
// Runs a shell command or the real tableclear binary (TABLECLEAR_CLI, set by tests/CMakeLists.txt)
// and collects its exit code and output, for the suites that test the CLI end to end.

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace tableclear::test {

struct CliRun {
  int code;
  std::string output;  // stdout and stderr together
};

/// `cmd` through the shell, stderr merged into stdout; code −1 if it could not run or was killed.
inline CliRun runShell(const std::string& cmd) {
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  CliRun r{-1, ""};
  if (!pipe) return r;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

#ifdef TABLECLEAR_CLI
/// The tableclear binary with `args`.
inline CliRun runCli(const std::string& args) {
  return runShell(std::string(TABLECLEAR_CLI) + " " + args);
}
#endif

}  // namespace tableclear::test
