// End-to-end tests of `tableclear scene generate` and `tableclear bench` on the real binary:
// the expected rows on small kinematic scenes, one small MuJoCo case (and that parallel workers
// give the same rows as one), generated scene files, bad input.

#include <sys/wait.h>
#include <algorithm>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/core/scene_io.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

using tableclear::test::CliRun;
using tableclear::test::runCli;

using Row = std::map<std::string, std::string>;

std::vector<Row> readCsv(const std::string& path, std::vector<std::string>* header_out = nullptr) {
  std::istringstream in(tableclear::readTextFile(path));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string f; std::getline(hs, f, ',');) header.push_back(f);
  if (header_out) *header_out = header;
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    Row row;
    std::stringstream ls(line);
    std::size_t i = 0;
    for (std::string f; std::getline(ls, f, ',') && i < header.size(); ++i) row[header[i]] = f;
    rows.push_back(row);
  }
  return rows;
}

/// A scene file of boxes resting on the table. Each box: name, x, y, size x, y, z.
struct B {
  std::string name;
  double x, y, sx, sy, sz;
};
std::string sceneJson(const std::string& name, const std::vector<B>& boxes) {
  tableclear::Scene scene;  // the default table, camera, robot and bin
  scene.name = name;
  for (const auto& b : boxes) {
    tableclear::SceneObject o;
    o.name = b.name;
    o.shape = tableclear::ShapeType::kBox;
    o.size = {b.sx, b.sy, b.sz};
    o.pose = tableclear::poseFromXyzRpy({b.x, b.y, b.sz / 2}, {0, 0, 0});
    scene.objects.push_back(o);
  }
  return tableclear::sceneToJson(scene);
}

class BenchCli : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return dir_.file(name); }
  std::string write(const std::string& name, const std::string& text) const {
    fs::create_directories(fs::path(path(name)).parent_path());
    std::ofstream(path(name)) << text;
    return path(name);
  }
  /// Two scenes: three separated boxes, and the touching pair of tests/pipeline/test_loop.cpp
  /// (side by side 5 mm apart, each grasped across y: one must be pushed first).
  std::string smallScenes() const {
    write("scenes/a_separated.json", sceneJson("separated", {{"a", 0.45, 0.2, 0.05, 0.10, 0.06},
                                                             {"b", 0.6, -0.2, 0.04, 0.12, 0.05},
                                                             {"c", 0.7, 0.05, 0.05, 0.05, 0.05}}));
    write("scenes/b_touching.json",
          sceneJson("touching", {{"left", 0.55, 0.0325, 0.08, 0.06, 0.05},
                                 {"right", 0.55, -0.0325, 0.08, 0.06, 0.07}}));
    return path("scenes");
  }
  tableclear::test::TempDir dir_;
};

const char* kHeader =
    "scene,strategy,objects,cleared,success,actions,pushes,grasps,failed_grasps,backtracks,"
    "iterations,fell_off,perception_s,state_s,planning_s,reachability_s,execution_sim_s,wall_s,"
    "removed,stop,group,prediction_s,pushes_predicted,first_actions_changed,faults,faults_fired";

TEST_F(BenchCli, KinematicRowsOnSmallScenes) {
  const CliRun r = runCli("bench --scenes " + smallScenes() +
                          " --physics kinematic --jobs 2 --out " + path("out"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("6/6 runs"), std::string::npos) << r.output;  // the progress bar

  std::vector<std::string> header;
  const auto rows = readCsv(path("out/results.csv"), &header);
  EXPECT_EQ(
      tableclear::readTextFile(path("out/results.csv")).substr(0, std::string(kHeader).size()),
      kHeader);
  ASSERT_EQ(rows.size(), 6u);
  // Scenes in file order, strategies in the default order, whatever the threads did.
  const std::vector<std::pair<std::string, std::string>> order = {
      {"separated", "planner"}, {"separated", "grasp-only"}, {"separated", "reactive"},
      {"touching", "planner"},  {"touching", "grasp-only"},  {"touching", "reactive"}};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].at("scene"), order[i].first);
    EXPECT_EQ(rows[i].at("strategy"), order[i].second);
  }
  for (std::size_t i = 0; i < 3; ++i) {  // separated: one grasp each, whatever the strategy
    EXPECT_EQ(rows[i].at("objects"), "3");
    EXPECT_EQ(rows[i].at("cleared"), "1") << rows[i].at("strategy");
    EXPECT_EQ(rows[i].at("success"), "1") << rows[i].at("strategy");
    EXPECT_EQ(rows[i].at("actions"), "3");
    EXPECT_EQ(rows[i].at("grasps"), "3");
    EXPECT_EQ(rows[i].at("pushes"), "0");
    EXPECT_EQ(rows[i].at("stop"), "cleared");
  }
  // touching: the planner and the reactive baseline push once and grasp both; grasp-only cannot.
  for (std::size_t i : {3u, 5u}) {
    EXPECT_EQ(rows[i].at("cleared"), "1") << rows[i].at("strategy");
    EXPECT_GE(std::stoi(rows[i].at("pushes")), 1);
    EXPECT_EQ(rows[i].at("grasps"), "2");
    EXPECT_EQ(rows[i].at("failed_grasps"), "0");
  }
  EXPECT_EQ(rows[4].at("cleared"), "0");
  EXPECT_EQ(rows[4].at("actions"), "0");
  EXPECT_EQ(rows[4].at("stop"), "nothing_actionable");
  for (const auto& row : rows) EXPECT_GT(std::stod(row.at("perception_s")), 0.0);

  const std::string md = tableclear::readTextFile(path("out/results.md"));
  EXPECT_NE(md.find("Table 7.1"), std::string::npos);
  // Columns by object count: the touching pair (2 objects), then the separated boxes (3).
  EXPECT_NE(
      md.find("| completion (every object in the bin) | grasp-only | 0 % (0/1) | 100 % (1/1) |"),
      std::string::npos)
      << md;
  EXPECT_NE(
      md.find("| completion (every object in the bin) | planner | 100 % (1/1) | 100 % (1/1) |"),
      std::string::npos)
      << md;
  EXPECT_NE(
      md.find("| no object on the table (floor counted) | planner | 100 % (1/1) | 100 % (1/1) |"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("| objects on the floor | planner | 0.0 % (0/2) | 0.0 % (0/3) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| touching | grasp-only | 2 | 0 | 0 | nothing_actionable |"),
            std::string::npos)
      << md;
  for (const char* svg : {"completion.svg", "actions.svg"}) {
    const std::string text = tableclear::readTextFile(path(std::string("out/") + svg));
    EXPECT_EQ(text.rfind("<svg", 0), 0u) << svg;
    EXPECT_NE(text.find("<polyline"), std::string::npos) << svg;
    EXPECT_NE(text.find("reactive"), std::string::npos) << svg;
  }
  for (const char* run : {"separated__planner", "touching__grasp-only", "touching__reactive"}) {
    const std::string trace = path(std::string("out/runs/") + run + "/trace.jsonl");
    ASSERT_TRUE(fs::exists(trace)) << run;
    const auto summary = nlohmann::json::parse(
        tableclear::readTextFile(path(std::string("out/runs/") + run + "/summary.json")));
    EXPECT_EQ(summary["format"], "tableclear-run/1");
  }
}

TEST_F(BenchCli, RandomScenesPerObjectCount) {
  const CliRun r = runCli(
      "bench --random 2 --objects 3..4 --strategies planner --physics kinematic --jobs 2 -q --seed "
      "5 --out " +
      path("out"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output, "");  // --quiet
  const auto rows = readCsv(path("out/results.csv"));
  ASSERT_EQ(rows.size(), 4u);
  const std::vector<std::string> scenes = {
      "clutter3_seed5003000_stack10", "clutter3_seed5003001_stack10",
      "clutter4_seed5004000_stack10", "clutter4_seed5004001_stack10"};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(rows[i].at("scene"), scenes[i]);
    EXPECT_EQ(rows[i].at("objects"), i < 2 ? "3" : "4");
    EXPECT_EQ(rows[i].at("strategy"), "planner");
  }
  // The generated scene is the one `scene generate` writes for that seed.
  ASSERT_EQ(runCli("scene generate -q --objects 4 --seed 5004001 --out " + path("g.json")).code, 0);
  EXPECT_EQ(tableclear::readScene(path("g.json")).name, scenes[3]);
}

TEST_F(BenchCli, MujocoRunsAgreeAcrossWorkerCounts) {
  // Two small scenes, two strategies, in MuJoCo: with two worker threads (two Worlds, two OSMesa
  // contexts rendering at once) the rows are the ones one worker gives, timings aside.
  write("scenes/pair.json", sceneJson("pair", {{"a", 0.5, 0.12, 0.05, 0.08, 0.05},
                                               {"b", 0.65, -0.1, 0.05, 0.05, 0.05}}));
  write("scenes/touching.json",
        sceneJson("touching", {{"left", 0.55, 0.0325, 0.08, 0.06, 0.05},
                               {"right", 0.55, -0.0325, 0.08, 0.06, 0.07}}));
  const std::string common =
      "bench --scenes " + path("scenes") + " --strategies planner,grasp-only --physics mujoco -q";
  const CliRun two = runCli(common + " --jobs 2 --out " + path("two"));
  ASSERT_EQ(two.code, 0) << two.output;
  const CliRun one = runCli(common + " --jobs 1 --out " + path("one"));
  ASSERT_EQ(one.code, 0) << one.output;
  const auto a = readCsv(path("one/results.csv")), b = readCsv(path("two/results.csv"));
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(b.size(), 4u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (const char* key :
         {"scene", "strategy", "cleared", "actions", "pushes", "grasps", "failed_grasps",
          "backtracks", "iterations", "fell_off", "execution_sim_s", "removed", "stop"}) {
      EXPECT_EQ(a[i].at(key), b[i].at(key)) << "row " << i << " " << key;
    }
  }
  EXPECT_EQ(a[0].at("scene"), "pair");
  EXPECT_EQ(a[0].at("cleared"), "1");
  EXPECT_GT(std::stod(a[0].at("execution_sim_s")), 0.0);
  EXPECT_EQ(a[3].at("scene"), "touching");
  EXPECT_EQ(a[3].at("strategy"), "grasp-only");
  EXPECT_EQ(a[3].at("cleared"), "0");
}

TEST_F(BenchCli, SceneGenerateIsDeterministic) {
  ASSERT_EQ(runCli("scene generate --objects 6 --seed 9 --out " + path("a.json")).code, 0);
  const CliRun again = runCli("scene generate --objects 6 --seed 9 --stack-fraction 0.1 --out " +
                              path("sub/b.json"));
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("6 objects"), std::string::npos) << again.output;
  ASSERT_EQ(runCli("scene generate --objects 6 --seed 10 --out " + path("c.json")).code, 0);
  const std::string a = tableclear::readTextFile(path("a.json"));
  EXPECT_EQ(a, tableclear::readTextFile(path("sub/b.json")));
  EXPECT_NE(a, tableclear::readTextFile(path("c.json")));
  const tableclear::Scene s = tableclear::readScene(path("a.json"));
  EXPECT_EQ(s.objects.size(), 6u);
  EXPECT_EQ(s.name, "clutter6_seed9_stack10");
  ASSERT_EQ(
      runCli("scene generate --objects 6 --seed 9 --stack-fraction 0 --out " + path("d.json")).code,
      0);
  EXPECT_EQ(tableclear::readScene(path("d.json")).name, "clutter6_seed9");
}

TEST_F(BenchCli, SceneGenerateDesigned) {
  for (const std::string kind : {"packed-block", "long-across", "near-edge", "colliding-pair"}) {
    const CliRun r =
        runCli("scene generate --designed " + kind + " --seed 3 --out " + path(kind + ".json"));
    ASSERT_EQ(r.code, 0) << r.output;
    const tableclear::Scene s = tableclear::readScene(path(kind + ".json"));
    EXPECT_EQ(s.name, "designed_" + kind + "_seed3");
    EXPECT_GE(s.objects.size(), 5u);
    EXPECT_LE(s.objects.size(), 8u);
  }
  const CliRun bad = runCli("scene generate --designed pyramid --out " + path("x.json"));
  EXPECT_EQ(bad.code, 30);
  EXPECT_NE(bad.output.find("'pyramid'"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("colliding-pair"), std::string::npos) << bad.output;
  EXPECT_EQ(runCli("scene generate --designed near-edge --objects 5 --out " + path("x.json")).code,
            30);
  EXPECT_EQ(runCli("scene generate --seed 3 --out " + path("x.json")).code, 30);  // neither
  EXPECT_FALSE(fs::exists(path("x.json")));
}

TEST_F(BenchCli, DesignedScenesAreReportedOnTheirOwn) {
  const CliRun r = runCli(
      "bench --designed 1 --arrangements near-edge --physics kinematic --perception ground-truth "
      "--strategies planner --jobs 1 -q --out " +
      path("out"));
  ASSERT_EQ(r.code, 0) << r.output;
  std::vector<std::string> header;
  const auto rows = readCsv(path("out/results.csv"), &header);
  ASSERT_EQ(rows.size(), 1u);
  ASSERT_NE(std::find(header.begin(), header.end(), "group"), header.end());
  EXPECT_EQ(rows[0].at("group"), "near-edge");
  // The scene is the one `scene generate` writes for its seed: 1·10⁶ + (100 + 2)·10³ + 0.
  EXPECT_EQ(rows[0].at("scene"), "designed_near-edge_seed1102000");
  const std::string md = tableclear::readTextFile(path("out/results.md"));
  EXPECT_NE(md.find("| | strategy | near-edge |"), std::string::npos) << md;
  EXPECT_NE(md.find("| near-edge | planner | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("--designed 1 --arrangements near-edge"), std::string::npos) << md;
}

TEST_F(BenchCli, DesignedBadInput) {
  const CliRun bad = runCli("bench --designed 1 --arrangements near-edge,pile --out " + path("o"));
  EXPECT_EQ(bad.code, 30);
  EXPECT_NE(bad.output.find("'pile'"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("packed-block"), std::string::npos) << bad.output;
  EXPECT_EQ(runCli("bench --designed 1 --arrangements near-edge,near-edge --out " + path("o")).code,
            30);
  EXPECT_EQ(runCli("bench --designed 1 --scenes " + smallScenes() + " --out " + path("o")).code,
            30);
  EXPECT_EQ(runCli("bench --designed 0 --out " + path("o")).code, 30);
  EXPECT_FALSE(fs::exists(path("o/results.csv")));
}

TEST_F(BenchCli, SceneGenerateBadInput) {
  EXPECT_EQ(runCli("scene generate --objects 0 --out " + path("x.json")).code, 30);
  EXPECT_EQ(runCli("scene generate --objects 3").code, 30);  // no --out
  EXPECT_EQ(runCli("scene generate --objects 3 --stack-fraction 0.9 --out " + path("x.json")).code,
            30);
  EXPECT_EQ(runCli("scene").code, 30);
  EXPECT_FALSE(fs::exists(path("x.json")));
  write("file", "not a folder");
  const CliRun r = runCli("scene generate --objects 3 --out " + path("file/x.json"));
  EXPECT_EQ(r.code, 34) << r.output;
}

TEST_F(BenchCli, BadInputWritesNothing) {
  const std::string scenes = smallScenes();
  const std::string out = " --physics kinematic --out " + path("out");
  struct Case {
    std::string args;
    int code;
    std::string says;
  };
  write("bad/broken.json", "{ not json");
  write("bad2/incomplete.json",
        R"({"format": "tableclear-scene/1", "name": "x", "objects": [{"name": "a"}]})");
  fs::create_directories(path("empty"));
  const std::vector<Case> cases = {
      {"bench --scenes " + scenes + " --random 2" + out, 30, "not both"},
      {"bench" + out, 30, "not both"},
      {"bench --scenes " + path("nowhere") + out, 31, "not a folder"},
      {"bench --scenes " + path("empty") + out, 31, "no .json scene files"},
      {"bench --scenes " + path("bad") + out, 32, "broken.json"},
      {"bench --scenes " + path("bad2") + out, 33, "incomplete.json"},
      {"bench --scenes " + scenes + " --strategies planner,greedy" + out, 30, "greedy"},
      {"bench --scenes " + scenes + " --strategies planner,planner" + out, 30, "twice"},
      {"bench --random 2 --objects 0..3" + out, 30, "--objects"},
      {"bench --random 2 --objects 5..3" + out, 30, "--objects"},
      {"bench --random 2 --objects 3-5" + out, 30, "--objects"},
      {"bench --scenes " + scenes + " --jobs 0" + out, 30, "jobs"},
      {"bench --scenes " + scenes + " --physics bullet --out " + path("out"), 30, "physics"},
  };
  for (const auto& c : cases) {
    const CliRun r = runCli(c.args);
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(path("out"))) << c.args;
  }
  write("blocker", "a file where the output folder should go");
  const CliRun r =
      runCli("bench --scenes " + scenes + " --physics kinematic --out " + path("blocker/out"));
  EXPECT_EQ(r.code, 34) << r.output;
}

}  // namespace
