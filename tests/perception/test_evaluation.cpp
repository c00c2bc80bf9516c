// Perception scored against ground truth (perception/evaluation.hpp): the scorer on hand-made
// results (perfect, split, merged, a stack, a hidden object), a small benchmark run, the real
// captures, and `tableclear perception-bench` end to end.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "scene_builder.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/footprint.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/perception/evaluation.hpp"
#include "temp_dir.hpp"

namespace {

using namespace tableclear;
using perception::PerceptionResult;
using perception::PerceptionScore;

const std::string kData = TABLECLEAR_DATA_DIR;

/// A perceived object: the flat top [x0, x1] × [y0, y1] at height z, sampled every 2 mm.
ObjectModel topModel(const std::string& name, double x0, double x1, double y0, double y1, double z,
                     const TablePlane& table) {
  std::vector<Eigen::Vector3d> pts;
  for (double x = x0; x <= x1 + 1e-9; x += 0.002) {
    for (double y = y0; y <= y1 + 1e-9; y += 0.002) pts.emplace_back(x, y, z);
  }
  auto m = buildObjectModel(name, pts, table);
  EXPECT_TRUE(m.has_value());
  return *m;
}

/// What perfect perception sees, as a perception result (scene frame, table z = 0).
PerceptionResult perfectResult(const Scene& scene) {
  const PerfectPerceptionResult truth = perceiveGroundTruth(scene);
  PerceptionResult r;
  r.table = truth.table;
  r.objects = truth.models;
  return r;
}

TEST(ScorePerception, APerfectResultScoresOne) {
  const Scene scene = test::sceneOf({test::box("a", 0.6, 0.0, {0.06, 0.06, 0.05}),
                                     test::box("b", 0.6, 0.1, {0.04, 0.06, 0.05}),
                                     test::cylinder("c", 0.7, -0.08, 0.03, 0.1)});
  const PerceptionScore s = perception::scorePerception(scene, perfectResult(scene));
  EXPECT_EQ(s.truth, 3);
  EXPECT_EQ(s.perceived, 3);
  EXPECT_EQ(s.matched, 3);
  EXPECT_DOUBLE_EQ(s.precision(), 1.0);
  EXPECT_DOUBLE_EQ(s.recall(), 1.0);
  EXPECT_EQ(s.over_segmented, 0);
  EXPECT_EQ(s.under_segmented, 0);
  EXPECT_EQ(s.facts_agree, s.facts_total);
  EXPECT_DOUBLE_EQ(s.factAgreement(), 1.0);
  EXPECT_NEAR(s.iou_sum / s.matched, 1.0, 1e-9);
  EXPECT_EQ(s.truth_to_perceived, (std::vector<int>{0, 1, 2}));
}

TEST(ScorePerception, AnObjectSplitInTwoIsOverSegmented) {
  const Scene scene = test::sceneOf(
      {test::box("a", 0.6, 0.0, {0.06, 0.06, 0.05}), test::box("b", 0.6, 0.1, {0.04, 0.06, 0.05})});
  PerceptionResult seen = perfectResult(scene);
  // a's top in two: 2.6 cm and 3.4 cm along x (the larger one still matches a, IoU ≈ 0.55).
  seen.objects[0] = topModel("p0", 0.571, 0.595, -0.029, 0.029, 0.05, seen.table);
  seen.objects.push_back(topModel("p2", 0.597, 0.629, -0.029, 0.029, 0.05, seen.table));
  const PerceptionScore s = perception::scorePerception(scene, seen);
  EXPECT_EQ(s.truth, 2);
  EXPECT_EQ(s.perceived, 3);
  EXPECT_EQ(s.matched, 2);
  EXPECT_EQ(s.truth_to_perceived[0], 2);  // the larger piece
  EXPECT_EQ(s.over_segmented, 1);
  EXPECT_EQ(s.under_segmented, 0);
  EXPECT_NEAR(s.precision(), 2.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.recall(), 1.0);
}

TEST(ScorePerception, TwoObjectsMergedAreUnderSegmented) {
  // a (6 × 6 cm) and b (4 × 6 cm) touching side by side; one segment over both.
  const Scene scene = test::sceneOf({test::box("a", 0.6, 0.0, {0.06, 0.06, 0.05}),
                                     test::box("b", 0.6, 0.05, {0.06, 0.04, 0.05})});
  PerceptionResult seen = perfectResult(scene);
  seen.objects = {topModel("p0", 0.571, 0.629, -0.029, 0.069, 0.05, seen.table)};
  const PerceptionScore s = perception::scorePerception(scene, seen);
  EXPECT_EQ(s.truth, 2);
  EXPECT_EQ(s.perceived, 1);
  EXPECT_EQ(s.matched, 1);  // a: IoU 0.6
  EXPECT_EQ(s.truth_to_perceived, (std::vector<int>{0, -1}));
  EXPECT_EQ(s.under_segmented, 1);
  EXPECT_EQ(s.over_segmented, 0);
  EXPECT_DOUBLE_EQ(s.precision(), 1.0);
  EXPECT_DOUBLE_EQ(s.recall(), 0.5);
  EXPECT_NEAR(s.truth_best_iou[1], 0.4, 0.02);
}

TEST(ScorePerception, AStackIsNeitherSplitNorMerged) {
  // The top's footprint lies inside the base's: neither counts as a part of the other.
  const Scene scene = test::sceneOf({test::box("base", 0.6, 0.0, {0.10, 0.10, 0.05}),
                                     test::box("top", 0.6, 0.0, {0.05, 0.05, 0.04}, 0.0, 0.05)});
  const PerceptionScore s = perception::scorePerception(scene, perfectResult(scene));
  EXPECT_EQ(s.matched, 2);
  EXPECT_EQ(s.over_segmented, 0);
  EXPECT_EQ(s.under_segmented, 0);
  // Merged into one: the base matches, the top is missed and inside it: under-segmented.
  PerceptionResult merged = perfectResult(scene);
  merged.objects.pop_back();
  const PerceptionScore m = perception::scorePerception(scene, merged);
  EXPECT_EQ(m.matched, 1);
  EXPECT_EQ(m.under_segmented, 1);
}

TEST(ScorePerception, AnObjectHiddenFromTheCameraIsLeftOut) {
  // A 30 cm wall between the camera and a small box.
  const Scene scene = test::sceneOf({test::box("small", 0.6, 0.0, {0.04, 0.04, 0.03}),
                                     test::box("wall", 0.66, 0.0, {0.02, 0.3, 0.3})});
  perception::ScoreOptions options;
  options.camera_xyz = Eigen::Vector3d(0.9, 0.0, 0.2);
  PerceptionResult seen = perfectResult(scene);
  const PerceptionScore all = perception::scorePerception(scene, seen, options);
  EXPECT_EQ(all.truth, 1);
  EXPECT_EQ(all.hidden, 1);
  EXPECT_EQ(all.truth_hidden, (std::vector<bool>{true, false}));
  EXPECT_EQ(all.perceived, 1);  // the small box's match is neither a hit nor a false positive
  EXPECT_EQ(all.matched, 1);
  seen.objects.erase(seen.objects.begin());  // only the wall perceived: still all found
  const PerceptionScore wall = perception::scorePerception(scene, seen, options);
  EXPECT_DOUBLE_EQ(wall.recall(), 1.0);
  EXPECT_DOUBLE_EQ(wall.precision(), 1.0);
  // From straight above the small box is in sight.
  options.camera_xyz = Eigen::Vector3d(0.6, 0.0, 0.7);
  EXPECT_EQ(perception::scorePerception(scene, seen, options).hidden, 0);
}

TEST(ScorePerception, SameObjectsComparesFrames) {
  const TablePlane table;
  const ObjectModel a = topModel("a", 0.5, 0.56, -0.03, 0.02, 0.04, table);
  Scene rotated = test::sceneOf({test::box("r", 0.54, 0.0, {0.05, 0.08, 0.04}, 0.6)});
  const ObjectModel b = perceiveGroundTruth(rotated).models[0];
  EXPECT_GT(footprintIoU(a.footprint, b.footprint), 0.2);  // overlapping, not the same

  PerceptionResult x, y;
  x.objects = {a, b};
  y.objects = {b, a};
  EXPECT_TRUE(perception::sameObjects(x, y));
  y.objects.pop_back();
  EXPECT_FALSE(perception::sameObjects(x, y));
}

TEST(ScorePerception, BadOptionsThrow) {
  const Scene scene = test::sceneOf({test::box("a", 0.6, 0.0, {0.06, 0.06, 0.05})});
  perception::ScoreOptions bad;
  bad.match_iou = 0.0;
  EXPECT_THROW(perception::scorePerception(scene, perfectResult(scene), bad),
               tableclear::InvalidArgument);
  perception::BenchmarkOptions o;
  o.cameras = {"oblique", "oblique"};
  EXPECT_THROW(o.validate(), tableclear::InvalidArgument);
  o.cameras = {"ceiling"};
  EXPECT_THROW(o.validate(), tableclear::InvalidArgument);
  o.cameras = {"oblique"};
  o.categories = {"floating"};
  EXPECT_THROW(o.validate(), tableclear::InvalidArgument);
}

// ---------------------------------------------------------------- the benchmark

const perception::BenchmarkResult& smallBenchmark() {
  static const perception::BenchmarkResult result = [] {
    perception::BenchmarkOptions o;
    o.scenes = 6;  // one of each category
    o.threads = 2;
    return perception::runPerceptionBenchmark(o);
  }();
  return result;
}

TEST(PerceptionBenchmark, SixScenesGiveFiniteFiguresPerCameraAndCategory) {
  const auto& r = smallBenchmark();
  ASSERT_EQ(r.frames.size(), 6u * 2 * 2);
  ASSERT_EQ(r.stability.size(), 6u * 2);
  ASSERT_EQ(r.per_camera.size(), 2u);
  EXPECT_EQ(r.per_camera[0].camera, "overhead");
  EXPECT_EQ(r.per_camera[1].camera, "oblique");
  ASSERT_EQ(r.per_category.size(), 12u);
  for (const auto& t : r.per_camera) {
    EXPECT_EQ(t.scenes, 6);
    EXPECT_EQ(t.frames, 12);
    EXPECT_EQ(t.stability_checked, 6);
    EXPECT_GT(t.truth, 18);
    for (double x : {t.precision(), t.recall(), t.factAgreement(), t.stability(), t.meanIoU()}) {
      EXPECT_TRUE(std::isfinite(x));
      EXPECT_GE(x, 0.0);
      EXPECT_LE(x, 1.0);
    }
    // Loose bounds that still catch a broken renderer, frame or scorer: most objects are found.
    EXPECT_GT(t.recall(), 0.6) << t.camera;
    EXPECT_GT(t.precision(), 0.6) << t.camera;
    EXPECT_GT(t.median_ms, 0.0);
    EXPECT_GE(t.max_ms, t.median_ms);
  }
  // Rows in scene, camera, frame order, each frame with its own noise seed.
  EXPECT_EQ(r.frames[0].scene_index, 0);
  EXPECT_EQ(r.frames[1].frame, 1);
  EXPECT_EQ(r.frames[2].camera, "oblique");
  EXPECT_NE(r.frames[0].noise_seed, r.frames[1].noise_seed);
  EXPECT_EQ(r.frames[4].category, "tall");

  const std::string csv = perception::benchmarkCsv(r);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 25);
  const auto json = nlohmann::json::parse(perception::benchmarkSummaryJson(r, {}, {"cmd", "m"}));
  EXPECT_EQ(json["format"], "tableclear-perception-bench/1");
  EXPECT_EQ(json["per_camera"].size(), 2u);
  EXPECT_EQ(json["per_category"].size(), 12u);
  const std::string md = perception::benchmarkMarkdown(r, {}, {"cmd", "m"});
  EXPECT_NE(md.find("## oblique by category"), std::string::npos);
  EXPECT_NE(md.find("| leaning |"), std::string::npos);
}

TEST(PerceptionBenchmark, FiguresDoNotDependOnTheThreadsAndCategoriesFilter) {
  perception::BenchmarkOptions o;
  o.scenes = 6;
  o.categories = {"tall", "leaning"};
  o.threads = 1;
  const auto r = perception::runPerceptionBenchmark(o);
  ASSERT_EQ(r.frames.size(), 2u * 2 * 2);
  const auto& all = smallBenchmark().frames;
  for (const auto& f : r.frames) {
    const auto it = std::find_if(all.begin(), all.end(), [&](const perception::BenchmarkFrame& g) {
      return g.scene_index == f.scene_index && g.camera == f.camera && g.frame == f.frame;
    });
    ASSERT_NE(it, all.end());
    EXPECT_EQ(f.score.matched, it->score.matched) << f.scene;
    EXPECT_EQ(f.score.perceived, it->score.perceived) << f.scene;
    EXPECT_EQ(f.score.facts_agree, it->score.facts_agree) << f.scene;
    EXPECT_EQ(f.score.iou_sum, it->score.iou_sum) << f.scene;
  }
}

TEST(PerceptionBenchmark, TheRealCapturesGiveTheirKnownObjectCounts) {
  const auto real = perception::perceiveRealCaptures(kData + "/captures");
  ASSERT_EQ(real.size(), 2u);
  for (const auto& r : real) {
    EXPECT_TRUE(r.right) << r.capture.file << ": " << r.perceived << " objects, expected "
                         << r.capture.objects << " (" << r.message << ")";
  }
  EXPECT_THROW(perception::perceiveRealCaptures(kData + "/no/such/folder"), InputError);
}

// ---------------------------------------------------------------- the CLI

TEST(PerceptionBenchCli, ThreeScenesWriteTheirFilesAndBadOptionsWriteNothing) {
  const test::TempDir dir;
  const std::string out = dir.file("bench");
  const auto r = test::runCli("perception-bench --scenes 3 --threads 2 --out " + out + " --real " +
                              kData + "/captures");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("precision"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("3/3 scenes"), std::string::npos) << r.output;
  const std::string csv = readTextFile(out + "/results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 3 * 2 * 2);
  const auto json = nlohmann::json::parse(readTextFile(out + "/summary.json"));
  EXPECT_EQ(json["per_camera"].size(), 2u);
  EXPECT_EQ(json["real_captures"].size(), 2u);
  EXPECT_NE(readTextFile(out + "/results.md").find("Real captures"), std::string::npos);

  for (const std::string& bad : std::vector<std::string>{
           "--cameras ceiling", "--categories floating", "--set no_such_option=1", "--frames 0",
           "--scenes 0", "--cameras overhead,", "--real " + dir.file("none")}) {
    const std::string target = dir.file("bad");
    const auto b = test::runCli("perception-bench --scenes 1 " + bad + " --out " + target);
    EXPECT_EQ(b.code, bad.rfind("--real", 0) == 0 ? 31 : 30) << bad << ": " << b.output;
    EXPECT_FALSE(std::filesystem::exists(target)) << bad;
  }
}

}  // namespace
