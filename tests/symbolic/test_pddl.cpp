#include "tableclear/symbolic/pddl.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tableclear/core/error.hpp"

namespace tableclear::symbolic {
namespace {

// ---------------------------------------------------------------------------------------------
// An s-expression reader written independently of the one in pddl_lexer.cpp, so the domain and
// problem text are checked by something that does not share its bugs.

struct Sexp {
  bool is_list = false;
  std::string atom;  // lower-cased
  std::vector<Sexp> items;
};

// Returns false (and says why) on unbalanced parentheses or trailing tokens.
bool parseSexp(const std::string& text, Sexp* out, std::string* why) {
  std::vector<Sexp> stack;
  std::vector<Sexp> roots;
  int depth = 0;
  for (size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (c == ';') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (c == '(') {
      ++depth;
      stack.emplace_back();
      stack.back().is_list = true;
      ++i;
    } else if (c == ')') {
      if (--depth < 0) {
        *why = "')' at offset " + std::to_string(i) + " closes nothing";
        return false;
      }
      Sexp done = std::move(stack.back());
      stack.pop_back();
      (stack.empty() ? roots : stack.back().items).push_back(std::move(done));
      ++i;
    } else {
      Sexp atom;
      while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i])) &&
             text[i] != '(' && text[i] != ')' && text[i] != ';') {
        atom.atom += static_cast<char>(std::tolower(static_cast<unsigned char>(text[i++])));
      }
      if (stack.empty()) {
        *why = "atom '" + atom.atom + "' outside any list";
        return false;
      }
      stack.back().items.push_back(std::move(atom));
    }
  }
  if (depth != 0) {
    *why = std::to_string(depth) + " '(' left open";
    return false;
  }
  if (roots.size() != 1) {
    *why = std::to_string(roots.size()) + " top-level lists, expected 1";
    return false;
  }
  *out = std::move(roots[0]);
  return true;
}

std::string head(const Sexp& s) {
  return s.is_list && !s.items.empty() && !s.items[0].is_list ? s.items[0].atom : "";
}

const Sexp* findSection(const Sexp& root, const std::string& key, size_t nth = 0) {
  for (const Sexp& item : root.items) {
    if (head(item) == key && nth-- == 0) return &item;
  }
  return nullptr;
}

// ---------------------------------------------------------------------------------------------
// States used below.

ObjectInfo object(const std::string& name, int cost = 1) {
  ObjectInfo info;
  info.name = name;
  info.push_cost = {cost, cost, cost, cost};
  return info;
}

// Thesis Listing 3.2 (the scene of Figure 6.8), with directions dir1..dir4 = 0..3.
State listing32() {
  State s;
  for (int i = 0; i < 5; ++i) s.objects.push_back(object("o" + std::to_string(i), 2));
  s.block_push = {{1, 0, 1}, {2, 1, 0}, {4, 1, 0}, {2, 1, 1}, {4, 1, 1}, {0, 1, 2},
                  {3, 1, 2}, {3, 1, 3}, {3, 2, 1}, {4, 3, 0}, {4, 3, 1}, {1, 3, 2},
                  {1, 3, 3}, {1, 4, 2}, {3, 4, 2}, {1, 4, 3}};
  s.block_grasp = {{3, 1}, {1, 3}, {1, 4}};
  s.on = {{0, 1}};
  return s;
}

InputError readError(const std::string& text, const std::string& source = "case.pddl") {
  try {
    readProblem(text, source);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "readProblem accepted:\n" << text;
  return InputError(ExitCode::kOk, "");
}

int countOccurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// ---------------------------------------------------------------------------------------------
// Domain.

TEST(PddlDomain, IsBalancedAndDeclaresWhatTheActionsUse) {
  const std::string text = writeDomain();
  EXPECT_EQ(text.rfind("; ", 0), 0u) << "expected a header comment";
  EXPECT_NE(text.find("tableclear"), std::string::npos);
  Sexp root;
  std::string why;
  ASSERT_TRUE(parseSexp(text, &root, &why)) << why;
  ASSERT_EQ(head(root), "define");
  ASSERT_GE(root.items.size(), 2u);
  EXPECT_EQ(head(root.items[1]), "domain");

  const Sexp* req = findSection(root, ":requirements");
  ASSERT_NE(req, nullptr);
  std::set<std::string> reqs;
  for (const Sexp& r : req->items) reqs.insert(r.atom);
  EXPECT_TRUE(reqs.count(":adl"));
  EXPECT_TRUE(reqs.count(":action-costs"));
  EXPECT_EQ(findSection(root, ":constants"), nullptr) << "the domain is constants-free";

  // Predicate -> argument types, as the brief fixes them.
  const std::map<std::string, std::vector<std::string>> expected = {
      {"on", {"obj", "obj"}},
      {"block_grasp", {"obj", "obj"}},
      {"block_push", {"obj", "obj", "direction"}},
      {"removed", {"obj"}},
      {"ik_unfeasible_grasp", {"obj"}},
      {"ik_unfeasible_dir", {"obj", "direction"}},
      {"grasp_infeasible", {"obj"}},
      {"push_infeasible", {"obj", "direction"}},
      {"ambiguous", {"obj"}},
      {"singulated", {"obj"}},
      {"singulate_infeasible", {"obj"}},
      {"ik_unfeasible_singulate", {"obj"}},
  };
  const Sexp* preds = findSection(root, ":predicates");
  ASSERT_NE(preds, nullptr);
  std::map<std::string, std::vector<std::string>> declared;
  for (size_t i = 1; i < preds->items.size(); ++i) {
    const Sexp& p = preds->items[i];
    std::vector<std::string> types;
    for (size_t k = 1; k + 2 < p.items.size(); k += 3) {
      ASSERT_EQ(p.items[k].atom[0], '?');
      ASSERT_EQ(p.items[k + 1].atom, "-");
      types.push_back(p.items[k + 2].atom);
    }
    declared[head(p)] = types;
  }
  EXPECT_EQ(declared, expected);
  std::map<std::string, size_t> functions;  // name -> arity
  const Sexp* fns = findSection(root, ":functions");
  ASSERT_NE(fns, nullptr);
  for (const Sexp& f : fns->items) {
    if (f.is_list) functions[head(f)] = (f.items.size() - 1) / 3;
  }
  EXPECT_EQ(functions, (std::map<std::string, size_t>{
                           {"total-cost", 0}, {"push-cost", 2}, {"singulate-cost", 1}}));

  // Every atom in a precondition or effect names a declared predicate with the right arity
  // and uses only bound variables.
  const std::set<std::string> connectives = {"and", "or", "not", "exists", "forall", "increase"};
  std::map<std::string, std::vector<std::string>> actions;  // name -> parameter names
  for (size_t n = 0; const Sexp* action = findSection(root, ":action", n); ++n) {
    ASSERT_GE(action->items.size(), 8u);
    const std::string name = action->items[1].atom;
    std::vector<std::string> params;
    std::set<std::string> bound;
    for (size_t i = 0; i + 1 < action->items.size(); ++i) {
      if (action->items[i].atom == ":parameters") {
        for (const Sexp& p : action->items[i + 1].items) {
          if (p.atom[0] == '?') {
            params.push_back(p.atom);
            bound.insert(p.atom);
          }
        }
      }
    }
    actions[name] = params;
    std::function<void(const Sexp&, std::set<std::string>)> check = [&](const Sexp& s,
                                                                        std::set<std::string> b) {
      if (!s.is_list) return;
      const std::string h = head(s);
      if (h == "exists" || h == "forall") {
        for (const Sexp& v : s.items[1].items) {
          if (v.atom[0] == '?') b.insert(v.atom);
        }
        for (size_t i = 2; i < s.items.size(); ++i) check(s.items[i], b);
        return;
      }
      if (h == "increase") {
        EXPECT_EQ(head(s.items[1]), "total-cost") << name;
        if (s.items[2].is_list) {
          EXPECT_EQ(head(s.items[2]), name == "singulate" ? "singulate-cost" : "push-cost") << name;
          for (size_t i = 1; i < s.items[2].items.size(); ++i) {
            EXPECT_TRUE(b.count(s.items[2].items[i].atom)) << name;
          }
        }
        return;
      }
      if (connectives.count(h)) {
        for (size_t i = 1; i < s.items.size(); ++i) check(s.items[i], b);
        return;
      }
      ASSERT_TRUE(expected.count(h)) << name << " uses undeclared '" << h << "'";
      EXPECT_EQ(s.items.size() - 1, expected.at(h).size()) << name << ": " << h;
      for (size_t i = 1; i < s.items.size(); ++i) {
        EXPECT_TRUE(b.count(s.items[i].atom)) << name << ": unbound " << s.items[i].atom;
      }
    };
    for (size_t i = 0; i + 1 < action->items.size(); ++i) {
      if (action->items[i].atom == ":precondition" || action->items[i].atom == ":effect") {
        check(action->items[i + 1], bound);
      }
    }
  }
  EXPECT_EQ(actions, (std::map<std::string, std::vector<std::string>>{
                         {"grasp", {"?o"}}, {"push", {"?o", "?d"}}, {"singulate", {"?o"}}}));
}

TEST(PddlDomain, StatesTheActionSemantics) {
  // Whitespace-collapsed text, so these literals are layout-independent.
  std::string flat;
  for (char c : writeDomain()) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      if (!flat.empty() && flat.back() != ' ') flat += ' ';
    } else {
      if (c == ')' && !flat.empty() && flat.back() == ' ') flat.pop_back();
      flat += c;
    }
  }
  const size_t grasp = flat.find("(:action grasp");
  const size_t push = flat.find("(:action push");
  const size_t singulate = flat.find("(:action singulate");
  ASSERT_NE(grasp, std::string::npos);
  ASSERT_NE(push, std::string::npos);
  ASSERT_NE(singulate, std::string::npos);
  ASSERT_LT(grasp, push);
  ASSERT_LT(push, singulate);
  const std::string g = flat.substr(grasp, push - grasp);
  const std::string p = flat.substr(push, singulate - push);
  const std::string u = flat.substr(singulate);
  for (const char* lit :
       {"(not (removed ?o))", "(not (grasp_infeasible ?o))", "(not (ik_unfeasible_grasp ?o))",
        "(or (not (ambiguous ?o)) (singulated ?o))", "(not (exists (?x - obj) (on ?x ?o)))",
        "(not (exists (?x - obj) (block_grasp ?x ?o)))", "(removed ?o)", "(not (on ?o ?x))",
        "(not (block_grasp ?o ?x))", "(forall (?d - direction) (not (block_push ?o ?x ?d)))",
        "(increase (total-cost) 1)"}) {
    EXPECT_NE(g.find(lit), std::string::npos) << "grasp lacks " << lit;
  }
  for (const char* lit :
       {"(not (removed ?o))", "(not (push_infeasible ?o ?d))", "(not (ik_unfeasible_dir ?o ?d))",
        "(not (exists (?x - obj) (block_push ?x ?o ?d)))", "(not (exists (?x - obj) (on ?x ?o)))",
        "(not (exists (?x - obj) (on ?o ?x)))", "(not (ik_unfeasible_grasp ?o))",
        "(forall (?e - direction) (not (ik_unfeasible_dir ?o ?e)))", "(not (block_grasp ?o ?x))",
        "(not (block_grasp ?x ?o))", "(not (block_push ?o ?x ?e))", "(not (block_push ?x ?o ?e))",
        "(increase (total-cost) (push-cost ?o ?d))"}) {
    EXPECT_NE(p.find(lit), std::string::npos) << "push lacks " << lit;
  }
  // The singulation: a push's preconditions without block_push, its deletes, and singulated.
  for (const char* lit :
       {"(not (removed ?o))", "(ambiguous ?o)", "(not (singulated ?o))",
        "(not (singulate_infeasible ?o))", "(not (ik_unfeasible_singulate ?o))",
        "(not (exists (?x - obj) (on ?x ?o)))", "(not (exists (?x - obj) (on ?o ?x)))",
        "(singulated ?o)", "(not (ik_unfeasible_grasp ?o))",
        "(forall (?e - direction) (not (ik_unfeasible_dir ?o ?e)))", "(not (block_grasp ?o ?x))",
        "(not (block_grasp ?x ?o))", "(not (block_push ?o ?x ?e))", "(not (block_push ?x ?o ?e))",
        "(increase (total-cost) (singulate-cost ?o))"}) {
    EXPECT_NE(u.find(lit), std::string::npos) << "singulate lacks " << lit;
  }
  EXPECT_EQ(u.find("block_push ?x ?o ?d"), std::string::npos) << "no block_push precondition";
  // Grasping must not touch the ik flags, nor pushing add anything.
  EXPECT_EQ(g.find("ik_unfeasible_dir"), std::string::npos);
  EXPECT_EQ(countOccurrences(p, "(removed ?o)"), 1);  // only inside the precondition's not
}

TEST(PddlDomain, ProblemUsesTheDomainName) {
  Sexp domain, problem;
  std::string why;
  ASSERT_TRUE(parseSexp(writeDomain(), &domain, &why)) << why;
  ASSERT_TRUE(parseSexp(writeProblem(listing32()), &problem, &why)) << why;
  const Sexp* d = findSection(problem, ":domain");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->items[1].atom, domain.items[1].items[1].atom);
}

// ---------------------------------------------------------------------------------------------
// Problem writing.

TEST(PddlProblem, Listing32RoundTrips) {
  const State s = listing32();
  const std::string text = writeProblem(s, "problem_new_full");
  EXPECT_EQ(readProblem(text), s);

  EXPECT_EQ(text.rfind("; ", 0), 0u);
  EXPECT_NE(text.find("written by tableclear"), std::string::npos);
  EXPECT_NE(text.find("(define (problem problem_new_full)"), std::string::npos);
  EXPECT_NE(text.find("dir1 dir2 dir3 dir4 - direction"), std::string::npos);
  EXPECT_EQ(countOccurrences(text, "(= (push-cost "), 20);
  EXPECT_NE(text.find("\n    (= (push-cost o3 dir4) 2)\n"), std::string::npos);
  EXPECT_EQ(countOccurrences(text, "(block_push "), 16);
  EXPECT_EQ(countOccurrences(text, "(block_grasp "), 3);
  EXPECT_NE(text.find("\n    (block_push o1 o0 dir2)\n"), std::string::npos);
  EXPECT_NE(text.find("\n    (block_push o1 o4 dir4)\n"), std::string::npos);
  EXPECT_NE(text.find("\n    (on o0 o1)\n"), std::string::npos);
  EXPECT_EQ(countOccurrences(text, "(removed "), 5);  // the goal, all objects
  EXPECT_NE(text.find("(:metric minimize (total-cost))"), std::string::npos);
  EXPECT_EQ(text.find("; object"), std::string::npos) << "o0..o4 are valid names";
  // One fact per line: no line holds two '(' that open facts in :init.
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    EXPECT_LE(countOccurrences(line, "(block_"), 1) << line;
  }
}

TEST(PddlProblem, FlagsAndPartialGoalRoundTrip) {
  State s = listing32();
  s.objects[2].grasp_feasible = false;
  s.objects[3].push_feasible = {true, false, true, false};
  s.objects[4].push_cost = {1, 200, 75, 3};
  s.ik_unfeasible_grasp = {4};
  s.ik_unfeasible_dir = {{0, 0}, {0, 3}};
  s.removed = {2};
  for (ObjectInfo& info : s.objects) info.in_goal = false;
  s.objects[1].in_goal = true;
  s.objects[3].in_goal = true;
  const std::string text = writeProblem(s);
  EXPECT_NE(text.find("\n    (grasp_infeasible o2)\n"), std::string::npos);
  EXPECT_NE(text.find("\n    (push_infeasible o3 dir2)\n"), std::string::npos);
  EXPECT_NE(text.find("\n    (push_infeasible o3 dir4)\n"), std::string::npos);
  EXPECT_NE(text.find("\n    (= (push-cost o4 dir2) 200)\n"), std::string::npos);
  EXPECT_NE(text.find("\n    (ik_unfeasible_dir o0 dir4)\n"), std::string::npos);
  EXPECT_NE(text.find("(:goal (and\n    (removed o1)\n    (removed o3)\n  ))"), std::string::npos);
  EXPECT_EQ(readProblem(text), s);
}

TEST(PddlProblem, EmptyStateIsValidPddl) {
  const State empty;
  const std::string text = writeProblem(empty);
  EXPECT_NE(text.find("\n  (:goal (and))\n"), std::string::npos) << text;
  Sexp root;
  std::string why;
  ASSERT_TRUE(parseSexp(text, &root, &why)) << why;
  const State back = readProblem(text);
  EXPECT_EQ(back, empty);
  EXPECT_EQ(back.numObjects(), 0);
}

TEST(PddlProblem, EmptyGoalWithObjectsRoundTrips) {
  // A sub-goal that drops every object: "remove nothing", not "remove everything".
  State s = listing32();
  for (ObjectInfo& info : s.objects) info.in_goal = false;
  ASSERT_TRUE(s.goalObjects().empty());
  const std::string text = writeProblem(s);
  EXPECT_NE(text.find("\n  (:goal (and))\n"), std::string::npos) << text;
  EXPECT_EQ(countOccurrences(text, "(removed "), 0) << text;
  Sexp root;
  std::string why;
  ASSERT_TRUE(parseSexp(text, &root, &why)) << why;
  const State back = readProblem(text);
  EXPECT_EQ(back, s);
  EXPECT_EQ(back.numObjects(), s.numObjects());
  EXPECT_TRUE(back.goalObjects().empty());
  EXPECT_NE(back, listing32()) << "the empty goal must not read back as the full goal";
  EXPECT_EQ(writeProblem(back), text);
}

TEST(PddlProblem, ProblemNameIsSanitised) {
  const State s = listing32();
  EXPECT_NE(writeProblem(s, "scene 3/run#2").find("(problem scene_3_run_2)"), std::string::npos);
  EXPECT_NE(writeProblem(s, "7up").find("(problem p_7up)"), std::string::npos);
  EXPECT_NE(writeProblem(s, "").find("(problem table-clearing)"), std::string::npos);
  EXPECT_EQ(readProblem(writeProblem(s, "((evil))")), s);
}

TEST(PddlProblem, WriteRejectsAnInvalidState) {
  State s = listing32();
  s.on.push_back({0, 9});
  EXPECT_THROW(writeProblem(s), tableclear::InvalidArgument);
}

TEST(PddlProblem, ReadsOtherLayoutsAndCase) {
  // Several facts per line, tabs, CRLF, upper case keywords and names, the goal as one atom.
  const std::string text =
      "(DEFINE (PROBLEM x) (:DOMAIN Table-Clearing)\r\n"
      "\t(:objects Cup Plate - OBJ DIR1 dir2 Dir3 dir4 - Direction) ; trailing comment\r\n"
      "(:init (= (total-cost) 0) (ON cup PLATE) (Block_Push plate CUP DIR3)"
      " (= (push-cost cup dir1) 4) (= (push-cost cup dir2) 4) (= (push-cost cup dir3) 4)"
      " (= (push-cost cup dir4) 4) (= (push-cost plate dir1) 1) (= (push-cost plate dir2) 1)"
      " (= (push-cost plate dir3) 1) (= (push-cost plate dir4) 1))\r\n"
      "(:goal (REMOVED plate)))";
  State expected;
  expected.objects = {object("Cup", 4), object("Plate", 1)};
  expected.on = {{0, 1}};
  expected.block_push = {{1, 0, 2}};
  expected.objects[0].in_goal = false;
  EXPECT_EQ(readProblem(text), expected);
}

// ---------------------------------------------------------------------------------------------
// Names.

State named(const std::vector<std::string>& names) {
  State s;
  for (const std::string& n : names) s.objects.push_back(object(n, 3));
  s.on = {{0, 1}};
  if (names.size() > 2) s.block_push = {{2, 0, 1}};
  return s;
}

TEST(PddlNames, ValidNamesAreKept) {
  const State s = named({"wood_cube_8cm", "Box-2", "x"});
  EXPECT_EQ(pddlObjectNames(s), (std::vector<std::string>{"wood_cube_8cm", "Box-2", "x"}));
  const std::string text = writeProblem(s);
  EXPECT_NE(text.find("\n    (on wood_cube_8cm Box-2)\n"), std::string::npos);
  EXPECT_EQ(text.find("; object"), std::string::npos);
  EXPECT_EQ(readProblem(text), s);
}

TEST(PddlNames, InvalidOrClashingNamesFallBack) {
  const std::vector<std::vector<std::string>> cases = {
      {"3box", "cup"}, {"a b", "cup"},         {"dir1", "cup"}, {"Box", "box"},
      {"cup", "DIR4"}, {"caf\xc3\xa9", "cup"}, {"cup", "_x"},   {"cup", "a.b"},
      {"cup", "-x"},   {"o1", "o0", "3d"},     {"cup", "(on)"}, {"cup", "a;b"},
  };
  for (const auto& names : cases) {
    const State s = named(names);
    std::vector<std::string> expected;
    for (size_t i = 0; i < names.size(); ++i) expected.push_back("o" + std::to_string(i));
    EXPECT_EQ(pddlObjectNames(s), expected) << names[0] << ", " << names[1];
    const std::string text = writeProblem(s);
    EXPECT_NE(text.find("\n    (on o0 o1)\n"), std::string::npos) << text;
    const State back = readProblem(text);
    EXPECT_EQ(back, s) << text;
    if (back.numObjects() == s.numObjects()) {
      for (int i = 0; i < s.numObjects(); ++i) {
        EXPECT_EQ(back.objects[static_cast<size_t>(i)].name, names[static_cast<size_t>(i)]);
      }
    }
  }
  EXPECT_NE(writeProblem(named({"3box", "cup"})).find("; object o0 = 3box\n"), std::string::npos);
  EXPECT_NE(writeProblem(named({"a b", "cup"})).find("; object o0 = a b\n"), std::string::npos);
}

TEST(PddlNames, NamesAwkwardInACommentAreQuoted) {
  const std::vector<std::string> awkward = {" lead",    "trail\t", "line\nbreak", "\"quoted\"",
                                            "back\\sl", "cr\r",    "  ",          "del\x7f",
                                            "= eq",     "\\x41"};
  const State s = named({awkward[0], awkward[1], awkward[2], awkward[3], awkward[4], awkward[5],
                         awkward[6], awkward[7], awkward[8], awkward[9]});
  const std::string text = writeProblem(s);
  EXPECT_NE(text.find("; object o2 = \"line\\x0abreak\"\n"), std::string::npos) << text;
  EXPECT_NE(text.find("; object o4 = back\\sl\n"), std::string::npos) << text;
  EXPECT_EQ(readProblem(text), s);
}

TEST(PddlNames, HandWrittenNameCommentsRestoreNames) {
  const std::string text =
      "; object A = first box\n"
      "; object b = \"second \\\"box\\\"\"   \n"
      ";object-like comment that is not a mapping\n"
      "(define (problem x) (:domain table-clearing) (:objects a b - obj dir1 dir2 dir3 dir4 - "
      "direction)\n"
      "(:init (= (push-cost a dir1) 1) (= (push-cost a dir2) 1) (= (push-cost a dir3) 1)\n"
      " (= (push-cost a dir4) 1) (= (push-cost b dir1) 1) (= (push-cost b dir2) 1)\n"
      " (= (push-cost b dir3) 1) (= (push-cost b dir4) 1))\n"
      "(:goal (and (removed a) (removed b))))\n";
  const State s = readProblem(text);
  ASSERT_EQ(s.numObjects(), 2);
  EXPECT_EQ(s.objects[0].name, "first box");
  EXPECT_EQ(s.objects[1].name, "second \"box\"");
  EXPECT_EQ(s.goalObjects(), (std::vector<ObjectId>{0, 1}));
}

// ---------------------------------------------------------------------------------------------
// Property: random states round-trip exactly.

std::string randomValidName(std::mt19937& rng) {
  static const std::string first = "abcxyzABCXYZ";
  static const std::string rest = "abcdefxyzABCXYZ0123456789-_";
  std::string s(1, first[rng() % first.size()]);
  const int len = static_cast<int>(rng() % 8);
  for (int i = 0; i < len; ++i) s += rest[rng() % rest.size()];
  return s;
}

std::string randomAnyName(std::mt19937& rng) {
  static const std::vector<std::string> pieces = {
      "a",    "Z",  "0",   "7",    " ",    "\t",    "\n", "\r",       "\"",
      "\\",   ";",  "(",   ")",    "=",    "-",     "_",  "\xc3\xa9", "\xe2\x82\xac",
      "dir1", "o3", "x41", "\x01", "\x7f", "object"};
  std::string s;
  const int len = 1 + static_cast<int>(rng() % 6);
  for (int i = 0; i < len; ++i) s += pieces[rng() % pieces.size()];
  return s;
}

State randomState(std::mt19937& rng) {
  State s;
  const int n = 1 + static_cast<int>(rng() % 12);
  const int name_mode = static_cast<int>(rng() % 4);  // 0,1: valid; 2: mixed; 3: arbitrary
  const int goal_mode = static_cast<int>(rng() % 4);  // 0: all; 1: none; 2,3: random subset
  std::set<std::string> used;
  for (int i = 0; i < n; ++i) {
    ObjectInfo info;
    do {
      if (name_mode <= 1) {
        info.name = randomValidName(rng);
      } else if (name_mode == 2) {
        info.name = rng() % 5 == 0 ? randomAnyName(rng) : randomValidName(rng);
      } else {
        info.name = randomAnyName(rng);
      }
    } while (!used.insert(info.name).second);
    info.grasp_feasible = rng() % 4 != 0;
    for (int d = 0; d < kNumDirections; ++d) {
      info.push_feasible[static_cast<size_t>(d)] = rng() % 5 != 0;
      info.push_cost[static_cast<size_t>(d)] = 1 + static_cast<int>(rng() % 200);
    }
    info.in_goal = goal_mode == 0 || (goal_mode >= 2 && rng() % 2 == 0);
    s.objects.push_back(info);
  }
  auto obj = [&] { return static_cast<ObjectId>(rng() % static_cast<unsigned>(n)); };
  auto dir = [&] { return static_cast<DirectionId>(rng() % kNumDirections); };
  auto count = [&](int max) { return static_cast<int>(rng() % static_cast<unsigned>(max + 1)); };
  if (n >= 2) {
    for (int k = count(n); k > 0; --k) {
      const ObjectId a = obj(), b = obj();
      if (a != b) s.on.push_back({a, b});
    }
    for (int k = count(2 * n); k > 0; --k) {
      const ObjectId a = obj(), b = obj();
      if (a != b) s.block_grasp.push_back({a, b});
    }
    for (int k = count(4 * n); k > 0; --k) {
      const ObjectId a = obj(), b = obj();
      if (a != b) s.block_push.push_back({a, b, dir()});
    }
  }
  for (int k = count(n); k > 0; --k) s.ik_unfeasible_grasp.push_back(obj());
  for (int k = count(2 * n); k > 0; --k) s.ik_unfeasible_dir.push_back({obj(), dir()});
  for (int k = count(n / 2); k > 0; --k) s.removed.push_back(obj());
  return s;
}

TEST(PddlProperty, RandomStatesRoundTripExactly) {
  std::mt19937 rng(20240611u);
  int fallbacks = 0, kept = 0, empty_goals = 0, partial_goals = 0;
  for (int trial = 0; trial < 2500; ++trial) {
    const State s = randomState(rng);
    const size_t goal_size = s.goalObjects().size();
    if (goal_size == 0) ++empty_goals;
    if (goal_size > 0 && goal_size < s.objects.size()) ++partial_goals;
    const std::string text = writeProblem(s, "trial-" + std::to_string(trial));
    State back;
    try {
      back = readProblem(text, "trial.pddl");
    } catch (const InputError& e) {
      FAIL() << "trial " << trial << ": " << e.what() << "\n" << text;
    }
    ASSERT_EQ(back, s) << "trial " << trial << "\n" << text;
    // Writing what was read gives the same text: the writer is deterministic and canonical.
    ASSERT_EQ(writeProblem(back, "trial-" + std::to_string(trial)), text) << "trial " << trial;
    // The names are either all original or all o0..; never a mixture.
    const std::vector<std::string> names = pddlObjectNames(s);
    bool all_original = true;
    for (int i = 0; i < s.numObjects(); ++i) {
      all_original =
          all_original && names[static_cast<size_t>(i)] == s.objects[static_cast<size_t>(i)].name;
    }
    if (all_original) {
      ++kept;
      EXPECT_EQ(text.find("; object"), std::string::npos);
    } else {
      ++fallbacks;
      for (int i = 0; i < s.numObjects(); ++i) {
        ASSERT_EQ(names[static_cast<size_t>(i)], "o" + std::to_string(i));
      }
    }
  }
  // Both naming paths are exercised by the seed.
  EXPECT_GT(kept, 500);
  EXPECT_GT(fallbacks, 500);
  // So are empty goals ("remove nothing") and partial ones.
  EXPECT_GT(empty_goals, 500);
  EXPECT_GT(partial_goals, 500);
}

// ---------------------------------------------------------------------------------------------
// Malformed input: code and line.

// A valid problem whose line 7 is `fact7` (line numbers are 1-based, shown on the right).
std::string baseProblem(const std::string& fact7 = "(on a b)",
                        const std::string& objects4 = "a b - obj dir1 dir2 dir3 dir4 - direction",
                        const std::string& goal11 = "(:goal (and (removed a)))",
                        const std::string& line1 = "; test problem") {
  const std::vector<std::string> lines = {
      line1,                            // 1
      "(define (problem t)",            // 2
      "  (:domain table-clearing)",     // 3
      "  (:objects " + objects4 + ")",  // 4
      "  (:init",                       // 5
      "    (= (total-cost) 0)",         // 6
      "    " + fact7,                   // 7
      "    (= (push-cost a dir1) 1) (= (push-cost a dir2) 1) (= (push-cost a dir3) 1) "
      "(= (push-cost a dir4) 1)",  // 8
      "    (= (push-cost b dir1) 1) (= (push-cost b dir2) 1) (= (push-cost b dir3) 1) "
      "(= (push-cost b dir4) 1)",           // 9
      "  )",                                // 10
      "  " + goal11,                        // 11
      "  (:metric minimize (total-cost))",  // 12
      ")",                                  // 13
  };
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  return text;
}

TEST(PddlErrors, BaseProblemIsValid) {
  const State s = readProblem(baseProblem());
  ASSERT_EQ(s.numObjects(), 2);
  EXPECT_EQ(s.on, (std::vector<On>{{0, 1}}));
  EXPECT_EQ(s.goalObjects(), (std::vector<ObjectId>{0}));
}

TEST(PddlErrors, EmptyGoalWithObjectsIsAccepted) {
  const State s = readProblem(
      baseProblem("(on a b)", "a b - obj dir1 dir2 dir3 dir4 - direction", "(:goal (and))"));
  ASSERT_EQ(s.numObjects(), 2);
  EXPECT_TRUE(s.goalObjects().empty());
  EXPECT_FALSE(s.objects[0].in_goal);
  EXPECT_FALSE(s.objects[1].in_goal);
}

TEST(PddlErrors, CodeAndLine) {
  struct Case {
    std::string text;
    ExitCode code;
    int line;
    std::string contains;
  };
  const ExitCode kM = ExitCode::kMalformedFile;
  const ExitCode kI = ExitCode::kInvalidContent;
  const std::string ok_objects = "a b - obj dir1 dir2 dir3 dir4 - direction";
  const std::string ok_goal = "(:goal (and (removed a)))";
  std::string deep = "(define (problem t)";
  for (int i = 0; i < 40; ++i) deep += "\n(";
  const std::vector<Case> cases = {
      {baseProblem("(stacked a b)"), kI, 7, "unknown predicate 'stacked'"},
      {baseProblem("(not (on a b))"), kI, 7, "unknown predicate 'not'"},
      {baseProblem("(on a)"), kI, 7, "takes 2 arguments, got 1"},
      {baseProblem("(block_push a b)"), kI, 7, "takes 3 arguments"},
      {baseProblem("(removed a b)"), kI, 7, "takes 1 argument, got 2"},
      {baseProblem("(on a c)"), kI, 7, "unknown object 'c'"},
      {baseProblem("(block_push a b north)"), kI, 7, "unknown object 'north'"},
      {baseProblem("(on a dir1)"), kI, 7, "not an obj"},
      {baseProblem("(ik_unfeasible_dir a b)"), kI, 7, "not a direction"},
      {baseProblem("(on a a)"), kI, 7, "itself"},
      {baseProblem("(block_grasp b B)"), kI, 7, "itself"},
      {baseProblem("(= (push-cost a dir1) 0)"), kI, 7, "push-cost '0'"},
      {baseProblem("(= (push-cost a dir1) 1.5)"), kI, 7, "push-cost '1.5'"},
      {baseProblem("(= (push-cost a dir1) 99999999999)"), kI, 7, "push-cost"},
      {baseProblem("(= (push-cost a dir1) 5)"), kI, 8, "set again"},
      {baseProblem("(= (total-cost) 3)"), kI, 7, "total-cost"},
      {baseProblem("(= (speed a) 3)"), kI, 7, "unknown function 'speed'"},
      {baseProblem("foo"), kM, 7, "unexpected token 'foo'"},
      {baseProblem("((on) a b)"), kM, 7, "unexpected '('"},
      {baseProblem("()"), kM, 7, "empty list"},
      {baseProblem("(on a b"), kM, 13, "unexpected end of file"},
      {baseProblem() + ")\n", kM, 14, "unexpected ')'"},
      {baseProblem() + "(define)\n", kM, 14, "after the end of the problem"},
      {baseProblem() + "extra\n", kM, 14, "unexpected token 'extra'"},
      {baseProblem("(on a b)", ok_objects, ""), kM, 13, "missing (:goal ...) section"},
      {baseProblem("(on a b)", ok_objects, ok_goal + " " + ok_goal), kM, 11, "a second (:goal"},
      {baseProblem("(on a b)", ok_objects, "(:constraints)"), kM, 11, "unexpected section"},
      {baseProblem("(on a b)", ok_objects, "(:goal (or (removed a)))"), kI, 11, "unsupported goal"},
      {baseProblem("(on a b)", ok_objects, "(:goal (and (removed a)) x)"), kM, 11, "unexpected"},
      {baseProblem("(on a b)", ok_objects, "(:goal (and (removed z)))"), kI, 11, "unknown object"},
      {baseProblem("(on a b)", "a b dir1 dir2 dir3 dir4 - direction"), kI, 4, "direction 'a'"},
      {baseProblem("(on a b)", "a b dir1 dir2 dir3 dir4"), kI, 4, "has no type"},
      {baseProblem("(on a b)", "a b - thing"), kI, 4, "unknown type 'thing'"},
      {baseProblem("(on a b)", "a b A - obj dir1 dir2 dir3 dir4 - direction"), kI, 4, "twice"},
      {baseProblem("(on a b)", "a b Dir2 - obj dir1 dir3 dir4 - direction"), kI, 4, "direction"},
      {baseProblem("(on a b)", "a b - obj dir1 dir2 dir3 dir4 -"), kM, 4, "a type after '-'"},
      {baseProblem("(on a b)", "- obj"), kM, 4, "'-' without names"},
      {baseProblem("(on a b)", ok_objects, ok_goal, "; object z = foo"), kI, 1, "unknown object"},
      {baseProblem("(on a b)", ok_objects, ok_goal, "; object a = b"), kI, 1, "two objects"},
      {baseProblem("(on a b)", ok_objects, ok_goal, "; object a = \"x"), kM, 1, "unterminated"},
      {baseProblem("(on a b)", ok_objects, ok_goal, "; object a = \"\\q\""), kM, 1, "bad escape"},
      {baseProblem("(on a b)", ok_objects, ok_goal, "; object a = \"x\" y"), kM, 1, "after"},
      {baseProblem("(on a b)", ok_objects, ok_goal, "; object a = \"\""), kI, 1, "empty"},
      {"", kM, 1, "unexpected end of file"},
      {"; only a comment\n\n", kM, 1, "unexpected end of file"},
      {"\n\n  problem", kM, 3, "unexpected token 'problem'"},
      {"(define (domain table-clearing))", kM, 1, "expected 'problem'"},
      {"(define (problem t)\n(:domain table-clearing)\n(:objects)\n(:init)\n)", kM, 5,
       "missing (:goal"},
      {"(define (problem t)\n(:domain table-clearing)\n(:objects)\n(:init)\n(:goal (and))\n"
       "(:metric maximize (total-cost)))",
       kI, 6, "unsupported metric"},
      {deep, kM, 33, "nested deeper"},
  };
  for (const Case& c : cases) {
    const InputError e = readError(c.text);
    const std::string message = e.what();
    EXPECT_EQ(e.code(), c.code) << message << "\n--- input:\n" << c.text;
    const std::string prefix = "case.pddl:" + std::to_string(c.line) + ": ";
    EXPECT_EQ(message.rfind(prefix, 0), 0u) << "expected prefix '" << prefix << "': " << message;
    EXPECT_NE(message.find(c.contains), std::string::npos)
        << "expected '" << c.contains << "' in: " << message;
  }
}

TEST(PddlErrors, MissingPushCostIsReported) {
  std::string text = baseProblem();
  const size_t line9 = text.find("    (= (push-cost b dir1)");
  text.replace(line9, text.find('\n', line9) - line9, "    (= (push-cost b dir1) 1)");
  const InputError e = readError(text);
  EXPECT_EQ(e.code(), ExitCode::kInvalidContent);
  EXPECT_NE(std::string(e.what()).find("case.pddl:10: missing (= (push-cost b dir2) N)"),
            std::string::npos)
      << e.what();
}

TEST(PddlErrors, SourceNameIsUsed) {
  const InputError e = readError(baseProblem("(stacked a b)"), "/tmp/scene_1/problem.pddl");
  EXPECT_EQ(std::string(e.what()).rfind("/tmp/scene_1/problem.pddl:7: ", 0), 0u) << e.what();
}

// ---------------------------------------------------------------------------------------------
// Fast Downward, only where it is installed (it normally is not).

std::string findOnPath(const std::vector<std::string>& programs) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return "";
  std::istringstream dirs(path);
  for (std::string dir; std::getline(dirs, dir, ':');) {
    for (const std::string& p : programs) {
      const std::filesystem::path candidate = std::filesystem::path(dir) / p;
      std::error_code ec;
      if (std::filesystem::is_regular_file(candidate, ec)) return candidate.string();
    }
  }
  return "";
}

TEST(PddlFastDownward, SolvesListing32) {
  const std::string fd = findOnPath({"fast-downward", "fast-downward.py"});
  if (fd.empty()) GTEST_SKIP() << "fast-downward is not on PATH";
  const auto dir = std::filesystem::temp_directory_path() / "tableclear_test_pddl_fd";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "domain.pddl") << writeDomain();
  std::ofstream(dir / "problem.pddl") << writeProblem(listing32());
  const std::string plan = (dir / "sas_plan").string();
  std::filesystem::remove(plan);
  const std::string cmd = "cd '" + dir.string() + "' && '" + fd + "' --plan-file '" + plan +
                          "' domain.pddl problem.pddl --search 'astar(blind())' > fd.log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "see " << (dir / "fd.log").string();
  std::ifstream in(plan);
  std::stringstream content;
  content << in.rdbuf();
  // Five objects must all be grasped.
  EXPECT_EQ(countOccurrences(content.str(), "(grasp "), 5) << content.str();
}

TEST(PddlRead, AnyDomainNameIsAcceptedAndReported) {
  // The thesis's problems name another domain than its domain file (Listings 3.1, 3.2).
  ProblemInfo info;
  const State s =
      readProblem("(define (problem t)\n(:domain blocks)\n(:objects)\n(:init)\n(:goal (and)))",
                  "case.pddl", &info);
  EXPECT_EQ(s.numObjects(), 0);
  EXPECT_EQ(info.domain_name, "blocks");
  EXPECT_EQ(info.problem_name, "t");
}

// ---------------------------------------------------------------------------------------------
// The singulation push (issue 17).

/// Marks some objects of `s` ambiguous (their pushes infeasible, State::validate), with random
/// singulations, singulated facts and ik flags; `rng` is separate from the one that made `s`.
State withAmbiguousObjects(State s, std::mt19937& rng) {
  for (ObjectInfo& info : s.objects) {
    if (rng() % 3 != 0) continue;
    info.ambiguous = true;
    info.push_feasible = {false, false, false, false};
    info.singulate_feasible = rng() % 4 != 0;
    info.singulate_cost = 1 + static_cast<int>(rng() % 150);
  }
  for (ObjectId o = 0; o < s.numObjects(); ++o) {
    if (!s.objects[static_cast<size_t>(o)].ambiguous) continue;
    if (rng() % 4 == 0) s.singulated.push_back(o);
    if (rng() % 4 == 0) s.ik_unfeasible_singulate.push_back(o);
  }
  return s;
}

TEST(PddlSingulation, AProblemWithoutAmbiguousObjectsSaysNothingOfSingulations) {
  const std::string text = writeProblem(listing32());
  EXPECT_EQ(text.find("singulat"), std::string::npos) << text;
  EXPECT_EQ(text.find("ambiguous"), std::string::npos) << text;
}

TEST(PddlSingulation, AmbiguousObjectsAndTheirFactsAreWritten) {
  State s = listing32();
  s.objects[2].ambiguous = true;
  s.objects[2].push_feasible = {false, false, false, false};
  s.objects[2].singulate_feasible = true;
  s.objects[2].singulate_cost = 7;
  s.objects[4].ambiguous = true;
  s.objects[4].push_feasible = {false, false, false, false};
  s.singulated = {2};
  s.ik_unfeasible_singulate = {4};
  const std::string text = writeProblem(s);
  for (const char* line :
       {"    (ambiguous o2)\n", "    (= (singulate-cost o2) 7)\n", "    (ambiguous o4)\n",
        "    (= (singulate-cost o4) 1)\n", "    (singulate_infeasible o4)\n",
        "    (singulated o2)\n", "    (ik_unfeasible_singulate o4)\n"}) {
    EXPECT_NE(text.find(line), std::string::npos) << line << " in\n" << text;
  }
  EXPECT_EQ(text.find("(singulate_infeasible o2)"), std::string::npos);
  EXPECT_EQ(readProblem(text), s);
}

TEST(PddlSingulation, RandomStatesWithAmbiguousObjectsRoundTripExactly) {
  std::mt19937 rng(20240611u);
  std::mt19937 ambiguity(17u);
  int ambiguous = 0, singulated = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    const State s = withAmbiguousObjects(randomState(rng), ambiguity);
    ASSERT_NO_THROW(s.validate()) << "trial " << trial;
    for (const ObjectInfo& info : s.objects) ambiguous += info.ambiguous;
    singulated += static_cast<int>(s.singulated.size());
    const std::string text = writeProblem(s, "trial-" + std::to_string(trial));
    State back;
    try {
      back = readProblem(text, "trial.pddl");
    } catch (const InputError& e) {
      FAIL() << "trial " << trial << ": " << e.what() << "\n" << text;
    }
    ASSERT_EQ(back, s) << "trial " << trial << "\n" << text;
    ASSERT_EQ(writeProblem(back, "trial-" + std::to_string(trial)), text) << "trial " << trial;
  }
  EXPECT_GT(ambiguous, 1500);
  EXPECT_GT(singulated, 300);
}

TEST(PddlSingulation, BadSingulationFactsAreReported) {
  const std::string ambiguous_a =
      "    (ambiguous a) (push_infeasible a dir1) (push_infeasible a dir2) (push_infeasible a "
      "dir3) (push_infeasible a dir4)";
  struct Case {
    std::string fact7;
    std::string says;
  };
  const Case cases[] = {
      {ambiguous_a, "case.pddl:7: missing (= (singulate-cost a) N)"},
      {"(= (singulate-cost a) 3)", "case.pddl:7: singulate-cost of a, which is not (ambiguous a)"},
      {"(singulated a)", "case.pddl:7: singulated a, which is not (ambiguous a)"},
      {"(= (singulate-cost a) 0)", "case.pddl:7: singulate-cost '0', expected an integer"},
      {"(= (singulate-cost a dir1) 2)", "case.pddl:7: 'singulate-cost' takes 1 argument, got 2"},
      {"(ambiguous a b)", "case.pddl:7: 'ambiguous' takes 1 argument, got 2"},
      {"(ambiguous a) (= (singulate-cost a) 2)", "push dir1 is feasible"},
  };
  for (const Case& c : cases) {
    const InputError e = readError(baseProblem(c.fact7));
    EXPECT_EQ(e.code(), ExitCode::kInvalidContent) << c.fact7;
    EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << c.fact7 << ": " << e.what();
  }
  // An ambiguous object whose singulation is infeasible needs no cost.
  const State s = readProblem(baseProblem(ambiguous_a + " (singulate_infeasible a)"), "case.pddl");
  EXPECT_TRUE(s.objects[0].ambiguous);
  EXPECT_FALSE(s.objects[0].singulate_feasible);
}

TEST(PddlSingulation, TheDomainBeforeIssue17IsStillOurOwn) {
  // applyGroundedDomain accepts tableclear's lifted domain, with or without singulate.
  State s = listing32();
  const State before = s;
  applyGroundedDomain(writeDomain(), "domain.pddl", s);
  EXPECT_EQ(s, before);
  std::string old_domain = writeDomain();
  old_domain.erase(old_domain.find("  (:action singulate"));
  old_domain += ")\n";
  applyGroundedDomain(old_domain, "old-domain.pddl", s);
  EXPECT_EQ(s, before);
}

}  // namespace
}  // namespace tableclear::symbolic
