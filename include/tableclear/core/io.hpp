#pragma once
/// \file io.hpp
/// File helpers with the guarantees the CLI promises: no partial output files.

#include <string>

namespace tableclear {

/// Reads a whole file. \throws InputError kFileNotFound naming the path.
std::string readTextFile(const std::string& path);

/// Writes `content` to `path` atomically (temporary file in the same folder, then rename), so a
/// failure never leaves a partial file. \throws InputError kOutputError naming the path.
void writeFileAtomically(const std::string& path, const std::string& content);

}  // namespace tableclear
