// `tableclear stereo compare` scores segmentation as `perception-bench` does (issue 31): its
// matched / over / under columns are perception::scorePerception's on the same frame — truth and
// perceived objects paired one-to-one at footprint IoU ≥ 0.5, hidden objects left out, facts of
// the matched ones compared — so no perceived object is matched to two truth objects, and a
// matched pair has IoU ≥ 0.5.

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_run.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/perception/cloud.hpp"
#include "tableclear/perception/evaluation.hpp"
#include "tableclear/perception/perceive.hpp"
#include "tableclear/pipeline/stereo_sim_environment.hpp"
#include "tableclear/sim/world.hpp"
#include "temp_dir.hpp"

namespace tableclear {
namespace {

using test::runCli;

const std::string kThesis = std::string(TABLECLEAR_DATA_DIR) + "/scenes/thesis/";

/// One data row of the compare table.
struct CompareRow {
  std::string scene, sensor;
  int found = -1, truth = -1, hidden = 0, matched = -1, over = -1, under = -1;
  int facts_agree = -1, facts_total = -1;
  double mean_iou = -1.0;  ///< −1 when the cell is "–"
};

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string c;
  std::getline(s, c, '|');  // before the first bar
  while (std::getline(s, c, '|')) {
    const auto b = c.find_first_not_of(' ');
    const auto e = c.find_last_not_of(' ');
    out.push_back(b == std::string::npos ? std::string() : c.substr(b, e - b + 1));
  }
  return out;
}

std::vector<CompareRow> parseTable(const std::string& table) {
  std::vector<CompareRow> rows;
  std::stringstream s(table);
  std::string line;
  while (std::getline(s, line)) {
    const std::vector<std::string> c = cells(line);
    if (c.size() < 13 || c[0] == "scene" || c[0].rfind("---", 0) == 0) continue;
    CompareRow r;
    r.scene = c[0];
    r.sensor = c[1];
    // "found / true" or "found / true (+k hidden)"
    EXPECT_EQ(std::sscanf(c[6].c_str(), "%d / %d", &r.found, &r.truth), 2) << line;
    const auto plus = c[6].find("(+");
    if (plus != std::string::npos) r.hidden = std::atoi(c[6].c_str() + plus + 2);
    r.matched = std::atoi(c[7].c_str());
    EXPECT_EQ(std::sscanf(c[8].c_str(), "%d / %d", &r.over, &r.under), 2) << line;
    if (c[10] != "–") r.mean_iou = std::atof(c[10].c_str());
    EXPECT_EQ(std::sscanf(c[11].c_str(), "%d / %d", &r.facts_agree, &r.facts_total), 2) << line;
    rows.push_back(r);
  }
  return rows;
}

/// The Kinect-like frame of `stereo compare` (seed 1), perceived and scored as perception-bench
/// scores a frame (camera_xyz = the camera that took it; facts computed).
perception::PerceptionScore kinectScore(const Scene& scene) {
  sim::SimOptions options;
  options.textured = true;
  options.camera.noise.seed = 1;
  sim::World world(scene, options);
  DepthFrame exact;
  world.renderView(pipeline::rigCamera1(scene), &exact, nullptr);  // as compare does
  const DepthFrame frame = world.renderDepth();
  const perception::Cloud cloud = perception::cloudFromDepthFrame(frame);
  perception::PerceptionInput input;
  input.cloud = &cloud;
  input.frame = perception::FrameSource::kCameraPose;
  input.camera_to_scene = frame.camera_to_scene;
  const perception::PerceptionResult seen = perception::perceive(input);
  perception::ScoreOptions score;
  score.camera_xyz = scene.camera.xyz;
  return perception::scorePerception(scene, perceiveGroundTruth(scene), seen, score);
}

TEST(StereoCompare, MatchesOneToOneAsThePerceptionBenchmark) {
  test::TempDir tmp;
  const std::vector<std::string> names = {"simple5_1", "comparison1"};
  std::string args;
  for (const auto& n : names) args += " " + kThesis + n + ".json";
  const test::CliRun r = runCli("stereo compare" + args + " -q --out " + tmp.file("table.md"));
  std::printf("%s", r.output.c_str());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(readTextFile(tmp.file("table.md")), r.output);  // -q: the table only
  EXPECT_NE(r.output.find("| over / under |"), std::string::npos);
  EXPECT_NE(r.output.find("| mean IoU of matched | facts agree |"), std::string::npos);
  const std::vector<CompareRow> rows = parseTable(r.output);
  ASSERT_EQ(rows.size(), 2 * names.size()) << r.output;
  for (const CompareRow& row : rows) {
    SCOPED_TRACE(row.scene + " " + row.sensor);
    // One-to-one: a perceived object is matched to one truth object at most, and back.
    EXPECT_GE(row.matched, 0);
    EXPECT_LE(row.matched, row.found);
    EXPECT_LE(row.matched, row.truth);
    EXPECT_GE(row.over, 0);
    EXPECT_GE(row.under, 0);
    EXPECT_LE(row.facts_agree, row.facts_total);
    if (row.matched > 0) {
      EXPECT_GE(row.mean_iou, 0.5 - 0.005);  // every matched pair has IoU ≥ match_iou (0.5)
      EXPECT_LE(row.mean_iou, 1.0);
    } else {
      EXPECT_EQ(row.mean_iou, -1.0);
    }
  }
  // The Kinect-like rows are scorePerception's on the same (deterministic) frame.
  for (size_t k = 0; k < names.size(); ++k) {
    const CompareRow& row = rows[2 * k];
    ASSERT_EQ(row.scene, names[k]);
    ASSERT_EQ(row.sensor, "Kinect-like");
    const perception::PerceptionScore s = kinectScore(readScene(kThesis + names[k] + ".json"));
    EXPECT_EQ(row.matched, s.matched) << names[k];
    EXPECT_EQ(row.found, s.perceived) << names[k];
    EXPECT_EQ(row.truth, s.truth) << names[k];
    EXPECT_EQ(row.hidden, s.hidden) << names[k];
    EXPECT_EQ(row.over, s.over_segmented) << names[k];
    EXPECT_EQ(row.under, s.under_segmented) << names[k];
    EXPECT_EQ(row.facts_agree, s.facts_agree) << names[k];
    EXPECT_EQ(row.facts_total, s.facts_total) << names[k];
    if (s.matched > 0) {
      EXPECT_NEAR(row.mean_iou, s.iou_sum / s.matched, 0.005) << names[k];
    }
  }
}

}  // namespace
}  // namespace tableclear
