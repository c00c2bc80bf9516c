#pragma once
// A list file of paths, as `stereo calibrate --left/--right` and `calibrate hand-eye --images`
// read it.

#include <string>
#include <vector>

namespace tableclear::cli {

/// One path per line (blank lines and '#' comments skipped, spaces around trimmed), relative
/// paths taken from the list's folder. \throws InputError kFileNotFound (unreadable list),
/// kInvalidContent naming the list when it lists nothing.
std::vector<std::string> readPathList(const std::string& path);

}  // namespace tableclear::cli
