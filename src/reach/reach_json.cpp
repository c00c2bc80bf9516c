#include "tableclear/reach/reach_json.hpp"

#include <cmath>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/json_reader.hpp"
#include "tableclear/core/error.hpp"

namespace tableclear::reach {
namespace {

using json = nlohmann::json;
using ojson = nlohmann::ordered_json;

ojson actionToJson(const ReachDocumentAction& a) {
  ojson j;
  if (!a.exists) {
    j["exists"] = false;
    return j;
  }
  j["exists"] = true;
  j["reachable"] = a.reachable;
  if (a.reachable) j["flipped"] = a.flipped;
  if (!a.reachable) j["why"] = a.why;
  j["waypoints"] = a.waypoints;
  j["ik_ms"] = a.ik_ms;
  return j;
}

/// Reads the keys of one document; every error names the source and the JSON path.
class Reader : public JsonReader {
 public:
  explicit Reader(std::string source) : JsonReader(std::move(source)) {}

  static std::string path(const std::string& where, const char* key) {
    return where.empty() ? std::string(key) : where + "." + key;
  }

  const json& member(const json& o, const char* key, const std::string& where) const {
    const auto it = o.find(key);
    if (it == o.end()) throw bad(path(where, key), "a value (the key is missing)");
    return *it;
  }

  bool boolean(const json& o, const char* key, const std::string& where) const {
    const json& v = member(o, key, where);
    if (!v.is_boolean()) throw bad(path(where, key), "true or false");
    return v.get<bool>();
  }

  double number(const json& o, const char* key, const std::string& where) const {
    const json& v = member(o, key, where);
    if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0) {
      throw bad(path(where, key), "a number >= 0");
    }
    return v.get<double>();
  }

  std::string string(const json& o, const char* key, const std::string& where) const {
    const json& v = member(o, key, where);
    if (!v.is_string()) throw bad(path(where, key), "a string");
    return v.get<std::string>();
  }

  ReachDocumentAction action(const json& j, const std::string& where) const {
    if (!j.is_object()) throw bad(where, "an object");
    ReachDocumentAction a;
    a.exists = boolean(j, "exists", where);
    if (!a.exists) return a;
    a.reachable = boolean(j, "reachable", where);
    if (a.reachable) a.flipped = boolean(j, "flipped", where);
    if (!a.reachable) a.why = string(j, "why", where);
    const json& n = member(j, "waypoints", where);
    if (!n.is_number_unsigned()) throw bad(where + ".waypoints", "a count >= 0");
    a.waypoints = n.get<std::size_t>();
    a.ik_ms = number(j, "ik_ms", where);
    return a;
  }

  ReachDocumentObject object(const json& o, const std::string& where) const {
    if (!o.is_object()) throw bad(where, "an object");
    ReachDocumentObject out;
    out.name = string(o, "name", where);
    if (out.name.empty()) throw bad(where + ".name", "a non-empty string");
    out.grasp = action(member(o, "grasp", where), where + ".grasp");
    const json& pushes = member(o, "pushes", where);
    if (!pushes.is_array() || pushes.size() != out.pushes.size()) {
      throw bad(where + ".pushes", "an array of 4 pushes (dir1 … dir4)");
    }
    for (std::size_t d = 0; d < out.pushes.size(); ++d) {
      const std::string k = where + ".pushes[" + std::to_string(d) + "]";
      out.pushes[d] = action(pushes[d], k);
      const char* dir = symbolic::directionName(static_cast<symbolic::DirectionId>(d));
      if (member(pushes[d], "dir", k) != dir) throw bad(k + ".dir", "\"" + std::string(dir) + "\"");
    }
    return out;
  }
};

}  // namespace

bool operator==(const ReachDocumentAction& a, const ReachDocumentAction& b) {
  return a.exists == b.exists && a.reachable == b.reachable && a.flipped == b.flipped &&
         a.why == b.why && a.waypoints == b.waypoints && a.ik_ms == b.ik_ms;
}

bool operator==(const ReachDocumentObject& a, const ReachDocumentObject& b) {
  return a.name == b.name && a.grasp == b.grasp && a.pushes == b.pushes;
}

bool operator==(const ReachDocument& a, const ReachDocument& b) {
  return a.scene == b.scene && a.objects == b.objects && a.ik_ms_total == b.ik_ms_total;
}

ReachDocumentAction reachDocumentAction(const ActionReach& reach, std::size_t waypoints) {
  ReachDocumentAction a;
  a.exists = true;
  a.reachable = reach.reachable;
  if (reach.reachable) a.flipped = reach.flipped;
  if (!reach.reachable) a.why = reach.why;
  a.waypoints = waypoints;
  a.ik_ms = reach.time_ms;
  return a;
}

std::string reachToJson(const ReachDocument& document) {
  ojson objects = ojson::array();
  for (const ReachDocumentObject& o : document.objects) {
    ojson entry;
    entry["name"] = o.name;
    entry["grasp"] = actionToJson(o.grasp);
    ojson pushes = ojson::array();
    for (std::size_t d = 0; d < o.pushes.size(); ++d) {
      ojson j = actionToJson(o.pushes[d]);
      j["dir"] = symbolic::directionName(static_cast<symbolic::DirectionId>(d));
      pushes.push_back(std::move(j));
    }
    entry["pushes"] = std::move(pushes);
    objects.push_back(std::move(entry));
  }
  ojson doc;
  doc["format"] = "tableclear-reach/1";
  doc["scene"] = document.scene;
  doc["objects"] = std::move(objects);
  doc["ik_ms_total"] = document.ik_ms_total;
  return doc.dump(2) + "\n";
}

ReachDocument reachFromJson(const std::string& text, const std::string& source) {
  const Reader r(source);
  const json doc = r.parse(text);
  const auto format = doc.is_object() ? doc.find("format") : doc.end();
  if (!doc.is_object() || format == doc.end() || *format != "tableclear-reach/1") {
    throw r.bad("format", "\"tableclear-reach/1\"");
  }
  ReachDocument out;
  out.scene = r.string(doc, "scene", "");
  const auto objects = doc.find("objects");
  if (objects == doc.end() || !objects->is_array()) throw r.bad("objects", "an array");
  for (std::size_t i = 0; i < objects->size(); ++i) {
    out.objects.push_back(r.object((*objects)[i], "objects[" + std::to_string(i) + "]"));
  }
  out.ik_ms_total = r.number(doc, "ik_ms_total", "");
  return out;
}

}  // namespace tableclear::reach
