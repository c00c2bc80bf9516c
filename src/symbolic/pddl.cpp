#include "tableclear/symbolic/pddl.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "tableclear/core/error.hpp"

namespace tableclear::symbolic {

namespace {

constexpr const char* kDomainName = "table-clearing";

// The domain is fixed text (only problems change per observation). Deletes are unconditional:
// deleting a fact that is false is a no-op in PDDL, so the thesis's `when` wrappers are not needed
// and the translator has fewer conditional effects to compile away.
constexpr const char* kDomainText =
    R"(; Table-clearing domain (thesis §3.4, DESIGN.md "Actions"), written by tableclear.
(define (domain table-clearing)
  (:requirements :adl :action-costs)
  (:types obj direction)
  (:predicates
    (on ?a - obj ?b - obj)
    (block_grasp ?x - obj ?o - obj)
    (block_push ?x - obj ?o - obj ?d - direction)
    (removed ?o - obj)
    (ik_unfeasible_grasp ?o - obj)
    (ik_unfeasible_dir ?o - obj ?d - direction)
    (grasp_infeasible ?o - obj)
    (push_infeasible ?o - obj ?d - direction)
    (ambiguous ?o - obj)
    (singulated ?o - obj)
    (singulate_infeasible ?o - obj)
    (ik_unfeasible_singulate ?o - obj)
  )
  (:functions
    (total-cost) - number
    (push-cost ?o - obj ?d - direction) - number
    (singulate-cost ?o - obj) - number
  )

  (:action grasp
    :parameters (?o - obj)
    :precondition (and
      (not (removed ?o))
      (not (grasp_infeasible ?o))
      (or (not (ambiguous ?o)) (singulated ?o))
      (not (ik_unfeasible_grasp ?o))
      (not (exists (?x - obj) (on ?x ?o)))
      (not (exists (?x - obj) (block_grasp ?x ?o)))
    )
    :effect (and
      (removed ?o)
      (forall (?x - obj)
        (and
          (not (on ?o ?x))
          (not (block_grasp ?o ?x))
          (forall (?d - direction) (not (block_push ?o ?x ?d)))
        )
      )
      (increase (total-cost) 1)
    )
  )

  (:action push
    :parameters (?o - obj ?d - direction)
    :precondition (and
      (not (removed ?o))
      (not (push_infeasible ?o ?d))
      (not (ik_unfeasible_dir ?o ?d))
      (not (exists (?x - obj) (block_push ?x ?o ?d)))
      (not (exists (?x - obj) (on ?x ?o)))
      (not (exists (?x - obj) (on ?o ?x)))
    )
    :effect (and
      (not (ik_unfeasible_grasp ?o))
      (forall (?e - direction) (not (ik_unfeasible_dir ?o ?e)))
      (forall (?x - obj)
        (and
          (not (block_grasp ?o ?x))
          (not (block_grasp ?x ?o))
          (forall (?e - direction)
            (and
              (not (block_push ?o ?x ?e))
              (not (block_push ?x ?o ?e))
            )
          )
        )
      )
      (increase (total-cost) (push-cost ?o ?d))
    )
  )

  (:action singulate
    :parameters (?o - obj)
    :precondition (and
      (not (removed ?o))
      (ambiguous ?o)
      (not (singulated ?o))
      (not (singulate_infeasible ?o))
      (not (ik_unfeasible_singulate ?o))
      (not (exists (?x - obj) (on ?x ?o)))
      (not (exists (?x - obj) (on ?o ?x)))
    )
    :effect (and
      (singulated ?o)
      (not (ik_unfeasible_grasp ?o))
      (not (ik_unfeasible_singulate ?o))
      (forall (?e - direction) (not (ik_unfeasible_dir ?o ?e)))
      (forall (?x - obj)
        (and
          (not (block_grasp ?o ?x))
          (not (block_grasp ?x ?o))
          (forall (?e - direction)
            (and
              (not (block_push ?o ?x ?e))
              (not (block_push ?x ?o ?e))
            )
          )
        )
      )
      (increase (total-cost) (singulate-cost ?o))
    )
  )
)
)";

std::string toLower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool isAsciiLetter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool isAsciiDigit(char c) { return c >= '0' && c <= '9'; }

// The rule of pddl.hpp: a letter, then letters, digits, '-' or '_'. ASCII only, because
// std::isalpha would accept locale-dependent bytes that other planners reject.
bool isPddlName(const std::string& s) {
  if (s.empty() || !isAsciiLetter(s[0])) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return isAsciiLetter(c) || isAsciiDigit(c) || c == '-' || c == '_';
  });
}

std::string sanitizeProblemName(const std::string& name) {
  std::string out;
  for (char c : name) out += (isAsciiLetter(c) || isAsciiDigit(c) || c == '-') ? c : '_';
  if (out.empty()) return kDomainName;
  if (!isAsciiLetter(out[0])) out = "p_" + out;
  return out;
}

// Original names go into `; object oI = NAME` comments. A name that a comment line could not
// carry verbatim (control characters, edge whitespace, a leading quote) is written as a quoted,
// escaped string so that readProblem restores it byte for byte.
bool needsQuoting(const std::string& name) {
  if (name.empty() || name.front() == '"') return true;
  auto edgeSpace = [](char c) { return c == ' ' || c == '\t'; };
  if (edgeSpace(name.front()) || edgeSpace(name.back())) return true;
  return std::any_of(name.begin(), name.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u < 0x20 || u == 0x7f;
  });
}

std::string quoteName(const std::string& name) {
  static const char* kHex = "0123456789abcdef";
  std::string out = "\"";
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 0xf];
    } else {
      out += c;
    }
  }
  out += '"';
  return out;
}

// ---------------------------------------------------------------------------------------------
// Reading: tokenizer -> s-expression tree -> State.

// Costs are plain decimal integers in 1 ... INT_MAX ("1.5", "+3", "-2", "0" are not).
std::optional<int> parsePositiveInt(const std::string& s) {
  if (s.empty() || s.size() > 10 || !std::all_of(s.begin(), s.end(), isAsciiDigit)) {
    return std::nullopt;
  }
  const long long v = std::stoll(s);
  if (v < 1 || v > std::numeric_limits<int>::max()) return std::nullopt;
  return static_cast<int>(v);
}

struct Node {
  bool is_list = false;
  std::string atom;  ///< original spelling, for atoms
  std::vector<Node> items;
  int line = 0;      ///< line of the atom or of the '('
  int end_line = 0;  ///< line of the ')' for lists
};

struct Comment {
  std::string text;  ///< after the ';', up to the end of the line
  int line = 0;
};

// Real problems nest four deep; the cap keeps Node's recursive destructor far from the stack
// limit on hostile input such as a file of a million '('.
constexpr int kMaxDepth = 32;

// The tokenizer, the s-expression tree and the error helpers, shared by the problem and the
// domain reader so that both report "SOURCE:LINE: ..." the same way. `kind` ("problem" or
// "domain") only words the messages.
class SexpReader {
 public:
  SexpReader(const std::string& text, const std::string& source, const char* kind)
      : text_(text), source_(source), kind_(kind) {}

 protected:
  [[noreturn]] void malformed(int line, const std::string& what) const {
    throw InputError(ExitCode::kMalformedFile, source_ + ":" + std::to_string(line) + ": " + what);
  }
  [[noreturn]] void invalid(int line, const std::string& what) const {
    throw InputError(ExitCode::kInvalidContent, source_ + ":" + std::to_string(line) + ": " + what);
  }

  // --- tokenizer + tree -------------------------------------------------------------------

  Node parseTree() {
    std::vector<Node> stack;  // open lists; stack.back() receives new items
    std::optional<Node> root;
    int line = 1;
    int last_line = 1;  // of the last token or comment: where an unexpected end of file is
    size_t i = 0;
    const size_t n = text_.size();
    auto addItem = [&](Node node) {
      if (!stack.empty()) {
        stack.back().items.push_back(std::move(node));
      } else if (root) {
        malformed(node.line,
                  "unexpected " + describe(node) + " after the end of the " + std::string(kind_));
      } else if (!node.is_list) {
        malformed(node.line, "unexpected token '" + node.atom + "', expected '(define'");
      } else {
        root = std::move(node);
      }
    };
    while (i < n) {
      const char c = text_[i];
      if (c != '\n' && !std::isspace(static_cast<unsigned char>(c))) last_line = line;
      if (c == '\n') {
        ++line;
        ++i;
      } else if (c == ';') {
        const size_t end = text_.find('\n', i);
        const size_t stop = end == std::string::npos ? n : end;
        comments_.push_back({text_.substr(i + 1, stop - i - 1), line});
        i = stop;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++i;
      } else if (c == '(') {
        if (root && stack.empty()) {
          malformed(line, "unexpected '(' after the end of the " + std::string(kind_));
        }
        if (static_cast<int>(stack.size()) >= kMaxDepth) {
          malformed(line, "lists nested deeper than " + std::to_string(kMaxDepth));
        }
        Node list;
        list.is_list = true;
        list.line = line;
        stack.push_back(std::move(list));
        ++i;
      } else if (c == ')') {
        if (stack.empty()) malformed(line, "unexpected ')' without a matching '('");
        Node list = std::move(stack.back());
        stack.pop_back();
        list.end_line = line;
        addItem(std::move(list));
        ++i;
      } else {
        size_t j = i;
        while (j < n && text_[j] != '(' && text_[j] != ')' && text_[j] != ';' &&
               !std::isspace(static_cast<unsigned char>(text_[j]))) {
          ++j;
        }
        Node atom;
        atom.atom = text_.substr(i, j - i);
        atom.line = line;
        addItem(std::move(atom));
        i = j;
      }
    }
    if (!stack.empty()) {
      malformed(last_line, "unexpected end of file: the '(' opened on line " +
                               std::to_string(stack.back().line) + " is not closed");
    }
    if (!root)
      malformed(last_line, "unexpected end of file: expected '(define (" + std::string(kind_) +
                               " NAME) ...)'");
    return std::move(*root);
  }

  static std::string describe(const Node& node) {
    return node.is_list ? std::string("'('") : "token '" + node.atom + "'";
  }

  static bool isAtom(const Node& node, const char* lower_text) {
    return !node.is_list && toLower(node.atom) == lower_text;
  }

  // The head keyword of a list, lower-cased; a list with no head or a list head is malformed.
  std::string head(const Node& list, const std::string& expected) const {
    if (list.items.empty()) malformed(list.line, "empty list, expected " + expected);
    if (list.items[0].is_list)
      malformed(list.items[0].line, "unexpected '(', expected " + expected);
    return toLower(list.items[0].atom);
  }

  const Node& atomAt(const Node& list, size_t k, const std::string& expected) const {
    if (k >= list.items.size()) malformed(list.end_line, "unexpected ')', expected " + expected);
    if (list.items[k].is_list)
      malformed(list.items[k].line, "unexpected '(', expected " + expected);
    return list.items[k];
  }

  const Node& listAt(const Node& list, size_t k, const std::string& expected) const {
    if (k >= list.items.size()) malformed(list.end_line, "unexpected ')', expected " + expected);
    if (!list.items[k].is_list) {
      malformed(list.items[k].line,
                "unexpected token '" + list.items[k].atom + "', expected " + expected);
    }
    return list.items[k];
  }

  void expectEnd(const Node& list, size_t k, const std::string& after) const {
    if (k < list.items.size()) {
      malformed(list.items[k].line, "unexpected " + describe(list.items[k]) + " after " + after);
    }
  }

  const std::string& text_;
  std::string source_;  // a copy: callers pass temporaries such as "<pddl>"
  const char* kind_;
  std::vector<Comment> comments_;
};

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
    } catch (const std::invalid_argument& e) {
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

// Reads a domain file only for what tableclear takes from it: which grounded actions exist and
// what they cost. Preconditions and effects are checked for syntax only; their meaning is
// DESIGN.md's, whatever the file says.
class DomainReader : private SexpReader {
 public:
  DomainReader(const std::string& text, const std::string& source)
      : SexpReader(text, source, "domain") {}

  struct ActionDef {
    const Node* name = nullptr;
    const Node* parameters = nullptr;  ///< the list after :parameters; null when absent
    const Node* effect = nullptr;      ///< null when absent
    bool lifted() const { return parameters != nullptr && !parameters->items.empty(); }
  };

  /// Parses the structure; throws kMalformedFile on syntax errors.
  void parse() {
    root_ = parseTree();
    if (head(root_, "'define'") != "define") {
      malformed(root_.items[0].line,
                "unexpected token '" + root_.items[0].atom + "', expected 'define'");
    }
    const Node& name = listAt(root_, 1, "'(domain NAME)'");
    if (head(name, "'domain'") != "domain") {
      malformed(name.items[0].line,
                "unexpected token '" + name.items[0].atom + "', expected 'domain'");
    }
    name_ = atomAt(name, 1, "a domain name").atom;
    expectEnd(name, 2, "the domain name");
    std::set<std::string> seen;
    for (size_t k = 2; k < root_.items.size(); ++k) {
      const Node& section = listAt(root_, k, "a section such as '(:action'");
      const std::string key = head(section, "a section keyword");
      if (key == ":action") {
        actions_.push_back(readAction(section));
        continue;
      }
      static const std::set<std::string> kKnown = {":requirements", ":types", ":constants",
                                                   ":predicates", ":functions"};
      if (kKnown.count(key) == 0) {
        malformed(section.items[0].line,
                  "unexpected section '" + section.items[0].atom +
                      "', expected :requirements, :types, :constants, :predicates, :functions "
                      "or :action");
      }
      if (!seen.insert(key).second) malformed(section.line, "a second (" + key + " ...) section");
    }
  }

  /// tableclear's own lifted domain (writeDomain): named table-clearing, with exactly the
  /// actions grasp, push and singulate (or grasp and push, before issue 17), all with
  /// parameters.
  bool isOwnLiftedDomain() const {
    if (toLower(name_) != kDomainName) return false;
    std::set<std::string> names;
    for (const ActionDef& a : actions_) {
      if (!a.lifted()) return false;
      names.insert(toLower(a.name->atom));
    }
    if (names.size() != actions_.size()) return false;
    return names == std::set<std::string>{"grasp", "push"} ||
           names == std::set<std::string>{"grasp", "push", "singulate"};
  }

  bool isGrounded() const {
    return !actions_.empty() && std::none_of(actions_.begin(), actions_.end(),
                                             [](const ActionDef& a) { return a.lifted(); });
  }

  /// Applies the grounded actions to `state` (see pddl.hpp). Strong guarantee: `state` is
  /// unchanged when this throws.
  void apply(State& state) const {
    if (isOwnLiftedDomain()) return;
    std::map<std::string, ObjectId> objects;  // lower-cased PDDL name -> object
    const std::vector<std::string> names = pddlObjectNames(state);
    for (size_t i = 0; i < names.size(); ++i) {
      objects[toLower(names[i])] = static_cast<ObjectId>(i);
    }
    State out = state;
    std::vector<int> grasp_line(names.size(), 0);  // 0 = no action seen yet
    std::vector<std::array<int, kNumDirections>> push_line(names.size(), {0, 0, 0, 0});
    for (const ActionDef& a : actions_) {
      const Node& name = *a.name;
      if (a.lifted()) {
        invalid(name.line, "action '" + name.atom +
                               "' has parameters; expected a grounded domain (grasp-OBJ, "
                               "push-OBJ-dirK with ':parameters ()') or tableclear's own domain");
      }
      const std::string lower = toLower(name.atom);
      const bool is_grasp = lower.rfind("grasp-", 0) == 0;
      const bool is_push = lower.rfind("push-", 0) == 0;
      if (!is_grasp && !is_push) {
        invalid(name.line, "action '" + name.atom + "', expected grasp-OBJ or push-OBJ-dirK");
      }
      // Object names may contain '-', so the direction is what follows the last '-'.
      std::string object = lower.substr(is_grasp ? 6 : 5);
      DirectionId dir = 0;
      if (is_push) {
        const size_t dash = object.rfind('-');
        dir = dash == std::string::npos ? -1 : directionFromName(object.substr(dash + 1));
        if (dir < 0) {
          invalid(name.line, "action '" + name.atom + "' names no direction dir1 ... dir4");
        }
        object.resize(dash);
      }
      const auto it = objects.find(object);
      if (it == objects.end()) {
        invalid(name.line, "action '" + name.atom + "' names unknown object '" +
                               name.atom.substr(is_grasp ? 6 : 5, object.size()) + "'");
      }
      const auto o = static_cast<size_t>(it->second);
      int& line = is_grasp ? grasp_line[o] : push_line[o][static_cast<size_t>(dir)];
      if (line != 0) {
        invalid(name.line, "action '" + name.atom + "' is defined twice (first on line " +
                               std::to_string(line) + ")");
      }
      line = name.line;
      const int cost = constantCost(a);
      if (is_grasp && cost != 1) {
        // State has no grasp cost: tableclear's grasps cost 1, as the thesis's do.
        invalid(name.line, "action '" + name.atom + "' costs " + std::to_string(cost) +
                               "; grasps cost 1 in tableclear");
      }
      if (is_push) out.objects[o].push_cost[static_cast<size_t>(dir)] = cost;
    }
    // The thesis writes no action that cannot be executed, so a missing one is infeasible. Flags
    // are only ever cleared: a problem's own grasp_infeasible/push_infeasible facts stay.
    for (size_t o = 0; o < names.size(); ++o) {
      if (grasp_line[o] == 0) out.objects[o].grasp_feasible = false;
      for (size_t d = 0; d < kNumDirections; ++d) {
        if (push_line[o][d] == 0) out.objects[o].push_feasible[d] = false;
      }
    }
    state = std::move(out);
  }

 private:
  ActionDef readAction(const Node& section) {
    ActionDef a;
    a.name = &atomAt(section, 1, "an action name");
    std::set<std::string> keys;
    for (size_t k = 2; k < section.items.size(); k += 2) {
      const Node& key = atomAt(section, k, "':parameters', ':precondition' or ':effect'");
      const std::string lower = toLower(key.atom);
      if (lower != ":parameters" && lower != ":precondition" && lower != ":effect") {
        malformed(key.line, "unexpected token '" + key.atom +
                                "', expected ':parameters', ':precondition' or ':effect'");
      }
      if (!keys.insert(lower).second) malformed(key.line, "a second '" + key.atom + "'");
      const Node& value = listAt(section, k + 1, "a '(' after " + key.atom);
      if (lower == ":parameters") a.parameters = &value;
      if (lower == ":effect") a.effect = &value;
    }
    return a;
  }

  // The constant N of the action's one `(increase (total-cost) N)`, at the top of its effect or
  // directly under the effect's `and` (a cost inside `when`/`forall` would not be constant).
  int constantCost(const ActionDef& a) const {
    const Node& name = *a.name;
    std::vector<const Node*> candidates;
    if (a.effect != nullptr && !a.effect->items.empty()) {
      if (isAtom(a.effect->items[0], "and")) {
        for (size_t k = 1; k < a.effect->items.size(); ++k) {
          candidates.push_back(&a.effect->items[k]);
        }
      } else {
        candidates.push_back(a.effect);
      }
    }
    const Node* value = nullptr;
    for (const Node* c : candidates) {
      if (!c->is_list || c->items.size() < 2 || !isAtom(c->items[0], "increase")) continue;
      const Node& fn = c->items[1];
      if (!fn.is_list || fn.items.size() != 1 || !isAtom(fn.items[0], "total-cost")) continue;
      if (c->items.size() != 3) {
        malformed(c->line,
                  "'increase' takes 2 arguments, got " + std::to_string(c->items.size() - 1));
      }
      if (value != nullptr) {
        invalid(c->line, "action '" + name.atom + "' increases total-cost twice (first on line " +
                             std::to_string(value->line) + ")");
      }
      value = &c->items[2];
    }
    if (value == nullptr) {
      invalid(name.line, "action '" + name.atom + "' has no (increase (total-cost) N) effect");
    }
    const std::optional<int> cost = value->is_list ? std::nullopt : parsePositiveInt(value->atom);
    if (!cost) {
      invalid(value->line, "cost '" + (value->is_list ? std::string("(...)") : value->atom) +
                               "' of action '" + name.atom + "', expected an integer in 1 ... " +
                               std::to_string(std::numeric_limits<int>::max()));
    }
    return *cost;
  }

  Node root_;
  std::string name_;
  std::vector<ActionDef> actions_;  // point into root_
};

}  // namespace

std::string writeDomain() { return kDomainText; }

std::vector<std::string> pddlObjectNames(const State& state) {
  std::vector<std::string> names;
  std::set<std::string> lower;
  bool keep = true;
  for (const ObjectInfo& info : state.objects) {
    keep = keep && isPddlName(info.name) && directionFromName(info.name) < 0 &&
           lower.insert(toLower(info.name)).second;
    names.push_back(info.name);
  }
  if (!keep) {
    for (size_t i = 0; i < names.size(); ++i) names[i] = "o" + std::to_string(i);
  }
  return names;
}

namespace {

// Only for ambiguous objects, so that a problem without one reads as before issue 17: the
// singulate action is then never instantiated, and Fast Downward needs no singulate-cost.
void writeSingulations(const State& state, const std::vector<std::string>& names,
                       std::ostringstream& out) {
  for (ObjectId o = 0; o < state.numObjects(); ++o) {
    const ObjectInfo& info = state.objects[static_cast<size_t>(o)];
    if (!info.ambiguous) continue;
    const std::string& nm = names[static_cast<size_t>(o)];
    out << "    (ambiguous " << nm << ")\n";
    out << "    (= (singulate-cost " << nm << ") " << info.singulate_cost << ")\n";
    if (!info.singulate_feasible) out << "    (singulate_infeasible " << nm << ")\n";
  }
  for (ObjectId o : state.singulated)
    out << "    (singulated " << names[static_cast<size_t>(o)] << ")\n";
  for (ObjectId o : state.ik_unfeasible_singulate) {
    out << "    (ik_unfeasible_singulate " << names[static_cast<size_t>(o)] << ")\n";
  }
}

}  // namespace

std::string writeProblem(const State& input, const std::string& problem_name) {
  input.validate();
  State state = input;
  state.canonicalize();
  const std::vector<std::string> names = pddlObjectNames(state);
  const auto nm = [&](ObjectId o) -> const std::string& { return names[static_cast<size_t>(o)]; };

  std::ostringstream out;
  out << "; Table-clearing problem, written by tableclear.\n";
  for (ObjectId o = 0; o < state.numObjects(); ++o) {
    const std::string& original = state.objects[static_cast<size_t>(o)].name;
    if (original == nm(o)) continue;
    out << "; object " << nm(o) << " = "
        << (needsQuoting(original) ? quoteName(original) : original) << "\n";
  }
  out << "(define (problem " << sanitizeProblemName(problem_name) << ")\n";
  out << "  (:domain " << kDomainName << ")\n";
  out << "  (:objects\n";
  for (const std::string& n : names) out << "    " << n << " - obj\n";
  out << "    dir1 dir2 dir3 dir4 - direction\n";
  out << "  )\n";
  out << "  (:init\n";
  out << "    (= (total-cost) 0)\n";
  for (ObjectId o = 0; o < state.numObjects(); ++o) {
    for (DirectionId d = 0; d < kNumDirections; ++d) {
      out << "    (= (push-cost " << nm(o) << " " << directionName(d) << ") "
          << state.objects[static_cast<size_t>(o)].push_cost[static_cast<size_t>(d)] << ")\n";
    }
  }
  for (const On& f : state.on) out << "    (on " << nm(f.top) << " " << nm(f.bottom) << ")\n";
  for (const BlockGrasp& f : state.block_grasp) {
    out << "    (block_grasp " << nm(f.blocker) << " " << nm(f.blocked) << ")\n";
  }
  for (const BlockPush& f : state.block_push) {
    out << "    (block_push " << nm(f.blocker) << " " << nm(f.pushed) << " " << directionName(f.dir)
        << ")\n";
  }
  for (ObjectId o : state.removed) out << "    (removed " << nm(o) << ")\n";
  for (ObjectId o : state.ik_unfeasible_grasp) out << "    (ik_unfeasible_grasp " << nm(o) << ")\n";
  for (const IkUnfeasibleDir& f : state.ik_unfeasible_dir) {
    out << "    (ik_unfeasible_dir " << nm(f.object) << " " << directionName(f.dir) << ")\n";
  }
  for (ObjectId o = 0; o < state.numObjects(); ++o) {
    const ObjectInfo& info = state.objects[static_cast<size_t>(o)];
    if (!info.grasp_feasible) out << "    (grasp_infeasible " << nm(o) << ")\n";
    for (DirectionId d = 0; d < kNumDirections; ++d) {
      if (!info.push_feasible[static_cast<size_t>(d)]) {
        out << "    (push_infeasible " << nm(o) << " " << directionName(d) << ")\n";
      }
    }
  }
  writeSingulations(state, names, out);
  out << "  )\n";
  const std::vector<ObjectId> goal = state.goalObjects();
  if (goal.empty()) {
    out << "  (:goal (and))\n";  // remove nothing: true in every state
  } else {
    out << "  (:goal (and\n";
    for (ObjectId o : goal) out << "    (removed " << nm(o) << ")\n";
    out << "  ))\n";
  }
  out << "  (:metric minimize (total-cost))\n";
  out << ")\n";
  return out.str();
}

State readProblem(const std::string& text, const std::string& source) {
  return ProblemReader(text, source).read(nullptr);
}

State readProblem(const std::string& text, const std::string& source, ProblemInfo* info) {
  return ProblemReader(text, source).read(info);
}

void applyGroundedDomain(const std::string& domain_text, const std::string& source, State& state) {
  DomainReader reader(domain_text, source);
  reader.parse();
  reader.apply(state);
}

bool isGroundedDomain(const std::string& text) {
  DomainReader reader(text, "<pddl>");
  try {
    reader.parse();
  } catch (const InputError&) {
    return false;
  }
  return reader.isGrounded();
}

}  // namespace tableclear::symbolic
