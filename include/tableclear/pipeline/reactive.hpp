#pragma once
/// \file reactive.hpp
/// The reactive baseline (thesis §7, third experiment, after Dogar & Srinivasa): no plan, one
/// target at a time. It decides on the same symbolic state, with the same reachability oracle,
/// as the planner, so that the two differ only in how they choose.
///
/// One decision, repeated every iteration of the loop (pipeline/loop.hpp):
///  1. Target: among the goal objects still present whose gripper fits, the one whose grasp
///     collides with the fewest others — blockers(t) = the distinct x with block_grasp(x, t) or
///     on(x, t) (what stands on t also keeps the gripper off it). Ties: first an object whose
///     grasp is not known to be unreachable (ik_unfeasible_grasp), then a seeded random order.
///  2. If grasp(t) is applicable (docs/design.md semantics), grasp it.
///  3. Otherwise push one of its block_grasp blockers away: the applicable pushes of the
///     blockers, cheapest first (then blocker index, then direction).
///  4. If there is none, push t itself when that makes it graspable: its applicable pushes,
///     cheapest first — a push deletes every block_grasp fact with t in either role and t's ik
///     flags, so t is graspable after it unless something stands on it. An ambiguous t (issue
///     17) has no push: its singulation, when applicable, takes that place.
///  5. If t has no action at all, take the next target of step 1.
/// The chosen action is checked with the oracle; when the arm cannot do it, the matching ik
/// flag (ik_unfeasible_grasp / ik_unfeasible_dir / ik_unfeasible_singulate) is added, the
/// rejection is recorded as a backtrack, and the decision starts again at step 1.
///
/// Nothing to do is not an error: the result is then kSolved with an empty plan and every
/// remaining goal object dropped (unactionable when all its five actions are known infeasible,
/// uncleared otherwise) — what planWithBacktracking reports when nothing can be done, so the
/// loop treats both alike (next rung of the relaxation ladder, or stop).

#include <cstdint>
#include <vector>

#include "tableclear/symbolic/backtracking.hpp"

namespace tableclear::pipeline {

struct ReactiveOptions {
  std::uint32_t seed = 1;     ///< tie-breaking between targets with as many blockers
  int max_backtracks = 1000;  ///< then the result is kTimeout
};

/// The objects that keep t's gripper off it: x with block_grasp(x, t) or on(x, t), sorted,
/// each once.
std::vector<symbolic::ObjectId> graspBlockers(const symbolic::State& state, symbolic::ObjectId t);

/// Candidate targets in the order step 1 tries them (goal objects, not removed, gripper fits).
/// Deterministic for a seed; different seeds order ties differently.
std::vector<symbolic::ObjectId> reactiveTargets(const symbolic::State& state, std::uint32_t seed);

/// One reactive decision. The result has the shape of planWithBacktracking's: `result.plan` holds
/// the one action accepted by the oracle (cost its action cost), `state` the input with the ik
/// flags learned and, when nothing is possible, the goal reduced.
/// \throws InvalidArgument if the state is invalid.
symbolic::BacktrackingResult reactiveDecision(symbolic::State state,
                                              symbolic::ReachabilityOracle& oracle,
                                              const ReactiveOptions& options = {});

}  // namespace tableclear::pipeline
