// The PDDL problem reader (pddl.hpp): a problem file, checked line by line, into a State.
#include <algorithm>
#include <array>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "pddl_lexer.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/symbolic/pddl.hpp"

namespace tableclear::symbolic {
namespace {

using detail::Comment;
using detail::isAsciiDigit;
using detail::Node;
using detail::parsePositiveInt;
using detail::SexpReader;
using detail::toLower;

class ProblemReader : private SexpReader {
 public:
  ProblemReader(const std::string& text, const std::string& source)
      : SexpReader(text, source, "problem") {}

  State read(ProblemInfo* info) {
    const Node root = parseTree();
    readDefine(root);
    state_.canonicalize();
    try {
      state_.validate();
    } catch (const InvalidArgument& e) {
      // Everything validate() checks is caught above with a line; this is the safety net.
      throw InputError(ExitCode::kInvalidContent,
                       source_ + ":" + std::to_string(root.line) + ": " + e.what());
    }
    if (info != nullptr) *info = info_;
    return state_;
  }

 private:
  enum class Kind { kObj, kDir };
  struct Symbol {
    Kind kind;
    int index;  ///< ObjectId or DirectionId
  };

  // --- problem structure ------------------------------------------------------------------

  void readDefine(const Node& root) {
    if (head(root, "'define'") != "define") {
      malformed(root.items[0].line,
                "unexpected token '" + root.items[0].atom + "', expected 'define'");
    }
    const Node& name = listAt(root, 1, "'(problem NAME)'");
    if (head(name, "'problem'") != "problem") {
      malformed(name.items[0].line,
                "unexpected token '" + name.items[0].atom + "', expected 'problem'");
    }
    info_.problem_name = atomAt(name, 1, "a problem name").atom;
    expectEnd(name, 2, "the problem name");

    std::map<std::string, const Node*> sections;
    for (size_t k = 2; k < root.items.size(); ++k) {
      const Node& section = listAt(root, k, "a section such as '(:init'");
      const std::string key = head(section, "a section keyword");
      static const std::set<std::string> kKnown = {":domain", ":requirements", ":objects",
                                                   ":init",   ":goal",         ":metric"};
      if (kKnown.count(key) == 0) {
        malformed(section.items[0].line, "unexpected section '" + section.items[0].atom +
                                             "', expected :domain, :objects, :init, :goal or "
                                             ":metric");
      }
      if (!sections.emplace(key, &section).second) {
        malformed(section.line, "a second (" + key + " ...) section");
      }
    }
    for (const char* required : {":domain", ":objects", ":init", ":goal"}) {
      if (sections.count(required) == 0) {
        malformed(root.end_line, std::string("missing (") + required + " ...) section");
      }
    }
    // Order matters: names must be known before init and goal refer to them, and the name
    // comments are applied last so that error messages use the names as written in the file.
    readDomain(*sections[":domain"]);
    readObjects(*sections[":objects"]);
    readInit(*sections[":init"]);
    readGoal(*sections[":goal"]);
    if (sections.count(":metric")) readMetric(*sections[":metric"]);
    applyNameComments();
  }

  // Any domain name is accepted: the thesis names its domain per run (Listing 3.2 even names one
  // that differs from Listing 3.1's), and tableclear's semantics do not depend on it. The name is
  // reported in ProblemInfo for callers that want to check it.
  void readDomain(const Node& section) {
    const Node& name = atomAt(section, 1, "the domain name");
    expectEnd(section, 2, "the domain name");
    info_.domain_name = name.atom;
  }

  void readObjects(const Node& section) {
    std::vector<const Node*> pending;  // names waiting for their "- type"
    for (size_t k = 1; k < section.items.size(); ++k) {
      const Node& item = section.items[k];
      if (item.is_list) malformed(item.line, "unexpected '(' in :objects, expected a name");
      if (item.atom != "-") {
        pending.push_back(&item);
        continue;
      }
      if (pending.empty()) malformed(item.line, "'-' without names before it");
      const Node& type = atomAt(section, ++k, "a type after '-'");
      const std::string t = toLower(type.atom);
      if (t != "obj" && t != "direction") {
        invalid(type.line, "unknown type '" + type.atom + "', expected 'obj' or 'direction'");
      }
      for (const Node* name : pending) declare(*name, t == "obj" ? Kind::kObj : Kind::kDir);
      pending.clear();
    }
    if (!pending.empty()) {
      invalid(pending.front()->line,
              "'" + pending.front()->atom + "' has no type, expected '- obj' or '- direction'");
    }
  }

  void declare(const Node& name, Kind kind) {
    const std::string key = toLower(name.atom);
    if (symbols_.count(key)) invalid(name.line, "'" + name.atom + "' is declared twice");
    if (kind == Kind::kDir) {
      const DirectionId d = directionFromName(name.atom);
      if (d < 0) invalid(name.line, "direction '" + name.atom + "', expected dir1 ... dir4");
      symbols_[key] = {Kind::kDir, d};
      return;
    }
    if (directionFromName(name.atom) >= 0) {
      invalid(name.line, "'" + name.atom + "' is a direction name and cannot be an obj");
    }
    symbols_[key] = {Kind::kObj, state_.numObjects()};
    ObjectInfo info;
    info.name = name.atom;
    state_.objects.push_back(info);
    cost_line_.emplace_back();
    singulation_.emplace_back();
  }

  int resolve(const Node& arg, Kind kind) const {
    const char* what = kind == Kind::kObj ? "an obj" : "a direction";
    if (arg.is_list) malformed(arg.line, std::string("unexpected '(', expected ") + what);
    const auto it = symbols_.find(toLower(arg.atom));
    if (it == symbols_.end()) invalid(arg.line, "unknown object '" + arg.atom + "'");
    if (it->second.kind != kind) {
      invalid(arg.line, "'" + arg.atom + "' is not " + what);
    }
    return it->second.index;
  }

  void readInit(const Node& section) {
    for (size_t k = 1; k < section.items.size(); ++k) {
      const Node& fact = listAt(section, k, "a fact '(...)'");
      const std::string pred = head(fact, "a predicate");
      if (pred == "=") {
        readAssignment(fact);
      } else {
        readFact(fact, pred);
      }
    }
    applySingulations();
    // No push-cost at all is the thesis's style (Listing 3.2: costs live in its grounded domain):
    // every push costs 1 until applyGroundedDomain says otherwise, and info says so. Some but
    // not all is an error: Fast Downward rejects an action whose cost is undefined, so such a
    // file is neither writeProblem's nor the thesis's.
    const bool any_cost = std::any_of(cost_line_.begin(), cost_line_.end(), [](const auto& lines) {
      return std::any_of(lines.begin(), lines.end(), [](int l) { return l != 0; });
    });
    info_.had_push_costs = any_cost || state_.objects.empty();
    if (!any_cost) return;
    for (ObjectId o = 0; o < state_.numObjects(); ++o) {
      for (DirectionId d = 0; d < kNumDirections; ++d) {
        if (cost_line_[static_cast<size_t>(o)][static_cast<size_t>(d)] == 0) {
          invalid(section.end_line, "missing (= (push-cost " +
                                        state_.objects[static_cast<size_t>(o)].name + " " +
                                        directionName(d) + ") N)");
        }
      }
    }
  }

  void checkArity(const Node& fact, size_t args) const {
    if (fact.items.size() != args + 1) {
      invalid(fact.line, "'" + fact.items[0].atom + "' takes " + std::to_string(args) +
                             " argument" + (args == 1 ? "" : "s") + ", got " +
                             std::to_string(fact.items.size() - 1));
    }
  }

  void checkDistinct(const Node& fact, int a, int b) const {
    if (a == b) invalid(fact.line, "'" + fact.items[0].atom + "' relates an object to itself");
  }

  void readFact(const Node& fact, const std::string& pred) {
    const auto obj = [&](size_t k) { return resolve(fact.items[k], Kind::kObj); };
    const auto dir = [&](size_t k) { return resolve(fact.items[k], Kind::kDir); };
    if (pred == "on") {
      checkArity(fact, 2);
      state_.on.push_back({obj(1), obj(2)});
      checkDistinct(fact, state_.on.back().top, state_.on.back().bottom);
    } else if (pred == "block_grasp") {
      checkArity(fact, 2);
      state_.block_grasp.push_back({obj(1), obj(2)});
      checkDistinct(fact, state_.block_grasp.back().blocker, state_.block_grasp.back().blocked);
    } else if (pred == "block_push") {
      checkArity(fact, 3);
      state_.block_push.push_back({obj(1), obj(2), dir(3)});
      checkDistinct(fact, state_.block_push.back().blocker, state_.block_push.back().pushed);
    } else if (pred == "removed") {
      checkArity(fact, 1);
      state_.removed.push_back(obj(1));
    } else if (pred == "ik_unfeasible_grasp") {
      checkArity(fact, 1);
      state_.ik_unfeasible_grasp.push_back(obj(1));
    } else if (pred == "ik_unfeasible_dir") {
      checkArity(fact, 2);
      state_.ik_unfeasible_dir.push_back({obj(1), dir(2)});
    } else if (pred == "grasp_infeasible") {
      checkArity(fact, 1);
      state_.objects[static_cast<size_t>(obj(1))].grasp_feasible = false;
    } else if (pred == "push_infeasible") {
      checkArity(fact, 2);
      const ObjectId o = obj(1);
      state_.objects[static_cast<size_t>(o)].push_feasible[static_cast<size_t>(dir(2))] = false;
    } else if (pred == "ambiguous") {
      checkArity(fact, 1);
      singulation_[static_cast<size_t>(obj(1))].ambiguous_line = fact.line;
    } else if (pred == "singulate_infeasible") {
      checkArity(fact, 1);
      singulation_[static_cast<size_t>(obj(1))].infeasible = true;
    } else if (pred == "singulated") {
      checkArity(fact, 1);
      state_.singulated.push_back(obj(1));
      singulation_[static_cast<size_t>(state_.singulated.back())].singulated_line = fact.line;
    } else if (pred == "ik_unfeasible_singulate") {
      checkArity(fact, 1);
      state_.ik_unfeasible_singulate.push_back(obj(1));
    } else {
      invalid(fact.items[0].line, "unknown predicate '" + fact.items[0].atom + "'");
    }
  }

  void readAssignment(const Node& fact) {
    if (fact.items.size() != 3) {
      invalid(fact.line, "'=' takes 2 arguments, got " + std::to_string(fact.items.size() - 1));
    }
    const Node& fn = listAt(fact, 1, "a function '(total-cost)' or '(push-cost o d)'");
    const std::string name = head(fn, "a function name");
    const Node& value = atomAt(fact, 2, "a number");
    if (name == "total-cost") {
      checkArity(fn, 0);
      if (value.atom != "0")
        invalid(value.line, "total-cost starts at '" + value.atom + "', expected 0");
      return;
    }
    if (name == "singulate-cost") {
      readSingulateCost(fact, fn, value);
      return;
    }
    if (name != "push-cost")
      invalid(fn.items[0].line, "unknown function '" + fn.items[0].atom + "'");
    checkArity(fn, 2);
    const ObjectId o = resolve(fn.items[1], Kind::kObj);
    const DirectionId d = resolve(fn.items[2], Kind::kDir);
    const int cost = parseCost(value);
    int& line = cost_line_[static_cast<size_t>(o)][static_cast<size_t>(d)];
    int& slot = state_.objects[static_cast<size_t>(o)].push_cost[static_cast<size_t>(d)];
    if (line != 0 && slot != cost) {
      invalid(fact.line, "push-cost of " + fn.items[1].atom + " " + fn.items[2].atom +
                             " is set again with another value (first on line " +
                             std::to_string(line) + ")");
    }
    line = fact.line;
    slot = cost;
  }

  int parseCost(const Node& value, const char* function = "push-cost") const {
    const std::optional<int> cost = parsePositiveInt(value.atom);
    if (!cost) {
      invalid(value.line, std::string(function) + " '" + value.atom +
                              "', expected an integer in 1 ... " +
                              std::to_string(std::numeric_limits<int>::max()));
    }
    return *cost;
  }

  void readSingulateCost(const Node& fact, const Node& fn, const Node& value) {
    checkArity(fn, 1);
    const ObjectId o = resolve(fn.items[1], Kind::kObj);
    const int cost = parseCost(value, "singulate-cost");
    Singulation& s = singulation_[static_cast<size_t>(o)];
    if (s.cost_line != 0 && s.cost != cost) {
      invalid(fact.line, "singulate-cost of " + fn.items[1].atom +
                             " is set again with another value (first on line " +
                             std::to_string(s.cost_line) + ")");
    }
    s.cost_line = fact.line;
    s.cost = cost;
  }

  // The singulation facts of each object into its ObjectInfo (state.hpp): only an ambiguous
  // object has a singulation, a cost for it, or can be singulated.
  void applySingulations() {
    for (size_t o = 0; o < singulation_.size(); ++o) {
      const Singulation& s = singulation_[o];
      ObjectInfo& info = state_.objects[o];
      const bool ambiguous = s.ambiguous_line != 0;
      if (!ambiguous && (s.cost_line != 0 || s.singulated_line != 0)) {
        invalid(s.cost_line != 0 ? s.cost_line : s.singulated_line,
                (s.cost_line != 0 ? "singulate-cost of " : "singulated ") + info.name +
                    ", which is not (ambiguous " + info.name + ")");
      }
      if (!ambiguous) continue;
      info.ambiguous = true;
      info.singulate_feasible = !s.infeasible;
      if (info.singulate_feasible && s.cost_line == 0) {
        invalid(s.ambiguous_line, "missing (= (singulate-cost " + info.name + ") N)");
      }
      info.singulate_cost = s.cost;
    }
  }

  void readGoal(const Node& section) {
    const Node& goal = listAt(section, 1, "a goal '(and (removed o) ...)'");
    expectEnd(section, 2, "the goal");
    const std::string key = head(goal, "'and' or 'removed'");
    if (key == "not" || key == "forall") {
      readQuantifiedGoal(goal, key);
      return;
    }
    std::vector<const Node*> atoms;
    if (key == "and") {
      for (size_t k = 1; k < goal.items.size(); ++k) {
        atoms.push_back(&listAt(goal, k, "'(removed o)'"));
      }
    } else {
      atoms.push_back(&goal);
    }
    // Only the objects named in the goal are in it; `(:goal (and))` means "remove nothing".
    for (ObjectInfo& info : state_.objects) info.in_goal = false;
    for (const Node* atom : atoms) {
      if (head(*atom, "'removed'") != "removed") {
        invalid(atom->line, "unsupported goal '" + atom->items[0].atom +
                                "', expected (removed o) facts under (and ...)");
      }
      checkArity(*atom, 1);
      const ObjectId o = resolve(atom->items[1], Kind::kObj);
      state_.objects[static_cast<size_t>(o)].in_goal = true;
    }
  }

  // The thesis's goal (Listing 3.2) `(not (exists (?x - obj) (not (removed ?x))))`, or its
  // equivalent `(forall (?x - obj) (removed ?x))`: every object is in the goal. Only these exact
  // shapes are read; anything else quantified is not a goal tableclear can represent.
  void readQuantifiedGoal(const Node& goal, const std::string& key) {
    const auto unsupported = [&](const Node& at) {
      invalid(at.line,
              "unsupported goal, expected (and (removed o) ...), "
              "(not (exists (?x - obj) (not (removed ?x)))) or (forall (?x - obj) (removed ?x))");
    };
    const Node* quantified = &goal;
    if (key == "not") {
      if (goal.items.size() != 2 || !goal.items[1].is_list) unsupported(goal);
      quantified = &goal.items[1];
      if (quantified->items.empty() || !isAtom(quantified->items[0], "exists")) {
        unsupported(*quantified);
      }
    }
    // quantified = (exists|forall (?x - obj) BODY)
    const Node& q = *quantified;
    if (q.items.size() != 3 || !q.items[1].is_list || !q.items[2].is_list) unsupported(q);
    const Node& vars = q.items[1];
    const bool typed_var = vars.items.size() == 3 && !vars.items[0].is_list &&
                           vars.items[0].atom.size() > 1 && vars.items[0].atom[0] == '?' &&
                           isAtom(vars.items[1], "-") && isAtom(vars.items[2], "obj");
    if (!typed_var) unsupported(vars);
    const std::string var = toLower(vars.items[0].atom);
    const Node* body = &q.items[2];
    if (key == "not") {  // (not (removed ?x))
      if (body->items.size() != 2 || !isAtom(body->items[0], "not") || !body->items[1].is_list) {
        unsupported(*body);
      }
      body = &body->items[1];
    }
    if (body->items.size() != 2 || !isAtom(body->items[0], "removed") ||
        !isAtom(body->items[1], var.c_str())) {
      unsupported(*body);
    }
    for (ObjectInfo& info : state_.objects) info.in_goal = true;
  }

  void readMetric(const Node& section) {
    const bool ok = section.items.size() == 3 && isAtom(section.items[1], "minimize") &&
                    section.items[2].is_list && section.items[2].items.size() == 1 &&
                    isAtom(section.items[2].items[0], "total-cost");
    if (!ok) invalid(section.line, "unsupported metric, expected (:metric minimize (total-cost))");
  }

  // `; object oI = NAME` restores an original name; NAME is verbatim to the end of the line
  // (trailing whitespace dropped) or a quoted string with \" \\ \xHH escapes.
  void applyNameComments() {
    std::map<ObjectId, int> renamed;  // object -> line of its comment
    for (const Comment& c : comments_) {
      std::istringstream in(c.text);
      std::string word, id, eq;
      if (!(in >> word >> id >> eq) || toLower(word) != "object" || eq != "=") continue;
      std::string rest;
      std::getline(in, rest);
      const size_t start = rest.find_first_not_of(" \t");
      rest = start == std::string::npos ? "" : rest.substr(start);
      std::string name;
      if (!rest.empty() && rest[0] == '"') {
        name = unquote(rest, c.line);
      } else {
        const size_t end = rest.find_last_not_of(" \t\r");
        name = end == std::string::npos ? "" : rest.substr(0, end + 1);
      }
      if (name.empty()) invalid(c.line, "empty original name for '" + id + "'");
      const auto it = symbols_.find(toLower(id));
      if (it == symbols_.end() || it->second.kind != Kind::kObj) {
        invalid(c.line, "name comment for unknown object '" + id + "'");
      }
      if (!renamed.emplace(it->second.index, c.line).second) {
        invalid(c.line, "second name comment for '" + id + "' (first on line " +
                            std::to_string(renamed[it->second.index]) + ")");
      }
      state_.objects[static_cast<size_t>(it->second.index)].name = name;
    }
    std::map<std::string, ObjectId> seen;
    for (ObjectId o = 0; o < state_.numObjects(); ++o) {
      const std::string& name = state_.objects[static_cast<size_t>(o)].name;
      const auto [it, fresh] = seen.emplace(name, o);
      if (!fresh) {
        const auto line = renamed.count(o) ? renamed[o] : renamed[it->second];
        invalid(line, "two objects are named \"" + name + "\"");
      }
    }
  }

  std::string unquote(const std::string& quoted, int line) const {
    std::string out;
    size_t i = 1;
    auto hex = [](char c) -> int {
      if (isAsciiDigit(c)) return c - '0';
      c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      return (c >= 'a' && c <= 'f') ? c - 'a' + 10 : -1;
    };
    while (i < quoted.size() && quoted[i] != '"') {
      if (quoted[i] != '\\') {
        out += quoted[i++];
        continue;
      }
      if (i + 1 >= quoted.size()) break;
      const char e = quoted[i + 1];
      if (e == '"' || e == '\\') {
        out += e;
        i += 2;
      } else if (e == 'x' && i + 3 < quoted.size() && hex(quoted[i + 2]) >= 0 &&
                 hex(quoted[i + 3]) >= 0) {
        out += static_cast<char>(hex(quoted[i + 2]) * 16 + hex(quoted[i + 3]));
        i += 4;
      } else {
        malformed(line, "bad escape '\\" + std::string(1, e) + "' in a quoted name");
      }
    }
    if (i >= quoted.size()) malformed(line, "unterminated quoted name");
    const size_t tail = quoted.find_first_not_of(" \t\r", i + 1);
    if (tail != std::string::npos) malformed(line, "unexpected text after the quoted name");
    return out;
  }

  std::map<std::string, Symbol> symbols_;  // lower-cased PDDL name -> object or direction
  std::vector<std::array<int, kNumDirections>> cost_line_;  // 0 = not defined yet
  /// What the problem says about each object's singulation (lines: 0 = not said).
  struct Singulation {
    int ambiguous_line = 0;
    int singulated_line = 0;
    bool infeasible = false;
    int cost_line = 0;
    int cost = 1;
  };
  std::vector<Singulation> singulation_;
  State state_;
  ProblemInfo info_;
};

}  // namespace

State readProblem(const std::string& text, const std::string& source) {
  return ProblemReader(text, source).read(nullptr);
}

State readProblem(const std::string& text, const std::string& source, ProblemInfo* info) {
  return ProblemReader(text, source).read(info);
}

}  // namespace tableclear::symbolic
