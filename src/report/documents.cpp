#include "tableclear/report/documents.hpp"

#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tableclear/core/error.hpp"

namespace tableclear::report {
namespace {

nlohmann::json parse(const std::string& text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(ExitCode::kMalformedFile, source + ": not JSON: " + e.what());
  }
}

InputError bad(const std::string& source, const std::string& key, const std::string& expected) {
  return InputError(ExitCode::kInvalidContent, source + ": " + key + ": expected " + expected);
}

Eigen::Vector3d vec3(const nlohmann::json& o, const char* key, const std::string& where, const std::string& source) {
  if (!o.contains(key) || !o[key].is_array() || o[key].size() != 3) {
    throw bad(source, where + "." + key, "an array of 3 numbers");
  }
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    if (!o[key][static_cast<std::size_t>(i)].is_number()) throw bad(source, where + "." + key, "an array of 3 numbers");
    v[i] = o[key][static_cast<std::size_t>(i)].get<double>();
  }
  if (!v.allFinite()) throw bad(source, where + "." + key, "finite numbers");
  return v;
}

}  // namespace

std::string documentFormat(const std::string& text, const std::string& source) {
  const nlohmann::json doc = parse(text, source);
  if (!doc.is_object() || !doc.contains("format") || !doc["format"].is_string()) {
    throw bad(source, "format", "a string naming the document's format (e.g. \"tableclear-state/1\")");
  }
  return doc["format"].get<std::string>();
}

StateView stateViewFromJson(const std::string& text, const std::string& source) {
  const nlohmann::json doc = parse(text, source);
  if (!doc.is_object() || doc.value("format", "") != "tableclear-state/1") {
    throw bad(source, "format", "\"tableclear-state/1\"");
  }
  StateView v;
  v.title = "state of '" + doc.value("scene", std::string("?")) + "' (" + source + ")";
  symbolic::State& s = v.state;
  std::map<std::string, int> index;
  if (!doc.contains("objects") || !doc["objects"].is_array()) throw bad(source, "objects", "an array");
  for (std::size_t i = 0; i < doc["objects"].size(); ++i) {
    const auto& o = doc["objects"][i];
    const std::string key = "objects[" + std::to_string(i) + "]";
    if (!o.is_object() || !o.contains("name") || !o["name"].is_string()) throw bad(source, key + ".name", "a string");
    const std::string name = o["name"];
    if (name.empty() || index.count(name)) throw bad(source, key + ".name", "a unique non-empty name");
    const Eigen::Vector3d centroid = vec3(o, "centroid", key, source);
    const Eigen::Vector3d a1 = vec3(o, "axis1", key, source);
    const Eigen::Vector3d a2 = vec3(o, "axis2", key, source);
    const Eigen::Vector3d size = vec3(o, "size", key, source);
    const Eigen::Vector2d u(a1.x(), a1.y()), w(a2.x(), a2.y());
    if (u.norm() < 1e-9 || w.norm() < 1e-9) throw bad(source, key + ".axis1/axis2", "directions along the table");
    if ((size.array() < 0).any()) throw bad(source, key + ".size", "non-negative lengths");
    ObjectView ov;
    ov.name = name;
    const Eigen::Vector2d c(centroid.x(), centroid.y());
    const Eigen::Vector2d un = u.normalized(), wn = w.normalized();
    const double a = 0.5 * size.x(), b = 0.5 * size.y();
    ov.outline = {c + a * un + b * wn, c - a * un + b * wn, c - a * un - b * wn, c + a * un - b * wn};
    ov.centroid = c;
    ov.top_z = o.contains("top_centroid") ? vec3(o, "top_centroid", key, source).z() : centroid.z() + 0.5 * size.z();
    ov.graspable = true;
    if (o.contains("graspable")) {
      if (!o["graspable"].is_boolean()) throw bad(source, key + ".graspable", "true or false");
      ov.graspable = o["graspable"];
    }
    if (o.contains("grasp_position")) {
      const Eigen::Vector3d g = vec3(o, "grasp_position", key, source);
      ov.grasp_xy = {g.x(), g.y()};
    } else {
      ov.grasp_xy = c;
    }
    ov.grasp_closing = wn;
    for (int d = 0; d < symbolic::kNumDirections; ++d) {
      PushView& p = ov.pushes[static_cast<std::size_t>(d)];
      p.direction = (d < 2 ? un : wn) * (d % 2 == 0 ? 1.0 : -1.0);
      p.feasible = false;  // until the document says otherwise
      p.status = "not in the document";
    }
    symbolic::ObjectInfo info;
    info.name = name;
    info.grasp_feasible = ov.graspable;
    info.push_feasible = {false, false, false, false};
    index[name] = static_cast<int>(s.objects.size());
    s.objects.push_back(info);
    v.objects.push_back(std::move(ov));
  }
  auto object = [&](const nlohmann::json& x, const std::string& key) {
    if (!x.is_string() || !index.count(x.get<std::string>())) throw bad(source, key, "the name of an object");
    return index[x.get<std::string>()];
  };
  auto direction = [&](const nlohmann::json& x, const std::string& key) {
    const int d = x.is_string() ? symbolic::directionFromName(x.get<std::string>()) : -1;
    if (d < 0) throw bad(source, key, "\"dir1\" … \"dir4\"");
    return d;
  };
  const nlohmann::json pushes = doc.value("pushes", nlohmann::json::array());
  if (!pushes.is_array()) throw bad(source, "pushes", "an array");
  for (std::size_t i = 0; i < pushes.size(); ++i) {
    const auto& p = pushes[i];
    const std::string k = "pushes[" + std::to_string(i) + "]";
    if (!p.is_object()) throw bad(source, k, "an object");
    const int o = object(p.value("object", nlohmann::json()), k + ".object");
    const int d = direction(p.value("dir", nlohmann::json()), k + ".dir");
    PushView& pv = v.objects[static_cast<std::size_t>(o)].pushes[static_cast<std::size_t>(d)];
    symbolic::ObjectInfo& info = s.objects[static_cast<std::size_t>(o)];
    if (p.contains("direction")) {
      const Eigen::Vector3d dir = vec3(p, "direction", k, source);
      if (Eigen::Vector2d(dir.x(), dir.y()).norm() > 1e-9) pv.direction = Eigen::Vector2d(dir.x(), dir.y()).normalized();
    }
    if (p.contains("length_m")) {
      if (!p["length_m"].is_number() || p["length_m"].get<double>() < 0) throw bad(source, k + ".length_m", "a length >= 0");
      pv.length_m = p["length_m"].get<double>();
    }
    if (!p.contains("cost") || !p["cost"].is_number_integer() || p["cost"].get<long long>() < 1 ||
        p["cost"].get<long long>() > 1000000000) {
      throw bad(source, k + ".cost", "an integer >= 1");
    }
    pv.cost = p["cost"].get<int>();
    info.push_cost[static_cast<std::size_t>(d)] = pv.cost;
    pv.feasible = true;
    if (p.contains("feasible")) {
      if (!p["feasible"].is_boolean()) throw bad(source, k + ".feasible", "true or false");
      pv.feasible = p["feasible"];
    }
    info.push_feasible[static_cast<std::size_t>(d)] = pv.feasible;
    pv.status = p.value("status", std::string(pv.feasible ? "feasible" : "infeasible"));
  }
  const nlohmann::json facts = doc.value("facts", nlohmann::json::object());
  if (!facts.is_object()) throw bad(source, "facts", "an object");
  auto list = [&](const char* name, std::size_t arity) {
    const std::string key = std::string("facts.") + name;
    const nlohmann::json l = facts.value(name, nlohmann::json::array());
    if (!l.is_array()) throw bad(source, key, "an array");
    for (std::size_t i = 0; i < l.size(); ++i) {
      if (!l[i].is_array() || l[i].size() != arity) {
        throw bad(source, key + "[" + std::to_string(i) + "]", "an array of " + std::to_string(arity));
      }
    }
    return l;
  };
  const auto on = list("on", 2);
  for (std::size_t i = 0; i < on.size(); ++i) {
    const std::string k = "facts.on[" + std::to_string(i) + "]";
    s.on.push_back({object(on[i][0], k + "[0]"), object(on[i][1], k + "[1]")});
  }
  const auto bg = list("block_grasp", 2);
  for (std::size_t i = 0; i < bg.size(); ++i) {
    const std::string k = "facts.block_grasp[" + std::to_string(i) + "]";
    s.block_grasp.push_back({object(bg[i][0], k + "[0]"), object(bg[i][1], k + "[1]")});
  }
  const auto bp = list("block_push", 3);
  for (std::size_t i = 0; i < bp.size(); ++i) {
    const std::string k = "facts.block_push[" + std::to_string(i) + "]";
    s.block_push.push_back(
        {object(bp[i][0], k + "[0]"), object(bp[i][1], k + "[1]"), direction(bp[i][2], k + "[2]")});
  }
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(ExitCode::kInvalidContent, source + ": " + e.what());
  }
  s.canonicalize();
  return v;
}

PlanDocument planFromJson(const std::string& text, const std::string& source, const symbolic::State& state) {
  const nlohmann::json doc = parse(text, source);
  if (!doc.is_object() || doc.value("format", "") != "tableclear-plan/1") {
    throw bad(source, "format", "\"tableclear-plan/1\"");
  }
  PlanDocument out;
  out.status = doc.value("status", std::string("solved"));
  if (doc.contains("cost") && doc["cost"].is_number_integer()) out.cost = doc["cost"].get<int>();
  if (!doc.contains("plan") || !doc["plan"].is_array()) throw bad(source, "plan", "an array of actions");
  std::map<std::string, int> index;
  for (int i = 0; i < state.numObjects(); ++i) index[state.objects[static_cast<std::size_t>(i)].name] = i;
  for (std::size_t i = 0; i < doc["plan"].size(); ++i) {
    const std::string key = "plan[" + std::to_string(i) + "]";
    const auto& a = doc["plan"][i];
    if (!a.is_string()) throw bad(source, key, "an action such as \"(grasp o1)\"");
    std::string t = a.get<std::string>();
    for (char& ch : t) {
      if (ch == '(' || ch == ')') ch = ' ';
    }
    std::istringstream in(t);
    std::string verb, obj, dir, extra;
    in >> verb >> obj >> dir >> extra;
    if (!extra.empty() || obj.empty()) throw bad(source, key, "\"(grasp NAME)\" or \"(push NAME dirK)\"");
    if (!index.count(obj)) {
      throw bad(source, key, "an object of the state (there is no '" + obj + "')");
    }
    if (verb == "grasp" && dir.empty()) {
      out.plan.push_back(symbolic::Action::grasp(index[obj]));
    } else if (verb == "push" && symbolic::directionFromName(dir) >= 0) {
      out.plan.push_back(symbolic::Action::push(index[obj], symbolic::directionFromName(dir)));
    } else {
      throw bad(source, key, "\"(grasp NAME)\" or \"(push NAME dirK)\"");
    }
  }
  return out;
}

}  // namespace tableclear::report
