// End-to-end tests of the real tableclear binary on real files.

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/symbolic/pddl.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

using tableclear::test::CliRun;
using tableclear::test::runCli;

class Cli : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return dir_.file(name); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
    return path(name);
  }
  tableclear::test::TempDir dir_;
};

const std::string kData = TABLECLEAR_DATA_DIR;

TEST_F(Cli, StateWritesJsonAndPddlThatAgree) {
  const CliRun ok = runCli("state " + kData + "/scenes/thesis/simple5_1.json --json " +
                           path("s.json") + " --pddl-dir " + path("pddl"));
  ASSERT_EQ(ok.code, 0) << ok.output;
  EXPECT_NE(ok.output.find("block_push"), std::string::npos);
  EXPECT_NE(ok.output.find("time (ms)"), std::string::npos);

  const auto doc = nlohmann::json::parse(tableclear::readTextFile(path("s.json")));
  EXPECT_EQ(doc["format"], "tableclear-state/1");
  ASSERT_EQ(doc["objects"].size(), 5u);
  EXPECT_EQ(doc["objects"][0]["name"], "wood_cube_5cm");
  EXPECT_TRUE(doc["objects"][0]["graspable"].is_boolean());
  EXPECT_EQ(doc["pushes"].size(), 20u);
  for (const char* key : {"models", "on", "block_grasp", "block_push", "total"}) {
    EXPECT_TRUE(doc["timings_ms"][key].is_number()) << key;
  }
  EXPECT_EQ(doc["facts"]["on"],
            nlohmann::json::parse(R"([["wood_cylinder_5x2cm","wood_cube_10cm"]])"));

  // The PDDL problem carries the same facts as the JSON.
  ASSERT_TRUE(fs::exists(path("pddl/domain.pddl")));
  const auto state = tableclear::symbolic::readProblem(
      tableclear::readTextFile(path("pddl/problem.pddl")), path("pddl/problem.pddl"));
  auto name = [&](int i) { return state.objects[static_cast<size_t>(i)].name; };
  std::set<std::string> from_pddl, from_json;
  for (const auto& f : state.block_push) {
    from_pddl.insert(name(f.blocker) + " " + name(f.pushed) + " " +
                     tableclear::symbolic::directionName(f.dir));
  }
  for (const auto& f : doc["facts"]["block_push"]) {
    from_json.insert(f[0].get<std::string>() + " " + f[1].get<std::string>() + " " +
                     f[2].get<std::string>());
  }
  EXPECT_EQ(from_pddl, from_json);
  EXPECT_EQ(state.block_grasp.size(), doc["facts"]["block_grasp"].size());
  for (const auto& p : doc["pushes"]) {
    const int o = [&] {
      for (int i = 0; i < state.numObjects(); ++i)
        if (name(i) == p["object"]) return i;
      return -1;
    }();
    ASSERT_GE(o, 0);
    const int d = tableclear::symbolic::directionFromName(p["dir"]);
    EXPECT_EQ(state.objects[static_cast<size_t>(o)].push_cost[static_cast<size_t>(d)],
              p["cost"].get<int>());
    EXPECT_EQ(state.objects[static_cast<size_t>(o)].push_feasible[static_cast<size_t>(d)],
              p["feasible"].get<bool>());
  }
}

TEST_F(Cli, DefaultSceneIsTheMainJob) {
  const CliRun r = runCli("state --json " + path("s.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto doc = nlohmann::json::parse(tableclear::readTextFile(path("s.json")));
  EXPECT_EQ(doc["objects"].size(), 7u);
  EXPECT_EQ(doc["scene"], "default7");
}

TEST_F(Cli, AllThesisScenesRun) {
  for (const char* s : {"simple3_1", "simple4_1", "simple5_1", "comparison1"}) {
    const CliRun r = runCli("state -q " + kData + "/scenes/thesis/" + s + ".json");
    EXPECT_EQ(r.code, 0) << s << ": " << r.output;
    EXPECT_TRUE(r.output.empty()) << "--quiet printed: " << r.output;
  }
}

TEST_F(Cli, BadSceneFilesFailCleanlyAndLeaveNoOutput) {
  const std::string good_object =
      R"({"name":"a","shape":"box","size":[0.05,0.1,0.05],"xyz":[0.6,0,0.025]})";
  auto scene = [&](const std::string& objects) {
    return R"({"format":"tableclear-scene/1","name":"t","table":{"center":[0.75,0],"size":[1.2,1]},"objects":[)" +
           objects + "]}";
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"missing key", R"({"format":"tableclear-scene/1","name":"t","objects":[]})"},
      {"wrong type", scene(R"({"name":"a","shape":"box","size":"big","xyz":[0.6,0,0.025]})")},
      {"negative size",
       scene(R"({"name":"a","shape":"box","size":[0.05,-0.1,0.05],"xyz":[0.6,0,0.025]})")},
      {"unknown shape",
       scene(R"({"name":"a","shape":"sphere","radius":0.03,"xyz":[0.6,0,0.025]})")},
      {"NaN", scene(R"({"name":"a","shape":"box","size":[0.05,NaN,0.05],"xyz":[0.6,0,0.025]})")},
      {"not JSON", scene(good_object).substr(0, 60)},
  };
  const std::vector<std::string> mention = {"table", "size", "size", "sphere", "NaN", "JSON"};
  for (size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].first);
    const std::string file = write("bad" + std::to_string(i) + ".json", cases[i].second);
    const CliRun r =
        runCli("state " + file + " --json " + path("out.json") + " --pddl-dir " + path("pddl"));
    EXPECT_GE(r.code, 30) << r.output;
    EXPECT_LE(r.code, 39) << r.output;
    EXPECT_NE(r.output.find(file), std::string::npos)
        << "message should name the file: " << r.output;
    EXPECT_NE(r.output.find(mention[i]), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(path("out.json")));
    EXPECT_FALSE(fs::exists(path("pddl")));
  }
}

TEST_F(Cli, MissingFileUnknownOptionAndUnwritableOutput) {
  CliRun r = runCli("state " + path("nope.json"));
  EXPECT_EQ(r.code, 31) << r.output;
  EXPECT_NE(r.output.find("nope.json"), std::string::npos);

  r = runCli("state --no-such-option");
  EXPECT_EQ(r.code, 30) << r.output;

  r = runCli("");
  EXPECT_EQ(r.code, 30) << r.output;

  r = runCli("state --grid-step -1");
  EXPECT_EQ(r.code, 30) << r.output;

  r = runCli("state --json " + path("no/such/dir/s.json"));
  EXPECT_EQ(r.code, 34) << r.output;
  EXPECT_FALSE(fs::exists(path("no")));

  // A file where the PDDL folder should be: nothing at all is written.
  write("blocker", "x");
  r = runCli("state --json " + path("s.json") + " --pddl-dir " + path("blocker"));
  EXPECT_EQ(r.code, 34) << r.output;
  EXPECT_FALSE(fs::exists(path("s.json")));
}

const std::string kSource = TABLECLEAR_SOURCE_DIR;

TEST_F(Cli, PlanThesisListingWithItsGroundedDomain) {
  const CliRun r =
      runCli("plan " + kSource + "/tests/data/thesis/listing_3_2_problem.pddl --domain " + kSource +
             "/tests/data/thesis/listing_3_1_domain_cost2.pddl --json " + path("plan.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto doc = nlohmann::json::parse(tableclear::readTextFile(path("plan.json")));
  EXPECT_EQ(doc["format"], "tableclear-plan/1");
  EXPECT_EQ(doc["status"], "solved");
  EXPECT_EQ(doc["cost"], 9);
  EXPECT_EQ(doc["plan"].size(), 7u);
  EXPECT_TRUE(doc["expanded"].is_number_integer());
  EXPECT_TRUE(doc["time_ms"].is_number());
  EXPECT_EQ(doc["plan"][0].get<std::string>().front(), '(');
}

TEST_F(Cli, PlanWithoutCostsWarnsAndUsesOne) {
  const CliRun r = runCli("plan " + kSource +
                          "/tests/data/thesis/listing_3_2_problem.pddl --json " + path("p.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("every push costs 1"), std::string::npos) << r.output;
  EXPECT_EQ(nlohmann::json::parse(tableclear::readTextFile(path("p.json")))["cost"], 7);
}

TEST_F(Cli, StateThenPlanFromPddlAndFromJsonAgree) {
  ASSERT_EQ(runCli("state -q " + kData + "/scenes/thesis/simple3_1.json --json " + path("s.json") +
                   " --pddl-dir " + path("pddl"))
                .code,
            0);
  const CliRun a = runCli("plan -q " + path("pddl/problem.pddl") + " --domain " +
                          path("pddl/domain.pddl") + " --json " + path("a.json"));
  const CliRun b = runCli("plan -q --state " + path("s.json") + " --json " + path("b.json"));
  ASSERT_EQ(a.code, 0) << a.output;
  ASSERT_EQ(b.code, 0) << b.output;
  const auto ja = nlohmann::json::parse(tableclear::readTextFile(path("a.json")));
  const auto jb = nlohmann::json::parse(tableclear::readTextFile(path("b.json")));
  EXPECT_EQ(ja["cost"], jb["cost"]);
  EXPECT_EQ(ja["plan"], jb["plan"]);
  EXPECT_GT(ja["plan"].size(), 3u);
  EXPECT_NE(ja["plan"].dump().find("wood_cube_8cm"), std::string::npos);  // the scene's names
}

TEST_F(Cli, PlanExitCodes) {
  // Unsolvable: two objects blocking each other's grasp and every push.
  std::string init;
  for (const char* d : {"dir1", "dir2", "dir3", "dir4"}) {
    init += std::string("(block_push a b ") + d + ") (block_push b a " + d + ")\n";
  }
  const std::string problem =
      "(define (problem t) (:domain table-clearing)\n(:objects a b - obj dir1 dir2 dir3 dir4 - "
      "direction)\n"
      "(:init (block_grasp a b) (block_grasp b a)\n" +
      init + ")\n(:goal (and (removed a) (removed b))))\n";
  const std::string file = write("stuck.pddl", problem);
  CliRun r = runCli("plan " + file + " --json " + path("out.json"));
  EXPECT_EQ(r.code, 10) << r.output;
  EXPECT_EQ(nlohmann::json::parse(tableclear::readTextFile(path("out.json")))["status"],
            "unsolvable");

  // Malformed PDDL: a clear message with the line number, code 32, nothing written.
  const std::string bad =
      write("bad.pddl", "(define (problem t)\n(:domain table-clearing)\n(:objects a - obj\n");
  r = runCli("plan " + bad + " --json " + path("bad.json"));
  EXPECT_EQ(r.code, 32) << r.output;
  EXPECT_NE(r.output.find("bad.pddl:"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("bad.json")));

  r = runCli("plan");
  EXPECT_EQ(r.code, 30) << r.output;
  r = runCli("plan " + file + " --planner fast-downward");
  EXPECT_EQ(r.code, 30) << r.output;
  r = runCli("plan " + file + " --planner fast-downward --fd " + path("no-such-fd.py"));
  EXPECT_EQ(r.code, 31) << r.output;
  r = runCli("plan --state " +
             write("x.json", "{\"format\":\"tableclear-state/1\",\"objects\":[{\"name\":1}]}"));
  EXPECT_EQ(r.code, 33) << r.output;
  EXPECT_NE(r.output.find("objects[0].name"), std::string::npos) << r.output;
}

TEST_F(Cli, PlanWithAFakeFastDownward) {
  // A stand-in for fast-downward.py: writes a recorded sas_plan where Fast Downward would.
  const std::string fd = write(
      "fake-fd.sh",
      "#!/bin/sh\nprintf '(grasp a)\\n(grasp b)\\n; cost = 2 (general cost)\\n' > sas_plan\n");
  fs::permissions(fd, fs::perms::owner_all);
  const std::string file = write("p.pddl",
                                 "(define (problem t) (:domain table-clearing)\n(:objects a b - "
                                 "obj dir1 dir2 dir3 dir4 - direction)\n"
                                 "(:init)\n(:goal (and (removed a) (removed b))))\n");
  const CliRun r =
      runCli("plan " + file + " --planner fast-downward --fd " + fd + " --json " + path("fd.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto doc = nlohmann::json::parse(tableclear::readTextFile(path("fd.json")));
  EXPECT_EQ(doc["cost"], 2);
  EXPECT_EQ(doc["planner"], "fast-downward");
  EXPECT_EQ(doc["plan"], nlohmann::json::parse(R"j(["(grasp a)","(grasp b)"])j"));
}

TEST_F(Cli, ReachReportsEveryActionOfTheDefaultScene) {
  const CliRun r = runCli("reach --json " + path("r.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto doc = nlohmann::json::parse(tableclear::readTextFile(path("r.json")));
  EXPECT_EQ(doc["format"], "tableclear-reach/1");
  ASSERT_EQ(doc["objects"].size(), 7u);
  int reachable = 0;
  for (const auto& o : doc["objects"]) {
    ASSERT_EQ(o["pushes"].size(), 4u);
    if (o["grasp"]["exists"] == true) reachable += o["grasp"]["reachable"] == true;
    for (const auto& p : o["pushes"]) {
      if (p["exists"] == true) reachable += p["reachable"] == true;
    }
  }
  // Every object of the default scene lies well inside the WAM's workspace.
  EXPECT_GE(reachable, 7);
}

TEST_F(Cli, ReachWithTheShippedUrdfFileAgreesWithTheEmbeddedArm) {
  ASSERT_EQ(runCli("reach -q --json " + path("a.json")).code, 0);
  const CliRun r = runCli("reach -q --json " + path("b.json") + " --urdf " + kSource +
                          "/data/robots/wam7.urdf --base-link wam_base --tip-link wam_tool_plate");
  ASSERT_EQ(r.code, 0) << r.output;
  auto strip = [](nlohmann::json doc) {
    for (auto& o : doc["objects"]) {
      o["grasp"].erase("ik_ms");
      for (auto& p : o["pushes"]) p.erase("ik_ms");
    }
    doc.erase("ik_ms_total");
    return doc;
  };
  // Same reachable set; the home pose differs (a URDF model's home is its zero pose) so the
  // chosen turn of the gripper may too.
  auto reachableSet = [](const nlohmann::json& doc) {
    std::set<std::string> out;
    for (const auto& o : doc["objects"]) {
      if (o["grasp"].value("reachable", false)) out.insert(o["name"].get<std::string>() + " grasp");
      for (const auto& p : o["pushes"]) {
        if (p.value("reachable", false))
          out.insert(o["name"].get<std::string>() + " " + p["dir"].get<std::string>());
      }
    }
    return out;
  };
  const auto a = strip(nlohmann::json::parse(tableclear::readTextFile(path("a.json"))));
  const auto b = strip(nlohmann::json::parse(tableclear::readTextFile(path("b.json"))));
  EXPECT_EQ(reachableSet(a), reachableSet(b));
  EXPECT_FALSE(reachableSet(a).empty());
}

TEST_F(Cli, ReachBadRobotArguments) {
  CliRun r = runCli("reach --urdf " + kSource + "/data/robots/wam7.urdf --json " + path("x.json"));
  EXPECT_EQ(r.code, 30) << r.output;
  EXPECT_NE(r.output.find("--base-link"), std::string::npos) << r.output;
  r = runCli("reach --urdf " + path("none.urdf") + " --base-link a --tip-link b --json " +
             path("x.json"));
  EXPECT_EQ(r.code, 31) << r.output;
  r = runCli("reach --urdf " + write("bad.urdf", "<robot name='x'><link name='a'>") +
             " --base-link a --tip-link b --json " + path("x.json"));
  EXPECT_EQ(r.code, 32) << r.output;
  EXPECT_NE(r.output.find("bad.urdf"), std::string::npos) << r.output;
  r = runCli("reach --urdf " + kSource +
             "/data/robots/wam7.urdf --base-link wam_base --tip-link nowhere --json " +
             path("x.json"));
  EXPECT_EQ(r.code, 33) << r.output;
  EXPECT_NE(r.output.find("nowhere"), std::string::npos) << r.output;
  r = runCli("reach --tcp 0 0 0.1 --json " + path("x.json"));
  EXPECT_EQ(r.code, 30) << r.output;
  EXPECT_FALSE(fs::exists(path("x.json")));
}

TEST_F(Cli, ReachBenchmarkIsSeededAndSolvesNearlyEveryPose) {
  const CliRun a = runCli("reach -q --benchmark 300 --seed 4 --json " + path("a.json"));
  ASSERT_EQ(a.code, 0) << a.output;
  const CliRun b = runCli("reach -q --benchmark 300 --seed 4 --json " + path("b.json"));
  ASSERT_EQ(b.code, 0) << b.output;
  const auto da = nlohmann::json::parse(tableclear::readTextFile(path("a.json")));
  const auto db = nlohmann::json::parse(tableclear::readTextFile(path("b.json")));
  for (const char* key :
       {"samples", "success_rate", "median_ms", "p95_ms", "max_position_error_m"}) {
    EXPECT_TRUE(da.contains(key)) << key;
  }
  EXPECT_EQ(da["samples"], 300);
  EXPECT_GE(da["success_rate"].get<double>(), 0.99);
  EXPECT_LT(da["max_position_error_m"].get<double>(), 1e-5);
  EXPECT_EQ(da["success_rate"], db["success_rate"]);
  EXPECT_EQ(da["max_position_error_m"], db["max_position_error_m"]);
  EXPECT_EQ(runCli("reach --benchmark 10 " + kData + "/scenes/thesis/simple3_1.json").code, 30);
}

TEST_F(Cli, PlanOnASceneReportsBacktracksAndDroppedObjects) {
  const CliRun r =
      runCli("plan --scene " + kData + "/scenes/thesis/simple3_1.json --json " + path("p.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto doc = nlohmann::json::parse(tableclear::readTextFile(path("p.json")));
  EXPECT_EQ(doc["status"], "solved");
  EXPECT_TRUE(doc["backtracks"].is_array());
  EXPECT_TRUE(doc["unactionable"].empty());
  EXPECT_EQ(doc["plan"].size(), 5u);
  EXPECT_EQ(runCli("plan --scene " + path("none.json")).code, 31);
}

TEST_F(Cli, RunClearsTheDefaultSceneAndWritesItsReport) {
  const CliRun r = runCli("run --out " + path("run"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("CLEARED"), std::string::npos) << r.output;
  const auto doc = nlohmann::json::parse(tableclear::readTextFile(path("run/summary.json")));
  EXPECT_EQ(doc["format"], "tableclear-run/1");
  EXPECT_EQ(doc["cleared"], true);
  EXPECT_EQ(doc["objects_total"], 7);
  EXPECT_EQ(doc["objects_removed"].get<int>() + static_cast<int>(doc["fell_off_table"].size()), 7);
  EXPECT_EQ(doc["actions"].get<int>(), doc["pushes"].get<int>() + doc["grasps"].get<int>());
  EXPECT_DOUBLE_EQ(doc["objects_per_action"].get<double>(),
                   doc["objects_removed"].get<double>() / doc["actions"].get<double>());
  for (const char* k : {"failed_grasps", "backtracks", "iterations", "dropped_from_goal"})
    EXPECT_TRUE(doc.contains(k)) << k;
  for (const char* k : {"perception", "state", "planning", "reachability", "execution_sim"}) {
    EXPECT_TRUE(doc["timings_s"][k].is_number()) << k;
  }
  std::ifstream trace(path("run/trace.jsonl"));
  int lines = 0;
  for (std::string line; std::getline(trace, line);) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j["iteration"], ++lines);
  }
  EXPECT_EQ(lines, doc["iterations"].get<int>());
}

TEST_F(Cli, RunGraspOnlyOnTheKinematicTableIsNotClearedAndSaysWhy) {
  // Two boxes 5 mm apart: neither can be grasped, and the grasp-only strategy may not push.
  const std::string scene = write(
      "pair.json",
      R"({"format":"tableclear-scene/1","name":"pair","table":{"center":[0.75,0],"size":[1.2,1.0]},"objects":[
      {"name":"left","shape":"box","size":[0.08,0.06,0.05],"xyz":[0.55,0.0325,0.025]},
      {"name":"right","shape":"box","size":[0.08,0.06,0.07],"xyz":[0.55,-0.0325,0.035]}]})");
  const CliRun r =
      runCli("run " + scene + " --physics kinematic --strategy grasp-only --out " + path("g"));
  EXPECT_EQ(r.code, 10) << r.output;
  const auto doc = nlohmann::json::parse(tableclear::readTextFile(path("g/summary.json")));
  EXPECT_EQ(doc["cleared"], false);
  EXPECT_EQ(doc["stop"], "nothing_actionable");
  const CliRun p = runCli("run " + scene + " --physics kinematic --out " + path("p"));
  EXPECT_EQ(p.code, 0) << p.output;
}

TEST_F(Cli, RunBadInputFailsCleanly) {
  CliRun r = runCli("run " + path("none.json") + " --out " + path("a"));
  EXPECT_EQ(r.code, 31) << r.output;
  EXPECT_FALSE(fs::exists(path("a")));
  r = runCli("run " + write("bad.json", "{not json") + " --out " + path("b"));
  EXPECT_EQ(r.code, 32) << r.output;
  EXPECT_FALSE(fs::exists(path("b")));
  r = runCli("run --strategy magic --out " + path("c"));
  EXPECT_EQ(r.code, 30) << r.output;
  r = runCli("run --prediction maybe --out " + path("c"));
  EXPECT_EQ(r.code, 30) << r.output;
  EXPECT_NE(r.output.find("--prediction"), std::string::npos) << r.output;
  r = runCli("run --rollouts 0 --out " + path("c"));
  EXPECT_EQ(r.code, 30) << r.output;
  EXPECT_FALSE(fs::exists(path("c")));
  write("file", "x");
  r = runCli("run --physics kinematic --out " + path("file"));
  EXPECT_EQ(r.code, 34) << r.output;
}

// The arm's own bad input (issue 16): a URDF whose links have no collision shapes cannot be
// planned for (named, exit 33; fine with --arm floating, which checks IK only), and a chain
// too short to reach the table is refused at once, not planned for until nothing is left.
TEST_F(Cli, RunWithAnArmThatCannotBeCheckedOrCannotReachFailsCleanly) {
  const std::string bare = write("bare.urdf", R"(<robot name="r">
    <link name="base"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
    <link name="arm"/>
    <link name="tip"><collision><geometry><box size="0.05 0.05 0.05"/></geometry></collision></link>
    <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
      <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <joint name="j2" type="revolute"><parent link="arm"/><child link="tip"/>
      <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  </robot>)");
  const std::string robot = " --urdf " + bare + " --base-link base --tip-link tip";
  CliRun r = runCli("run --physics kinematic --out " + path("a") + robot);
  EXPECT_EQ(r.code, 33) << r.output;
  EXPECT_NE(r.output.find("'arm' (no <collision> element)"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("a/summary.json")));
  // The WAM mounted 1 m behind the scene origin: the table (from x = 0.15 m) is 1.2 m from its
  // shoulder, beyond its 1.04 m reach.
  const std::string far_scene = write(
      "far.json",
      R"({"format":"tableclear-scene/1","name":"far","table":{"center":[0.75,0],"size":[1.2,1.0]},
      "robot":{"base_xyz":[-1.0,0,0]},"objects":[
      {"name":"a","shape":"box","size":[0.05,0.05,0.05],"xyz":[0.6,0.0,0.025]}]})");
  r = runCli("run " + far_scene + " --physics kinematic --arm floating --out " + path("b"));
  EXPECT_EQ(r.code, 33) << r.output;
  EXPECT_NE(r.output.find("cannot reach the table"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("b/summary.json")));
}

TEST_F(Cli, HelpListsExitCodes) {
  const CliRun r = runCli("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("Exit codes"), std::string::npos);
  EXPECT_NE(r.output.find("state"), std::string::npos);
}

}  // namespace
