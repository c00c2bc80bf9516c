// The optimal planner against the thesis's examples and against an exhaustive search written
// here from docs/design.md's action semantics, independently of the planner's own state encoding.

#include <map>
#include <queue>
#include <random>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "tableclear/core/error.hpp"
#include "tableclear/symbolic/planner.hpp"

namespace tableclear::symbolic {
namespace {

State namedState(int n) {
  State s;
  for (int i = 0; i < n; ++i) s.objects.push_back(ObjectInfo{"o" + std::to_string(i)});
  return s;
}

/// Thesis Listing 3.2 (5 objects), every push costing 2.
State listing32() {
  State s = namedState(5);
  for (auto& o : s.objects) o.push_cost = {2, 2, 2, 2};
  const int bp[][3] = {{1, 0, 1}, {2, 1, 0}, {4, 1, 0}, {2, 1, 1}, {4, 1, 1}, {0, 1, 2},
                       {3, 1, 2}, {3, 1, 3}, {3, 2, 1}, {4, 3, 0}, {4, 3, 1}, {1, 3, 2},
                       {1, 3, 3}, {1, 4, 2}, {3, 4, 2}, {1, 4, 3}};
  for (const auto& f : bp) s.block_push.push_back({f[0], f[1], f[2]});
  s.block_grasp = {{3, 1}, {1, 3}, {1, 4}};
  s.on = {{0, 1}};
  s.canonicalize();
  return s;
}

TEST(Planner, ThesisListing32CostsNine) {
  const State s = listing32();
  const PlanResult r = plan(s);
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  EXPECT_EQ(r.cost, 9);
  std::string why;
  EXPECT_TRUE(validatePlan(s, r.plan, &why)) << why;
  int cost = 0;
  for (const auto& a : r.plan) cost += actionCost(a, s);
  EXPECT_EQ(cost, r.cost);
  EXPECT_EQ(r.plan.size(), 7u);  // 5 grasps and 2 pushes of cost 2
}

TEST(Planner, NothingToDoIsAnEmptyPlan) {
  State s = namedState(3);
  for (auto& o : s.objects) o.in_goal = false;
  const PlanResult r = plan(s);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  EXPECT_TRUE(r.plan.empty());
  EXPECT_EQ(r.cost, 0);
  EXPECT_EQ(plan(State{}).status, PlanStatus::kSolved);
}

TEST(Planner, UnsolvableTasks) {
  // The gripper does not fit a goal object.
  State a = namedState(2);
  a.objects[1].grasp_feasible = false;
  EXPECT_EQ(plan(a).status, PlanStatus::kUnsolvable);
  // A stack whose support blocks the top's grasp: the top cannot be pushed (it is on the
  // support), the support cannot be grasped or pushed (something is on it).
  State b = namedState(2);
  b.on = {{0, 1}};
  b.block_grasp = {{1, 0}};
  EXPECT_EQ(plan(b).status, PlanStatus::kUnsolvable);
  // Mutual grasp blocking with every push blocked by the other.
  State c = namedState(2);
  c.block_grasp = {{0, 1}, {1, 0}};
  for (int d = 0; d < 4; ++d) c.block_push.push_back({0, 1, d}), c.block_push.push_back({1, 0, d});
  c.canonicalize();
  const PlanResult rc = plan(c);
  EXPECT_EQ(rc.status, PlanStatus::kUnsolvable);
  EXPECT_FALSE(rc.message.empty());
}

TEST(Planner, PicksTheCheapestPush) {
  State s = namedState(2);
  s.block_grasp = {{0, 1}, {1, 0}};
  s.objects[0].push_cost = {50, 40, 30, 20};
  s.objects[1].push_cost = {9, 7, 8, 149};
  const PlanResult r = plan(s);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  EXPECT_EQ(r.cost, 7 + 2);
  ASSERT_FALSE(r.plan.empty());
  EXPECT_EQ(r.plan[0], Action::push(1, 1));
  EXPECT_EQ(toString(r.plan[0], s), "(push o1 dir2)");
}

TEST(Planner, ExpansionLimitGivesTimeout) {
  const State s = listing32();
  PlannerOptions options;
  options.max_expansions = 1;
  EXPECT_EQ(plan(s, options).status, PlanStatus::kTimeout);
  options.max_expansions = -1;
  EXPECT_THROW(plan(s, options), tableclear::InvalidArgument);
}

TEST(Planner, ApplyActionRefusesWhatTheSemanticsForbid) {
  State s = namedState(3);
  s.on = {{0, 1}};
  s.block_grasp = {{2, 0}};
  std::string why;
  EXPECT_FALSE(applyAction(s, Action::grasp(1), &why));  // o0 on it
  EXPECT_NE(why.find("on it"), std::string::npos);
  EXPECT_FALSE(applyAction(s, Action::push(0, 0), &why));  // o0 is on o1
  EXPECT_FALSE(applyAction(s, Action::grasp(0), &why));    // blocked by o2
  EXPECT_TRUE(applyAction(s, Action::grasp(2), &why)) << why;
  EXPECT_TRUE(s.block_grasp.empty());
  EXPECT_TRUE(applyAction(s, Action::grasp(0), &why)) << why;
  EXPECT_TRUE(s.on.empty());
  EXPECT_FALSE(applyAction(s, Action::grasp(0), &why));  // already removed
}

// ---------------------------------------------------------------------------------------------
// Exhaustive reference: uniform-cost search over literal fact sets, written from docs/design.md.

struct Literal {
  std::set<std::pair<int, int>> on, bg;
  std::set<std::tuple<int, int, int>> bp;
  std::set<int> ikg, removed;
  std::set<std::pair<int, int>> ikd;
  std::set<int> iks, singulated;  // issue 17
  bool operator<(const Literal& o) const {
    return std::tie(on, bg, bp, ikg, removed, ikd, iks, singulated) <
           std::tie(o.on, o.bg, o.bp, o.ikg, o.removed, o.ikd, o.iks, o.singulated);
  }
};

Literal literalOf(const State& s) {
  Literal l;
  for (const auto& f : s.on) l.on.insert({f.top, f.bottom});
  for (const auto& f : s.block_grasp) l.bg.insert({f.blocker, f.blocked});
  for (const auto& f : s.block_push) l.bp.insert({f.blocker, f.pushed, f.dir});
  for (int o : s.ik_unfeasible_grasp) l.ikg.insert(o);
  for (const auto& f : s.ik_unfeasible_dir) l.ikd.insert({f.object, f.dir});
  for (int o : s.removed) l.removed.insert(o);
  for (int o : s.ik_unfeasible_singulate) l.iks.insert(o);
  for (int o : s.singulated) l.singulated.insert(o);
  return l;
}

/// docs/design.md "Actions", literally. Returns false if a precondition fails.
bool literalApply(const State& task, Literal& l, const Action& a) {
  const int o = a.object;
  const auto& info = task.objects[static_cast<size_t>(o)];
  if (l.removed.count(o)) return false;
  for (const auto& [x, y] : l.on)
    if (y == o) return false;
  if (a.kind == Action::Kind::kGrasp) {
    if (!info.grasp_feasible || l.ikg.count(o)) return false;
    if (info.ambiguous && !l.singulated.count(o)) return false;
    for (const auto& [x, y] : l.bg)
      if (y == o) return false;
    l.removed.insert(o);
    for (auto it = l.on.begin(); it != l.on.end();)
      it = it->first == o ? l.on.erase(it) : std::next(it);
    for (auto it = l.bg.begin(); it != l.bg.end();)
      it = it->first == o ? l.bg.erase(it) : std::next(it);
    for (auto it = l.bp.begin(); it != l.bp.end();)
      it = std::get<0>(*it) == o ? l.bp.erase(it) : std::next(it);
    return true;
  }
  if (a.kind == Action::Kind::kSingulate) {
    // The PDDL singulate: ambiguous(o), not singulated, feasible, no ik flag; no block_push.
    if (!info.ambiguous || !info.singulate_feasible || l.singulated.count(o) || l.iks.count(o))
      return false;
  } else {
    if (!info.push_feasible[static_cast<size_t>(a.dir)] || l.ikd.count({o, a.dir})) return false;
    for (const auto& [x, y, d] : l.bp)
      if (y == o && d == a.dir) return false;
  }
  for (const auto& [x, y] : l.on)
    if (x == o) return false;
  if (a.kind == Action::Kind::kSingulate) {
    l.singulated.insert(o);
    l.iks.erase(o);
  }
  for (auto it = l.bg.begin(); it != l.bg.end();)
    it = (it->first == o || it->second == o) ? l.bg.erase(it) : std::next(it);
  for (auto it = l.bp.begin(); it != l.bp.end();) {
    it = (std::get<0>(*it) == o || std::get<1>(*it) == o) ? l.bp.erase(it) : std::next(it);
  }
  l.ikg.erase(o);
  for (auto it = l.ikd.begin(); it != l.ikd.end();)
    it = it->first == o ? l.ikd.erase(it) : std::next(it);
  return true;
}

bool literalGoal(const State& task, const Literal& l) {
  for (int o = 0; o < task.numObjects(); ++o) {
    if (task.objects[static_cast<size_t>(o)].in_goal && !l.removed.count(o)) return false;
  }
  return true;
}

/// Optimal cost by uniform-cost search over every action (repeated pushes included); −1 if none.
int exhaustiveOptimum(const State& task) {
  std::map<Literal, int> best;
  using Item = std::pair<int, Literal>;
  auto cmp = [](const Item& a, const Item& b) { return a.first > b.first; };
  std::priority_queue<Item, std::vector<Item>, decltype(cmp)> open(cmp);
  const Literal start = literalOf(task);
  best[start] = 0;
  open.push({0, start});
  while (!open.empty()) {
    auto [g, l] = open.top();
    open.pop();
    if (best[l] < g) continue;
    if (literalGoal(task, l)) return g;
    for (int o = 0; o < task.numObjects(); ++o) {
      std::vector<Action> actions{Action::grasp(o), Action::singulate(o)};
      for (int d = 0; d < kNumDirections; ++d) actions.push_back(Action::push(o, d));
      for (const auto& a : actions) {
        Literal next = l;
        if (!literalApply(task, next, a)) continue;
        const int ng = g + actionCost(a, task);
        auto it = best.find(next);
        if (it != best.end() && it->second <= ng) continue;
        best[next] = ng;
        open.push({ng, next});
      }
    }
  }
  return -1;
}

State randomTask(std::mt19937& rng, int n) {
  auto chance = [&](double p) { return std::uniform_real_distribution<double>(0, 1)(rng) < p; };
  auto pick = [&](int k) { return std::uniform_int_distribution<int>(0, k - 1)(rng); };
  State s = namedState(n);
  const double density = std::uniform_real_distribution<double>(0.05, 0.5)(rng);
  for (auto& o : s.objects) {
    o.grasp_feasible = !chance(0.05);
    for (int d = 0; d < 4; ++d) {
      o.push_feasible[static_cast<size_t>(d)] = !chance(0.15);
      // Push costs as state generation makes them: mostly 1, a tail up to 149.
      o.push_cost[static_cast<size_t>(d)] = chance(0.5) ? 1 : 1 + pick(chance(0.7) ? 10 : 149);
    }
    o.in_goal = !chance(0.1);
  }
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      if (a == b) continue;
      if (a < b && chance(0.06)) s.on.push_back({a, b});  // a < b: no cycles of on
      if (chance(density)) s.block_grasp.push_back({a, b});
      for (int d = 0; d < 4; ++d) {
        if (chance(density * 0.7)) s.block_push.push_back({a, b, d});
      }
    }
  }
  for (int o = 0; o < n; ++o) {
    if (chance(0.05)) s.ik_unfeasible_grasp.push_back(o);
    for (int d = 0; d < 4; ++d) {
      if (chance(0.03)) s.ik_unfeasible_dir.push_back({o, d});
    }
  }
  if (chance(0.05)) s.removed.push_back(pick(n));
  s.canonicalize();
  return s;
}

TEST(Planner, OptimalAgainstExhaustiveSearchOnRandomTasks) {
  std::mt19937 rng(20261213);
  int solved = 0, unsolvable = 0, with_push = 0;
  for (int trial = 0; trial < 2500; ++trial) {
    const int n = 1 + trial % 7;
    const State task = randomTask(rng, n);
    const int optimum = exhaustiveOptimum(task);
    const PlanResult r = plan(task);
    ASSERT_NE(r.status, PlanStatus::kTimeout) << "trial " << trial;
    if (optimum < 0) {
      ASSERT_EQ(r.status, PlanStatus::kUnsolvable)
          << "trial " << trial << " planner cost " << r.cost;
      ++unsolvable;
      continue;
    }
    ASSERT_EQ(r.status, PlanStatus::kSolved) << "trial " << trial << " optimum " << optimum;
    ASSERT_EQ(r.cost, optimum) << "trial " << trial;
    // Replay under the literal semantics written above, and under the library's.
    Literal l = literalOf(task);
    int cost = 0;
    for (const auto& a : r.plan) {
      ASSERT_TRUE(literalApply(task, l, a)) << "trial " << trial << ": " << toString(a, task);
      cost += actionCost(a, task);
      with_push += a.kind == Action::Kind::kPush;
    }
    ASSERT_TRUE(literalGoal(task, l)) << "trial " << trial;
    ASSERT_EQ(cost, r.cost);
    std::string why;
    ASSERT_TRUE(validatePlan(task, r.plan, &why)) << why;
    ++solved;
  }
  // The generator must exercise both outcomes and plans with pushes.
  EXPECT_GT(solved, 1000);
  EXPECT_GT(unsolvable, 100);
  EXPECT_GT(with_push, 500);
}

/// Objects in a row, each blocking only neighbours up to three away: long chains of blocking,
/// as in a cluttered table, with many pushes in the optimal plans.
State chainTask(std::mt19937& rng, int n, double density) {
  auto chance = [&](double p) { return std::uniform_real_distribution<double>(0, 1)(rng) < p; };
  auto pick = [&](int k) { return std::uniform_int_distribution<int>(0, k - 1)(rng); };
  State s = namedState(n);
  for (auto& o : s.objects) {
    for (int d = 0; d < 4; ++d)
      o.push_cost[static_cast<size_t>(d)] = chance(0.5) ? 1 : 1 + pick(chance(0.7) ? 10 : 149);
  }
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      if (a == b || std::abs(a - b) > 3) continue;
      if (chance(density)) s.block_grasp.push_back({a, b});
      for (int d = 0; d < 4; ++d) {
        if (chance(density * 0.6)) s.block_push.push_back({a, b, d});
      }
    }
  }
  s.canonicalize();
  return s;
}

TEST(Planner, HeuristicSearchMatchesUniformCostSearchOnLargerTasks) {
  // Beyond what the exhaustive reference can do: the cycle heuristic must not change the cost
  // found by uniform-cost search (h = 0) on the same reduced state space.
  std::mt19937 rng(99);
  PlannerOptions blind;
  blind.heuristic = PlannerOptions::Heuristic::kBlind;
  int solved = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const State task = chainTask(rng, 8 + trial % 7, 0.3 + 0.1 * (trial % 4));
    const PlanResult a = plan(task), b = plan(task, blind);
    ASSERT_EQ(a.status, b.status) << "trial " << trial;
    if (a.status != PlanStatus::kSolved) continue;
    ASSERT_EQ(a.cost, b.cost) << "trial " << trial;
    EXPECT_LE(a.expanded, b.expanded) << "trial " << trial;
    std::string why;
    ASSERT_TRUE(validatePlan(task, a.plan, &why)) << why;
    ++solved;
  }
  EXPECT_GT(solved, 100);
}

TEST(Planner, SameTaskSamePlan) {
  std::mt19937 rng(5);
  for (int i = 0; i < 50; ++i) {
    const State task = randomTask(rng, 7);
    const PlanResult a = plan(task), b = plan(task);
    ASSERT_EQ(a.status, b.status);
    ASSERT_EQ(a.plan.size(), b.plan.size());
    for (size_t k = 0; k < a.plan.size(); ++k) ASSERT_EQ(a.plan[k], b.plan[k]);
  }
}

// ---------------------------------------------------------------------------------------------
// The singulation push (issue 17).

/// Object o of `s` made ambiguous: no push (State::validate), a singulation of `cost`.
void makeAmbiguous(State& s, ObjectId o, int cost = 1, bool feasible = true) {
  ObjectInfo& info = s.objects[static_cast<size_t>(o)];
  info.ambiguous = true;
  info.push_feasible = {false, false, false, false};
  info.singulate_feasible = feasible;
  info.singulate_cost = cost;
}

TEST(PlannerSingulation, ALoneAmbiguousObjectIsSingulatedThenGrasped) {
  State s = namedState(1);
  makeAmbiguous(s, 0, 5);
  const PlanResult r = plan(s);
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  EXPECT_EQ(r.plan, (std::vector<Action>{Action::singulate(0), Action::grasp(0)}));
  EXPECT_EQ(r.cost, 6);
  EXPECT_EQ(toString(r.plan[0], s), "(singulate o0)");
  EXPECT_EQ(actionCost(r.plan[0], s), 5);
  std::string why;
  EXPECT_TRUE(validatePlan(s, r.plan, &why)) << why;
  // Already singulated (an earlier action of the same plan): grasped at once.
  s.singulated = {0};
  EXPECT_EQ(plan(s).plan, (std::vector<Action>{Action::grasp(0)}));
}

TEST(PlannerSingulation, AnAmbiguousObjectWithSomethingOnItIsSingulatedAfterThatIsRemoved) {
  State s = namedState(2);
  makeAmbiguous(s, 0, 3);
  s.on = {{1, 0}};
  const PlanResult r = plan(s);
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  EXPECT_EQ(r.plan,
            (std::vector<Action>{Action::grasp(1), Action::singulate(0), Action::grasp(0)}));
  EXPECT_EQ(r.cost, 5);
  std::string why;
  EXPECT_TRUE(validatePlan(s, r.plan, &why)) << why;
  // Singulating first is refused: something stands on it.
  State t = s;
  EXPECT_FALSE(applyAction(t, Action::singulate(0), &why));
  EXPECT_NE(why.find("on it"), std::string::npos) << why;
}

TEST(PlannerSingulation, ASingulationDeletesWhatAPushDeletes) {
  State s = namedState(3);
  makeAmbiguous(s, 0, 2);
  s.block_grasp = {{0, 1}, {2, 0}};
  s.block_push = {{0, 2, 1}, {1, 0, 0}};
  s.ik_unfeasible_grasp = {0};
  s.ik_unfeasible_singulate = {};
  std::string why;
  EXPECT_FALSE(applyAction(s, Action::grasp(0), &why));
  EXPECT_NE(why.find("ambiguous, not singulated"), std::string::npos) << why;
  ASSERT_TRUE(applyAction(s, Action::singulate(0), &why)) << why;
  EXPECT_TRUE(s.block_grasp.empty());
  EXPECT_TRUE(s.block_push.empty());
  EXPECT_TRUE(s.ik_unfeasible_grasp.empty());
  EXPECT_EQ(s.singulated, std::vector<ObjectId>{0});
  EXPECT_FALSE(applyAction(s, Action::singulate(0), &why));  // once
  EXPECT_NE(why.find("already singulated"), std::string::npos) << why;
  EXPECT_TRUE(applyAction(s, Action::grasp(0), &why)) << why;
  // Refusals: not ambiguous, infeasible, ik flag.
  State t = namedState(2);
  makeAmbiguous(t, 1, 1, false);
  EXPECT_FALSE(applyAction(t, Action::singulate(0), &why));
  EXPECT_NE(why.find("not ambiguous"), std::string::npos) << why;
  EXPECT_FALSE(applyAction(t, Action::singulate(1), &why));
  EXPECT_NE(why.find("singulation infeasible"), std::string::npos) << why;
  makeAmbiguous(t, 1, 1, true);
  t.ik_unfeasible_singulate = {1};
  EXPECT_FALSE(applyAction(t, Action::singulate(1), &why));
  EXPECT_NE(why.find("ik_unfeasible_singulate"), std::string::npos) << why;
  EXPECT_EQ(plan(t).status, PlanStatus::kUnsolvable);
}

TEST(PlannerSingulation, AnAmbiguousObjectWithoutASingulationIsUnsolvable) {
  State s = namedState(2);
  makeAmbiguous(s, 1, 1, false);
  EXPECT_EQ(plan(s).status, PlanStatus::kUnsolvable);
  // Standing on another object it cannot be singulated either.
  State t = namedState(2);
  makeAmbiguous(t, 1);
  t.on = {{1, 0}};
  EXPECT_EQ(plan(t).status, PlanStatus::kUnsolvable);
}

TEST(PlannerSingulation, ASingulationThatUnblocksIsWorthItsCost) {
  // o1 (ambiguous, out of the goal) blocks o0's grasp and every push of o0: singulating it (cost
  // 4) deletes the blocks, as a push would.
  State s = namedState(2);
  makeAmbiguous(s, 1, 4);
  s.objects[1].in_goal = false;
  s.block_grasp = {{1, 0}};
  for (int d = 0; d < 4; ++d) s.block_push.push_back({1, 0, d});
  const PlanResult r = plan(s);
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  EXPECT_EQ(r.plan, (std::vector<Action>{Action::singulate(1), Action::grasp(0)}));
  EXPECT_EQ(r.cost, 5);
}

TEST(PlannerSingulation, ValidateKeepsAmbiguityApartFromPushes) {
  State s = namedState(2);
  s.objects[0].ambiguous = true;  // pushes still feasible
  EXPECT_THROW(s.validate(), tableclear::InvalidArgument);
  makeAmbiguous(s, 0);
  EXPECT_NO_THROW(s.validate());
  s.objects[0].singulate_cost = 0;
  EXPECT_THROW(s.validate(), tableclear::InvalidArgument);
  s.objects[0].singulate_cost = 1;
  s.objects[1].singulate_feasible = true;  // not ambiguous
  EXPECT_THROW(s.validate(), tableclear::InvalidArgument);
  s.objects[1].singulate_feasible = false;
  s.singulated = {1};  // not ambiguous
  EXPECT_THROW(s.validate(), tableclear::InvalidArgument);
  s.singulated = {0};
  s.ik_unfeasible_singulate = {2};  // out of range
  EXPECT_THROW(s.validate(), tableclear::InvalidArgument);
}

/// randomTask with about a third of its objects ambiguous (separate generator, so randomTask's
/// own sequence is unchanged), some singulations infeasible or ik-flagged, a few done already.
State randomAmbiguousTask(std::mt19937& rng, std::mt19937& ambiguity, int n) {
  State s = randomTask(rng, n);
  auto chance = [&](double p) {
    return std::uniform_real_distribution<double>(0, 1)(ambiguity) < p;
  };
  for (ObjectId o = 0; o < n; ++o) {
    if (!chance(0.35)) continue;
    const int cost = chance(0.5) ? 1 : 1 + std::uniform_int_distribution<int>(0, 20)(ambiguity);
    makeAmbiguous(s, o, cost, !chance(0.1));
    if (chance(0.05)) s.ik_unfeasible_singulate.push_back(o);
    if (chance(0.05)) s.singulated.push_back(o);
  }
  s.canonicalize();
  return s;
}

TEST(PlannerSingulation, OptimalAgainstExhaustiveSearchOnRandomTasksWithAmbiguousObjects) {
  std::mt19937 rng(20261717);
  std::mt19937 ambiguity(4);
  int solved = 0, unsolvable = 0, with_singulation = 0;
  PlannerOptions blind;
  blind.heuristic = PlannerOptions::Heuristic::kBlind;
  for (int trial = 0; trial < 2500; ++trial) {
    const int n = 1 + trial % 7;
    const State task = randomAmbiguousTask(rng, ambiguity, n);
    ASSERT_NO_THROW(task.validate()) << "trial " << trial;
    const int optimum = exhaustiveOptimum(task);
    const PlanResult r = plan(task);
    const PlanResult b = plan(task, blind);
    ASSERT_NE(r.status, PlanStatus::kTimeout) << "trial " << trial;
    ASSERT_EQ(r.status, b.status) << "trial " << trial;
    if (optimum < 0) {
      ASSERT_EQ(r.status, PlanStatus::kUnsolvable) << "trial " << trial << " cost " << r.cost;
      ++unsolvable;
      continue;
    }
    ASSERT_EQ(r.status, PlanStatus::kSolved) << "trial " << trial << " optimum " << optimum;
    ASSERT_EQ(r.cost, optimum) << "trial " << trial;
    ASSERT_EQ(b.cost, optimum) << "trial " << trial;
    Literal l = literalOf(task);
    for (const auto& a : r.plan) {
      ASSERT_TRUE(literalApply(task, l, a)) << "trial " << trial << ": " << toString(a, task);
      with_singulation += a.kind == Action::Kind::kSingulate;
    }
    ASSERT_TRUE(literalGoal(task, l)) << "trial " << trial;
    std::string why;
    ASSERT_TRUE(validatePlan(task, r.plan, &why)) << "trial " << trial << ": " << why;
    ++solved;
  }
  EXPECT_GT(solved, 700);
  EXPECT_GT(unsolvable, 100);
  EXPECT_GT(with_singulation, 500);
}

TEST(PlannerSingulation, HeuristicSearchMatchesUniformCostSearchWithAmbiguousObjects) {
  std::mt19937 rng(1717);
  std::mt19937 ambiguity(71);
  PlannerOptions blind;
  blind.heuristic = PlannerOptions::Heuristic::kBlind;
  int solved = 0;
  for (int trial = 0; trial < 150; ++trial) {
    State task = chainTask(rng, 8 + trial % 7, 0.3 + 0.1 * (trial % 4));
    for (ObjectId o = 0; o < task.numObjects(); ++o) {
      if (ambiguity() % 4 == 0) makeAmbiguous(task, o, 1 + static_cast<int>(ambiguity() % 30));
    }
    const PlanResult a = plan(task), b = plan(task, blind);
    ASSERT_EQ(a.status, b.status) << "trial " << trial;
    if (a.status != PlanStatus::kSolved) continue;
    ASSERT_EQ(a.cost, b.cost) << "trial " << trial;
    EXPECT_LE(a.expanded, b.expanded) << "trial " << trial;
    std::string why;
    ASSERT_TRUE(validatePlan(task, a.plan, &why)) << why;
    ++solved;
  }
  EXPECT_GT(solved, 80);
}

}  // namespace
}  // namespace tableclear::symbolic
