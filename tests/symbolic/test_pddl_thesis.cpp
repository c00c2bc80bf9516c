// The thesis's own PDDL style (§3.4.4): Listing 3.2's problem and Listing 3.1's grounded domain.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tableclear/core/error.hpp"
#include "tableclear/symbolic/pddl.hpp"

namespace tableclear::symbolic {
namespace {

const std::string kThesisDir = std::string(TABLECLEAR_SOURCE_DIR) + "/tests/data/thesis/";
const std::string kProblemPath = kThesisDir + "listing_3_2_problem.pddl";
const std::string kDomainPath = kThesisDir + "listing_3_1_domain_cost2.pddl";

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << "cannot open " << path;
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

// Listing 3.2's initial state written out by hand from the thesis, independent of any reader.
State listing32Expected() {
  State s;
  for (int i = 0; i < 5; ++i) {
    ObjectInfo info;
    info.name = "o" + std::to_string(i);
    s.objects.push_back(info);
  }
  const int d1 = 0, d2 = 1, d3 = 2, d4 = 3;
  s.block_push = {{1, 0, d2}, {2, 1, d1}, {4, 1, d1}, {2, 1, d2}, {4, 1, d2}, {0, 1, d3},
                  {3, 1, d3}, {3, 1, d4}, {3, 2, d2}, {4, 3, d1}, {4, 3, d2}, {1, 3, d3},
                  {1, 3, d4}, {1, 4, d3}, {3, 4, d3}, {1, 4, d4}};
  s.block_grasp = {{3, 1}, {1, 3}, {1, 4}};
  s.on = {{0, 1}};
  s.canonicalize();
  return s;
}

TEST(PddlThesis, ListingProblemAndGroundedDomain) {
  ProblemInfo info;
  State s = readProblem(readText(kProblemPath), kProblemPath, &info);
  applyGroundedDomain(readText(kDomainPath), kDomainPath, s);

  State expected = listing32Expected();
  for (ObjectInfo& o : expected.objects) o.push_cost = {2, 2, 2, 2};
  EXPECT_EQ(s, expected);
  EXPECT_EQ(s.block_push.size() + s.block_grasp.size() + s.on.size(), 20u);
  EXPECT_EQ(s.goalObjects(), (std::vector<ObjectId>{0, 1, 2, 3, 4}));
  for (const ObjectInfo& o : s.objects) {
    EXPECT_TRUE(o.grasp_feasible) << o.name;
    EXPECT_EQ(o.push_feasible, (std::array<bool, kNumDirections>{true, true, true, true}));
    EXPECT_EQ(o.push_cost, (std::array<int, kNumDirections>{2, 2, 2, 2})) << o.name;
  }
  EXPECT_FALSE(info.had_push_costs);
  EXPECT_EQ(info.domain_name, "domain_new_full");
  EXPECT_EQ(info.problem_name, "problem_new_full");
}

TEST(PddlThesis, ProblemAloneHasUnitCosts) {
  ProblemInfo info;
  const State s = readProblem(readText(kProblemPath), kProblemPath, &info);
  EXPECT_EQ(s, listing32Expected());
  for (const ObjectInfo& o : s.objects) {
    EXPECT_EQ(o.push_cost, (std::array<int, kNumDirections>{1, 1, 1, 1})) << o.name;
  }
  EXPECT_FALSE(info.had_push_costs);
  // The two-argument form reads it the same way.
  EXPECT_EQ(readProblem(readText(kProblemPath), kProblemPath), s);
}

TEST(PddlThesis, WrittenProblemReportsItsCostsAndDomain) {
  ProblemInfo info;
  State s = readProblem(readText(kProblemPath), kProblemPath);
  s.objects[2].push_cost[3] = 9;
  const State back = readProblem(writeProblem(s, "again"), "again.pddl", &info);
  EXPECT_EQ(back, s);
  EXPECT_TRUE(info.had_push_costs);
  EXPECT_EQ(info.domain_name, "table-clearing");
  EXPECT_EQ(info.problem_name, "again");
}

TEST(PddlThesis, EmptyProblemHasNoMissingCosts) {
  ProblemInfo info;
  const State s = readProblem("(define (problem e) (:domain d) (:objects) (:init) (:goal (and)))",
                              "e.pddl", &info);
  EXPECT_EQ(s.numObjects(), 0);
  EXPECT_TRUE(info.had_push_costs);
}

// Listing 3.2 with its goal section replaced.
std::string withGoal(const std::string& goal) {
  std::string text = readText(kProblemPath);
  const size_t at = text.find("  (:goal");
  const size_t end = text.find("  (:metric");
  return text.substr(0, at) + goal + "\n" + text.substr(end);
}

TEST(PddlThesis, QuantifiedGoals) {
  for (const char* goal : {"(:goal (forall (?x - obj) (removed ?x)))",
                           "(:goal (NOT (Exists (?obj - OBJ) (not (removed ?OBJ)))))"}) {
    const State s = readProblem(withGoal(goal), "g.pddl");
    EXPECT_EQ(s.goalObjects().size(), 5u) << goal;
  }
  const int goal_line = 40;  // the goal section's line in listing_3_2_problem.pddl
  for (const char* goal : {
           "(:goal (not (exists (?x - obj) (removed ?x))))",
           "(:goal (not (exists (?x - direction) (not (removed ?x)))))",
           "(:goal (not (exists (?x - obj) (not (removed ?y)))))",
           "(:goal (not (forall (?x - obj) (not (removed ?x)))))",
           "(:goal (forall (?x - obj) (on ?x ?x)))",
           "(:goal (forall (x - obj) (removed x)))",
       }) {
    try {
      readProblem(withGoal(goal), "g.pddl");
      ADD_FAILURE() << "accepted " << goal;
    } catch (const InputError& e) {
      EXPECT_EQ(e.code(), ExitCode::kInvalidContent) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind("g.pddl:" + std::to_string(goal_line) + ": ", 0), 0u)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("unsupported goal"), std::string::npos) << e.what();
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Grounded domains written here, one action a line, for objects a and b.

State twoObjects() {
  State s;
  s.objects.resize(2);
  s.objects[0].name = "a";
  s.objects[1].name = "b";
  return s;
}

std::string groundedAction(const std::string& name, int cost) {
  return "  (:action " + name + " :parameters () :precondition (and) :effect (and (increase " +
         "(total-cost) " + std::to_string(cost) + ")))";
}

// Line 1 "(define ...", 2 requirements, 3-4 grasp-a/grasp-b, 5-12 push-a-dir1 ... push-b-dir4
// (push cost 10·object + direction, so every cost is distinct), 13 ")".
std::vector<std::string> baseDomainLines() {
  std::vector<std::string> lines = {"(define (domain grounded)",
                                    "  (:requirements :adl :action-costs)"};
  for (const char* o : {"a", "b"}) lines.push_back(groundedAction(std::string("grasp-") + o, 1));
  for (int o = 0; o < 2; ++o) {
    for (int d = 1; d <= 4; ++d) {
      lines.push_back(
          groundedAction(std::string("push-") + (o == 0 ? "a" : "b") + "-dir" + std::to_string(d),
                         10 * (o + 1) + d));
    }
  }
  lines.push_back(")");
  return lines;
}

std::string join(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

TEST(PddlThesis, GroundedCostsAndMissingActions) {
  State s = twoObjects();
  applyGroundedDomain(join(baseDomainLines()), "d.pddl", s);
  EXPECT_EQ(s.objects[0].push_cost, (std::array<int, kNumDirections>{11, 12, 13, 14}));
  EXPECT_EQ(s.objects[1].push_cost, (std::array<int, kNumDirections>{21, 22, 23, 24}));
  EXPECT_TRUE(s.objects[0].grasp_feasible && s.objects[1].grasp_feasible);

  // Without grasp-b (line 4) and push-a-dir3 (line 7): those actions are infeasible.
  std::vector<std::string> lines = baseDomainLines();
  lines.erase(lines.begin() + 6);
  lines.erase(lines.begin() + 3);
  State t = twoObjects();
  applyGroundedDomain(join(lines), "d.pddl", t);
  EXPECT_TRUE(t.objects[0].grasp_feasible);
  EXPECT_FALSE(t.objects[1].grasp_feasible);
  EXPECT_EQ(t.objects[0].push_feasible,
            (std::array<bool, kNumDirections>{true, true, false, true}));
  EXPECT_EQ(t.objects[1].push_feasible, (std::array<bool, kNumDirections>{true, true, true, true}));
  EXPECT_EQ(t.objects[0].push_cost, (std::array<int, kNumDirections>{11, 12, 1, 14}));

  // A flag the problem already cleared stays cleared.
  State u = twoObjects();
  u.objects[1].push_feasible[0] = false;
  applyGroundedDomain(join(baseDomainLines()), "d.pddl", u);
  EXPECT_FALSE(u.objects[1].push_feasible[0]);
}

TEST(PddlThesis, GroundedNamesIgnoreCaseAndMayContainDashes) {
  State s;
  s.objects.resize(2);
  s.objects[0].name = "Red-Cup";
  s.objects[1].name = "box_2";
  const std::string text = join(
      {"(define (domain x)", groundedAction("GRASP-red-cup", 1), groundedAction("grasp-BOX_2", 1),
       groundedAction("push-RED-CUP-Dir2", 7), groundedAction("Push-box_2-DIR4", 5), ")"});
  applyGroundedDomain(text, "x.pddl", s);
  EXPECT_EQ(s.objects[0].push_cost[1], 7);
  EXPECT_EQ(s.objects[1].push_cost[3], 5);
  EXPECT_EQ(s.objects[0].push_feasible,
            (std::array<bool, kNumDirections>{false, true, false, false}));
  EXPECT_EQ(s.objects[1].push_feasible,
            (std::array<bool, kNumDirections>{false, false, false, true}));
  EXPECT_TRUE(s.objects[0].grasp_feasible && s.objects[1].grasp_feasible);
}

TEST(PddlThesis, RenamedObjectsUseTheirPddlNames) {
  // Names that are not PDDL names are written as o0, o1, ...; the domain uses those.
  State s;
  s.objects.resize(2);
  s.objects[0].name = "red cup";
  s.objects[1].name = "box";
  applyGroundedDomain(join({"(define (domain x)", groundedAction("grasp-o0", 1),
                            groundedAction("push-o1-dir1", 4), ")"}),
                      "x.pddl", s);
  EXPECT_TRUE(s.objects[0].grasp_feasible);
  EXPECT_FALSE(s.objects[1].grasp_feasible);
  EXPECT_EQ(s.objects[1].push_cost[0], 4);
}

TEST(PddlThesis, GroundedDomainErrorsGiveCodeAndLine) {
  struct Case {
    int line_to_replace;  // 1-based line of baseDomainLines(), 0 = append before ")"
    std::string text;
    ExitCode code;
    int line;
    std::string contains;
  };
  const ExitCode kM = ExitCode::kMalformedFile;
  const ExitCode kI = ExitCode::kInvalidContent;
  const std::string ok = ":parameters () :precondition (and) :effect";
  const std::vector<Case> cases = {
      {1, "(define (problem grounded)", kM, 1, "expected 'domain'"},
      {1, "(define", kM, 2, "unexpected token ':requirements', expected 'domain'"},
      {3, groundedAction("grasp-a", 1) + ")", kM, 4, "after the end of the domain"},
      {13, "))", kM, 13, "unexpected ')' without a matching '('"},
      {3, "  (:action grasp-a " + ok + " (and (increase (total-cost) 1))", kM, 13,
       "unexpected end of file"},
      {2, "  (:derived (x) (y))", kM, 2, "unexpected section ':derived'"},
      {2, "  (:types obj) (:types direction)", kM, 2, "a second (:types"},
      {3, "  (:action grasp-a :pre (and) :effect (and (increase (total-cost) 1)))", kM, 3,
       "unexpected token ':pre'"},
      {3, "  (:action grasp-a :parameters :effect (and (increase (total-cost) 1)))", kM, 3,
       "expected a '(' after :parameters"},
      {3, "  (:action)", kM, 3, "expected an action name"},
      {3, "  (:action grasp-a :effect (and) :effect (and (increase (total-cost) 1)))", kM, 3,
       "a second ':effect'"},
      {3, "  (:action grasp-a " + ok + " (and (increase (total-cost))))", kM, 3,
       "'increase' takes 2 arguments"},
      {3, groundedAction("grasp-c", 1), kI, 3, "unknown object 'c'"},
      {5, groundedAction("push-a-dir5", 2), kI, 5, "names no direction"},
      {5, groundedAction("push-a", 2), kI, 5, "names no direction"},
      {5, groundedAction("push-z-dir1", 2), kI, 5, "unknown object 'z'"},
      {3, groundedAction("pick-a", 1), kI, 3, "expected grasp-OBJ or push-OBJ-dirK"},
      {3, groundedAction("grasp", 1), kI, 3, "expected grasp-OBJ or push-OBJ-dirK"},
      {4, groundedAction("grasp-A", 1), kI, 4, "defined twice (first on line 3)"},
      {3, "  (:action grasp-a " + ok + " (and (removed a)))", kI, 3,
       "has no (increase (total-cost) N)"},
      {3, "  (:action grasp-a :parameters ())", kI, 3, "has no (increase (total-cost) N)"},
      {3, "  (:action grasp-a " + ok + " (and (forall (?x - obj) (increase (total-cost) 1))))", kI,
       3, "has no (increase (total-cost) N)"},
      {5, groundedAction("push-a-dir1", 0), kI, 5, "cost '0'"},
      {5, groundedAction("push-a-dir1", -2), kI, 5, "cost '-2'"},
      {5, "  (:action push-a-dir1 " + ok + "\n(and (increase (total-cost) 1.5)))", kI, 6,
       "cost '1.5'"},
      {5, "  (:action push-a-dir1 " + ok + " (and (increase (total-cost) 99999999999)))", kI, 5,
       "cost '99999999999'"},
      {5, "  (:action push-a-dir1 " + ok + " (increase (total-cost) (push-cost a dir1)))", kI, 5,
       "cost '(...)'"},
      {5,
       "  (:action push-a-dir1 " + ok +
           " (and (increase (total-cost) 1)\n(increase (total-cost) 2)))",
       kI, 6, "increases total-cost twice (first on line 5)"},
      {3, groundedAction("grasp-a", 3), kI, 3, "grasps cost 1"},
      {3, "  (:action grasp :parameters (?o - obj) :effect (increase (total-cost) 1))", kI, 3,
       "has parameters"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> lines = baseDomainLines();
    if (c.line_to_replace == 0) {
      lines.insert(lines.end() - 1, c.text);
    } else {
      lines[static_cast<size_t>(c.line_to_replace - 1)] = c.text;
    }
    const std::string text = join(lines);
    State s = twoObjects();
    s.objects[0].push_cost[1] = 5;
    const State before = s;
    try {
      applyGroundedDomain(text, "bad.pddl", s);
      ADD_FAILURE() << "accepted:\n" << text;
      continue;
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(e.code(), c.code) << message << "\n--- input:\n" << text;
      const std::string prefix = "bad.pddl:" + std::to_string(c.line) + ": ";
      EXPECT_EQ(message.rfind(prefix, 0), 0u) << "expected prefix '" << prefix << "': " << message;
      EXPECT_NE(message.find(c.contains), std::string::npos)
          << "expected '" << c.contains << "' in: " << message;
    }
    EXPECT_EQ(s, before) << "the state changed on error: " << c.text;
  }
}

TEST(PddlThesis, OwnLiftedDomainChangesNothing) {
  State s = readProblem(readText(kProblemPath), kProblemPath);
  s.objects[1].push_cost = {3, 4, 5, 6};
  s.objects[2].grasp_feasible = false;
  s.objects[3].push_feasible[2] = false;
  s.ik_unfeasible_grasp = {4};
  // Via a file round trip, as a user would pass it.
  State read = readProblem(writeProblem(s), "p.pddl");
  const State before = read;
  applyGroundedDomain(writeDomain(), "domain.pddl", read);
  EXPECT_EQ(read, before);
  EXPECT_EQ(read, s);
}

TEST(PddlThesis, IsGroundedDomain) {
  EXPECT_TRUE(isGroundedDomain(readText(kDomainPath)));
  EXPECT_TRUE(isGroundedDomain(join(baseDomainLines())));
  EXPECT_FALSE(isGroundedDomain(writeDomain()));
  EXPECT_FALSE(isGroundedDomain("(define (domain empty))"));
  EXPECT_FALSE(isGroundedDomain("(define (domain x) (:action grasp-a"));
  EXPECT_FALSE(isGroundedDomain(readText(kProblemPath)));
  EXPECT_FALSE(isGroundedDomain(""));
}

}  // namespace
}  // namespace tableclear::symbolic
