#pragma once
/// \file io.hpp
/// File helpers with the guarantees the CLI promises: no partial output files.

#include <string>
#include <vector>

namespace tableclear {

/// Reads a whole file. \throws InputError kFileNotFound naming the path.
std::string readTextFile(const std::string& path);

/// Writes `content` to `path` atomically (temporary file in the same folder, then rename), so a
/// failure never leaves a partial file. An existing target that is not a regular file (a device
/// such as /dev/null or /dev/full, a FIFO, a terminal) is written directly instead — replacing the
/// device node or FIFO by a rename would be wrong — with every write, flush and close checked
/// (/dev/full fails). A symbolic link is followed (the link stays); a directory is refused.
/// \throws InputError kOutputError naming the path.
void writeFileAtomically(const std::string& path, const std::string& content);

/// An output folder made for one command: created (with its parents) when it does not exist, and
/// removed again — only the folders this object created, only while they are still empty — when
/// the scope is left by an exception, so a failed command leaves no empty folder behind.
class OutputFolder {
 public:
  /// \throws InputError kOutputError "cannot create the WHAT PATH" when it cannot be made.
  explicit OutputFolder(const std::string& path, const std::string& what = "output folder");
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// Removes what this object created if it is still empty (also without an exception).
  void removeIfEmpty() noexcept;

 private:
  std::vector<std::string> created_;  ///< deepest last
  int exceptions_at_start_ = 0;
};

}  // namespace tableclear
