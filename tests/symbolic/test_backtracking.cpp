// Backtracking (thesis Algorithm 2) and sub-goals against scripted oracles.

#include <functional>

#include <gtest/gtest.h>

#include "tableclear/symbolic/backtracking.hpp"

namespace tableclear::symbolic {
namespace {

class ScriptedOracle : public ReachabilityOracle {
 public:
  explicit ScriptedOracle(std::function<bool(const Action&)> ok) : ok_(std::move(ok)) {}
  bool reachable(const State& state, const Action& action, std::string* why) override {
    asked.push_back(action);
    if (ok_(action)) return true;
    if (why) *why = "scripted: " + toString(action, state) + " out of reach";
    return false;
  }
  std::vector<Action> asked;

 private:
  std::function<bool(const Action&)> ok_;
};

/// Thesis Fig. 3.3: o2 (the white cup) is out of reach; o0 and o1 block each other's grasp and
/// every one of their pushes needs o2 moved first; pushing o0 along dir1 is the cheapest way out.
State figure33() {
  State s;
  for (const char* n : {"o0", "o1", "o2"}) s.objects.push_back(ObjectInfo{n});
  s.objects[0].push_cost = {1, 5, 5, 5};
  s.objects[1].push_cost = {5, 5, 5, 5};
  s.block_grasp = {{1, 0}, {0, 1}, {2, 0}, {2, 1}};
  for (int d = 0; d < 4; ++d) s.block_push.push_back({2, 0, d}), s.block_push.push_back({2, 1, d});
  s.canonicalize();
  return s;
}

std::vector<std::string> names(const std::vector<Action>& plan, const State& s) {
  std::vector<std::string> out;
  for (const auto& a : plan) out.push_back(toString(a, s));
  return out;
}

TEST(Backtracking, ThesisFigure33FirstPlan) {
  const State s = figure33();
  const PlanResult r = plan(s);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  EXPECT_EQ(names(r.plan, s),
            (std::vector<std::string>{"(grasp o2)", "(push o0 dir1)", "(grasp o1)", "(grasp o0)"}));
}

TEST(Backtracking, ThesisFigure33UnreachableCupLeavesTheGoal) {
  ScriptedOracle oracle([](const Action& a) { return a.object != 2; });
  const BacktrackingResult r = planWithBacktracking(figure33(), oracle);
  // The flags come one by one: grasp first, then each push direction in turn.
  ASSERT_EQ(r.backtracks.size(), 5u);
  EXPECT_EQ(r.backtracks[0].action, Action::grasp(2));
  for (int d = 0; d < 4; ++d)
    EXPECT_EQ(r.backtracks[static_cast<size_t>(d + 1)].action, Action::push(2, d));
  EXPECT_NE(r.backtracks[0].reason.find("out of reach"), std::string::npos);
  EXPECT_EQ(r.unactionable, (std::vector<ObjectId>{2}));
  EXPECT_EQ(r.uncleared, (std::vector<ObjectId>{0, 1}));
  EXPECT_EQ(r.result.status, PlanStatus::kSolved);
  EXPECT_TRUE(r.result.plan.empty());
  EXPECT_EQ(r.state.ik_unfeasible_grasp, (std::vector<ObjectId>{2}));
  EXPECT_EQ(r.state.ik_unfeasible_dir.size(), 4u);
  EXPECT_TRUE(r.state.goalObjects().empty());
  EXPECT_EQ(r.plans, 6 + 1);  // five rejected plans, one unsolvable, one for the empty goal
}

TEST(Backtracking, ReachableFirstActionNeedsNoBacktrack) {
  ScriptedOracle oracle([](const Action&) { return true; });
  const BacktrackingResult r = planWithBacktracking(figure33(), oracle);
  EXPECT_TRUE(r.backtracks.empty());
  ASSERT_EQ(r.result.status, PlanStatus::kSolved);
  EXPECT_EQ(r.result.cost, 4);
  ASSERT_EQ(oracle.asked.size(), 1u);  // lazy: only the first action is checked
}

TEST(Backtracking, AnUnreachableObjectLeavesTheGoalWhileTheRestIsCleared) {
  // The closed loop in miniature: plan with backtracking, execute the first action, repeat.
  // "far" is judged only once its action comes first; then its five actions are rejected one
  // by one and it leaves the goal.
  State s;
  for (const char* n : {"far", "near", "other"}) s.objects.push_back(ObjectInfo{n});
  ScriptedOracle oracle([](const Action& a) { return a.object != 0; });
  std::vector<std::string> executed;
  std::vector<ObjectId> dropped;
  size_t backtracks = 0;
  for (int iteration = 0; iteration < 10; ++iteration) {
    BacktrackingResult r = planWithBacktracking(s, oracle);
    ASSERT_EQ(r.result.status, PlanStatus::kSolved);
    backtracks += r.backtracks.size();
    dropped.insert(dropped.end(), r.unactionable.begin(), r.unactionable.end());
    s = r.state;
    if (r.result.plan.empty()) break;
    executed.push_back(toString(r.result.plan.front(), s));
    ASSERT_TRUE(applyAction(s, r.result.plan.front()));
  }
  EXPECT_EQ(executed, (std::vector<std::string>{"(grasp near)", "(grasp other)"}));
  EXPECT_EQ(dropped, (std::vector<ObjectId>{0}));
  EXPECT_EQ(backtracks, 5u);
  EXPECT_EQ(s.goalObjects(), (std::vector<ObjectId>{1, 2}));
  EXPECT_EQ(s.removed, (std::vector<ObjectId>{1, 2}));
}

TEST(Backtracking, OnlyTheFirstActionIsChecked) {
  State s;
  for (const char* n : {"near", "far"}) s.objects.push_back(ObjectInfo{n});
  ScriptedOracle oracle([](const Action& a) { return a.object != 1; });
  const BacktrackingResult r = planWithBacktracking(s, oracle);
  EXPECT_TRUE(r.backtracks.empty());  // "far" is judged when it comes first, after replanning
  EXPECT_EQ(oracle.asked.size(), 1u);
}

TEST(Backtracking, PushingRestoresAGraspThatWasUnreachable) {
  // The grasp of o0 is out of reach where it stands, but it can be pushed to where it is not:
  // pushing deletes ik_unfeasible_grasp (thesis §3.5).
  State s;
  s.objects.push_back(ObjectInfo{"o0"});
  int grasp_asks = 0;
  ScriptedOracle oracle([&](const Action& a) {
    if (a.kind == Action::Kind::kGrasp) return ++grasp_asks > 1;
    return true;
  });
  const BacktrackingResult r = planWithBacktracking(s, oracle);
  ASSERT_EQ(r.backtracks.size(), 1u);
  ASSERT_EQ(r.result.status, PlanStatus::kSolved);
  EXPECT_EQ(names(r.result.plan, s), (std::vector<std::string>{"(push o0 dir1)", "(grasp o0)"}));
}

TEST(Backtracking, RemovableObjectsFixpoint) {
  State s = figure33();
  EXPECT_EQ(removableObjects(s), (std::vector<ObjectId>{0, 1, 2}));
  s.ik_unfeasible_grasp = {2};
  for (int d = 0; d < 4; ++d) s.ik_unfeasible_dir.push_back({2, d});
  EXPECT_TRUE(unactionable(s, 2));
  EXPECT_FALSE(unactionable(s, 0));
  EXPECT_TRUE(removableObjects(s).empty());
}

// The singulation push (issue 17): a two-box segment o1 too wide to grasp, beside a free o0.
State ambiguousPair() {
  State s;
  for (const char* n : {"o0", "o1"}) s.objects.push_back(ObjectInfo{n});
  ObjectInfo& pair = s.objects[1];
  pair.ambiguous = true;
  pair.push_feasible = {false, false, false, false};
  pair.singulate_feasible = true;
  pair.singulate_cost = 2;
  return s;
}

TEST(Backtracking, AnUnreachableSingulationIsFlaggedAndItsObjectLeavesTheGoal) {
  State s = ambiguousPair();
  s.objects[0].in_goal = false;  // so that the singulation is the plan's first action
  ScriptedOracle oracle([](const Action& a) { return a.kind != Action::Kind::kSingulate; });
  const BacktrackingResult r = planWithBacktracking(s, oracle);
  ASSERT_EQ(r.result.status, PlanStatus::kSolved) << r.result.message;
  ASSERT_EQ(r.backtracks.size(), 1u);
  EXPECT_EQ(toString(r.backtracks[0].action, s), "(singulate o1)");
  EXPECT_EQ(r.state.ik_unfeasible_singulate, std::vector<ObjectId>{1});
  EXPECT_EQ(r.unactionable, std::vector<ObjectId>{1});
  EXPECT_TRUE(r.result.plan.empty());
}

TEST(Backtracking, AReachableSingulationIsPlannedWithTheGraspAfterIt) {
  const State s = ambiguousPair();
  ScriptedOracle oracle([](const Action&) { return true; });
  const BacktrackingResult r = planWithBacktracking(s, oracle);
  ASSERT_EQ(r.result.status, PlanStatus::kSolved);
  EXPECT_TRUE(r.backtracks.empty());
  EXPECT_EQ(r.result.cost, 4);
  // The object grasped at once first, then the singulation and the grasp of its part.
  EXPECT_EQ(names(r.result.plan, s),
            (std::vector<std::string>{"(grasp o0)", "(singulate o1)", "(grasp o1)"}));
}

TEST(Backtracking, RemovableObjectsAndUnactionableCountTheSingulation) {
  State s = ambiguousPair();
  EXPECT_EQ(removableObjects(s), (std::vector<ObjectId>{0, 1}));
  EXPECT_FALSE(unactionable(s, 1));
  s.ik_unfeasible_singulate = {1};
  EXPECT_TRUE(unactionable(s, 1));
  EXPECT_EQ(removableObjects(s), (std::vector<ObjectId>{0}));
  s.singulated = {1};  // singulated already: its grasp is what is left
  EXPECT_FALSE(unactionable(s, 1));
  s.ik_unfeasible_grasp = {1};
  EXPECT_TRUE(unactionable(s, 1));
  State t;
  addIkFlag(t, Action::grasp(3));
  addIkFlag(t, Action::push(4, 2));
  addIkFlag(t, Action::singulate(5));
  EXPECT_EQ(t.ik_unfeasible_grasp, std::vector<ObjectId>{3});
  EXPECT_EQ(t.ik_unfeasible_dir.size(), 1u);
  EXPECT_EQ(t.ik_unfeasible_singulate, std::vector<ObjectId>{5});
}

}  // namespace
}  // namespace tableclear::symbolic
