// readPoseFile (tableclear-camera-pose/1 JSON, apps/tableclear/camera_pose_file.hpp: the reader
// lives with the CLI, in tableclear_cli_common). The input is written to a temporary .json file
// for each run (the reader takes a path). Property: an accepted pose is finite and rigid.
#include <cmath>

#include <Eigen/Core>

#include "camera_pose_file.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tableclear;
  static fuzz::InputFile file("pose.json");
  const std::string& path = file.write(data, size);
  Pose pose = Pose::Identity();
  if (!fuzz::accepts([&] { pose = cli::readPoseFile(path); })) return 0;
  fuzz::check(pose.matrix().allFinite(), "an accepted pose that is not finite");
  const Eigen::Matrix3d r = pose.linear();
  fuzz::check((r * r.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-9 &&
                  std::abs(r.determinant() - 1.0) < 1e-9,
              "an accepted pose whose rotation is not a rotation");
  return 0;
}
