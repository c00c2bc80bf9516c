// readCloud on a .pcd file (perception/cloud.hpp): the header checks of cloud_headers.cpp, then
// PCL's reader. The input is written to a temporary .pcd file for each run (readCloud takes a
// path). Property: an accepted cloud has points (no more than kMaxCloudPoints), width x height
// of them, and a colour for each or none.
#include "fuzz_common.hpp"
#include "tableclear/perception/cloud.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tableclear;
  static fuzz::InputFile file("input.pcd");
  const std::string& path = file.write(data, size);
  perception::Cloud cloud;
  if (!fuzz::accepts([&] { cloud = perception::readCloud(path); })) return 0;
  fuzz::check(cloud.size() > 0 && cloud.size() <= perception::kMaxCloudPoints,
              "an accepted cloud with 0 or too many points");
  fuzz::check(static_cast<std::size_t>(cloud.width) * static_cast<std::size_t>(cloud.height) ==
                  cloud.size(),
              "width x height is not the number of points");
  fuzz::check(cloud.rgb.empty() || cloud.rgb.size() == cloud.size(), "colours and points differ");
  return 0;
}
