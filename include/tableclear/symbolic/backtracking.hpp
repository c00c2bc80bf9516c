#pragma once
/// \file backtracking.hpp
/// Lazy reachability (thesis §3.5, Algorithm 2) and sub-goals.
///
/// Plan on the facts alone; ask the oracle (inverse kinematics, in the end) about the first
/// action only; if the arm cannot do it, record `ik_unfeasible_grasp o`, `ik_unfeasible_dir o d`
/// or `ik_unfeasible_singulate o` and plan again, until the first action is reachable or no plan
/// exists.
///
/// Sub-goal rule, when no plan exists. Because every action only deletes facts (a singulation's
/// singulated(o) only enables a grasp), an object can be cleared together with the others exactly
/// when it can be cleared on its own: the objects that are removable are those removed by the
/// fixpoint "apply any applicable grasp, else any applicable singulation or push of a not yet
/// pushed object, until nothing applies" (order does not matter). Every goal object outside that
/// set leaves the goal, and the rest is planned for. The result names them in two groups:
/// `unactionable` (all its actions are known infeasible: the gripper does not fit or
/// ik_unfeasible_grasp, and each push infeasible or ik_unfeasible_dir; for an ambiguous object
/// not yet singulated, its singulation infeasible or ik_unfeasible_singulate) and `uncleared`
/// (every way to it runs through an object that cannot be moved).

#include <string>
#include <vector>

#include "tableclear/symbolic/planner.hpp"

namespace tableclear::symbolic {

/// Answers whether the arm can execute an action in a state. Implemented by kinematics; tests
/// script it.
class ReachabilityOracle {
 public:
  virtual ~ReachabilityOracle() = default;
  /// \param[out] why a short reason when the answer is false (e.g. which waypoint failed)
  virtual bool reachable(const State& state, const Action& action, std::string* why) = 0;
};

struct BacktrackingOptions {
  PlannerOptions planner;
  int max_backtracks = 1000;  ///< then the result is kTimeout
};

struct Backtrack {
  Action action;       ///< the rejected first action
  std::string reason;  ///< the oracle's why
};

struct BacktrackingResult {
  /// The final plan: for the reduced goal, its first action accepted by the oracle. kSolved
  /// with an empty plan when nothing is left to do (possibly after dropping objects).
  PlanResult result;
  State state;                         ///< the input with the ik flags learned and the goal reduced
  std::vector<Backtrack> backtracks;   ///< in the order they happened
  std::vector<ObjectId> unactionable;  ///< dropped: no feasible action at all
  std::vector<ObjectId> uncleared;     ///< dropped: blocked for good by the above (or otherwise)
  int plans = 0;                       ///< planner calls
  double time_ms = 0.0;                ///< all planner calls and oracle queries
};

/// The goal objects that can be cleared (sorted): the fixpoint of the sub-goal rule above.
std::vector<ObjectId> removableObjects(const State& state);

/// True if all actions of `o` are known to be infeasible in `state` (see above).
bool unactionable(const State& state, ObjectId o);

/// Records that the arm cannot do `action`: ik_unfeasible_grasp, ik_unfeasible_dir or
/// ik_unfeasible_singulate (not canonicalised).
void addIkFlag(State& state, const Action& action);

/// Algorithm 2 with sub-goals. \throws InvalidArgument as plan() does.
BacktrackingResult planWithBacktracking(State state, ReachabilityOracle& oracle,
                                        const BacktrackingOptions& options = {});

}  // namespace tableclear::symbolic
