#pragma once
// What the harnesses share (docs/development.md, "Fuzzing"). A harness calls one reader on the
// input and accepts the refusals the readers document — tableclear::InputError with an exit code
// of the 3x range (bad input; an invalid option or argument is InvalidArgument, 30) — the
// errors apps/tableclear/cli_main.cpp maps to 30-34. Anything else it maps to 40 ("internal":
// std::bad_alloc, std::logic_error, std::out_of_range, an unknown exception) is a finding and
// escapes the harness, so that libFuzzer (or the replay driver, through std::terminate) reports
// it; so does a broken property (check()).

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "tableclear/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace tableclear::fuzz {

inline std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Aborts (a finding) when `ok` is false: a property of an accepted input does not hold.
inline void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz: property broken: %s\n", what);
    std::abort();
  }
}

/// Runs `read`; true when it returned, false when it refused the input as documented.
template <class Read>
bool accepts(Read&& read) {
  try {
    read();
    return true;
  } catch (const InputError& e) {
    const int code = static_cast<int>(e.code());
    if (code < static_cast<int>(ExitCode::kUsage) ||
        code > static_cast<int>(ExitCode::kOutputError)) {
      throw;  // an InputError outside 30-34 is not a refusal of bad input
    }
    return false;
  }
}

/// A file holding the input, for the readers that take a path: $TMPDIR (else /dev/shm, else
/// /tmp)/tableclear-fuzz-PID-NAME, rewritten for each input and removed at exit. The PID keeps
/// parallel runs (ctest -j, libFuzzer -jobs) apart.
class InputFile {
 public:
  explicit InputFile(const std::string& name) {
    const char* tmp = std::getenv("TMPDIR");
    std::string dir = tmp && *tmp ? tmp : "/dev/shm";
    if (::access(dir.c_str(), W_OK) != 0) dir = "/tmp";
    path_ = dir + "/tableclear-fuzz-" + std::to_string(::getpid()) + "-" + name;
  }
  ~InputFile() { std::remove(path_.c_str()); }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  /// Replaces the file's content by the input; its path.
  const std::string& write(const std::uint8_t* data, std::size_t size) {
    std::FILE* f = std::fopen(path_.c_str(), "wb");
    if (!f) {
      std::perror(path_.c_str());
      std::abort();  // the harness cannot work, not a finding about the reader
    }
    const bool ok = size == 0 || std::fwrite(data, 1, size, f) == size;
    if (std::fclose(f) != 0 || !ok) {
      std::perror(path_.c_str());
      std::abort();
    }
    return path_;
  }

 private:
  std::string path_;
};

}  // namespace tableclear::fuzz
