#include "path_list.hpp"

#include <filesystem>
#include <sstream>

#include "tableclear/core/error.hpp"
#include "tableclear/core/io.hpp"

namespace tableclear::cli {

std::vector<std::string> readPathList(const std::string& path) {
  namespace fs = std::filesystem;
  std::istringstream lines(readTextFile(path));
  std::vector<std::string> out;
  std::string line;
  while (std::getline(lines, line)) {
    line.erase(0, line.find_first_not_of(" \t\r"));
    line.erase(line.find_last_not_of(" \t\r") + 1);
    if (line.empty() || line[0] == '#') continue;
    fs::path p(line);
    if (p.is_relative()) p = fs::path(path).parent_path() / p;
    out.push_back(p.string());
  }
  if (out.empty()) throw InputError(ExitCode::kInvalidContent, path + ": lists no image");
  return out;
}

}  // namespace tableclear::cli
