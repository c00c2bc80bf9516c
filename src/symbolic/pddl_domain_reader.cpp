// The PDDL domain reader (pddl.hpp): a grounded domain's actions and costs applied to a State.
#include <algorithm>
#include <array>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "pddl_lexer.hpp"
#include "tableclear/symbolic/pddl.hpp"

namespace tableclear::symbolic {
namespace {

using detail::kDomainName;
using detail::Node;
using detail::parsePositiveInt;
using detail::SexpReader;
using detail::toLower;

// Reads a domain file only for what tableclear takes from it: which grounded actions exist and
// what they cost. Preconditions and effects are checked for syntax only; their meaning is
// docs/design.md's, whatever the file says.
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
