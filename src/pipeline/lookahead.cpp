// The lookahead (lookahead.hpp): a one-step search over the loop's first action, valued by the
// optimal symbolic planner and, for pushes, by the outcome predictor's predictions.
#include "tableclear/pipeline/lookahead.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "tableclear/core/error.hpp"
#include "tableclear/core/stopwatch.hpp"
#include "tableclear/symbolic/backtracking.hpp"

namespace tableclear::pipeline {

void LookaheadOptions::validate() const {
  if (max_pushes < 0) throw InvalidArgument("LookaheadOptions::max_pushes must be >= 0");
  if (!(risk_threshold >= 0 && risk_threshold <= 1))
    throw InvalidArgument("LookaheadOptions::risk_threshold must be in [0, 1]");
  if (!(unclearable_cost >= 0) || !std::isfinite(unclearable_cost))
    throw InvalidArgument("LookaheadOptions::unclearable_cost must be finite and >= 0");
}

double costToGo(const symbolic::State& state, double unclearable_cost) {
  symbolic::State s = state;
  const std::vector<symbolic::ObjectId> goal = s.goalObjects();
  const std::vector<symbolic::ObjectId> removable = symbolic::removableObjects(s);
  for (auto& o : s.objects) o.in_goal = false;
  for (symbolic::ObjectId o : removable) s.objects[static_cast<std::size_t>(o)].in_goal = true;
  const double lost = unclearable_cost * static_cast<double>(goal.size() - removable.size());
  symbolic::PlannerOptions planner;
  planner.deadline = std::chrono::milliseconds(200);
  const symbolic::PlanResult r = symbolic::plan(s, planner);
  if (r.status != symbolic::PlanStatus::kSolved)
    return lost + unclearable_cost * static_cast<double>(removable.size());
  return lost + r.cost;
}

namespace {

/// Every applicable first action of `s` with its symbolic value, best first (grasps before
/// pushes on a tie: they need no prediction).
std::vector<LookaheadCandidate> candidatesOf(const symbolic::State& s, double unclearable_cost) {
  std::vector<symbolic::Action> actions;
  for (int o = 0; o < s.numObjects(); ++o) {
    actions.push_back(symbolic::Action::grasp(o));
    actions.push_back(symbolic::Action::singulate(o));
    for (int d = 0; d < symbolic::kNumDirections; ++d)
      actions.push_back(symbolic::Action::push(o, d));
  }
  std::vector<LookaheadCandidate> out;
  for (const symbolic::Action& a : actions) {
    symbolic::State after = s;
    if (!symbolic::applyAction(after, a)) continue;
    LookaheadCandidate c;
    c.action = a;
    c.text = symbolic::toString(a, s);
    c.symbolic_value = symbolic::actionCost(a, s) + costToGo(after, unclearable_cost);
    c.value = c.symbolic_value;
    out.push_back(std::move(c));
  }
  auto rank = [](const LookaheadCandidate& c) {
    return c.action.kind == symbolic::Action::Kind::kPush ? 1 : 0;
  };
  std::stable_sort(out.begin(), out.end(), [&](const auto& a, const auto& b) {
    if (a.value != b.value) return a.value < b.value;
    return rank(a) < rank(b);
  });
  return out;
}

/// The index of the best candidate still open (not risky, not unreachable), preferring the
/// plan's first action on a tie; −1 when none is left.
int bestOpen(const std::vector<LookaheadCandidate>& c, const symbolic::Action& planned) {
  int best = -1;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c[i].risky || c[i].unreachable) continue;
    if (best < 0) {
      best = static_cast<int>(i);
      continue;
    }
    const LookaheadCandidate& b = c[static_cast<std::size_t>(best)];
    const bool better =
        c[i].value < b.value - 1e-9 ||
        (std::abs(c[i].value - b.value) <= 1e-9 && c[i].action == planned && b.action != planned);
    if (better) best = static_cast<int>(i);
  }
  return best;
}

/// When every candidate is risky or unreachable: the plan's first action (checked reachable),
/// whatever its risk — stopping with objects on the table is no better.
int fallback(Lookahead& look, const symbolic::Action& planned) {
  int chosen = -1;
  for (std::size_t i = 0; i < look.candidates.size(); ++i)
    if (look.candidates[i].action == planned) chosen = static_cast<int>(i);
  if (look.message.empty()) {
    look.message = chosen >= 0 && look.candidates[static_cast<std::size_t>(chosen)].risky
                       ? "every candidate risky or unreachable: the plan's first action taken"
                       : "nothing beat the plan's first action";
  }
  return chosen;
}

}  // namespace

Lookahead lookahead(const PredictionRequest& request, const symbolic::Action& planned_first,
                    const LookaheadOptions& options, OutcomePredictor& outcome_predictor,
                    const ReachCheck& reachable) {
  if (!request.goal || !request.objects || !request.table || !request.state)
    throw InvalidArgument("lookahead: the request needs its goal, objects, table and state");
  const auto t0 = std::chrono::steady_clock::now();
  const symbolic::State& symbolic = *request.goal;
  Lookahead look;
  look.used = true;
  look.candidates = candidatesOf(symbolic, options.unclearable_cost);
  // The predicted costs to go count an unclearable object as the symbolic values do.
  PredictionRequest asked = request;
  asked.unclearable_cost = options.unclearable_cost;
  const std::unique_ptr<PushOutcomes> outcomes = outcome_predictor.forView(asked);
  PushOutcomes& predictor = *outcomes;
  int reach_checks = 0;
  for (;;) {
    const int b = bestOpen(look.candidates, planned_first);
    if (b < 0) break;
    LookaheadCandidate& c = look.candidates[static_cast<std::size_t>(b)];
    const bool push = c.action.kind == symbolic::Action::Kind::kPush;
    if (push && !c.predicted && static_cast<int>(look.predictions.size()) < options.max_pushes) {
      PushPrediction p = predictor.predict(c.action.object, c.action.dir);
      c.predicted = true;
      if (!p.error.empty()) {
        look.message = p.error;
        look.predictions.push_back(std::move(p));
        break;  // no physics: the symbolic plan's first action
      }
      c.prediction = static_cast<int>(look.predictions.size());
      c.value = symbolic::actionCost(c.action, symbolic) + p.expected_cost_to_go;
      c.risky = p.risky(options.risk_threshold);
      look.predictions.push_back(std::move(p));
      continue;
    }
    if (push && !c.predicted) {
      // Out of rollouts: an unpredicted push is not taken over what was predicted.
      c.unreachable = true;
      continue;
    }
    if (c.action != planned_first && reachable) {
      if (++reach_checks > 6) break;
      if (!reachable(c.action)) {
        c.unreachable = true;
        continue;
      }
    }
    look.chosen = b;
    break;
  }
  if (look.chosen < 0) look.chosen = fallback(look, planned_first);
  look.changed = look.chosen >= 0 &&
                 look.candidates[static_cast<std::size_t>(look.chosen)].action != planned_first;
  look.rollouts = predictor.rollouts();
  look.ms = msSince(t0);
  return look;
}

}  // namespace tableclear::pipeline
