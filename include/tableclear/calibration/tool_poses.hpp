#pragma once
/// \file tool_poses.hpp
/// The tool poses of a hand-eye calibration (hand_eye.hpp): the pose of the gripper in the
/// scene (robot base) frame that the robot reported when each image was taken, matched to the
/// images by file name. Format `tableclear-tool-poses/1` (docs/cli.md, `calibrate hand-eye`):
///
///   {"format": "tableclear-tool-poses/1", "poses": [{"image": "view_00.png", POSE}, …]}
///
/// or the bare list. POSE is either "xyz" [x, y, z] (m) + "quaternion_xyzw" [x, y, z, w] (any
/// non-zero norm; normalised), or "matrix": 4 rows of 4 numbers, a rigid transform (rotation,
/// translation, last row 0 0 0 1). "image" may be a path: only its file name is kept.

#include <map>
#include <string>

#include "tableclear/core/pose.hpp"

namespace tableclear::calibration {

/// The poses of `text` by image file name; `source` names it in messages.
/// \throws InputError kMalformedFile when it is not JSON, kInvalidContent (naming the key, e.g.
///   "poses[2].quaternion_xyzw") for an empty list, a missing or non-string image name, the same
///   image twice, a pose with a wrong count of numbers, a non-finite number, a zero quaternion or
///   a matrix that is not rigid.
std::map<std::string, Pose> parseToolPoses(const std::string& text, const std::string& source);

/// parseToolPoses of the file at `path`. \throws InputError kFileNotFound when it cannot be read.
std::map<std::string, Pose> readToolPoses(const std::string& path);

}  // namespace tableclear::calibration
