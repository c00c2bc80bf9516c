#pragma once
// The camera pose file (docs/cli.md, "Camera pose file"): what `perceive --camera-pose-file` and
// `run --camera-pose-file` read and `calibrate hand-eye` writes.
//
//   {"format": "tableclear-camera-pose/1", "xyz": [x, y, z], "quaternion_xyzw": [qx, qy, qz, qw],
//    ...}
//
// the camera's optical frame (z forward, x right, y down) in the scene frame, metres. A document
// with a "camera_to_scene" object of that shape (an objects document) is read as well; any other
// key (the calibration's report: views, residuals, the board's pose) is ignored by the reader.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tableclear/core/pose.hpp"

namespace tableclear::cli {

/// x y z qx qy qz qw → a pose (the quaternion normalised).
/// \throws InputError kUsage, naming `what`, for a non-finite number or a zero quaternion.
Pose poseFrom7(const std::vector<double>& v, const std::string& what);

/// \throws InputError kFileNotFound, kMalformedFile (not JSON), kInvalidContent (xyz or
///   quaternion_xyzw missing or not numbers; a zero quaternion).
Pose readPoseFile(const std::string& path);

/// {"xyz": …, "quaternion_xyzw": …} of a pose (round-trip precision).
nlohmann::json poseJson(const Pose& pose);

/// The file's text: the format tag, the pose, then every key of `extra` (an object).
std::string cameraPoseFileText(const Pose& camera_to_scene, const nlohmann::json& extra);

}  // namespace tableclear::cli
