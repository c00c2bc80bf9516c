// readCloud on a .pcd file (perception/cloud.hpp): the header checks of cloud_headers.cpp, then
// PCL's reader, on the input written to a temporary .pcd file for each run (fuzz_cloud.hpp says
// what an accepted cloud must satisfy).
#include "fuzz_cloud.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static tableclear::fuzz::InputFile file("input.pcd");
  return tableclear::fuzz::fuzzCloudFile(file, data, size);
}
