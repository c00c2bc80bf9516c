#include "tableclear/core/io.hpp"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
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

/// Writes `content` straight into an existing file that is not a regular one (a device such as
/// /dev/full or /dev/null, a FIFO, a terminal): renaming a temporary over it would replace the
/// device node or FIFO itself, which is never what was asked. Every step's result is checked, so
/// /dev/full gives kOutputError. No fsync: pipes and terminals refuse it and there is nothing to
/// make durable.
void writeDirectly(const std::string& path, const std::string& content) {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) throwWriteError(path, errnoText(errno));
  const bool written =
      content.empty() || std::fwrite(content.data(), 1, content.size(), file) == content.size();
  const int error = errno;
  const bool flushed = written && std::fflush(file) == 0;
  const int flush_error = errno;
  if (std::fclose(file) != 0 || !written || !flushed) {
    throwWriteError(path, errnoText(!written ? error : (!flushed ? flush_error : errno)));
  }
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
  namespace fs = std::filesystem;
  std::error_code ec;
  // A symbolic link (/dev/stdout, a link to a results file) is followed: the link stays, its
  // target gets the content. status() follows links, so `kind` is the target's.
  const fs::file_status kind = fs::status(path, ec);
  if (!ec && fs::exists(kind)) {
    if (fs::is_directory(kind)) throwWriteError(path, "is a directory");
    if (!fs::is_regular_file(kind)) return writeDirectly(path, content);
    if (fs::is_symlink(fs::symlink_status(path, ec))) {
      const fs::path target = fs::canonical(path, ec);
      if (ec) throwWriteError(path, ec.message());
      return writeFileAtomically(target.string(), content);
    }
  }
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

OutputFolder::OutputFolder(const std::string& path, const std::string& what)
    : exceptions_at_start_(std::uncaught_exceptions()) {
  namespace fs = std::filesystem;
  std::error_code ec;
  // The missing folders, from `path` up to the first that exists.
  std::vector<std::string> missing;
  for (fs::path p = fs::absolute(path, ec).lexically_normal(); !p.empty() && !fs::exists(p, ec);
       p = p.parent_path()) {
    missing.push_back(p.string());
    if (p == p.parent_path()) break;
  }
  fs::create_directories(path, ec);
  const bool ok = !ec && fs::is_directory(path, ec);
  created_.assign(missing.rbegin(), missing.rend());
  if (!ok) {
    removeIfEmpty();
    throw InputError(ExitCode::kOutputError, "cannot create the " + what + " " + path +
                                                 (ec ? ": " + ec.message() : std::string()));
  }
}

OutputFolder::~OutputFolder() {
  if (std::uncaught_exceptions() > exceptions_at_start_) removeIfEmpty();
}

void OutputFolder::removeIfEmpty() noexcept {
  std::error_code ec;
  for (auto it = created_.rbegin(); it != created_.rend(); ++it) {
    if (!std::filesystem::is_empty(*it, ec) || ec) break;
    std::filesystem::remove(*it, ec);
  }
  created_.clear();
}

}  // namespace tableclear
