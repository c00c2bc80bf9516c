#include "tableclear/core/objects_json.hpp"

#include <cmath>
#include <set>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "core/json_reader.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/scene_io.hpp"

namespace tableclear {
namespace {

using json = nlohmann::json;
using ojson = nlohmann::ordered_json;

/// Rounds to 0.1 mm (or 1e-4 of a unit vector): enough for the models, a third of the text.
double round4(double v) { return std::round(v * 1e4) / 1e4; }

ojson vec(const Eigen::Vector3d& v, bool round = false) {
  if (round) return ojson::array({round4(v.x()), round4(v.y()), round4(v.z())});
  return ojson::array({v.x(), v.y(), v.z()});
}

[[noreturn]] void bad(const std::string& source, const std::string& key,
                      const std::string& expected) {
  throw InputError(ExitCode::kInvalidContent, source + ": key '" + key + "': expected " + expected);
}

const json& member(const json& obj, const char* key, const std::string& source,
                   const std::string& where) {
  const auto it = obj.find(key);
  if (it == obj.end()) {
    throw InputError(ExitCode::kInvalidContent, source + ": missing key '" + where + key + "'");
  }
  return *it;
}

Eigen::VectorXd readNumbers(const json& v, std::size_t n, const std::string& source,
                            const std::string& key) {
  const std::string expected = "an array of " + std::to_string(n) + " numbers";
  if (!v.is_array() || v.size() != n) bad(source, key, expected);
  Eigen::VectorXd out(static_cast<Eigen::Index>(n));
  for (std::size_t k = 0; k < n; ++k) {
    if (!v[k].is_number()) bad(source, key, expected);
    const double x = v[k].get<double>();
    if (!std::isfinite(x)) bad(source, key, "finite numbers");
    // Every vector of objects/1 is a position, a size, a direction or a quaternion: none is
    // beyond the scene's coordinate cap. (A hull point of 4.5e307 was read, then written as
    // null by round4's overflow: fuzz/regressions/objects/hull_point_4e307.json.)
    if (std::abs(x) > kMaxCoordinateM) {
      bad(source, key, "numbers within +-" + std::to_string(static_cast<int>(kMaxCoordinateM)));
    }
    out[static_cast<Eigen::Index>(k)] = x;
  }
  return out;
}

Eigen::Vector3d readVec(const json& v, const std::string& source, const std::string& key) {
  return readNumbers(v, 3, source, key);
}

std::vector<Eigen::Vector3d> readPoints(const json& v, const std::string& source,
                                        const std::string& key) {
  if (!v.is_array()) bad(source, key, "an array of [x, y, z] points");
  std::vector<Eigen::Vector3d> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    out.push_back(readVec(v[i], source, key + "[" + std::to_string(i) + "]"));
  }
  return out;
}

TablePlane readTable(const json& doc, const std::string& source) {
  const json& table = member(doc, "table", source, "");
  if (!table.is_object()) bad(source, "table", "an object");
  TablePlane out;
  out.normal = readVec(member(table, "normal", source, "table."), source, "table.normal");
  const double len = out.normal.norm();
  if (!(len > 1e-9)) bad(source, "table.normal", "a non-zero vector");
  const json& d = member(table, "d", source, "table.");
  if (!d.is_number() || !(std::abs(d.get<double>()) <= kMaxCoordinateM * len))
    bad(source, "table.d", "a number within the coordinate cap");
  out.normal /= len;
  out.d = d.get<double>() / len;
  out.outline = readPoints(member(table, "hull", source, "table."), source, "table.hull");
  if (!out.outline.empty() && out.outline.size() < 3)
    bad(source, "table.hull", "at least 3 points");
  return out;
}

Pose readCameraToScene(const json& c, const std::string& source) {
  if (!c.is_object()) bad(source, "camera_to_scene", "an object");
  const Eigen::Vector3d xyz =
      readVec(member(c, "xyz", source, "camera_to_scene."), source, "camera_to_scene.xyz");
  const Eigen::VectorXd q = readNumbers(member(c, "quaternion_xyzw", source, "camera_to_scene."), 4,
                                        source, "camera_to_scene.quaternion_xyzw");
  const Eigen::Quaterniond rotation(q[3], q[0], q[1], q[2]);
  if (!(rotation.norm() > 1e-9))
    bad(source, "camera_to_scene.quaternion_xyzw", "a non-zero quaternion");
  Pose pose = Pose::Identity();
  pose.linear() = rotation.normalized().toRotationMatrix();
  pose.translation() = xyz;
  return pose;
}

ObjectsTimings readTimings(const json& t, const std::string& source) {
  if (!t.is_object()) bad(source, "timings_ms", "an object");
  ObjectsTimings out;
  for (auto [key, value] : {std::pair<const char*, double*>{"filter", &out.filter_ms},
                            {"table", &out.table_ms},
                            {"segment", &out.segment_ms},
                            {"model", &out.model_ms},
                            {"total", &out.total_ms}}) {
    const auto it = t.find(key);
    if (it == t.end()) continue;
    if (!it->is_number()) bad(source, std::string("timings_ms.") + key, "a number");
    *value = it->get<double>();
  }
  return out;
}

}  // namespace

std::string objectsToJson(const ObjectsDocument& document) {
  ojson doc;
  doc["format"] = "tableclear-objects/1";
  doc["source"] = document.source;
  const Eigen::Quaterniond q(document.camera_to_scene.linear());
  doc["camera_to_scene"] = {{"xyz", vec(document.camera_to_scene.translation())},
                            {"quaternion_xyzw", ojson::array({q.x(), q.y(), q.z(), q.w()})}};
  ojson hull = ojson::array();
  for (const auto& p : document.table.outline) hull.push_back(vec(p, true));
  doc["table"] = {{"normal", vec(document.table.normal)}, {"d", document.table.d}, {"hull", hull}};
  ojson objects = ojson::array();
  for (const ObjectModel& m : document.objects) {
    ojson o;
    o["name"] = m.name;
    o["centroid"] = vec(m.centroid);
    o["size"] = vec(m.box.size);
    o["points"] = m.top_points.size();
    o["axis1"] = vec(m.axis1);
    o["axis2"] = vec(m.axis2);
    o["box_center"] = vec(m.box.pose.translation());
    ojson pts = ojson::array();
    for (const auto& p : m.top_points) pts.push_back(vec(p, true));
    o["top_points"] = std::move(pts);
    objects.push_back(std::move(o));
  }
  doc["objects"] = std::move(objects);
  const ObjectsTimings& t = document.timings;
  doc["timings_ms"] = {{"filter", t.filter_ms},
                       {"table", t.table_ms},
                       {"segment", t.segment_ms},
                       {"model", t.model_ms},
                       {"total", t.total_ms}};
  return doc.dump(1) + "\n";
}

ObjectsDocument objectsFromJson(const std::string& text, const std::string& source,
                                std::vector<std::string>* unseen) {
  const json doc = parseJson(text, source);
  if (!doc.is_object()) {
    throw InputError(ExitCode::kInvalidContent, source + ": expected a JSON object");
  }
  const json& format = member(doc, "format", source, "");
  if (!format.is_string() || format.get<std::string>() != "tableclear-objects/1") {
    bad(source, "format", "\"tableclear-objects/1\"");
  }
  ObjectsDocument out;
  if (const auto it = doc.find("source"); it != doc.end()) {
    if (!it->is_string()) bad(source, "source", "a string");
    out.source = it->get<std::string>();
  }
  if (const auto it = doc.find("camera_to_scene"); it != doc.end()) {
    out.camera_to_scene = readCameraToScene(*it, source);
  }
  out.table = readTable(doc, source);
  if (const auto it = doc.find("timings_ms"); it != doc.end())
    out.timings = readTimings(*it, source);

  const json& objects = member(doc, "objects", source, "");
  if (!objects.is_array()) bad(source, "objects", "an array");
  if (objects.size() > kMaxSceneObjects) {
    bad(source, "objects", "at most " + std::to_string(kMaxSceneObjects) + " objects");
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const std::string where = "objects[" + std::to_string(i) + "].";
    const json& o = objects[i];
    if (!o.is_object()) bad(source, where.substr(0, where.size() - 1), "an object");
    const json& name = member(o, "name", source, where);
    if (!name.is_string() || name.get<std::string>().empty()) {
      bad(source, where + "name", "a non-empty string");
    }
    if (const std::string problem = nameProblem(name.get<std::string>()); !problem.empty()) {
      throw InputError(ExitCode::kInvalidContent, source + ": " + where + "name: " + problem);
    }
    if (!names.insert(name.get<std::string>()).second) {
      bad(source, where + "name", "a name no other object has");
    }
    auto points = readPoints(member(o, "top_points", source, where), source, where + "top_points");
    std::string why;
    auto model = buildObjectModel(name.get<std::string>(), std::move(points), out.table, &why);
    if (!model) {
      if (unseen) unseen->push_back(name.get<std::string>() + ": " + why);
      continue;
    }
    out.objects.push_back(std::move(*model));
  }
  return out;
}

}  // namespace tableclear
