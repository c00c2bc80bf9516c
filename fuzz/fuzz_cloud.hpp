#pragma once
// The body of the two point-cloud harnesses (fuzz_pcd.cpp, fuzz_ply.cpp): readCloud
// (perception/cloud.hpp) on the input written to a temporary file named `file_name` (readCloud
// takes a path, and picks the format by its extension): the header checks of cloud_headers.cpp,
// then PCL's reader. Property: an accepted cloud has points (no more than kMaxCloudPoints),
// width x height of them, and a colour for each or none.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.hpp"
#include "tableclear/perception/cloud.hpp"

namespace tableclear::fuzz {

inline int fuzzCloudFile(InputFile& file, const std::uint8_t* data, std::size_t size) {
  const std::string& path = file.write(data, size);
  perception::Cloud cloud;
  if (!accepts([&] { cloud = perception::readCloud(path); })) return 0;
  check(cloud.size() > 0 && cloud.size() <= perception::kMaxCloudPoints,
        "an accepted cloud with 0 or too many points");
  check(static_cast<std::size_t>(cloud.width) * static_cast<std::size_t>(cloud.height) ==
            cloud.size(),
        "width x height is not the number of points");
  check(cloud.rgb.empty() || cloud.rgb.size() == cloud.size(), "colours and points differ");
  return 0;
}

}  // namespace tableclear::fuzz
