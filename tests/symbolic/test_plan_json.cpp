// The tableclear-plan/1 document: a planner's result (with and without backtracking) is written
// and read back equal (the text too), and bad documents name the JSON path.

#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "tableclear/core/error.hpp"
#include "tableclear/symbolic/backtracking.hpp"
#include "tableclear/symbolic/plan_json.hpp"
#include "tableclear/symbolic/planner.hpp"

namespace tableclear::symbolic {
namespace {

/// o0 and o1 block each other's grasp; o2 blocks every push of both (thesis Fig. 3.3).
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

class UnreachableCup : public ReachabilityOracle {
 public:
  bool reachable(const State&, const Action& action, std::string* why) override {
    if (action.object != 2) return true;
    if (why) *why = "waypoint 2 (grasp): not reachable";
    return false;
  }
};

TEST(PlanJson, APlanIsReadBackEqual) {
  const State s = figure33();
  const PlanResult r = plan(s);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  ASSERT_EQ(r.plan.size(), 4u);
  const PlanDocument doc = planDocument(r, "tableclear");
  EXPECT_EQ(doc.plan, r.plan);
  const std::string text = planToJson(doc, s);
  const PlanDocument back = planFromJson(text, "p.json", s);
  EXPECT_EQ(back, doc);
  EXPECT_FALSE(back.backtracking.has_value());
  EXPECT_EQ(planToJson(back, s), text);
  EXPECT_EQ(text.find("\"message\""), std::string::npos) << "no message for a solved plan";
}

TEST(PlanJson, BacktracksAndDroppedObjectsRoundTrip) {
  UnreachableCup oracle;
  const BacktrackingResult b = planWithBacktracking(figure33(), oracle);
  ASSERT_FALSE(b.backtracks.empty());
  ASSERT_FALSE(b.unactionable.empty());
  PlanDocument doc = planDocument(b.result, "tableclear");
  doc.backtracking = PlanDocumentBacktracking{b.backtracks, b.unactionable, b.uncleared};
  const std::string text = planToJson(doc, b.state);
  const PlanDocument back = planFromJson(text, "p.json", b.state);
  EXPECT_EQ(back, doc);
  ASSERT_TRUE(back.backtracking.has_value());
  EXPECT_EQ(back.backtracking->backtracks.front().reason, "waypoint 2 (grasp): not reachable");
  EXPECT_EQ(planToJson(back, b.state), text);
}

TEST(PlanJson, ASingulationRoundTrips) {
  State s = figure33();
  s.objects[2].ambiguous = true;
  s.objects[2].push_feasible = {false, false, false, false};
  s.objects[2].singulate_feasible = true;
  s.objects[2].singulate_cost = 3;
  const PlanResult r = plan(s);
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  PlanDocument doc = planDocument(r, "tableclear");
  doc.backtracking =
      PlanDocumentBacktracking{{{Action::singulate(2), "no_ik: waypoint 1"}}, {}, {}};
  const std::string text = planToJson(doc, s);
  EXPECT_NE(text.find("\"(singulate o2)\""), std::string::npos) << text;
  EXPECT_EQ(planFromJson(text, "p.json", s), doc);
}

TEST(PlanJson, AFailedPlanKeepsItsStatusAndMessage) {
  State s = figure33();
  s.objects[2].grasp_feasible = false;
  s.objects[2].push_feasible = {false, false, false, false};
  PlanResult r = plan(s);
  ASSERT_EQ(r.status, PlanStatus::kUnsolvable);
  ASSERT_FALSE(r.message.empty());
  const PlanDocument doc = planDocument(r, "fast-downward");
  const PlanDocument back = planFromJson(planToJson(doc, s), "p.json", s);
  EXPECT_EQ(back, doc);
  EXPECT_EQ(back.status, PlanStatus::kUnsolvable);
  // What a person writes by hand: the actions alone.
  const PlanDocument hand =
      planFromJson(R"J({"format":"tableclear-plan/1","plan":["(push o0 dir1)"]})J", "h.json", s);
  EXPECT_EQ(hand.status, PlanStatus::kSolved);
  EXPECT_EQ(hand.plan, std::vector<Action>{Action::push(0, 0)});
}

TEST(PlanJson, BadDocumentsNameTheJsonPath) {
  const State s = figure33();
  struct Case {
    std::string text;
    ExitCode code;
    std::string says;
  };
  const Case cases[] = {
      {R"J({"format":"tableclear-plan/1","plan":["(grasp zz)"]})J", ExitCode::kInvalidContent,
       "p.json: plan[0]: expected an object of the state (there is no 'zz')"},
      {R"J({"format":"tableclear-plan/1","plan":["(grasp o1)", "(push o1)"]})J",
       ExitCode::kInvalidContent,
       "p.json: plan[1]: expected \"(grasp NAME)\", \"(push NAME dirK)\" or \"(singulate "
       "NAME)\""},
      {R"J({"format":"tableclear-plan/1","plan":[3]})J", ExitCode::kInvalidContent,
       "p.json: plan[0]: expected an action such as \"(grasp o1)\""},
      {R"J({"format":"tableclear-plan/1"})J", ExitCode::kInvalidContent,
       "p.json: plan: expected an array of actions"},
      {R"J({"format":"tableclear-state/1","plan":[]})J", ExitCode::kInvalidContent,
       "p.json: format: expected \"tableclear-plan/1\""},
      {R"J({"format":"tableclear-plan/1","status":"done","plan":[]})J", ExitCode::kInvalidContent,
       "p.json: status: expected \"solved\", \"unsolvable\" or \"timeout\""},
      {R"J({"format":"tableclear-plan/1","cost":1.5,"plan":[]})J", ExitCode::kInvalidContent,
       "p.json: cost: expected an integer >= 0"},
      {R"J({"format":"tableclear-plan/1","plan":[],"backtracks":[{"action":"(grasp o2)"}]})J",
       ExitCode::kInvalidContent, "p.json: backtracks[0].why: expected a string"},
      {R"J({"format":"tableclear-plan/1","plan":[],"unactionable":["o2","o9"]})J",
       ExitCode::kInvalidContent,
       "p.json: unactionable[1]: expected an object of the state (there is no 'o9')"},
      {R"J({"format":"tableclear-plan/1","plan":[)J", ExitCode::kMalformedFile, "p.json: not JSON"},
  };
  for (const auto& c : cases) {
    try {
      planFromJson(c.text, "p.json", s);
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.code(), c.code) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace tableclear::symbolic
