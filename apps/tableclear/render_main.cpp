// tableclear-render: the CLI's drawing program (OpenCV for PNG), run by `tableclear render`.
#include "commands.hpp"

int main(int argc, char** argv) {
  return tableclear::cli::runCli(argc, argv, {tableclear::cli::addRenderCommand});
}
