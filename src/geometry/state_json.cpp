#include "tableclear/geometry/state_json.hpp"

#include <cmath>
#include <cstdlib>
#include <map>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/json_reader.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/scene_io.hpp"

namespace tableclear::geometry {
namespace {

using json = nlohmann::json;
using ojson = nlohmann::ordered_json;

ojson vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// Reads the keys of one document; every error names the source and the JSON path.
class Reader : public JsonReader {
 public:
  explicit Reader(std::string source) : JsonReader(std::move(source)) {}

  std::optional<Eigen::Vector3d> vec3(const json& o, const char* key,
                                      const std::string& where) const {
    const auto it = o.find(key);
    if (it == o.end()) return std::nullopt;
    const std::string path = where + "." + key;
    if (!it->is_array() || it->size() != 3) throw bad(path, "an array of 3 numbers");
    Eigen::Vector3d v;
    for (std::size_t i = 0; i < 3; ++i) {
      if (!(*it)[i].is_number()) throw bad(path, "an array of 3 numbers");
      v[static_cast<Eigen::Index>(i)] = (*it)[i].get<double>();
    }
    if (!v.allFinite()) throw bad(path, "finite numbers");
    return v;
  }

  std::optional<double> number(const json& o, const char* key, const std::string& where,
                               bool non_negative) const {
    const auto it = o.find(key);
    if (it == o.end()) return std::nullopt;
    const std::string path = where + "." + key;
    if (!it->is_number() || !std::isfinite(it->get<double>())) throw bad(path, "a number");
    if (non_negative && it->get<double>() < 0) throw bad(path, "a length >= 0");
    return it->get<double>();
  }

  std::optional<bool> boolean(const json& o, const char* key, const std::string& where) const {
    const auto it = o.find(key);
    if (it == o.end()) return std::nullopt;
    if (!it->is_boolean()) throw bad(where + "." + key, "true or false");
    return it->get<bool>();
  }

  std::optional<std::string> string(const json& o, const char* key,
                                    const std::string& where) const {
    const auto it = o.find(key);
    if (it == o.end()) return std::nullopt;
    if (!it->is_string()) throw bad(where.empty() ? key : where + "." + key, "a string");
    return it->get<std::string>();
  }

  /// An optional array member (absent = empty).
  json array(const json& o, const char* key, const std::string& path) const {
    const auto it = o.find(key);
    if (it == o.end()) return json::array();
    if (!it->is_array()) throw bad(path, "an array");
    return *it;
  }

  symbolic::ObjectId object(const json& v, const std::string& key) const {
    const auto it = v.is_string() ? index_.find(v.get<std::string>()) : index_.end();
    if (it == index_.end()) throw bad(key, "the name of an object");
    return it->second;
  }

  symbolic::DirectionId direction(const json& v, const std::string& key) const {
    const int d = v.is_string() ? symbolic::directionFromName(v.get<std::string>()) : -1;
    if (d < 0) throw bad(key, "\"dir1\" … \"dir4\"");
    return d;
  }

  void readObjects(const json& doc, StateDocument& out) {
    const auto it = doc.find("objects");
    if (it == doc.end() || !it->is_array()) throw bad("objects", "an array");
    if (it->size() > kMaxSceneObjects) {
      throw bad("objects", "at most " + std::to_string(kMaxSceneObjects) + " objects");
    }
    for (std::size_t i = 0; i < it->size(); ++i) {
      const json& o = (*it)[i];
      const std::string key = "objects[" + std::to_string(i) + "]";
      if (!o.is_object() || !o.contains("name") || !o["name"].is_string()) {
        throw bad(key + ".name", "a string");
      }
      const std::string name = o["name"];
      if (name.empty() || index_.count(name)) throw bad(key + ".name", "a unique non-empty name");
      if (const std::string problem = nameProblem(name); !problem.empty()) {
        throw InputError(ExitCode::kInvalidContent, source_ + ": " + key + ".name: " + problem);
      }
      symbolic::ObjectInfo info;
      info.name = name;
      info.grasp_feasible = boolean(o, "graspable", key).value_or(true);
      StateDocumentObject d;
      d.width_m = number(o, "width_m", key, false);
      if (const auto p = o.find("points"); p != o.end()) {
        if (!p->is_number_unsigned()) throw bad(key + ".points", "a count >= 0");
        d.points = p->get<std::size_t>();
      }
      d.centroid = vec3(o, "centroid", key);
      d.top_centroid = vec3(o, "top_centroid", key);
      d.axis1 = vec3(o, "axis1", key);
      d.axis2 = vec3(o, "axis2", key);
      d.size = vec3(o, "size", key);
      if (d.size && (d.size->array() < 0).any()) throw bad(key + ".size", "non-negative lengths");
      d.grasp_position = vec3(o, "grasp_position", key);
      readSingulation(o, key, info, d);
      index_[name] = static_cast<int>(out.state.objects.size());
      out.state.objects.push_back(info);
      out.objects.push_back(d);
    }
  }

  /// "ambiguous" and "singulation" of an object (state.hpp: only an ambiguous object has one).
  void readSingulation(const json& o, const std::string& key, symbolic::ObjectInfo& info,
                       StateDocumentObject& d) const {
    info.ambiguous = boolean(o, "ambiguous", key).value_or(false);
    const auto it = o.find("singulation");
    if (it == o.end()) return;
    const std::string path = key + ".singulation";
    if (!info.ambiguous) throw bad(path, "no singulation for an object that is not ambiguous");
    if (!it->is_object()) throw bad(path, "an object");
    const json& j = *it;
    info.singulate_feasible = boolean(j, "feasible", path).value_or(false);
    if (const auto c = j.find("cost"); c != j.end()) {
      if (!c->is_number_integer() || c->get<long long>() < 1 || c->get<long long>() > 1000000000)
        throw bad(path + ".cost", "an integer >= 1");
      info.singulate_cost = c->get<int>();
    }
    StateDocumentSingulation g;
    g.status = string(j, "status", path);
    if (const auto e = j.find("end"); e != j.end()) {
      if (!e->is_number_integer() || std::abs(e->get<long long>()) > 1)
        throw bad(path + ".end", "1, -1 or 0");
      g.end = e->get<int>();
    }
    g.direction = vec3(j, "direction", path);
    g.length_m = number(j, "length_m", path, true);
    g.clearance_m = number(j, "clearance_m", path, false);
    g.pushing_position = vec3(j, "pushing_position", path);
    g.part_centroid = vec3(j, "part_centroid", path);
    if (g.status || g.end || g.direction || g.length_m || g.clearance_m || g.pushing_position ||
        g.part_centroid) {
      d.singulation = std::move(g);
    }
  }

  void readFacts(const json& doc, symbolic::State& s) const {
    const auto it = doc.find("facts");
    if (it == doc.end()) return;
    const json& facts = *it;
    if (!facts.is_object()) throw bad("facts", "an object");
    auto list = [&](const char* name, std::size_t arity) {
      const std::string key = std::string("facts.") + name;
      json l = array(facts, name, key);
      for (std::size_t i = 0; i < l.size(); ++i) {
        if (!l[i].is_array() || l[i].size() != arity) {
          throw bad(key + "[" + std::to_string(i) + "]", "an array of " + std::to_string(arity));
        }
      }
      return l;
    };
    const json on = list("on", 2);
    for (std::size_t i = 0; i < on.size(); ++i) {
      const std::string k = "facts.on[" + std::to_string(i) + "]";
      s.on.push_back({object(on[i][0], k + "[0]"), object(on[i][1], k + "[1]")});
    }
    const json bg = list("block_grasp", 2);
    for (std::size_t i = 0; i < bg.size(); ++i) {
      const std::string k = "facts.block_grasp[" + std::to_string(i) + "]";
      s.block_grasp.push_back({object(bg[i][0], k + "[0]"), object(bg[i][1], k + "[1]")});
    }
    const json bp = list("block_push", 3);
    for (std::size_t i = 0; i < bp.size(); ++i) {
      const std::string k = "facts.block_push[" + std::to_string(i) + "]";
      s.block_push.push_back({object(bp[i][0], k + "[0]"), object(bp[i][1], k + "[1]"),
                              direction(bp[i][2], k + "[2]")});
    }
  }

  void readPushes(const json& doc, StateDocument& out) const {
    const json pushes = array(doc, "pushes", "pushes");
    std::map<std::pair<int, int>, std::size_t> seen;
    for (std::size_t i = 0; i < pushes.size(); ++i) {
      const json& p = pushes[i];
      const std::string k = "pushes[" + std::to_string(i) + "]";
      if (!p.is_object()) throw bad(k, "an object");
      StateDocumentPush push;
      push.object = object(p.contains("object") ? p["object"] : json(), k + ".object");
      push.dir = direction(p.contains("dir") ? p["dir"] : json(), k + ".dir");
      const auto [previous, fresh] = seen.emplace(std::make_pair(push.object, push.dir), i);
      if (!fresh) {
        throw bad(k, "one entry per object and direction (pushes[" +
                         std::to_string(previous->second) + "] is the same push)");
      }
      symbolic::ObjectInfo& info = out.state.objects[static_cast<std::size_t>(push.object)];
      const auto d = static_cast<std::size_t>(push.dir);
      if (!p.contains("cost") || !p["cost"].is_number_integer() || p["cost"].get<long long>() < 1 ||
          p["cost"].get<long long>() > 1000000000) {
        throw bad(k + ".cost", "an integer >= 1");
      }
      info.push_cost[d] = p["cost"].get<int>();
      info.push_feasible[d] = boolean(p, "feasible", k).value_or(true);
      push.direction = vec3(p, "direction", k);
      push.length_m = number(p, "length_m", k, true);
      push.clearance_m = number(p, "clearance_m", k, false);
      push.status = string(p, "status", k);
      push.pushing_position = vec3(p, "pushing_position", k);
      out.pushes.push_back(std::move(push));
    }
  }

  StateDocumentTimings readTimings(const json& doc) const {
    StateDocumentTimings t;
    const auto it = doc.find("timings_ms");
    if (it == doc.end()) return t;
    if (!it->is_object()) throw bad("timings_ms", "an object");
    for (auto [key, value] : {std::pair<const char*, double*>{"models", &t.models_ms},
                              {"on", &t.on_ms},
                              {"block_grasp", &t.block_grasp_ms},
                              {"block_push", &t.block_push_ms},
                              {"total", &t.total_ms}}) {
      if (const auto n = number(*it, key, "timings_ms", false)) *value = *n;
    }
    return t;
  }

 private:
  std::map<std::string, int> index_;
};

}  // namespace

bool operator==(const StateDocumentSingulation& a, const StateDocumentSingulation& b) {
  return a.status == b.status && a.end == b.end && a.direction == b.direction &&
         a.length_m == b.length_m && a.clearance_m == b.clearance_m &&
         a.pushing_position == b.pushing_position && a.part_centroid == b.part_centroid;
}

bool operator==(const StateDocumentObject& a, const StateDocumentObject& b) {
  return a.width_m == b.width_m && a.points == b.points && a.centroid == b.centroid &&
         a.top_centroid == b.top_centroid && a.axis1 == b.axis1 && a.axis2 == b.axis2 &&
         a.size == b.size && a.grasp_position == b.grasp_position && a.singulation == b.singulation;
}

bool operator==(const StateDocumentPush& a, const StateDocumentPush& b) {
  return a.object == b.object && a.dir == b.dir && a.direction == b.direction &&
         a.length_m == b.length_m && a.clearance_m == b.clearance_m && a.status == b.status &&
         a.pushing_position == b.pushing_position;
}

bool operator==(const StateDocumentTimings& a, const StateDocumentTimings& b) {
  return a.models_ms == b.models_ms && a.on_ms == b.on_ms && a.block_grasp_ms == b.block_grasp_ms &&
         a.block_push_ms == b.block_push_ms && a.total_ms == b.total_ms;
}

bool operator==(const StateDocument& a, const StateDocument& b) {
  return a.scene == b.scene && a.state == b.state && a.objects == b.objects &&
         a.pushes == b.pushes && a.unseen == b.unseen && a.timings == b.timings;
}

StateDocument stateDocument(const std::string& scene, const std::vector<ObjectModel>& models,
                            const StateResult& result, const std::vector<std::string>& unseen,
                            double models_ms) {
  if (models.size() != result.objects.size() || models.size() != result.state.objects.size()) {
    throw InvalidArgument("stateDocument: " + std::to_string(models.size()) + " models but " +
                          std::to_string(result.objects.size()) + " object states and " +
                          std::to_string(result.state.objects.size()) + " state objects");
  }
  StateDocument doc;
  doc.scene = scene;
  doc.state = result.state;
  for (std::size_t i = 0; i < models.size(); ++i) {
    const ObjectModel& m = models[i];
    const ObjectState& o = result.objects[i];
    StateDocumentObject d;
    d.width_m = o.grasp.width_m;
    d.points = m.top_points.size();
    d.centroid = m.centroid;
    d.top_centroid = m.top_centroid;
    d.axis1 = m.axis1;
    d.axis2 = m.axis2;
    d.size = m.box.size;
    d.grasp_position = o.grasp.pose.translation();
    if (o.ambiguous) {
      const SingulationInfo& si = o.singulation;
      d.singulation = StateDocumentSingulation{pushStatusName(si.push.status),
                                               si.end,
                                               si.push.direction,
                                               si.push.length_m,
                                               si.push.clearance_m,
                                               si.push.pushing_pose.translation(),
                                               si.part_centroid};
    }
    doc.objects.push_back(d);
    for (int k = 0; k < symbolic::kNumDirections; ++k) {
      const PushInfo& p = o.pushes[static_cast<std::size_t>(k)];
      StateDocumentPush push;
      push.object = static_cast<symbolic::ObjectId>(i);
      push.dir = k;
      push.direction = p.direction;
      push.length_m = p.length_m;
      push.clearance_m = p.clearance_m;
      push.status = pushStatusName(p.status);
      push.pushing_position = p.pushing_pose.translation();
      doc.pushes.push_back(std::move(push));
    }
  }
  doc.unseen = unseen;
  doc.timings = {models_ms, result.timings.on_ms, result.timings.block_grasp_ms,
                 result.timings.block_push_ms, models_ms + result.timings.total_ms};
  return doc;
}

std::string stateToJson(const StateDocument& document) {
  const symbolic::State& s = document.state;
  if (document.objects.size() != s.objects.size()) {
    throw InvalidArgument("stateToJson: " + std::to_string(document.objects.size()) +
                          " object summaries for " + std::to_string(s.objects.size()) + " objects");
  }
  auto name = [&](int i) { return s.objects.at(static_cast<std::size_t>(i)).name; };
  ojson doc;
  doc["format"] = "tableclear-state/1";
  doc["scene"] = document.scene;

  ojson objects = ojson::array();
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const StateDocumentObject& d = document.objects[i];
    ojson o;
    o["name"] = s.objects[i].name;
    o["graspable"] = s.objects[i].grasp_feasible;
    if (d.width_m) o["width_m"] = *d.width_m;
    if (d.points) o["points"] = *d.points;
    if (d.centroid) o["centroid"] = vec(*d.centroid);
    if (d.top_centroid) o["top_centroid"] = vec(*d.top_centroid);
    if (d.axis1) o["axis1"] = vec(*d.axis1);
    if (d.axis2) o["axis2"] = vec(*d.axis2);
    if (d.size) o["size"] = vec(*d.size);
    if (d.grasp_position) o["grasp_position"] = vec(*d.grasp_position);
    if (s.objects[i].ambiguous) o["ambiguous"] = true;
    if (s.objects[i].ambiguous && d.singulation) {
      const StateDocumentSingulation& g = *d.singulation;
      ojson j;
      j["feasible"] = s.objects[i].singulate_feasible;
      j["cost"] = s.objects[i].singulate_cost;
      if (g.status) j["status"] = *g.status;
      if (g.end) j["end"] = *g.end;
      if (g.direction) j["direction"] = vec(*g.direction);
      if (g.length_m) j["length_m"] = *g.length_m;
      if (g.clearance_m) j["clearance_m"] = *g.clearance_m;
      if (g.pushing_position) j["pushing_position"] = vec(*g.pushing_position);
      if (g.part_centroid) j["part_centroid"] = vec(*g.part_centroid);
      o["singulation"] = std::move(j);
    } else if (s.objects[i].ambiguous) {
      o["singulation"] = {{"feasible", s.objects[i].singulate_feasible},
                          {"cost", s.objects[i].singulate_cost}};
    }
    objects.push_back(std::move(o));
  }
  doc["objects"] = std::move(objects);

  ojson on = ojson::array(), bg = ojson::array(), bp = ojson::array();
  for (const auto& f : s.on) on.push_back({name(f.top), name(f.bottom)});
  for (const auto& f : s.block_grasp) bg.push_back({name(f.blocker), name(f.blocked)});
  for (const auto& f : s.block_push) {
    bp.push_back({name(f.blocker), name(f.pushed), symbolic::directionName(f.dir)});
  }
  doc["facts"] = {{"on", on}, {"block_grasp", bg}, {"block_push", bp}};

  ojson pushes = ojson::array();
  for (const StateDocumentPush& p : document.pushes) {
    const symbolic::ObjectInfo& info = s.objects.at(static_cast<std::size_t>(p.object));
    const auto d = static_cast<std::size_t>(p.dir);
    ojson j;
    j["object"] = info.name;
    j["dir"] = symbolic::directionName(p.dir);
    if (p.direction) j["direction"] = vec(*p.direction);
    if (p.length_m) j["length_m"] = *p.length_m;
    j["cost"] = info.push_cost.at(d);
    if (p.clearance_m) j["clearance_m"] = *p.clearance_m;
    j["feasible"] = info.push_feasible.at(d);
    if (p.status) j["status"] = *p.status;
    if (p.pushing_position) j["pushing_position"] = vec(*p.pushing_position);
    pushes.push_back(std::move(j));
  }
  doc["pushes"] = std::move(pushes);
  doc["unseen"] = document.unseen;
  const StateDocumentTimings& t = document.timings;
  doc["timings_ms"] = {{"models", t.models_ms},
                       {"on", t.on_ms},
                       {"block_grasp", t.block_grasp_ms},
                       {"block_push", t.block_push_ms},
                       {"total", t.total_ms}};
  return doc.dump(2) + "\n";
}

StateDocument stateFromJson(const std::string& text, const std::string& source) {
  Reader r(source);
  const json doc = r.parse(text);
  const auto format = doc.is_object() ? doc.find("format") : doc.end();
  if (!doc.is_object() || format == doc.end() || *format != "tableclear-state/1") {
    throw r.bad("format", "\"tableclear-state/1\"");
  }
  StateDocument out;
  out.scene = r.string(doc, "scene", "").value_or("");
  r.readObjects(doc, out);
  r.readFacts(doc, out.state);
  r.readPushes(doc, out);
  const json unseen = r.array(doc, "unseen", "unseen");
  for (std::size_t i = 0; i < unseen.size(); ++i) {
    if (!unseen[i].is_string()) throw r.bad("unseen[" + std::to_string(i) + "]", "a string");
    out.unseen.push_back(unseen[i].get<std::string>());
  }
  out.timings = r.readTimings(doc);
  try {
    out.state.validate();
  } catch (const InvalidArgument& e) {
    throw InputError(ExitCode::kInvalidContent, source + ": " + e.what());
  }
  out.state.canonicalize();
  return out;
}

}  // namespace tableclear::geometry
