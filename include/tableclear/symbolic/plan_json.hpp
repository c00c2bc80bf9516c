#pragma once
/// \file plan_json.hpp
/// The `tableclear-plan/1` document, as `tableclear plan --json` writes it and
/// `tableclear render --plan` reads it. Actions are written by name ("(push o1 dir1)",
/// "(grasp o1)"), so writing and reading both need the state the plan is for.
///
/// {"format":"tableclear-plan/1","status":"solved","cost":N,"plan":["(push o1 dir1)",…],
///  "expanded":N,"time_ms":T,"planner":"tableclear","message":…,
///  "backtracks":[{"action":…,"why":…}…],"unactionable":[…],"uncleared":[…]}
///
/// `message` is there when not empty; the last three keys only for a plan made with
/// backtracking (`plan --scene`).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tableclear/symbolic/backtracking.hpp"
#include "tableclear/symbolic/planner.hpp"
#include "tableclear/symbolic/state.hpp"

namespace tableclear::symbolic {

/// What backtracking on reachability adds to a plan document (BacktrackingResult).
struct PlanDocumentBacktracking {
  std::vector<Backtrack> backtracks;
  std::vector<ObjectId> unactionable;
  std::vector<ObjectId> uncleared;
};

bool operator==(const PlanDocumentBacktracking& a, const PlanDocumentBacktracking& b);

/// The content of a `tableclear-plan/1` document; objects by index into the state.
struct PlanDocument {
  PlanStatus status = PlanStatus::kSolved;
  int cost = 0;
  std::vector<Action> plan;
  std::int64_t expanded = 0;
  double time_ms = 0.0;
  std::string planner;  ///< "tableclear", "fast-downward"
  std::string message;  ///< why, when not solved
  std::optional<PlanDocumentBacktracking> backtracking;
};

bool operator==(const PlanDocument& a, const PlanDocument& b);
inline bool operator!=(const PlanDocument& a, const PlanDocument& b) { return !(a == b); }

/// The document of a planner's result (no backtracking part).
PlanDocument planDocument(const PlanResult& result, const std::string& planner);

/// The document's text as `tableclear plan --json` writes it (JSON, two-space indent, a
/// newline at the end).
/// \param[in] state names the objects (the state the plan was made for)
/// \throws std::out_of_range for an action or object index outside `state`.
std::string planToJson(const PlanDocument& document, const State& state);

/// Reads a `tableclear-plan/1` document for `state`. Required: `format` and `plan` (actions
/// naming objects of `state`); `status` (default "solved"), `cost`, `expanded`, `time_ms`,
/// `planner`, `message`, `backtracks`, `unactionable` and `uncleared` are read when present and
/// checked. planFromJson(planToJson(d, s), …, s) == d.
/// \throws InputError kMalformedFile (not JSON), kInvalidContent naming `source` and the JSON
///   path (e.g. "p.json: plan[0]: expected an object of the state (there is no 'zz')").
PlanDocument planFromJson(const std::string& text, const std::string& source, const State& state);

}  // namespace tableclear::symbolic
