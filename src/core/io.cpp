#include "tableclear/core/io.hpp"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include <unistd.h>

#include "tableclear/core/error.hpp"

namespace tableclear {
namespace {

std::string errnoText(int error) { return std::system_category().message(error); }

[[noreturn]] void throwWriteError(const std::string& path, const std::string& reason) {
  throw InputError(ExitCode::kOutputError, "cannot write " + path + ": " + reason);
}

}  // namespace

std::string readTextFile(const std::string& path) {
  std::error_code ec;
  // An ifstream opens a directory without complaint on Linux and then reads nothing; say so.
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(ExitCode::kFileNotFound, "cannot read " + path + ": is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(ExitCode::kFileNotFound, "cannot read " + path + ": " + errnoText(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    throw InputError(ExitCode::kFileNotFound, "cannot read " + path + ": read error");
  }
  return text.str();
}

void writeFileAtomically(const std::string& path, const std::string& content) {
  // The temporary sits next to the target so that rename() stays within one file system and is
  // atomic. Its name is unique per process and call, and "x" (exclusive create) guards against
  // clobbering a file someone else made with the same name.
  static std::atomic<unsigned long> counter{0};
  std::string tmp;
  std::FILE* file = nullptr;
  for (int attempt = 0; attempt < 100 && file == nullptr; ++attempt) {
    tmp = path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    file = std::fopen(tmp.c_str(), "wbx");
    if (file == nullptr && errno != EEXIST) throwWriteError(path, errnoText(errno));
  }
  if (file == nullptr) throwWriteError(path, "cannot create a unique temporary file");

  auto fail = [&](const std::string& reason) {
    if (file != nullptr) std::fclose(file);
    std::remove(tmp.c_str());
    throwWriteError(path, reason);
  };
  if (!content.empty() && std::fwrite(content.data(), 1, content.size(), file) != content.size()) {
    fail(errnoText(errno));
  }
  // Flush to disk before the rename: otherwise a crash can leave the new name on an empty file.
  if (std::fflush(file) != 0 || ::fsync(::fileno(file)) != 0) fail(errnoText(errno));
  const int close_result = std::fclose(file);
  file = nullptr;
  if (close_result != 0) fail(errnoText(errno));
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail(errnoText(errno));
}

}  // namespace tableclear
