// tableclear-sim: the CLI's simulation program (MuJoCo, OSMesa, PCL, OpenCV), run by
// `tableclear run`, `tableclear bench`, `tableclear stereo` and `tableclear calibrate`.
#include "commands.hpp"

int main(int argc, char** argv) {
  using namespace tableclear::cli;
  return runCli(argc, argv,
                {addRunCommand, addBenchCommand, addStereoCommand, addCalibrateCommand});
}
