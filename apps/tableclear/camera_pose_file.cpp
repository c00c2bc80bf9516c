#include "camera_pose_file.hpp"

#include <cmath>
#include <utility>

#include <Eigen/Geometry>

#include "core/json_reader.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/io.hpp"

namespace tableclear::cli {

Pose poseFrom7(const std::vector<double>& v, const std::string& what) {
  for (double x : v) {
    if (!std::isfinite(x))
      throw InputError(ExitCode::kUsage, what + ": every number must be finite");
  }
  Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  if (!(q.norm() > 1e-9))
    throw InputError(ExitCode::kUsage, what + ": the quaternion must not be zero");
  Pose pose = Pose::Identity();
  pose.linear() = q.normalized().toRotationMatrix();
  pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return pose;
}

Pose readPoseFile(const std::string& path) {
  const std::string text = readTextFile(path);
  nlohmann::json doc = parseJson(text, path);
  if (doc.is_object() && doc.contains("camera_to_scene")) doc = doc["camera_to_scene"];
  std::vector<double> v;
  for (const auto& [key, n] : {std::pair<const char*, size_t>{"xyz", 3}, {"quaternion_xyzw", 4}}) {
    if (!doc.is_object() || !doc.contains(key) || !doc[key].is_array() || doc[key].size() != n) {
      throw InputError(
          ExitCode::kInvalidContent,
          path + ": key '" + key + "': expected an array of " + std::to_string(n) + " numbers");
    }
    for (const auto& x : doc[key]) {
      if (!x.is_number()) {
        throw InputError(ExitCode::kInvalidContent, path + ": key '" + key + "': expected numbers");
      }
      v.push_back(x.get<double>());
    }
  }
  try {
    return poseFrom7(v, path);
  } catch (const InputError& e) {
    throw InputError(ExitCode::kInvalidContent, e.what());  // a bad file, not a bad command line
  }
}

nlohmann::json poseJson(const Pose& pose) {
  const Eigen::Quaterniond q(pose.linear());
  const Eigen::Vector3d t = pose.translation();
  return {{"xyz", {t.x(), t.y(), t.z()}}, {"quaternion_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
}

std::string cameraPoseFileText(const Pose& camera_to_scene, const nlohmann::json& extra) {
  nlohmann::ordered_json doc;
  doc["format"] = "tableclear-camera-pose/1";
  const nlohmann::json pose = poseJson(camera_to_scene);
  doc["xyz"] = pose["xyz"];
  doc["quaternion_xyzw"] = pose["quaternion_xyzw"];
  for (const auto& [key, value] : extra.items()) doc[key] = value;
  return doc.dump(2) + "\n";
}

}  // namespace tableclear::cli
