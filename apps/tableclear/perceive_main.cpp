// tableclear-perceive: the CLI's perception program (PCL), run by `tableclear perceive` and
// `tableclear perception-bench`.
#include "commands.hpp"

int main(int argc, char** argv) {
  return tableclear::cli::runCli(
      argc, argv,
      {tableclear::cli::addPerceiveCommand, tableclear::cli::addPerceptionBenchCommand});
}
