#pragma once
/// \file planner.hpp
/// The optimal table-clearing planner (thesis chapter 3) over docs/design.md's action semantics,
/// from the symbolic state alone, with the singulation push of issue 17: singulate(o) of an
/// ambiguous object o (one that may be several objects seen as one) has the preconditions of a
/// push without its block_push facts (¬removed(o), ambiguous(o), ¬singulated(o), a
/// singulation exists, ∄x on(x, o), ∄x on(o, x), ¬ik_unfeasible_singulate(o)), the effects of
/// a push plus singulated(o), and cost singulate_cost; grasp(o) of an ambiguous o needs
/// singulated(o).
///
/// Why it is fast. Every action only deletes facts (singulated(o) aside, which only enables a
/// grasp), and every precondition asks for the absence of facts, so the state after any plan is
/// fixed by two sets: the objects removed (R) and the objects pushed or singulated and still
/// present (P). A fact block_grasp(x, o) holds iff it held at the start and x ∉ R ∪ P and
/// o ∉ P; block_push(x, o, d) likewise; on(x, o) iff x ∉ R; the ik flags of o iff o ∉ P;
/// singulated(o) of an ambiguous o iff it held at the start or o ∈ P (an ambiguous object has
/// no push, State::validate, so P holds it only when singulated). The search runs on (R, P) as
/// two 64-bit masks (≤ 64 objects): no fact lists are copied. Three exact reductions shrink it
/// further:
///  - a goal object whose grasp is applicable is grasped at once: some optimal plan does so
///    (grasping it early only deletes facts earlier, and its grasp costs 1 in every plan);
///  - an object is pushed (or singulated) at most once: a second push deletes nothing;
///  - A* with an admissible heuristic: one grasp per goal object still present, plus, for a set
///    of vertex-disjoint cycles of "must be handled before" (block_grasp between unpushed present
///    objects, on, and a self-loop: ik_unfeasible_grasp, or an ambiguous object not singulated)
///    that each contain a goal object, the cheapest push in the cycle — for an ambiguous object
///    its singulation, which is its only push: the first object of such a cycle to be handled
///    cannot have been grasped, so it was pushed. A state where such a cycle has no possible
///    push is a dead end.
/// Ties are broken deterministically (lower f, then higher g, then creation order), so the same
/// task always gives the same plan.

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "tableclear/core/termination.hpp"
#include "tableclear/symbolic/state.hpp"

namespace tableclear::symbolic {

struct Action {
  /// kSingulate: the singulation push of an ambiguous object (see above); the geometry of the
  /// push is state generation's (geometry::ObjectState::singulation), not a direction.
  enum class Kind { kGrasp, kPush, kSingulate };
  Kind kind = Kind::kGrasp;
  ObjectId object = 0;
  DirectionId dir = 0;  ///< push only

  static Action grasp(ObjectId o) { return {Kind::kGrasp, o, 0}; }
  static Action push(ObjectId o, DirectionId d) { return {Kind::kPush, o, d}; }
  static Action singulate(ObjectId o) { return {Kind::kSingulate, o, 0}; }
  bool operator==(const Action& a) const {
    return kind == a.kind && object == a.object && (kind != Kind::kPush || dir == a.dir);
  }
  bool operator!=(const Action& a) const { return !(*this == a); }
};

/// "(grasp NAME)" / "(push NAME dirK)" / "(singulate NAME)" with the state's object names.
std::string toString(const Action& action, const State& state);
/// Cost under the state's costs: 1 for a grasp, push_cost for a push, singulate_cost for a
/// singulation.
int actionCost(const Action& action, const State& state);

enum class PlanStatus { kSolved, kUnsolvable, kTimeout };
/// "solved", "unsolvable", "timeout".
const char* planStatusName(PlanStatus status);

struct PlannerOptions {
  /// The A* heuristic. kCycles is the one described above; kBlind (h = 0) is uniform-cost
  /// search, for comparison and for checking kCycles' admissibility on large tasks.
  enum class Heuristic { kCycles, kBlind };
  Heuristic heuristic = Heuristic::kCycles;
  /// Wall-clock budget for one search; the search reports kTimeout when it runs out.
  std::chrono::milliseconds deadline{std::chrono::seconds(10)};
  /// Also stop after this many expansions (0 = no limit); reported as kTimeout.
  std::int64_t max_expansions = 0;
  /// The caller's termination condition (core/termination.hpp: the loop's step deadline, a
  /// cancel flag), checked with the deadline every 256 expansions and between components;
  /// reported as kTimeout with the message "stopped by the caller". Default: never.
  Termination stop;
  /// Throws InvalidArgument naming the bad field.
  void validate() const;
};

struct PlanResult {
  PlanStatus status = PlanStatus::kUnsolvable;
  std::vector<Action> plan;  ///< when kSolved: an optimal plan (empty if nothing to do)
  int cost = 0;              ///< when kSolved: sum of actionCost over the plan
  std::int64_t expanded = 0;
  std::int64_t generated = 0;
  double time_ms = 0.0;
  std::string message;  ///< why, when not kSolved
};

/// Cheapest plan that removes every goal object of `state`. Objects out of the goal may be
/// pushed or grasped when that helps.
/// \throws InvalidArgument if the state is invalid or has more than 64 objects.
PlanResult plan(const State& state, const PlannerOptions& options = {});

/// Applies `action` to `state` under docs/design.md's semantics.
/// \return false (state unchanged) if a precondition does not hold; `why` then says which.
bool applyAction(State& state, const Action& action, std::string* why = nullptr);

/// Replays `plan` from `state`; true if every action is applicable in turn and the goal holds at
/// the end. `why` gets the first failure. The literal fact semantics, independent of the search.
bool validatePlan(const State& state, const std::vector<Action>& plan, std::string* why = nullptr);

}  // namespace tableclear::symbolic
