#include "state_json.hpp"

#include <map>

#include "tableclear/core/error.hpp"

namespace tableclear::cli {
namespace {

nlohmann::ordered_json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

nlohmann::ordered_json stateToJson(const std::string& scene_name, const std::vector<ObjectModel>& models,
                           const geometry::StateResult& result,
                           const std::vector<std::string>& unseen, double models_ms) {
  const symbolic::State& s = result.state;
  auto name = [&](int i) { return s.objects[static_cast<size_t>(i)].name; };
  nlohmann::ordered_json doc;
  doc["format"] = "tableclear-state/1";
  doc["scene"] = scene_name;

  nlohmann::ordered_json objects = nlohmann::ordered_json::array();
  nlohmann::ordered_json pushes = nlohmann::ordered_json::array();
  for (size_t i = 0; i < models.size(); ++i) {
    const auto& m = models[i];
    const auto& o = result.objects[i];
    objects.push_back({{"name", m.name},
                       {"graspable", o.grasp.fits},
                       {"width_m", o.grasp.width_m},
                       {"points", m.top_points.size()},
                       {"centroid", vec(m.centroid)},
                       {"top_centroid", vec(m.top_centroid)},
                       {"axis1", vec(m.axis1)},
                       {"axis2", vec(m.axis2)},
                       {"size", vec(m.box.size)},
                       {"grasp_position", vec(o.grasp.pose.translation())}});
    for (int d = 0; d < symbolic::kNumDirections; ++d) {
      const auto& p = o.pushes[static_cast<size_t>(d)];
      pushes.push_back({{"object", m.name},
                        {"dir", symbolic::directionName(d)},
                        {"direction", vec(p.direction)},
                        {"length_m", p.length_m},
                        {"cost", p.cost},
                        {"clearance_m", p.clearance_m},
                        {"feasible", p.feasible()},
                        {"status", geometry::pushStatusName(p.status)},
                        {"pushing_position", vec(p.pushing_pose.translation())}});
    }
  }
  doc["objects"] = std::move(objects);

  nlohmann::ordered_json on = nlohmann::ordered_json::array(), bg = nlohmann::ordered_json::array(),
                 bp = nlohmann::ordered_json::array();
  for (const auto& f : s.on) on.push_back({name(f.top), name(f.bottom)});
  for (const auto& f : s.block_grasp) bg.push_back({name(f.blocker), name(f.blocked)});
  for (const auto& f : s.block_push) {
    bp.push_back({name(f.blocker), name(f.pushed), symbolic::directionName(f.dir)});
  }
  doc["facts"] = {{"on", on}, {"block_grasp", bg}, {"block_push", bp}};
  doc["pushes"] = std::move(pushes);
  doc["unseen"] = unseen;
  doc["timings_ms"] = {{"models", models_ms},
                       {"on", result.timings.on_ms},
                       {"block_grasp", result.timings.block_grasp_ms},
                       {"block_push", result.timings.block_push_ms},
                       {"total", models_ms + result.timings.total_ms}};
  return doc;
}

symbolic::State stateFromJson(const std::string& text, const std::string& source) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(ExitCode::kMalformedFile, source + ": not JSON: " + e.what());
  }
  auto bad = [&](const std::string& key, const std::string& expected) {
    return InputError(ExitCode::kInvalidContent, source + ": " + key + ": expected " + expected);
  };
  if (!doc.is_object() || doc.value("format", "") != "tableclear-state/1") {
    throw bad("format", "\"tableclear-state/1\"");
  }
  symbolic::State s;
  std::map<std::string, int> index;
  if (!doc.contains("objects") || !doc["objects"].is_array()) throw bad("objects", "an array");
  for (size_t i = 0; i < doc["objects"].size(); ++i) {
    const auto& o = doc["objects"][i];
    const std::string key = "objects[" + std::to_string(i) + "]";
    if (!o.is_object() || !o.contains("name") || !o["name"].is_string()) throw bad(key + ".name", "a string");
    const std::string name = o["name"];
    if (name.empty() || index.count(name)) throw bad(key + ".name", "a unique non-empty name");
    symbolic::ObjectInfo info;
    info.name = name;
    if (o.contains("graspable")) {
      if (!o["graspable"].is_boolean()) throw bad(key + ".graspable", "true or false");
      info.grasp_feasible = o["graspable"];
    }
    index[name] = static_cast<int>(s.objects.size());
    s.objects.push_back(info);
  }
  auto object = [&](const nlohmann::json& v, const std::string& key) {
    if (!v.is_string() || !index.count(v.get<std::string>())) throw bad(key, "the name of an object");
    return index[v.get<std::string>()];
  };
  auto direction = [&](const nlohmann::json& v, const std::string& key) {
    const int d = v.is_string() ? symbolic::directionFromName(v.get<std::string>()) : -1;
    if (d < 0) throw bad(key, "\"dir1\" … \"dir4\"");
    return d;
  };
  const nlohmann::json facts = doc.value("facts", nlohmann::json::object());
  if (!facts.is_object()) throw bad("facts", "an object");
  auto list = [&](const char* name, size_t arity) {
    const std::string key = std::string("facts.") + name;
    const nlohmann::json l = facts.value(name, nlohmann::json::array());
    if (!l.is_array()) throw bad(key, "an array");
    for (size_t i = 0; i < l.size(); ++i) {
      if (!l[i].is_array() || l[i].size() != arity) {
        throw bad(key + "[" + std::to_string(i) + "]", "an array of " + std::to_string(arity));
      }
    }
    return l;
  };
  const auto on = list("on", 2);
  for (size_t i = 0; i < on.size(); ++i) {
    const std::string k = "facts.on[" + std::to_string(i) + "]";
    s.on.push_back({object(on[i][0], k + "[0]"), object(on[i][1], k + "[1]")});
  }
  const auto bg = list("block_grasp", 2);
  for (size_t i = 0; i < bg.size(); ++i) {
    const std::string k = "facts.block_grasp[" + std::to_string(i) + "]";
    s.block_grasp.push_back({object(bg[i][0], k + "[0]"), object(bg[i][1], k + "[1]")});
  }
  const auto bp = list("block_push", 3);
  for (size_t i = 0; i < bp.size(); ++i) {
    const std::string k = "facts.block_push[" + std::to_string(i) + "]";
    s.block_push.push_back({object(bp[i][0], k + "[0]"), object(bp[i][1], k + "[1]"), direction(bp[i][2], k + "[2]")});
  }
  const nlohmann::json pushes = doc.value("pushes", nlohmann::json::array());
  if (!pushes.is_array()) throw bad("pushes", "an array");
  for (size_t i = 0; i < pushes.size(); ++i) {
    const auto& p = pushes[i];
    const std::string k = "pushes[" + std::to_string(i) + "]";
    if (!p.is_object()) throw bad(k, "an object");
    auto& info = s.objects[static_cast<size_t>(object(p.value("object", nlohmann::json()), k + ".object"))];
    const int d = direction(p.value("dir", nlohmann::json()), k + ".dir");
    if (!p.contains("cost") || !p["cost"].is_number_integer() || p["cost"].get<long long>() < 1 ||
        p["cost"].get<long long>() > 1000000000) {
      throw bad(k + ".cost", "an integer >= 1");
    }
    info.push_cost[static_cast<size_t>(d)] = p["cost"].get<int>();
    if (p.contains("feasible")) {
      if (!p["feasible"].is_boolean()) throw bad(k + ".feasible", "true or false");
      info.push_feasible[static_cast<size_t>(d)] = p["feasible"];
    }
  }
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(ExitCode::kInvalidContent, source + ": " + e.what());
  }
  s.canonicalize();
  return s;
}

}  // namespace tableclear::cli
