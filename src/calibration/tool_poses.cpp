// The reader of tableclear-tool-poses/1 (calibration/tool_poses.hpp). No OpenCV here: the file
// is plain JSON, read like every other document (core/json_reader.hpp).
#include "tableclear/calibration/tool_poses.hpp"

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "core/json_reader.hpp"
#include "tableclear/core/io.hpp"

namespace tableclear::calibration {
namespace {

using nlohmann::json;

std::vector<double> numbers(const json& v, std::size_t n, const JsonReader& r,
                            const std::string& key) {
  if (!v.is_array() || v.size() != n)
    throw r.bad(key, "an array of " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (const auto& x : v) {
    if (!x.is_number()) throw r.bad(key, "an array of " + std::to_string(n) + " numbers");
    out.push_back(x.get<double>());
    if (!std::isfinite(out.back())) throw r.bad(key, "finite numbers");
  }
  return out;
}

Pose matrixPose(const json& m, const JsonReader& r, const std::string& key) {
  if (!m.is_array() || m.size() != 4) throw r.bad(key, "4 rows of 4 numbers");
  Pose p = Pose::Identity();
  for (std::size_t i = 0; i < 4; ++i) {
    const std::vector<double> row = numbers(m[i], 4, r, key + "[" + std::to_string(i) + "]");
    for (std::size_t j = 0; j < 4; ++j)
      p.matrix()(static_cast<int>(i), static_cast<int>(j)) = row[j];
  }
  const bool rigid = (p.linear().transpose() * p.linear()).isIdentity(1e-4) &&
                     p.linear().determinant() > 0 &&
                     p.matrix().row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1));
  if (!rigid) throw r.bad(key, "a rigid transform (rotation, translation; 0 0 0 1)");
  return p;
}

/// One entry: "xyz" + "quaternion_xyzw", or "matrix".
Pose toolPose(const json& e, const JsonReader& r, const std::string& key) {
  if (e.contains("matrix")) return matrixPose(e["matrix"], r, key + ".matrix");
  if (!e.contains("xyz") || !e.contains("quaternion_xyzw"))
    throw r.bad(key, "\"xyz\" and \"quaternion_xyzw\", or \"matrix\"");
  const std::vector<double> t = numbers(e["xyz"], 3, r, key + ".xyz");
  const std::vector<double> q = numbers(e["quaternion_xyzw"], 4, r, key + ".quaternion_xyzw");
  const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
  // Not `norm() <= 1e-9`: a norm that overflows to infinity must be refused too.
  if (!(quat.norm() > 1e-9) || !std::isfinite(quat.norm()))
    throw r.bad(key + ".quaternion_xyzw", "a non-zero, finite quaternion");
  Pose p = Pose::Identity();
  p.linear() = quat.normalized().toRotationMatrix();
  p.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  return p;
}

}  // namespace

std::map<std::string, Pose> parseToolPoses(const std::string& text, const std::string& source) {
  const JsonReader r(source);
  json doc = r.parse(text);
  if (doc.is_object()) {
    if (!doc.contains("poses")) throw r.bad("poses", "a list of tool poses");
    doc = json(doc["poses"]);
  }
  if (!doc.is_array() || doc.empty()) throw r.bad("poses", "a non-empty list of tool poses");
  std::map<std::string, Pose> out;
  for (std::size_t k = 0; k < doc.size(); ++k) {
    const std::string key = "poses[" + std::to_string(k) + "]";
    const json& e = doc[k];
    if (!e.is_object() || !e.contains("image") || !e["image"].is_string())
      throw r.bad(key + ".image", "the image's file name (a string)");
    const std::string name =
        std::filesystem::path(e["image"].get<std::string>()).filename().string();
    if (name.empty()) throw r.bad(key + ".image", "a file name, not a folder");
    if (out.count(name)) throw r.bad(key + ".image", "one pose per image, '" + name + "' twice");
    out[name] = toolPose(e, r, key);
  }
  return out;
}

std::map<std::string, Pose> readToolPoses(const std::string& path) {
  return parseToolPoses(readTextFile(path), path);
}

}  // namespace tableclear::calibration
