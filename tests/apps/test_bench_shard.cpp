// End-to-end tests of `tableclear bench --shard K/N` and `tableclear bench merge` on the real
// binary: shards merged give the unsharded run's outputs byte for byte, wall times aside; the
// merge refuses a missing, duplicate or foreign shard and a folder that is no shard, writing
// nothing; bad --shard values are usage errors.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "tableclear/core/io.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

using tableclear::test::CliRun;
using tableclear::test::runShell;

/// The columns of results.csv (and of results.md's tables) that are wall-clock times, and so
/// differ from run to run: everything else is decided by the seed.
const std::set<std::string> kTimingColumns = {"perception_s",   "state_s",      "planning_s",
                                              "reachability_s", "prediction_s", "wall_s"};
const std::set<std::string> kTimingMdColumns = {"perception s", "state s", "planning s",
                                                "reachability s", "wall s"};
const std::vector<std::string> kTimingMdLines = {"| perception [s] |", "| planning [s] |",
                                                 "| push prediction [s] |"};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string f; std::getline(ss, f, sep);) out.push_back(f);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

/// The lines of `text`, without the empty one after its last newline.
std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out = split(text, '\n');
  if (!out.empty() && out.back().empty()) out.pop_back();
  return out;
}

std::string join(const std::vector<std::string>& parts, char sep) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? std::string(1, sep) : "") + parts[i];
  return out;
}

/// results.csv without its timing columns (these test scenes give no quoted fields).
std::string timingFreeCsv(const std::string& csv) {
  EXPECT_EQ(csv.find('"'), std::string::npos);
  std::istringstream in(csv);
  std::string line, out;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    const std::vector<std::string> fields = split(line, ',');
    if (keep.empty()) {
      for (const auto& f : fields) keep.push_back(!kTimingColumns.count(f));
    }
    EXPECT_EQ(fields.size(), keep.size()) << line;
    std::vector<std::string> kept;
    for (std::size_t i = 0; i < fields.size() && i < keep.size(); ++i) {
      if (keep[i]) kept.push_back(fields[i]);
    }
    out += join(kept, ',') + "\n";
  }
  return out;
}

/// results.md without its timing lines (the header's wall time, the time rows of Table 7.1)
/// and the time columns of its tables.
std::string timingFreeMd(const std::string& md) {
  std::istringstream in(md);
  std::string line, out;
  std::vector<bool> keep;  // of the current table's columns
  while (std::getline(in, line)) {
    if (line.rfind("- ", 0) == 0 && line.find(" s wall ") != std::string::npos) continue;
    if (std::any_of(kTimingMdLines.begin(), kTimingMdLines.end(),
                    [&](const std::string& p) { return line.rfind(p, 0) == 0; }))
      continue;
    if (line.rfind("|", 0) != 0) {
      keep.clear();
      out += line + "\n";
      continue;
    }
    const std::vector<std::string> cells = split(line, '|');
    if (keep.empty()) {  // a table's header
      for (const auto& c : cells) {
        const std::string name = c.size() > 2 ? c.substr(1, c.size() - 2) : c;
        keep.push_back(!kTimingMdColumns.count(name));
      }
    }
    std::vector<std::string> kept;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i >= keep.size() || keep[i]) kept.push_back(cells[i]);
    }
    out += join(kept, '|') + "\n";
  }
  return out;
}

std::string cli() { return TABLECLEAR_CLI; }

class BenchShard : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return dir_.file(name); }
  std::string read(const std::string& name) const { return tableclear::readTextFile(path(name)); }
  /// `tableclear ARGS` run in the folder `cwd` (made if need be) of the test's folder.
  CliRun runIn(const std::string& cwd, const std::string& args) const {
    fs::create_directories(path(cwd));
    return runShell("cd '" + path(cwd) + "' && " + cli() + " " + args);
  }
  tableclear::test::TempDir dir_;
};

/// Four scenes (generated with 3 and 4 objects, and a designed one: a group of its own) × two
/// strategies: 8 cells, so 3 shards hold 3, 3 and 2 runs. Kinematic, floating gripper, ground
/// truth: a few seconds.
const std::string kBench =
    "bench --random 1 --objects 3..5 --designed 1 --arrangements near-edge --strategies "
    "planner,grasp-only --physics kinematic --arm floating --perception ground-truth --jobs 1 -q";

/// One scene × two strategies: 2 cells, the cheapest bench, for the refusals.
const std::string kTiny =
    "bench --random 1 --objects 3 --strategies planner,grasp-only --physics kinematic --arm "
    "floating --perception ground-truth --jobs 1 -q";

TEST_F(BenchShard, ThreeShardsMergeToTheUnshardedRun) {
  // The same relative --out, from different folders: the command lines in results.md agree.
  const CliRun full = runIn("full", kBench + " --out out");
  ASSERT_EQ(full.code, 0) << full.output;
  for (int k = 1; k <= 3; ++k) {
    const CliRun shard = runIn(
        "shards", kBench + " --shard " + std::to_string(k) + "/3 --out s" + std::to_string(k));
    ASSERT_EQ(shard.code, 0) << shard.output;
  }
  // The shards hold cells i with i mod 3 = K − 1 of the grid: 3, 3 and 2 of the 8 rows.
  const std::vector<std::string> rows = lines(timingFreeCsv(read("full/out/results.csv")));
  ASSERT_EQ(rows.size(), 9u);  // header + 8
  for (int k = 1; k <= 3; ++k) {
    const std::vector<std::string> shard_rows =
        lines(timingFreeCsv(read("shards/s" + std::to_string(k) + "/results.csv")));
    std::vector<std::string> expected = {rows[0]};
    for (std::size_t i = static_cast<std::size_t>(k - 1); i + 1 < rows.size(); i += 3)
      expected.push_back(rows[i + 1]);
    EXPECT_EQ(shard_rows, expected) << "shard " << k;
    const auto manifest =
        nlohmann::json::parse(read("shards/s" + std::to_string(k) + "/shard.json"));
    EXPECT_EQ(manifest["format"], "tableclear-bench-shard/1");
    EXPECT_EQ(manifest["shard"], k);
    EXPECT_EQ(manifest["shards"], 3);
    EXPECT_EQ(manifest["cells"], 8);
  }

  // Out of order on the command line: the merge orders by the grid.
  const CliRun merge =
      runIn("merged", "bench merge ../shards/s3 ../shards/s1 ../shards/s2 --out out");
  ASSERT_EQ(merge.code, 0) << merge.output;
  EXPECT_NE(merge.output.find("8 runs from 3 shards"), std::string::npos) << merge.output;
  const std::string a_csv = read("full/out/results.csv"), b_csv = read("merged/out/results.csv");
  EXPECT_EQ(timingFreeCsv(a_csv), timingFreeCsv(b_csv));
  EXPECT_NE(a_csv, b_csv);  // the wall times differ: the comparison above did strip something
  const std::string a_md = read("full/out/results.md"), b_md = read("merged/out/results.md");
  EXPECT_EQ(timingFreeMd(a_md), timingFreeMd(b_md));
  EXPECT_NE(timingFreeMd(b_md).find("| near-edge | planner | 1 |"), std::string::npos) << b_md;
  EXPECT_NE(b_md.find("--jobs 1 --physics kinematic"), std::string::npos) << b_md;
  EXPECT_EQ(b_md.find("--shard"), std::string::npos) << b_md;
  EXPECT_NE(b_md.find("8 runs in 3 shards"), std::string::npos) << b_md;
  for (const char* svg : {"completion.svg", "actions.svg"})
    EXPECT_EQ(read(std::string("full/out/") + svg), read(std::string("merged/out/") + svg)) << svg;
  std::set<std::string> a_runs, b_runs;
  for (const auto& e : fs::directory_iterator(path("full/out/runs")))
    a_runs.insert(e.path().filename().string());
  for (const auto& e : fs::directory_iterator(path("merged/out/runs")))
    b_runs.insert(e.path().filename().string());
  EXPECT_EQ(a_runs.size(), 8u);
  EXPECT_EQ(a_runs, b_runs);
  for (const auto& run : b_runs)
    EXPECT_TRUE(fs::exists(path("merged/out/runs/" + run + "/trace.jsonl"))) << run;
}

TEST_F(BenchShard, MergeRefusesWhatIsNotOneWholeBench) {
  for (int k = 1; k <= 3; ++k) {  // 2 cells: shard 3 of 3 is empty, and still a shard
    const CliRun r =
        runIn(".", kTiny + " --shard " + std::to_string(k) + "/3 --out s" + std::to_string(k));
    ASSERT_EQ(r.code, 0) << r.output;
  }
  ASSERT_EQ(runIn(".", kTiny + " --seed 2 --shard 3/3 --out seed2").code, 0);
  ASSERT_EQ(runIn(".", kTiny + " --shard 2/2 --out halves").code, 0);
  ASSERT_EQ(runIn(".", kTiny + " --out whole").code, 0);
  fs::copy(path("s1"), path("copy_of_s1"), fs::copy_options::recursive);
  fs::create_directories(path("broken"));
  std::ofstream(path("broken/shard.json")) << "{ not json";
  fs::create_directories(path("other"));
  std::ofstream(path("other/shard.json")) << R"({"format": "tableclear-run/1"})";

  struct Case {
    std::string shards;
    int code;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"s1 s2", 30, "missing shard 3/3"},
      {"s1", 30, "missing shards 2/3, 3/3"},
      {"s1 s2 s3 s2", 30, "shard 2/3 is given twice"},
      {"s1 s2 s3 copy_of_s1", 30, "shard 1/3 is given twice"},
      {"s1 s2 seed2", 33, "seed ('1' vs '2')"},
      {"s1 s2 seed2", 33, "scene_digest"},  // the seed made other scenes
      {"s1 s2 halves", 33, "differ in the number of shards N"},
      {"s1 s2 s3 whole", 31, "whole is not a bench shard: it has no shard.json"},
      {"s1 s2 nowhere", 31, "nowhere: not a folder"},
      {"s1 s2 broken", 32, "not JSON"},
      {"s1 s2 other", 33, "not a bench shard manifest"},
  };
  for (const Case& c : cases) {
    const CliRun r = runIn(".", "bench merge " + c.shards + " --out merged");
    EXPECT_EQ(r.code, c.code) << c.shards << ": " << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << c.shards << ": " << r.output;
    EXPECT_FALSE(fs::exists(path("merged"))) << c.shards << " left output behind";
  }
  const CliRun into_shard = runIn(".", "bench merge s1 s2 s3 --out s2");
  EXPECT_EQ(into_shard.code, 30) << into_shard.output;
  EXPECT_NE(into_shard.output.find("is one of the shards"), std::string::npos) << into_shard.output;
  EXPECT_EQ(runIn(".", "bench merge --out merged").code, 30);  // no shard at all
  EXPECT_EQ(runIn(".", "bench merge s1 s2 s3").code, 30);      // no --out

  // And the three do merge: into the unsharded rows, the empty shard included.
  const CliRun ok = runIn(".", "bench merge s2 s3 s1 --out merged");
  ASSERT_EQ(ok.code, 0) << ok.output;
  EXPECT_EQ(timingFreeCsv(read("merged/results.csv")), timingFreeCsv(read("whole/results.csv")));
}

TEST_F(BenchShard, BadShardValuesAreUsageErrors) {
  for (const std::string bad :
       {"0/3", "4/3", "a/b", "1/0", "3", "1/3/", "-1/3", "/3", "1/", "1.5/3", "", " 1/3"}) {
    const CliRun r = runIn(".", kTiny + " --shard '" + bad + "' --out out");
    EXPECT_EQ(r.code, 30) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("--shard: expected K/N with 1 <= K <= N"), std::string::npos)
        << bad << ": " << r.output;
    EXPECT_NE(r.output.find("'" + bad + "'"), std::string::npos) << bad << ": " << r.output;
    EXPECT_FALSE(fs::exists(path("out"))) << bad << " left output behind";
  }
  const CliRun r = runIn(".", kTiny + " --shard 4/3 --out out");
  EXPECT_NE(r.output.find("K must be 1 to 3"), std::string::npos) << r.output;
  const CliRun one = runIn(".", kTiny + " --shard 1/1 --out out");  // a whole bench, as a shard
  EXPECT_EQ(one.code, 0) << one.output;
  EXPECT_TRUE(fs::exists(path("out/shard.json")));
}

}  // namespace
