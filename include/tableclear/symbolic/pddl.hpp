#pragma once
/// \file pddl.hpp
/// PDDL for the table-clearing domain (docs/design.md "Actions"), accepted by Fast Downward.
///
/// The domain is lifted and fixed: `(grasp ?o)` and `(push ?o ?d)` with the thesis's
/// predicates, the ik flags per object, two static predicates for actions that do not exist
/// (`grasp_infeasible ?o`: the gripper does not fit; `push_infeasible ?o ?d`: too long or off
/// the table) and per-push costs as a static numeric function `(push-cost ?o ?d)` defined in the
/// problem's init. So plans read `(push o0 dir1)` exactly as the thesis writes them, and only the
/// problem changes from one observation to the next.
///
/// The singulation push (issue 17, planner.hpp) is `(singulate ?o)`: static `(ambiguous ?o)`
/// and `(singulate_infeasible ?o)`, its ik flag `(ik_unfeasible_singulate ?o)`, its cost
/// `(singulate-cost ?o)`, and the fluent `(singulated ?o)` it adds, which grasp requires of an
/// ambiguous object: `(or (not (ambiguous ?o)) (singulated ?o))`. A problem writes these facts
/// (and a singulate-cost) for ambiguous objects only, so a problem without one is the same text
/// as before, and Fast Downward never instantiates a singulation without its cost. readProblem
/// requires a singulate-cost for an ambiguous object whose singulation is feasible, and rejects
/// a singulate-cost or a singulated fact for an object that is not ambiguous.
///
/// Object names: the state's names are used as PDDL names when every one is a valid PDDL name
/// (letter first, then letters, digits, '-' or '_'), all distinct ignoring case and none is a
/// direction name; otherwise every object is written as o0, o1, … and a comment
/// `; object oI = NAME` records the original name (readProblem restores it). NAME is written
/// verbatim unless a comment line could not carry it: a name with a control character (below
/// 0x20, or 0x7f), a leading or trailing space or tab, or a leading '"' is written quoted,
/// `; object oI = "ESCAPED"`, with `\"` for '"', `\\` for '\' and `\xHH` (two lower-case hex
/// digits) for each control character; readProblem undoes the escapes, so the name comes back
/// byte for byte. A verbatim NAME is read up to the end of the line, trailing whitespace
/// dropped.
///
/// The goal is written as `(:goal (and (removed o) ...))` for State::goalObjects(), and as
/// `(:goal (and))` when no object is in the goal.

#include <string>
#include <vector>

#include "tableclear/symbolic/state.hpp"

namespace tableclear::symbolic {

/// The domain file text.
std::string writeDomain();

/// The problem file text for `state`. \param[in] problem_name written as the problem's name
/// (sanitised to a PDDL name).
/// \throws InvalidArgument if `state` is invalid (the message of State::validate()).
std::string writeProblem(const State& state, const std::string& problem_name = "table-clearing");

/// The PDDL name each object gets in writeProblem (see the naming rule above).
std::vector<std::string> pddlObjectNames(const State& state);

/// What readProblem saw besides the state.
struct ProblemInfo {
  /// false when the problem gave no `(= (push-cost o d) N)` at all (the thesis's style, whose
  /// costs live in its grounded domain): every push cost was then set to 1. True when it gave
  /// every one, or has no objects.
  bool had_push_costs = true;
  std::string domain_name;   ///< as written in (:domain NAME); any name is accepted
  std::string problem_name;  ///< as written in (problem NAME)
};

/// Parses a problem back into a State (canonical). Reads what writeProblem writes, and also the
/// thesis's problems (Listing 3.2):
///  - any domain name in `(:domain NAME)` (reported in ProblemInfo, not checked);
///  - objects and directions declared in any grouping (`o0 - obj`, `dir1 - direction`, one a
///    line, or several before one type);
///  - no push-cost at all: every push costs 1 and ProblemInfo::had_push_costs is false (some but
///    not all costs is an error); `(= (total-cost) 0)` is optional;
///  - the goal `(not (exists (?x - obj) (not (removed ?x))))` or `(forall (?x - obj) (removed
///    ?x))`: every object is in the goal.
/// ObjectInfo::in_goal is otherwise set exactly for the objects named by `(removed o)` in the
/// goal; an empty goal `(:goal (and))` is accepted and leaves every object out of the goal.
/// \param[in] source name for error messages (a path)
/// \param[out] info when not null, what the file said besides the state
/// \throws InputError kMalformedFile with "SOURCE:LINE: what was expected" for syntax errors,
///   kInvalidContent for unknown objects/predicates or a wrong number of arguments.
State readProblem(const std::string& text, const std::string& source = "<pddl>");
State readProblem(const std::string& text, const std::string& source, ProblemInfo* info);

/// Takes from a thesis-style grounded domain (Listing 3.1: one action `grasp-OBJ` per object and
/// `push-OBJ-dirK` per object and direction, each with `:parameters ()` and a constant
/// `(increase (total-cost) N)` in its effect) what the problem file does not carry:
///  - each push's cost, ObjectInfo::push_cost, from its action;
///  - ObjectInfo::grasp_feasible = false for an object with no grasp action, and
///    push_feasible = false for a pair with no push action (the thesis only writes actions that
///    can be executed). Flags are only cleared, never set.
/// Preconditions and effects are checked for syntax only and NOT read: tableclear's actions
/// always mean docs/design.md's fixed semantics (which differ from Listing 3.1 in small ways, e.g.
/// the thesis's grasp clears every object's ik flags, ours only its own object's).
/// Action names are matched case-insensitively against pddlObjectNames(state); an object name
/// may contain '-' (the direction is what follows the last '-'). The domain name is not compared
/// with the problem's (Listing 3.2 names another domain than Listing 3.1).
/// tableclear's own lifted domain (writeDomain: domain table-clearing, actions grasp, push and
/// singulate with parameters; or grasp and push, as written before issue 17) is accepted and
/// changes nothing, since its problems carry the costs.
/// \param[in] source name for error messages (a path)
/// \param[in,out] state the problem's state; unchanged when this throws
/// \throws InputError "SOURCE:LINE: ..." with kMalformedFile for syntax errors (unbalanced
///   parentheses, not `(define (domain NAME) ...)`, an unknown section or action keyword),
///   kInvalidContent for an action name that is not grasp-OBJ/push-OBJ-dirK, names an unknown
///   object or direction, or is defined twice; a lifted action in another domain; an action
///   without a total-cost increase, with two, or with a cost that is not an integer ≥ 1; a grasp
///   that does not cost 1 (tableclear's grasps cost 1).
void applyGroundedDomain(const std::string& domain_text, const std::string& source, State& state);

/// True when `text` is a syntactically valid domain with at least one action and no action
/// with parameters (the thesis's grounded style). Never throws; false for anything unreadable.
bool isGroundedDomain(const std::string& text);

}  // namespace tableclear::symbolic
