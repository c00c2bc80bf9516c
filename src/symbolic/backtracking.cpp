#include "tableclear/symbolic/backtracking.hpp"

#include <algorithm>
#include <chrono>

namespace tableclear::symbolic {

namespace {

bool contains(const std::vector<ObjectId>& v, ObjectId x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

}  // namespace

bool unactionable(const State& s, ObjectId o) {
  const auto& info = s.objects.at(static_cast<size_t>(o));
  if (info.ambiguous && !contains(s.singulated, o)) {
    // Its grasp waits for its singulation, and it has no push (State::validate).
    return !info.grasp_feasible || !info.singulate_feasible ||
           contains(s.ik_unfeasible_singulate, o);
  }
  const bool grasp_known_bad = !info.grasp_feasible || contains(s.ik_unfeasible_grasp, o);
  if (!grasp_known_bad) return false;
  for (int d = 0; d < kNumDirections; ++d) {
    const bool flagged =
        std::any_of(s.ik_unfeasible_dir.begin(), s.ik_unfeasible_dir.end(),
                    [&](const IkUnfeasibleDir& f) { return f.object == o && f.dir == d; });
    if (info.push_feasible[static_cast<size_t>(d)] && !flagged) return false;
  }
  return true;
}

std::vector<ObjectId> removableObjects(const State& state) {
  // The fixpoint on a copy, with the literal semantics of applyAction. Monotone: applying an
  // action never disables an action of another object, so any order reaches the same set.
  State s = state;
  std::vector<char> pushed(static_cast<size_t>(s.numObjects()), 0);
  for (bool changed = true; changed;) {
    changed = false;
    for (int o = 0; o < s.numObjects(); ++o) {
      if (applyAction(s, Action::grasp(o))) {
        changed = true;
        continue;
      }
      if (pushed[static_cast<size_t>(o)]) continue;
      if (applyAction(s, Action::singulate(o))) {
        pushed[static_cast<size_t>(o)] = 1;
        changed = true;
        continue;
      }
      for (int d = 0; d < kNumDirections; ++d) {
        if (applyAction(s, Action::push(o, d))) {
          pushed[static_cast<size_t>(o)] = 1;
          changed = true;
          break;
        }
      }
    }
  }
  std::vector<ObjectId> result;
  for (ObjectId o : state.goalObjects()) {
    if (std::find(s.removed.begin(), s.removed.end(), o) != s.removed.end()) result.push_back(o);
  }
  return result;
}

void addIkFlag(State& state, const Action& action) {
  switch (action.kind) {
    case Action::Kind::kGrasp:
      state.ik_unfeasible_grasp.push_back(action.object);
      break;
    case Action::Kind::kPush:
      state.ik_unfeasible_dir.push_back({action.object, action.dir});
      break;
    case Action::Kind::kSingulate:
      state.ik_unfeasible_singulate.push_back(action.object);
      break;
  }
}

BacktrackingResult planWithBacktracking(State state, ReachabilityOracle& oracle,
                                        const BacktrackingOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  BacktrackingResult out;
  auto elapsed = [&] {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
  };
  for (;;) {
    PlanResult r = plan(state, options.planner);
    ++out.plans;
    if (r.status == PlanStatus::kTimeout) {
      out.result = std::move(r);
      break;
    }
    if (r.status == PlanStatus::kUnsolvable) {
      const std::vector<ObjectId> keep = removableObjects(state);
      bool dropped = false;
      for (ObjectId o : state.goalObjects()) {
        if (std::binary_search(keep.begin(), keep.end(), o)) continue;
        state.objects[static_cast<size_t>(o)].in_goal = false;
        (unactionable(state, o) ? out.unactionable : out.uncleared).push_back(o);
        dropped = true;
      }
      if (!dropped) {  // cannot happen by the fixpoint argument; kept as a guard
        out.result = std::move(r);
        break;
      }
      continue;
    }
    if (r.plan.empty()) {
      out.result = std::move(r);
      break;
    }
    std::string why;
    const Action& first = r.plan.front();
    if (oracle.reachable(state, first, &why)) {
      out.result = std::move(r);
      break;
    }
    out.backtracks.push_back({first, why});
    addIkFlag(state, first);
    state.canonicalize();
    if (static_cast<int>(out.backtracks.size()) >= options.max_backtracks) {
      out.result = PlanResult{};
      out.result.status = PlanStatus::kTimeout;
      out.result.message =
          "backtrack limit (" + std::to_string(options.max_backtracks) + ") reached";
      break;
    }
  }
  std::sort(out.unactionable.begin(), out.unactionable.end());
  std::sort(out.uncleared.begin(), out.uncleared.end());
  out.state = std::move(state);
  out.time_ms = elapsed();
  return out;
}

}  // namespace tableclear::symbolic
