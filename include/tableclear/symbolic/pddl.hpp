#pragma once
/// \file pddl.hpp
/// PDDL for the table-clearing domain (DESIGN.md "Actions"), accepted by Fast Downward.
///
/// The domain is lifted and fixed: `(grasp ?o)` and `(push ?o ?d)` with the thesis's
/// predicates, the ik flags per object, two static predicates for actions that do not exist
/// (`grasp_infeasible ?o`: the gripper does not fit; `push_infeasible ?o ?d`: too long or off
/// the table) and per-push costs as a static numeric function `(push-cost ?o ?d)` defined in the
/// problem's init. So plans read `(push o0 dir1)` exactly as the thesis writes them, and only the
/// problem changes from one observation to the next.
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
/// \throws std::invalid_argument if `state` is invalid (the message of State::validate()).
std::string writeProblem(const State& state, const std::string& problem_name = "table-clearing");

/// The PDDL name each object gets in writeProblem (see the naming rule above).
std::vector<std::string> pddlObjectNames(const State& state);

/// Parses a problem written by writeProblem back into a State (canonical). ObjectInfo::in_goal
/// is set exactly for the objects named by `(removed o)` in the goal; an empty goal
/// `(:goal (and))` is accepted and leaves every object out of the goal.
/// \param[in] source name for error messages (a path)
/// \throws InputError kMalformedFile with "SOURCE:LINE: what was expected" for syntax errors,
///   kInvalidContent for unknown objects/predicates or a wrong number of arguments.
State readProblem(const std::string& text, const std::string& source = "<pddl>");

}  // namespace tableclear::symbolic
