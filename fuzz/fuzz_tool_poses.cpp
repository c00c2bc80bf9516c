// parseToolPoses (calibration/tool_poses.hpp): the tool poses of a hand-eye calibration.
// Property: every accepted pose is a finite rigid transform (orthonormal rotation, det +1) and
// its image name is a non-empty file name without a folder.
#include <Eigen/Core>

#include "fuzz_common.hpp"
#include "tableclear/calibration/tool_poses.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tableclear;
  std::map<std::string, Pose> poses;
  if (!fuzz::accepts([&] { poses = calibration::parseToolPoses(fuzz::text(data, size), "fuzz"); }))
    return 0;
  fuzz::check(!poses.empty(), "an accepted file without a pose");
  for (const auto& [name, pose] : poses) {
    fuzz::check(!name.empty() && name.find('/') == std::string::npos,
                "an accepted image name that is empty or has a folder");
    fuzz::check(pose.matrix().allFinite(), "an accepted pose with a non-finite entry");
    const Eigen::Matrix3d r = pose.linear();
    fuzz::check((r.transpose() * r).isIdentity(1e-3) && r.determinant() > 0,
                "an accepted pose whose rotation is not a rotation");
  }
  return 0;
}
