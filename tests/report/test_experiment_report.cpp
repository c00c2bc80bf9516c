// The bench report (report/experiment_report.hpp) with designed scenes: rows carry their group
// (an arrangement's name) into results.csv (after the stop) and into results.md, where each group
// is a column (Table 7.1 layout) or a line (the other tables) of its own, after the object
// counts; the line plots over object counts leave the groups out. Shards (`bench --shard K/N`):
// every cell in exactly one shard; shard.json gives its rows back exactly.

#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tableclear/core/error.hpp"
#include "tableclear/report/experiment_report.hpp"

namespace tableclear::report {
namespace {

pipeline::ExperimentRow row(const std::string& scene, const std::string& strategy, int objects,
                            bool cleared, int actions, const std::string& group = "") {
  pipeline::ExperimentRow r;
  r.scene = scene;
  r.strategy = strategy;
  r.objects = objects;
  r.cleared = cleared;
  r.success = cleared;
  r.actions = actions;
  r.grasps = objects;
  r.removed = cleared ? objects : objects - 1;
  r.stop = cleared ? "cleared" : "no_progress";
  r.group = group;
  return r;
}

/// Rows in a shuffled order: near-edge before packed-block, 7 objects before 5.
std::vector<pipeline::ExperimentRow> mixedRows() {
  return {row("ne", "planner", 6, true, 9, "near-edge"),
          row("ne", "reactive", 6, false, 14, "near-edge"),
          row("r7", "planner", 7, true, 10),
          row("r7", "reactive", 7, true, 11),
          row("pb", "planner", 8, true, 12, "packed-block"),
          row("pb", "reactive", 8, true, 15, "packed-block"),
          row("r5", "planner", 5, true, 6),
          row("r5", "reactive", 5, true, 6)};
}

const std::vector<std::string> kStrategies = {"planner", "reactive"};

TEST(ExperimentReport, CsvHasTheGroupAfterTheStop) {
  const std::string csv = resultsCsv(mixedRows());
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header,
            "scene,strategy,objects,cleared,success,actions,pushes,grasps,failed_grasps,"
            "backtracks,iterations,fell_off,perception_s,state_s,planning_s,reachability_s,"
            "execution_sim_s,wall_s,removed,stop,group,prediction_s,pushes_predicted,"
            "first_actions_changed,faults,faults_fired");
  EXPECT_NE(csv.find("\nne,planner,6,1,1,9,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",cleared,near-edge,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",no_progress,near-edge,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",cleared,packed-block,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nr5,planner,5,1,1,6,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",cleared,,"), std::string::npos) << "an empty group for random scenes";
}

TEST(ExperimentReport, MarkdownShowsEachArrangementOnItsOwn) {
  const std::string md = resultsMarkdown(mixedRows(), kStrategies, ExperimentInfo{});
  // Table 7.1 layout: counts ascending, then the arrangements in enum order.
  EXPECT_NE(md.find("| | strategy | 5 objects | 7 objects | packed-block | near-edge |"),
            std::string::npos)
      << md;
  EXPECT_NE(
      md.find("| completion (every object in the bin) | reactive | 100 % (1/1) | 100 % (1/1) | "
              "100 % (1/1) | 0 % "
              "(0/1) |"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("| n° actions | planner | 6.0 ± 0.0 | 10.0 ± 0.0 | 12.0 ± 0.0 | 9.0 ± 0.0 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| n° actions | thesis (Table 7.1) | 8 ± 1 | 12 ± 3.46 | – | – |"),
            std::string::npos)
      << md;
  // Per count (and arrangement): a line each, in the same order.
  const auto pb = md.find("| packed-block | planner | 1 | 100 % | 12.0 ± 0.0 |");
  const auto ne = md.find("| near-edge | reactive | 1 | 0 % | – | 14.0 ± 0.0 |");
  const auto r7 = md.find("| 7 | planner | 1 | 100 % | 10.0 ± 0.0 |");
  ASSERT_NE(pb, std::string::npos) << md;
  ASSERT_NE(ne, std::string::npos) << md;
  ASSERT_NE(r7, std::string::npos) << md;
  EXPECT_LT(r7, pb);
  EXPECT_LT(pb, ne);
  // Paired: all scenes, then each arrangement.
  EXPECT_NE(md.find("| reactive | 3 | "), std::string::npos) << md;
  EXPECT_NE(md.find("| reactive, packed-block | 1 | 12.00 ± 0.00 | 15.00 ± 0.00 | 1 / 0 / 0 | 0 "
                    "| 0 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| reactive, near-edge | 0 | – | – | 0 / 0 / 0 | 1 | 0 |"), std::string::npos)
      << md;
  // Failed runs: the arrangement beside the object count.
  EXPECT_NE(md.find("| ne | reactive | 6 (near-edge) | 5 | 0 | no_progress |"), std::string::npos)
      << md;
}

TEST(ExperimentReport, WithoutGroupsNothingChanges) {
  std::vector<pipeline::ExperimentRow> rows;
  for (const auto& r : mixedRows()) {
    if (r.group.empty()) rows.push_back(r);
  }
  const std::string md = resultsMarkdown(rows, kStrategies, ExperimentInfo{});
  EXPECT_NE(md.find("| | strategy | 5 objects | 7 objects |\n"), std::string::npos) << md;
  EXPECT_EQ(md.find("Designed scenes"), std::string::npos) << md;
  EXPECT_EQ(md.find("reactive, "), std::string::npos) << md;
}

// Issue 32, item 6: the efficiency headline is Σ objects / Σ actions over the strict successes,
// pushes per table over all runs, and the actions against grasp-only's where grasp-only cleared.
TEST(ExperimentReport, EfficiencyIsSumsOverStrictSuccessesAgainstGraspOnly) {
  std::vector<pipeline::ExperimentRow> rows = {
      row("a", "planner", 5, true, 7),   row("a", "grasp-only", 5, true, 5),
      row("b", "planner", 5, true, 6),   row("b", "grasp-only", 5, false, 3),
      row("c", "planner", 5, false, 20), row("c", "grasp-only", 5, true, 5),
      row("a", "reactive", 5, true, 5),  row("b", "reactive", 5, true, 8),
      row("c", "reactive", 5, true, 6)};
  rows[0].pushes = 2;
  rows[2].pushes = 1;
  rows[4].pushes = 6;
  const std::string md =
      resultsMarkdown(rows, {"planner", "reactive", "grasp-only"}, ExperimentInfo{});
  ASSERT_NE(md.find("## Action efficiency"), std::string::npos) << md;
  // Planner: a and b strict (10 objects, 13 actions); c failed and is left out.
  EXPECT_NE(md.find("| objects per action | planner | 0.77 (10/13) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| objects per action | grasp-only | 1.00 (10/10) |"), std::string::npos);
  // Pushes per table: all three planner runs, (2 + 1 + 6) / 3.
  EXPECT_NE(md.find("| pushes per table | planner | 3.00 |"), std::string::npos) << md;
  // Against grasp-only: only table a (grasp-only cleared a and c; the planner failed c).
  EXPECT_NE(md.find("| actions against grasp-only | planner | +40 % (7 vs 5, 1 tables) |"),
            std::string::npos)
      << md;
  // Reactive cleared a and c: 11 against 10.
  EXPECT_NE(md.find("| actions against grasp-only | reactive | +10 % (11 vs 10, 2 tables) |"),
            std::string::npos)
      << md;
}

TEST(ExperimentReport, PlotsOverObjectCountsLeaveTheGroupsOut) {
  for (const std::string& svg :
       {completionSvg(mixedRows(), kStrategies), actionsSvg(mixedRows(), kStrategies)}) {
    EXPECT_NE(svg.find("<polyline"), std::string::npos);
    EXPECT_NE(svg.find("\"middle\">5</text>"), std::string::npos);
    EXPECT_NE(svg.find("\"middle\">7</text>"), std::string::npos);
    EXPECT_EQ(svg.find("\"middle\">6</text>"), std::string::npos)
        << "near-edge's 6 objects plotted";
    EXPECT_EQ(svg.find("\"middle\">8</text>"), std::string::npos)
        << "packed-block's 8 objects plotted";
  }
}

TEST(ExperimentShards, EveryCellIsInExactlyOneShard) {
  for (std::size_t cells : {0u, 1u, 2u, 7u, 8u, 30u}) {
    for (int n = 1; n <= 10; ++n) {
      std::vector<int> owners(cells, 0);
      for (int k = 1; k <= n; ++k) {
        const std::vector<std::size_t> mine = pipeline::shardCells(cells, k, n);
        // Round robin: shard sizes differ by at most one, cells ascending.
        EXPECT_LE(mine.size(), (cells + static_cast<std::size_t>(n) - 1) / n);
        EXPECT_GE(mine.size(), cells / n);
        for (std::size_t i = 0; i < mine.size(); ++i) {
          EXPECT_EQ(mine[i], static_cast<std::size_t>(k - 1) + i * static_cast<std::size_t>(n));
          ++owners.at(mine[i]);
        }
      }
      for (std::size_t c = 0; c < cells; ++c) EXPECT_EQ(owners[c], 1) << c << " of " << n;
    }
  }
}

TEST(ExperimentShards, ManifestGivesTheRowsBackExactly) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> time(0.0, 30.0);
  ShardManifest shard;
  shard.index = 2;
  shard.count = 3;
  shard.cells = 3000;
  shard.bench = {{"seed", "1"}, {"physics", "mujoco"}};
  shard.strategies = {"planner", "reactive"};
  shard.info.command = "tableclear bench --random 2";
  shard.info.wall_s = 12.5;
  shard.errors = {"x planner: boom"};
  for (std::size_t c = 1; c < shard.cells; c += 3) {  // thousand rows of random times
    pipeline::ExperimentRow r =
        row("s" + std::to_string(c), c % 2 ? "planner" : "reactive", static_cast<int>(c % 9) + 1,
            c % 5 != 0, static_cast<int>(c % 13), c % 7 ? "" : "near-edge");
    r.perception_s = time(rng);
    r.state_s = time(rng) / 1000;
    r.planning_s = time(rng) / 1e6;
    r.reachability_s = time(rng);
    r.prediction_s = time(rng);
    r.execution_sim_s = time(rng);
    r.wall_s = time(rng);
    r.stop = c % 11 ? r.stop : "error: a \"quoted\", comma";
    shard.rows.push_back(r);
    shard.row_cells.push_back(c);
  }
  const ShardManifest back = shardFromJson(shardJson(shard), "shard.json");
  EXPECT_EQ(back.index, 2);
  EXPECT_EQ(back.count, 3);
  EXPECT_EQ(back.cells, 3000u);
  EXPECT_EQ(back.bench, shard.bench);
  EXPECT_EQ(back.strategies, shard.strategies);
  EXPECT_EQ(back.info.command, shard.info.command);
  EXPECT_EQ(back.errors, shard.errors);
  EXPECT_EQ(back.row_cells, shard.row_cells);
  ASSERT_EQ(back.rows.size(), shard.rows.size());
  for (std::size_t i = 0; i < shard.rows.size(); ++i) {
    const auto &a = shard.rows[i], &b = back.rows[i];
    EXPECT_EQ(a.perception_s, b.perception_s);  // exactly: full precision
    EXPECT_EQ(a.state_s, b.state_s);
    EXPECT_EQ(a.planning_s, b.planning_s);
    EXPECT_EQ(a.execution_sim_s, b.execution_sim_s);
    EXPECT_EQ(a.wall_s, b.wall_s);
    EXPECT_EQ(a.stop, b.stop);
    EXPECT_EQ(a.group, b.group);
  }
  // Every output made from the rows read back is the one made from the rows written.
  EXPECT_EQ(resultsCsv(back.rows), resultsCsv(shard.rows));
  EXPECT_EQ(resultsMarkdown(back.rows, shard.strategies, shard.info),
            resultsMarkdown(shard.rows, shard.strategies, shard.info));
}

TEST(ExperimentShards, BadManifestsAreRefused) {
  const auto code = [](const std::string& text) {
    try {
      shardFromJson(text, "m.json");
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("m.json"), std::string::npos) << e.what();
      return static_cast<int>(e.code());
    }
    return 0;
  };
  ShardManifest ok;
  ok.cells = 4;
  ok.count = 2;
  ok.rows = {row("a", "planner", 3, true, 3)};
  ok.row_cells = {2};
  EXPECT_EQ(code(shardJson(ok)), 0);
  EXPECT_EQ(code("{ not json"), 32);
  EXPECT_EQ(code(R"({"format": "tableclear-run/1"})"), 33);
  EXPECT_EQ(code(R"({"format": "tableclear-bench-shard/1", "shard": 1})"), 33);  // keys missing
  ShardManifest wrong_cell = ok;
  wrong_cell.row_cells = {1};  // cell 1 belongs to shard 2 of 2
  EXPECT_EQ(code(shardJson(wrong_cell)), 33);
  ShardManifest out_of_range = ok;
  out_of_range.index = 3;
  EXPECT_EQ(code(shardJson(out_of_range)), 33);
}

}  // namespace
}  // namespace tableclear::report
