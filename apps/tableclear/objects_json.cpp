#include "objects_json.hpp"

#include <cmath>
#include <set>

#include "tableclear/core/error.hpp"

namespace tableclear::cli {
namespace {

using json = nlohmann::json;
using ojson = nlohmann::ordered_json;

/// Rounds to 0.1 mm (or 1e-4 of a unit vector): enough for the models, a third of the text.
double round4(double v) { return std::round(v * 1e4) / 1e4; }

ojson vec(const Eigen::Vector3d& v, bool round = false) {
  if (round) return ojson::array({round4(v.x()), round4(v.y()), round4(v.z())});
  return ojson::array({v.x(), v.y(), v.z()});
}

[[noreturn]] void bad(const std::string& source, const std::string& key, const std::string& expected) {
  throw InputError(ExitCode::kInvalidContent, source + ": key '" + key + "': expected " + expected);
}

const json& member(const json& obj, const char* key, const std::string& source, const std::string& where) {
  const auto it = obj.find(key);
  if (it == obj.end()) {
    throw InputError(ExitCode::kInvalidContent, source + ": missing key '" + where + key + "'");
  }
  return *it;
}

Eigen::Vector3d readVec(const json& v, const std::string& source, const std::string& key) {
  if (!v.is_array() || v.size() != 3) bad(source, key, "an array of 3 numbers");
  Eigen::Vector3d out;
  for (int k = 0; k < 3; ++k) {
    if (!v[static_cast<size_t>(k)].is_number()) bad(source, key, "an array of 3 numbers");
    out[k] = v[static_cast<size_t>(k)].get<double>();
    if (!std::isfinite(out[k])) bad(source, key, "finite numbers");
  }
  return out;
}

std::vector<Eigen::Vector3d> readPoints(const json& v, const std::string& source, const std::string& key) {
  if (!v.is_array()) bad(source, key, "an array of [x, y, z] points");
  std::vector<Eigen::Vector3d> out;
  out.reserve(v.size());
  for (size_t i = 0; i < v.size(); ++i) out.push_back(readVec(v[i], source, key + "[" + std::to_string(i) + "]"));
  return out;
}

}  // namespace

ojson objectsToJson(const perception::PerceptionResult& r, const std::string& source) {
  ojson doc;
  doc["format"] = "tableclear-objects/1";
  doc["source"] = source;
  const Eigen::Quaterniond q(r.camera_to_scene.linear());
  doc["camera_to_scene"] = {{"xyz", vec(r.camera_to_scene.translation())},
                            {"quaternion_xyzw", ojson::array({q.x(), q.y(), q.z(), q.w()})}};
  ojson hull = ojson::array();
  for (const auto& p : r.table.outline) hull.push_back(vec(p, true));
  doc["table"] = {{"normal", vec(r.table.normal)}, {"d", r.table.d}, {"hull", hull}};
  ojson objects = ojson::array();
  for (size_t i = 0; i < r.objects.size(); ++i) {
    const ObjectModel& m = r.objects[i];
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
  doc["timings_ms"] = {{"filter", r.timings.filter_ms},
                       {"table", r.timings.table_ms},
                       {"segment", r.timings.segment_ms},
                       {"model", r.timings.model_ms},
                       {"total", r.timings.total_ms}};
  return doc;
}

PerceivedObjects objectsFromJson(const std::string& text, const std::string& source) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(ExitCode::kMalformedFile, source + ": not valid JSON (" + e.what() + ")");
  }
  if (!doc.is_object()) throw InputError(ExitCode::kInvalidContent, source + ": expected a JSON object");
  const json& format = member(doc, "format", source, "");
  if (!format.is_string() || format.get<std::string>() != "tableclear-objects/1") {
    bad(source, "format", "\"tableclear-objects/1\"");
  }
  PerceivedObjects out;
  const json& table = member(doc, "table", source, "");
  if (!table.is_object()) bad(source, "table", "an object");
  out.table.normal = readVec(member(table, "normal", source, "table."), source, "table.normal");
  const double len = out.table.normal.norm();
  if (!(len > 1e-9)) bad(source, "table.normal", "a non-zero vector");
  const json& d = member(table, "d", source, "table.");
  if (!d.is_number()) bad(source, "table.d", "a number");
  out.table.normal /= len;
  out.table.d = d.get<double>() / len;
  out.table.outline = readPoints(member(table, "hull", source, "table."), source, "table.hull");
  if (!out.table.outline.empty() && out.table.outline.size() < 3) bad(source, "table.hull", "at least 3 points");

  const json& objects = member(doc, "objects", source, "");
  if (!objects.is_array()) bad(source, "objects", "an array");
  std::set<std::string> names;
  for (size_t i = 0; i < objects.size(); ++i) {
    const std::string where = "objects[" + std::to_string(i) + "].";
    const json& o = objects[i];
    if (!o.is_object()) bad(source, where.substr(0, where.size() - 1), "an object");
    const json& name = member(o, "name", source, where);
    if (!name.is_string() || name.get<std::string>().empty()) bad(source, where + "name", "a non-empty string");
    if (!names.insert(name.get<std::string>()).second) bad(source, where + "name", "a name no other object has");
    auto points = readPoints(member(o, "top_points", source, where), source, where + "top_points");
    std::string why;
    auto model = buildObjectModel(name.get<std::string>(), std::move(points), out.table, &why);
    if (!model) {
      out.unseen.push_back(name.get<std::string>() + ": " + why);
      continue;
    }
    out.models.push_back(std::move(*model));
  }
  return out;
}

}  // namespace tableclear::cli
