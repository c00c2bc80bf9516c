#include "tableclear/symbolic/plan_json.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/json_reader.hpp"
#include "tableclear/core/error.hpp"

namespace tableclear::symbolic {
namespace {

using json = nlohmann::json;
using ojson = nlohmann::ordered_json;

/// Reads the keys of one document; every error names the source and the JSON path.
class Reader : public JsonReader {
 public:
  Reader(std::string source, const State& state) : JsonReader(std::move(source)) {
    for (int i = 0; i < state.numObjects(); ++i) {
      index_[state.objects[static_cast<std::size_t>(i)].name] = i;
    }
  }

  ObjectId object(const std::string& name, const std::string& key) const {
    const auto it = index_.find(name);
    if (it == index_.end()) throw bad(key, "an object of the state (there is no '" + name + "')");
    return it->second;
  }

  /// "(grasp NAME)", "(push NAME dirK)" or "(singulate NAME)".
  Action action(const json& a, const std::string& key) const {
    static const char* kExpected = "\"(grasp NAME)\", \"(push NAME dirK)\" or \"(singulate NAME)\"";
    if (!a.is_string()) throw bad(key, "an action such as \"(grasp o1)\"");
    std::string t = a.get<std::string>();
    for (char& ch : t) {
      if (ch == '(' || ch == ')') ch = ' ';
    }
    std::istringstream in(t);
    std::string verb, obj, dir, extra;
    in >> verb >> obj >> dir >> extra;
    if (!extra.empty() || obj.empty()) throw bad(key, kExpected);
    const ObjectId o = object(obj, key);
    if (verb == "grasp" && dir.empty()) return Action::grasp(o);
    if (verb == "singulate" && dir.empty()) return Action::singulate(o);
    if (verb == "push" && directionFromName(dir) >= 0)
      return Action::push(o, directionFromName(dir));
    throw bad(key, kExpected);
  }

  std::vector<ObjectId> names(const json& doc, const char* key) const {
    std::vector<ObjectId> out;
    const auto it = doc.find(key);
    if (it == doc.end()) return out;
    if (!it->is_array()) throw bad(key, "an array of object names");
    for (std::size_t i = 0; i < it->size(); ++i) {
      const std::string k = std::string(key) + "[" + std::to_string(i) + "]";
      if (!(*it)[i].is_string()) throw bad(k, "an object name");
      out.push_back(object((*it)[i].get<std::string>(), k));
    }
    return out;
  }

  std::vector<Backtrack> backtracks(const json& doc) const {
    std::vector<Backtrack> out;
    const auto it = doc.find("backtracks");
    if (it == doc.end()) return out;
    if (!it->is_array()) throw bad("backtracks", "an array");
    for (std::size_t i = 0; i < it->size(); ++i) {
      const json& b = (*it)[i];
      const std::string k = "backtracks[" + std::to_string(i) + "]";
      if (!b.is_object()) throw bad(k, "an object {\"action\": …, \"why\": …}");
      Backtrack x;
      x.action = action(b.contains("action") ? b["action"] : json(), k + ".action");
      if (!b.contains("why") || !b["why"].is_string()) throw bad(k + ".why", "a string");
      x.reason = b["why"].get<std::string>();
      out.push_back(std::move(x));
    }
    return out;
  }

 private:
  std::map<std::string, int> index_;
};

}  // namespace

bool operator==(const PlanDocumentBacktracking& a, const PlanDocumentBacktracking& b) {
  const auto same = [](const Backtrack& x, const Backtrack& y) {
    return x.action == y.action && x.reason == y.reason;
  };
  return std::equal(a.backtracks.begin(), a.backtracks.end(), b.backtracks.begin(),
                    b.backtracks.end(), same) &&
         a.unactionable == b.unactionable && a.uncleared == b.uncleared;
}

bool operator==(const PlanDocument& a, const PlanDocument& b) {
  return a.status == b.status && a.cost == b.cost && a.plan == b.plan && a.expanded == b.expanded &&
         a.time_ms == b.time_ms && a.planner == b.planner && a.message == b.message &&
         a.backtracking == b.backtracking;
}

PlanDocument planDocument(const PlanResult& result, const std::string& planner) {
  PlanDocument doc;
  doc.status = result.status;
  doc.cost = result.cost;
  doc.plan = result.plan;
  doc.expanded = result.expanded;
  doc.time_ms = result.time_ms;
  doc.planner = planner;
  doc.message = result.message;
  return doc;
}

std::string planToJson(const PlanDocument& document, const State& state) {
  ojson doc;
  doc["format"] = "tableclear-plan/1";
  doc["status"] = planStatusName(document.status);
  doc["cost"] = document.cost;
  ojson steps = ojson::array();
  for (const auto& a : document.plan) steps.push_back(toString(a, state));
  doc["plan"] = steps;
  doc["expanded"] = document.expanded;
  doc["time_ms"] = document.time_ms;
  doc["planner"] = document.planner;
  if (!document.message.empty()) doc["message"] = document.message;
  if (document.backtracking) {
    ojson b = ojson::array();
    for (const auto& x : document.backtracking->backtracks) {
      b.push_back({{"action", toString(x.action, state)}, {"why", x.reason}});
    }
    doc["backtracks"] = b;
    auto names = [&](const std::vector<ObjectId>& ids) {
      ojson out = ojson::array();
      for (auto o : ids) out.push_back(state.objects.at(static_cast<std::size_t>(o)).name);
      return out;
    };
    doc["unactionable"] = names(document.backtracking->unactionable);
    doc["uncleared"] = names(document.backtracking->uncleared);
  }
  return doc.dump(2) + "\n";
}

PlanDocument planFromJson(const std::string& text, const std::string& source, const State& state) {
  const Reader r(source, state);
  const json doc = r.parse(text);
  const auto format = doc.is_object() ? doc.find("format") : doc.end();
  if (!doc.is_object() || format == doc.end() || *format != "tableclear-plan/1") {
    throw r.bad("format", "\"tableclear-plan/1\"");
  }
  PlanDocument out;
  if (const auto it = doc.find("status"); it != doc.end()) {
    bool known = false;
    for (PlanStatus s : {PlanStatus::kSolved, PlanStatus::kUnsolvable, PlanStatus::kTimeout}) {
      if (*it == planStatusName(s)) out.status = s, known = true;
    }
    if (!known) throw r.bad("status", "\"solved\", \"unsolvable\" or \"timeout\"");
  }
  if (const auto it = doc.find("cost"); it != doc.end()) {
    if (!it->is_number_integer() || it->get<long long>() < 0 || it->get<long long>() > 2000000000) {
      throw r.bad("cost", "an integer >= 0");
    }
    out.cost = it->get<int>();
  }
  const auto plan = doc.find("plan");
  if (plan == doc.end() || !plan->is_array()) throw r.bad("plan", "an array of actions");
  for (std::size_t i = 0; i < plan->size(); ++i) {
    out.plan.push_back(r.action((*plan)[i], "plan[" + std::to_string(i) + "]"));
  }
  if (const auto it = doc.find("expanded"); it != doc.end()) {
    if (!it->is_number_integer() || it->get<std::int64_t>() < 0) {
      throw r.bad("expanded", "an integer >= 0");
    }
    out.expanded = it->get<std::int64_t>();
  }
  if (const auto it = doc.find("time_ms"); it != doc.end()) {
    if (!it->is_number() || !std::isfinite(it->get<double>())) throw r.bad("time_ms", "a number");
    out.time_ms = it->get<double>();
  }
  for (auto [key, value] :
       {std::pair<const char*, std::string*>{"planner", &out.planner}, {"message", &out.message}}) {
    const auto it = doc.find(key);
    if (it == doc.end()) continue;
    if (!it->is_string()) throw r.bad(key, "a string");
    *value = it->get<std::string>();
  }
  if (doc.contains("backtracks") || doc.contains("unactionable") || doc.contains("uncleared")) {
    PlanDocumentBacktracking b;
    b.backtracks = r.backtracks(doc);
    b.unactionable = r.names(doc, "unactionable");
    b.uncleared = r.names(doc, "uncleared");
    out.backtracking = std::move(b);
  }
  return out;
}

}  // namespace tableclear::symbolic
