// The PDDL writer (pddl.hpp): tableclear's fixed domain text, and a State as a problem.
#include <algorithm>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "pddl_lexer.hpp"
#include "tableclear/symbolic/pddl.hpp"

namespace tableclear::symbolic {
namespace {

using detail::isAsciiDigit;
using detail::isAsciiLetter;
using detail::kDomainName;
using detail::toLower;

// The domain is fixed text (only problems change per observation). Deletes are unconditional:
// deleting a fact that is false is a no-op in PDDL, so the thesis's `when` wrappers are not needed
// and the translator has fewer conditional effects to compile away.
constexpr const char* kDomainText =
    R"(; Table-clearing domain (thesis §3.4, docs/design.md "Actions"), written by tableclear.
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

}  // namespace tableclear::symbolic
