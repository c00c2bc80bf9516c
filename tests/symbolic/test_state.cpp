#include "tableclear/symbolic/state.hpp"

#include <gtest/gtest.h>

#include <string>

#include "tableclear/core/error.hpp"

namespace tableclear::symbolic {
namespace {

State threeObjects() {
  State s;
  for (const char* name : {"a", "b", "c"}) {
    ObjectInfo info;
    info.name = name;
    s.objects.push_back(info);
  }
  return s;
}

// The message of the tableclear::InvalidArgument that validate() throws, or "" if it does not
// throw.
std::string validateMessage(const State& s) {
  try {
    s.validate();
  } catch (const tableclear::InvalidArgument& e) {
    return e.what();
  }
  return "";
}

TEST(Direction, NamesRoundTrip) {
  for (DirectionId d = 0; d < kNumDirections; ++d) {
    EXPECT_EQ(directionFromName(directionName(d)), d);
  }
  EXPECT_STREQ(directionName(0), "dir1");
  EXPECT_STREQ(directionName(3), "dir4");
  EXPECT_EQ(directionFromName("DIR2"), 1);
  EXPECT_EQ(directionFromName("dir0"), -1);
  EXPECT_EQ(directionFromName("dir5"), -1);
  EXPECT_EQ(directionFromName(""), -1);
  EXPECT_EQ(directionFromName("dir1 "), -1);
  EXPECT_THROW(directionName(4), tableclear::InvalidArgument);
  EXPECT_THROW(directionName(-1), tableclear::InvalidArgument);
}

TEST(State, GoalObjectsListsTheObjectsInTheGoal) {
  State s = threeObjects();
  // Every object is in the goal by default.
  EXPECT_EQ(s.goalObjects(), (std::vector<ObjectId>{0, 1, 2}));
  s.objects[1].in_goal = false;
  EXPECT_EQ(s.goalObjects(), (std::vector<ObjectId>{0, 2}));
  // A sub-goal may drop every object: "remove nothing" is an empty list, not "all".
  for (ObjectInfo& info : s.objects) info.in_goal = false;
  EXPECT_TRUE(s.goalObjects().empty());
  EXPECT_TRUE(State{}.goalObjects().empty());
}

TEST(State, CanonicalizeSortsAndDropsDuplicates) {
  State s = threeObjects();
  s.on = {{2, 1}, {0, 1}, {2, 1}};
  s.block_grasp = {{1, 0}, {0, 1}, {1, 0}};
  s.block_push = {{1, 0, 3}, {1, 0, 1}, {0, 2, 0}, {1, 0, 1}};
  s.ik_unfeasible_grasp = {2, 2, 0};
  s.ik_unfeasible_dir = {{1, 2}, {0, 3}, {1, 0}, {1, 2}};
  s.removed = {1, 0, 1};
  s.objects[0].in_goal = false;
  s.canonicalize();
  EXPECT_EQ(s.on, (std::vector<On>{{0, 1}, {2, 1}}));
  EXPECT_EQ(s.block_grasp, (std::vector<BlockGrasp>{{0, 1}, {1, 0}}));
  EXPECT_EQ(s.block_push, (std::vector<BlockPush>{{0, 2, 0}, {1, 0, 1}, {1, 0, 3}}));
  EXPECT_EQ(s.ik_unfeasible_grasp, (std::vector<ObjectId>{0, 2}));
  EXPECT_EQ(s.ik_unfeasible_dir, (std::vector<IkUnfeasibleDir>{{0, 3}, {1, 0}, {1, 2}}));
  EXPECT_EQ(s.removed, (std::vector<ObjectId>{0, 1}));
  EXPECT_EQ(s.goalObjects(), (std::vector<ObjectId>{1, 2}));
}

TEST(State, CanonicalizeKeepsTheGoal) {
  State s = threeObjects();
  s.canonicalize();
  EXPECT_EQ(s.goalObjects(), (std::vector<ObjectId>{0, 1, 2}));
  s.objects[2].in_goal = false;
  s.canonicalize();
  EXPECT_EQ(s.goalObjects(), (std::vector<ObjectId>{0, 1}));
  // An empty goal stays empty; it does not turn into "all objects".
  for (ObjectInfo& info : s.objects) info.in_goal = false;
  s.canonicalize();
  EXPECT_TRUE(s.goalObjects().empty());
}

TEST(State, EqualityIgnoresOrderAndDuplicates) {
  State a = threeObjects();
  a.block_push = {{0, 1, 2}, {2, 1, 0}};
  a.on = {{0, 1}};
  State b = a;
  b.block_push = {{2, 1, 0}, {0, 1, 2}, {2, 1, 0}};
  EXPECT_EQ(a, b);
  // Comparing must not change its arguments.
  EXPECT_EQ(b.block_push.size(), 3u);
}

TEST(State, EmptyGoalDiffersFromFullGoal) {
  const State all = threeObjects();
  State none = all;
  for (ObjectInfo& info : none.objects) info.in_goal = false;
  EXPECT_NE(all, none);
  EXPECT_EQ(none, none);
}

TEST(State, EqualityNoticesEveryField) {
  const State base = threeObjects();
  std::vector<State> variants(17, base);
  variants[0].objects[1].name = "B";
  variants[1].objects[2].grasp_feasible = false;
  variants[2].objects[0].push_feasible[3] = false;
  variants[3].objects[0].push_cost[1] = 7;
  variants[4].on = {{0, 1}};
  variants[5].block_grasp = {{0, 1}};
  variants[6].block_push = {{0, 1, 2}};
  variants[7].ik_unfeasible_grasp = {1};
  variants[8].ik_unfeasible_dir = {{1, 1}};
  variants[9].removed = {2};
  variants[10].objects[1].in_goal = false;
  for (ObjectInfo& info : variants[11].objects) info.in_goal = false;
  // The singulation fields (issue 17).
  for (int v = 12; v <= 16; ++v) {
    variants[static_cast<size_t>(v)].objects[0].ambiguous = true;
    variants[static_cast<size_t>(v)].objects[0].push_feasible = {false, false, false, false};
  }
  variants[13].objects[0].singulate_feasible = true;
  variants[14].objects[0].singulate_cost = 3;
  variants[15].singulated = {0};
  variants[16].ik_unfeasible_singulate = {0};
  EXPECT_NE(variants[12], variants[13]);
  EXPECT_NE(variants[12], variants[14]);
  EXPECT_NE(variants[12], variants[15]);
  EXPECT_NE(variants[12], variants[16]);
  for (size_t i = 0; i < variants.size(); ++i) {
    EXPECT_NE(variants[i], base) << "variant " << i;
  }
  // Direction matters in block_push, and the argument order in on.
  State x = base, y = base;
  x.block_push = {{0, 1, 2}};
  y.block_push = {{0, 1, 3}};
  EXPECT_NE(x, y);
  x = base;
  y = base;
  x.on = {{0, 1}};
  y.on = {{1, 0}};
  EXPECT_NE(x, y);
}

TEST(State, FactOrderIsLexicographic) {
  EXPECT_TRUE((On{0, 5}) < (On{1, 0}));
  EXPECT_TRUE((On{1, 0}) < (On{1, 2}));
  EXPECT_FALSE((On{1, 2}) < (On{1, 2}));
  EXPECT_TRUE((BlockPush{0, 1, 3}) < (BlockPush{0, 2, 0}));
  EXPECT_TRUE((BlockPush{0, 2, 0}) < (BlockPush{0, 2, 1}));
  EXPECT_FALSE((BlockPush{1, 0, 0}) < (BlockPush{0, 9, 3}));
  EXPECT_TRUE((BlockGrasp{0, 3}) < (BlockGrasp{1, 0}));
  EXPECT_TRUE((IkUnfeasibleDir{0, 3}) < (IkUnfeasibleDir{1, 0}));
  EXPECT_TRUE((IkUnfeasibleDir{1, 0}) < (IkUnfeasibleDir{1, 1}));
  EXPECT_TRUE((BlockPush{1, 2, 3}) == (BlockPush{1, 2, 3}));
  EXPECT_FALSE((BlockPush{1, 2, 3}) == (BlockPush{1, 2, 0}));
}

TEST(State, ValidateAcceptsAGoodState) {
  State s = threeObjects();
  s.on = {{0, 1}};
  s.block_grasp = {{1, 2}};
  s.block_push = {{2, 0, 3}};
  s.ik_unfeasible_grasp = {0};
  s.ik_unfeasible_dir = {{2, 0}};
  s.removed = {1};
  s.objects[1].in_goal = false;
  EXPECT_NO_THROW(s.validate());
  // An empty goal is valid: the planner's sub-goals may drop every object.
  for (ObjectInfo& info : s.objects) info.in_goal = false;
  EXPECT_NO_THROW(s.validate());
  EXPECT_NO_THROW(State{}.validate());
}

TEST(State, ValidateNamesTheBadFact) {
  struct Case {
    const char* what;
    void (*mutate)(State&);
    const char* expected;  // substring of the message
  };
  const Case cases[] = {
      {"on out of range",
       [](State& s) {
         s.on = {{0, 3}};
       },
       "on[0] = (0, 3)"},
      {"on reflexive",
       [](State& s) {
         s.on = {{0, 1}, {2, 2}};
       },
       "on[1] = (2, 2)"},
      {"block_grasp negative",
       [](State& s) {
         s.block_grasp = {{-1, 0}};
       },
       "block_grasp[0]"},
      {"block_grasp reflexive",
       [](State& s) {
         s.block_grasp = {{1, 1}};
       },
       "itself"},
      {"block_push bad dir",
       [](State& s) {
         s.block_push = {{0, 1, 4}};
       },
       "direction 4"},
      {"block_push reflexive",
       [](State& s) {
         s.block_push = {{2, 2, 0}};
       },
       "block_push[0]"},
      {"ik grasp",
       [](State& s) {
         s.ik_unfeasible_grasp = {0, 5};
       },
       "ik_unfeasible_grasp[1]"},
      {"ik dir object",
       [](State& s) {
         s.ik_unfeasible_dir = {{3, 0}};
       },
       "ik_unfeasible_dir[0]"},
      {"ik dir dir",
       [](State& s) {
         s.ik_unfeasible_dir = {{0, -1}};
       },
       "direction -1"},
      {"removed", [](State& s) { s.removed = {7}; }, "removed[0] = 7"},
      {"empty name", [](State& s) { s.objects[1].name.clear(); }, "objects[1] has an empty name"},
      {"duplicate name", [](State& s) { s.objects[2].name = "a"; }, "objects[2] repeats"},
      {"cost", [](State& s) { s.objects[0].push_cost[2] = 0; }, "push_cost[dir3] = 0"},
      {"ambiguous with a push", [](State& s) { s.objects[1].ambiguous = true; },
       "objects[1] (\"b\") is ambiguous but push dir1 is feasible"},
      {"singulation of an object that is not ambiguous",
       [](State& s) { s.objects[2].singulate_feasible = true; },
       "objects[2] (\"c\") is not ambiguous"},
      {"singulate_cost",
       [](State& s) {
         s.objects[0].ambiguous = true;
         s.objects[0].push_feasible = {false, false, false, false};
         s.objects[0].singulate_cost = 0;
       },
       "singulate_cost = 0"},
      {"ik singulate", [](State& s) { s.ik_unfeasible_singulate = {9}; },
       "ik_unfeasible_singulate[0] = 9"},
      {"singulated, not ambiguous", [](State& s) { s.singulated = {1}; },
       "singulated[0] = 1: only an ambiguous object"},
  };
  for (const Case& c : cases) {
    State s = threeObjects();
    c.mutate(s);
    const std::string message = validateMessage(s);
    EXPECT_NE(message.find(c.expected), std::string::npos)
        << c.what << ": message was \"" << message << "\"";
  }
}

TEST(State, NamesDifferingOnlyInCaseAreDistinct) {
  // The state is case-sensitive; only the PDDL writer folds case (and then renames).
  State s = threeObjects();
  s.objects[0].name = "Box";
  s.objects[1].name = "box";
  EXPECT_NO_THROW(s.validate());
}

}  // namespace
}  // namespace tableclear::symbolic
