#include "tableclear/pipeline/reactive.hpp"

#include <algorithm>
#include <chrono>
#include <string>
#include <tuple>

#include "tableclear/core/splitmix.hpp"

namespace tableclear::pipeline {
namespace {

using symbolic::Action;
using symbolic::ObjectId;
using symbolic::State;

/// A well-mixed 32-bit value of (seed, k): the tie-breaking priority of object k. Portable
/// (no standard-library distribution), so an order is the same on every platform.
std::uint32_t mix(std::uint32_t seed, std::uint32_t k) {
  return static_cast<std::uint32_t>(splitmix64((static_cast<std::uint64_t>(seed) << 32) ^ k) >> 16);
}

bool contains(const std::vector<ObjectId>& v, ObjectId x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

bool applicable(const State& state, const Action& action) {
  State copy = state;
  return symbolic::applyAction(copy, action);
}

/// The applicable pushes of `o`, as (cost, object, dir) for sorting.
void addPushes(const State& state, ObjectId o, std::vector<std::tuple<int, ObjectId, int>>& out) {
  for (int d = 0; d < symbolic::kNumDirections; ++d) {
    const Action a = Action::push(o, d);
    if (applicable(state, a)) out.emplace_back(symbolic::actionCost(a, state), o, d);
  }
}

/// Steps 1–5 of the file comment without the oracle: the action to try next, if any.
bool chooseAction(const State& state, std::uint32_t seed, Action& chosen) {
  for (ObjectId t : reactiveTargets(state, seed)) {
    if (applicable(state, Action::grasp(t))) {
      chosen = Action::grasp(t);
      return true;
    }
    std::vector<std::tuple<int, ObjectId, int>> pushes;
    for (ObjectId b : graspBlockers(state, t)) {
      const bool grasp_blocker = std::any_of(
          state.block_grasp.begin(), state.block_grasp.end(),
          [&](const symbolic::BlockGrasp& f) { return f.blocker == b && f.blocked == t; });
      if (grasp_blocker) addPushes(state, b, pushes);
    }
    if (pushes.empty()) addPushes(state, t, pushes);
    if (pushes.empty()) {
      // An ambiguous target (issue 17) has no push: its singulation makes its parts graspable.
      if (!applicable(state, Action::singulate(t))) continue;
      chosen = Action::singulate(t);
      return true;
    }
    std::sort(pushes.begin(), pushes.end());
    chosen = Action::push(std::get<1>(pushes.front()), std::get<2>(pushes.front()));
    return true;
  }
  return false;
}

}  // namespace

std::vector<ObjectId> graspBlockers(const State& state, ObjectId t) {
  std::vector<ObjectId> out;
  for (const auto& f : state.block_grasp) {
    if (f.blocked == t && !contains(state.removed, f.blocker)) out.push_back(f.blocker);
  }
  for (const auto& f : state.on) {
    if (f.bottom == t && !contains(state.removed, f.top)) out.push_back(f.top);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<ObjectId> reactiveTargets(const State& state, std::uint32_t seed) {
  struct Key {
    std::size_t blockers;
    bool ik_flagged;
    std::uint32_t priority;
    ObjectId object;
  };
  std::vector<Key> keys;
  for (ObjectId o : state.goalObjects()) {
    if (contains(state.removed, o) || !state.objects[static_cast<std::size_t>(o)].grasp_feasible)
      continue;
    keys.push_back({graspBlockers(state, o).size(), contains(state.ik_unfeasible_grasp, o),
                    mix(seed, static_cast<std::uint32_t>(o)), o});
  }
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    return std::tie(a.blockers, a.ik_flagged, a.priority, a.object) <
           std::tie(b.blockers, b.ik_flagged, b.priority, b.object);
  });
  std::vector<ObjectId> out;
  out.reserve(keys.size());
  for (const auto& k : keys) out.push_back(k.object);
  return out;
}

symbolic::BacktrackingResult reactiveDecision(State state, symbolic::ReachabilityOracle& oracle,
                                              const ReactiveOptions& options) {
  state.validate();
  const auto start = std::chrono::steady_clock::now();
  symbolic::BacktrackingResult out;
  auto finish = [&] {
    out.state = state;
    out.time_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    out.result.time_ms = out.time_ms;
    return out;
  };
  for (;;) {
    ++out.plans;
    Action action;
    if (!chooseAction(state, options.seed, action)) {
      // Nothing at all: every remaining goal object leaves the goal (see the header).
      for (ObjectId o : state.goalObjects()) {
        if (contains(state.removed, o)) continue;
        state.objects[static_cast<std::size_t>(o)].in_goal = false;
        (symbolic::unactionable(state, o) ? out.unactionable : out.uncleared).push_back(o);
      }
      out.result.status = symbolic::PlanStatus::kSolved;
      out.result.plan.clear();
      out.result.cost = 0;
      if (!out.unactionable.empty() || !out.uncleared.empty())
        out.result.message = "reactive: no applicable action";
      return finish();
    }
    ++out.result.expanded;
    std::string why;
    if (oracle.reachable(state, action, &why)) {
      out.result.status = symbolic::PlanStatus::kSolved;
      out.result.plan = {action};
      out.result.cost = symbolic::actionCost(action, state);
      return finish();
    }
    out.backtracks.push_back({action, why});
    symbolic::addIkFlag(state, action);
    state.canonicalize();
    if (static_cast<int>(out.backtracks.size()) >= options.max_backtracks) {
      out.result.status = symbolic::PlanStatus::kTimeout;
      out.result.plan.clear();
      out.result.message = "reactive: backtrack limit reached";
      return finish();
    }
  }
}

}  // namespace tableclear::pipeline
