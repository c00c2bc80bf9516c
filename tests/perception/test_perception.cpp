// Perception: the virtual depth camera, the pipeline on the thesis scenes seen by it (objects,
// centroids, footprints, and the facts state generation derives from them), and real captures.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "scene_builder.hpp"
#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/footprint.hpp"
#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/perception/cloud.hpp"
#include "tableclear/perception/evaluation.hpp"
#include "tableclear/perception/perceive.hpp"
#include "temp_dir.hpp"

namespace {

using namespace tableclear;
using perception::FrameSource;
using perception::PerceptionInput;
using perception::PerceptionResult;
using perception::PerceptionStatus;

const std::string kData = TABLECLEAR_DATA_DIR;
const std::vector<std::string> kThesisScenes = {"simple3_1", "simple4_1", "simple5_1",
                                                "comparison1"};

struct ThesisRun {
  Scene scene;
  PerfectPerceptionResult truth;
  PerceptionResult seen;
  /// truth model i ↔ perceived object match[i] (−1: none), by the best footprint overlap.
  std::vector<int> match;
  std::vector<double> iou;
};

/// The scene seen by the virtual camera from its own camera, then perceived (cached: each scene
/// is perceived once for all tests).
const ThesisRun& thesisRun(const std::string& name) {
  static std::map<std::string, ThesisRun> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  ThesisRun run;
  run.scene = readScene(kData + "/scenes/thesis/" + name + ".json");
  run.truth = perceiveGroundTruth(run.scene);
  DepthNoiseOptions noise;
  noise.seed = 7;
  const DepthFrame frame = renderDepth(run.scene, noise);
  const perception::Cloud cloud = perception::cloudFromDepthFrame(frame);
  PerceptionInput input;
  input.cloud = &cloud;
  input.frame = FrameSource::kCameraPose;
  input.camera_to_scene = frame.camera_to_scene;
  run.seen = perception::perceive(input);
  // For a look at what went wrong: TABLECLEAR_PERCEPTION_DEBUG_DIR=/some/dir writes each scene's
  // top-down picture and labelled cloud there.
  if (const char* dir = std::getenv("TABLECLEAR_PERCEPTION_DEBUG_DIR")) {
    const auto png = perception::renderTopViewPng(run.seen);
    std::ofstream(std::string(dir) + "/" + name + ".png", std::ios::binary)
        .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    perception::writeLabelledCloud(std::string(dir) + "/" + name + ".pcd", run.seen);
  }
  for (const auto& t : run.truth.models) {
    int best = -1;
    double best_iou = 0.0;
    for (size_t j = 0; j < run.seen.objects.size(); ++j) {
      const double iou = footprintIoU(t.footprint, run.seen.objects[j].footprint);
      if (iou > best_iou) best_iou = iou, best = static_cast<int>(j);
    }
    run.match.push_back(best);
    run.iou.push_back(best_iou);
  }
  return cache.emplace(name, std::move(run)).first->second;
}

// ---------------------------------------------------------------- virtual depth camera

TEST(DepthCamera, AnOverheadCameraSeesTheTableAtItsHeight) {
  Scene scene = test::sceneOf({});
  scene.camera = test::overheadCamera();
  DepthNoiseOptions exact;
  exact.enabled = false;
  const DepthFrame f = renderDepth(scene, exact);
  ASSERT_EQ(f.depth_m.size(), 640u * 480u);
  // Optical axis straight down: every pixel on the table has depth = camera height.
  for (float z : f.depth_m) ASSERT_NEAR(z, 0.7, 1e-5);
  const auto pts = f.points(true);
  for (const auto& p : pts) ASSERT_NEAR(p.z(), 0.0, 1e-5);
  // The wider image axis runs along scene x.
  EXPECT_NEAR(f.camera_to_scene.linear().col(0).x(), 1.0, 1e-9);
}

TEST(DepthCamera, TheDefaultCameraIsTheThesisKinectAimedAtTheWorkspace) {
  const Scene scene = test::sceneOf({});
  DepthNoiseOptions exact;
  exact.enabled = false;
  const DepthFrame f = renderDepth(scene, exact);
  EXPECT_TRUE(f.camera_to_scene.translation().isApprox(Eigen::Vector3d(0.9015, -0.0594, 0.7252)));
  // The centre pixel sees (0.6, 0) on the table.
  const int w = f.intrinsics.width, h = f.intrinsics.height;
  const double centre = f.depth_m[static_cast<size_t>(h / 2 * w + w / 2)];
  EXPECT_NEAR(centre,
              (Eigen::Vector3d(0.6, 0, 0) - Eigen::Vector3d(0.9015, -0.0594, 0.7252)).norm(), 2e-3);
  // It sees the workspace the generated scenes fill (x 0.35–0.85, y ±0.25) and the table there.
  double x_min = 1e9, x_max = -1e9, y_min = 1e9, y_max = -1e9;
  for (const auto& p : f.points(true)) {
    if (!p.allFinite()) continue;  // beyond the table
    ASSERT_NEAR(p.z(), 0.0, 1e-5);
    x_min = std::min(x_min, double(p.x())), x_max = std::max(x_max, double(p.x()));
    y_min = std::min(y_min, double(p.y())), y_max = std::max(y_max, double(p.y()));
  }
  EXPECT_LT(x_min, 0.3);
  EXPECT_GT(x_max, 0.88);
  EXPECT_LT(y_min, -0.3);
  EXPECT_GT(y_max, 0.3);
}

TEST(DepthCamera, RaysOffTheTableSeeNothingAndObjectsOccludeTheTable) {
  Scene scene = test::sceneOf({test::box("b", 0.75, 0.0, {0.1, 0.1, 0.05})});
  scene.table.size = {0.4, 0.4};  // smaller than the view: the corners see no table
  scene.camera.xyz = {0.75, 0.0, 0.7};
  scene.camera.look_at = {0.75, 0.0, 0.0};
  DepthNoiseOptions exact;
  exact.enabled = false;
  const DepthFrame f = renderDepth(scene, exact);
  const int w = f.intrinsics.width, h = f.intrinsics.height;
  EXPECT_TRUE(std::isnan(f.depth_m[0]));
  EXPECT_NEAR(f.depth_m[static_cast<size_t>(h / 2 * w + w / 2)], 0.65, 1e-4);  // box top
}

TEST(DepthCamera, NoiseIsSeededDepthDependentAndDropsEdges) {
  Scene scene = test::sceneOf({test::box("b", 0.75, 0.0, {0.1, 0.1, 0.05})});
  scene.camera = test::overheadCamera();  // the table at one depth
  DepthNoiseOptions noise;
  noise.seed = 3;
  const DepthFrame a = renderDepth(scene, noise), b = renderDepth(scene, noise);
  noise.seed = 4;
  const DepthFrame c = renderDepth(scene, noise);
  size_t same = 0, differ = 0, missing = 0;
  double sq = 0;
  size_t table_pixels = 0;
  for (size_t i = 0; i < a.depth_m.size(); ++i) {
    const bool na = std::isnan(a.depth_m[i]), nb = std::isnan(b.depth_m[i]);
    ASSERT_EQ(na, nb);
    if (!na) {
      ASSERT_EQ(a.depth_m[i], b.depth_m[i]);
    }
    if (na) ++missing;
    if (!na && !std::isnan(c.depth_m[i])) (a.depth_m[i] == c.depth_m[i] ? same : differ)++;
    if (!na && a.depth_m[i] > 0.68)
      sq += (a.depth_m[i] - 0.7) * (a.depth_m[i] - 0.7), ++table_pixels;
  }
  EXPECT_GT(differ, same / 10);  // a different seed gives different noise
  EXPECT_GT(missing, 300u);      // the box's outline (≈ 1300 edge pixels) is mostly dropped
  EXPECT_LT(missing, 5000u);
  // σ at 0.7 m: 1.2 mm + 1.9·0.09 mm ≈ 1.37 mm, plus quantisation (step ≈ 1.4 mm).
  const double rms = std::sqrt(sq / static_cast<double>(table_pixels));
  EXPECT_GT(rms, 0.0008);
  EXPECT_LT(rms, 0.0025);
}

TEST(DepthCamera, ColourIsTheHitSurfacesShadedFromAboveAndReachesTheCloud) {
  Scene scene = test::sceneOf({test::box("b", 0.6, 0.0, {0.1, 0.1, 0.05})});
  scene.objects[0].rgba = {0.9, 0.2, 0.1, 1.0};
  scene.table.size = {0.4, 0.4};  // the image's corners see nothing
  scene.camera = test::overheadCamera();
  DepthNoiseOptions exact;
  exact.enabled = false;
  const DepthFrame f = renderDepth(scene, exact);
  const int w = f.intrinsics.width, h = f.intrinsics.height;
  ASSERT_EQ(f.rgb.size(), 3u * static_cast<size_t>(w * h));
  // Within 1 of 255 · colour · light (rounding).
  auto near = [&](const DepthFrame& frame, size_t pixel, std::array<double, 3> expected) {
    for (size_t k = 0; k < 3; ++k) {
      if (std::abs(frame.rgb[3 * pixel + k] - 255 * expected[k]) > 1.0) return false;
    }
    return true;
  };
  // The light straight above an overhead camera: the box's top fully lit, the table its grey.
  const size_t centre = static_cast<size_t>(h / 2 * w + w / 2);
  EXPECT_TRUE(near(f, centre, {0.9, 0.2, 0.1}));
  const size_t table = static_cast<size_t>(h / 2 * w + w / 2 + 150);  // 0.18 m along +x
  EXPECT_TRUE(near(f, table, {0.55, 0.55, 0.55}));
  EXPECT_TRUE(near(f, 0, {0, 0, 0}));  // no return: black
  // Seen obliquely, a side face is darker than the top (the same red, less light).
  Scene oblique = scene;
  oblique.camera = Camera{};
  oblique.table.size = {1.2, 1.0};
  const DepthFrame o = renderDepth(oblique, exact);
  std::set<int> reds;
  for (size_t i = 0; i < o.depth_m.size(); ++i) {
    if (o.rgb[3 * i] > 60 && o.rgb[3 * i] > 3 * o.rgb[3 * i + 2]) reds.insert(o.rgb[3 * i]);
  }
  ASSERT_GE(reds.size(), 2u);
  EXPECT_GT(*reds.rbegin() - *reds.begin(), 40);

  // Noise: seeded, small, independent of the depth noise; colour off leaves depth alone.
  DepthNoiseOptions noise;
  noise.seed = 5;
  const DepthFrame a = renderDepth(scene, noise), b = renderDepth(scene, noise);
  EXPECT_EQ(a.rgb, b.rgb);
  RenderColourOptions no_colour;
  no_colour.enabled = false;
  const DepthFrame depth_only = renderDepth(scene, noise, no_colour);
  EXPECT_TRUE(depth_only.rgb.empty());
  EXPECT_EQ(0, std::memcmp(depth_only.depth_m.data(), a.depth_m.data(),
                           a.depth_m.size() * sizeof(float)));  // NaN-safe equality
  double sq = 0.0;
  for (int k = 0; k < 3; ++k) sq += std::pow(a.rgb[3 * table + static_cast<size_t>(k)] - 140, 2);
  EXPECT_LT(std::sqrt(sq / 3), 10.0);
  noise.seed = 6;
  EXPECT_NE(renderDepth(scene, noise).rgb, a.rgb);

  const perception::Cloud cloud = perception::cloudFromDepthFrame(f);
  ASSERT_EQ(cloud.rgb.size(), cloud.points.size());
  EXPECT_EQ(cloud.rgb[centre][0], f.rgb[3 * centre]);
  EXPECT_EQ(cloud.rgb[centre][2], f.rgb[3 * centre + 2]);
}

// ---------------------------------------------------------------- pipeline on thesis scenes

TEST(Perception, ThesisScenesGiveOneSegmentPerObject) {
  std::printf("%-12s %-20s %8s %6s\n", "scene", "object", "err_mm", "IoU");
  for (const auto& name : kThesisScenes) {
    const ThesisRun& run = thesisRun(name);
    ASSERT_EQ(run.seen.status, PerceptionStatus::kOk) << name << ": " << run.seen.message;
    EXPECT_EQ(run.seen.objects.size(), run.truth.models.size()) << name << ": " << run.seen.message;
    EXPECT_NEAR(run.seen.table.normal.z(), 1.0, 1e-3) << name;
    EXPECT_NEAR(run.seen.table.d, 0.0, 0.003) << name;
    std::set<int> used;
    for (size_t i = 0; i < run.truth.models.size(); ++i) {
      const ObjectModel& t = run.truth.models[i];
      ASSERT_GE(run.match[i], 0) << name << ": " << t.name << " matched by no segment";
      EXPECT_TRUE(used.insert(run.match[i]).second) << name << ": two objects share one segment";
      const ObjectModel& p = run.seen.objects[static_cast<size_t>(run.match[i])];
      const double err = (p.centroid - t.centroid).norm();
      std::printf("%-12s %-20s %8.2f %6.3f\n", name.c_str(), t.name.c_str(), 1000 * err,
                  run.iou[i]);
      EXPECT_LT(err, 0.01) << name << ": " << t.name;
      EXPECT_GE(run.iou[i], 0.7) << name << ": " << t.name;
    }
  }
}

TEST(Perception, FactsFromPerceivedObjectsAgreeWithGroundTruth) {
  size_t agree = 0, total = 0;
  for (const auto& name : kThesisScenes) {
    const ThesisRun& run = thesisRun(name);
    ASSERT_EQ(run.seen.status, PerceptionStatus::kOk) << name;
    // Perceived models in ground-truth order and names; unmatched truth objects are left out
    // of both sides (the previous test already fails for them).
    std::vector<ObjectModel> truth, seen;
    for (size_t i = 0; i < run.truth.models.size(); ++i) {
      if (run.match[i] < 0) continue;
      truth.push_back(run.truth.models[i]);
      ObjectModel p = run.seen.objects[static_cast<size_t>(run.match[i])];
      p.name = truth.back().name;
      seen.push_back(std::move(p));
    }
    const auto f_truth = perception::factStrings(truth, run.truth.table);
    const auto f_seen = perception::factStrings(seen, run.seen.table, &truth);
    std::set<std::string> all = f_truth;
    all.insert(f_seen.begin(), f_seen.end());
    size_t scene_agree = 0;
    for (const auto& f : all) {
      const bool same = f_truth.count(f) == f_seen.count(f);
      scene_agree += same;
      if (!same)
        std::printf("  %s: %s only %s\n", name.c_str(), f.c_str(),
                    f_truth.count(f) ? "in truth" : "perceived");
    }
    std::printf("%-12s facts: %zu truth, %zu perceived, %zu of %zu agree\n", name.c_str(),
                f_truth.size(), f_seen.size(), scene_agree, all.size());
    agree += scene_agree;
    total += all.size();
  }
  const double rate = total == 0 ? 1.0 : static_cast<double>(agree) / static_cast<double>(total);
  std::printf(
      "fact agreement over the thesis scenes: %.1f %% (%zu of %zu facts true on either side)\n",
      100 * rate, agree, total);
  // From straight above (the default camera until issue 16) ≥ 90 % agreed; from the thesis's
  // sensor pose, 22° oblique, 88.9 % on a grey cloud, 93.2 % since the virtual camera gives
  // colour (issue 17: simple5_1's 5 cm cube comes out whole, IoU 0.82 → 0.92).
  EXPECT_GE(rate, 0.85);
}

// ---------------------------------------------------------------- real captures

PerceptionResult perceiveFile(const std::string& file) {
  const perception::Cloud cloud = perception::readCloud(kData + "/captures/" + file);
  PerceptionInput input;
  input.cloud = &cloud;
  input.frame = FrameSource::kTable;
  auto r = perception::perceive(input);
  if (const char* dir = std::getenv("TABLECLEAR_PERCEPTION_DEBUG_DIR")) {
    const auto png = perception::renderTopViewPng(r);
    std::ofstream(std::string(dir) + "/" + file + ".png", std::ios::binary)
        .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  }
  return r;
}

TEST(Perception, RealMugSceneGivesItsTableAndOneMug) {
  const PerceptionResult r = perceiveFile("table_scene_mug_stereo_textured.pcd");
  ASSERT_EQ(r.status, PerceptionStatus::kOk) << r.message;
  for (const auto& m : r.objects) {
    std::printf("%s: centroid (%.3f %.3f %.3f) size %.3f x %.3f x %.3f m, %zu points\n",
                m.name.c_str(), m.centroid.x(), m.centroid.y(), m.centroid.z(), m.box.size.x(),
                m.box.size.y(), m.box.size.z(), m.top_points.size());
  }
  ASSERT_EQ(r.objects.size(), 1u) << r.message;
  Eigen::AlignedBox3d all;
  for (const auto& p : r.objects[0].top_points) all.extend(p);
  for (const auto& p : r.objects[0].projected_points) all.extend(p);
  const ObjectModel& mug = r.objects[0];
  const Eigen::Vector3d size = all.sizes();
  std::printf("mug: size %.3f x %.3f x %.3f m, %zu points; table hull of %zu points\n", size.x(),
              size.y(), size.z(), mug.top_points.size(), r.table.outline.size());
  // A mug: 6–14 cm across (handle included), 6–14 cm tall.
  EXPECT_GT(size.x(), 0.06);
  EXPECT_LT(size.x(), 0.16);
  EXPECT_GT(size.y(), 0.05);
  EXPECT_LT(size.y(), 0.14);
  EXPECT_GT(size.z(), 0.06);
  EXPECT_LT(size.z(), 0.14);
  EXPECT_TRUE(r.table.containsProjection(mug.centroid));
}

// PCL's LCCP grouping visited supervoxels in heap-address order, so the same cloud gave one mug
// in one process and two or three segments in another (groupSupervoxels in perceive.cpp). The
// segmentation must not depend on where the allocator puts things: perceive the mug again after
// scattering the heap and demand the very same objects.
TEST(Perception, SegmentationDoesNotDependOnTheHeapLayout) {
  const perception::Cloud cloud =
      perception::readCloud(kData + "/captures/table_scene_mug_stereo_textured.pcd");
  PerceptionInput input;
  input.cloud = &cloud;
  input.frame = FrameSource::kTable;
  // The thesis's 5 mm voxels: many small LCCP segments, where the order of merging them showed.
  perception::PerceptionOptions options;
  options.voxel_resolution_m = 0.005;
  const PerceptionResult first = perception::perceive(input, options);
  for (int pattern = 1; pattern <= 4; ++pattern) {
    std::vector<std::unique_ptr<char[]>> scatter;
    for (int i = 0; i < 3000 * pattern; ++i) {
      scatter.emplace_back(new char[static_cast<std::size_t>(16 + (i * 37 * pattern) % 900)]);
    }
    for (std::size_t i = 0; i < scatter.size(); i += 1 + static_cast<std::size_t>(pattern % 3))
      scatter[i].reset();
    const PerceptionResult again = perception::perceive(input, options);
    ASSERT_EQ(first.objects.size(), again.objects.size()) << "heap pattern " << pattern;
    for (std::size_t k = 0; k < first.objects.size(); ++k) {
      EXPECT_EQ(first.objects[k].centroid, again.objects[k].centroid)
          << "pattern " << pattern << ", object " << k;
      EXPECT_EQ(first.objects[k].top_points.size(), again.objects[k].top_points.size())
          << "pattern " << pattern << ", object " << k;
    }
  }
}

TEST(Perception, RealLaptopAndBoxSceneGivesTheFloorAndTwoObjects) {
  const PerceptionResult r = perceiveFile("frame_20121214T142255.814212.pcd");
  ASSERT_EQ(r.status, PerceptionStatus::kOk) << r.message;
  for (const auto& m : r.objects) {
    std::printf("%s: centroid (%.3f %.3f %.3f) size %.3f x %.3f x %.3f m, %zu points\n",
                m.name.c_str(), m.centroid.x(), m.centroid.y(), m.centroid.z(), m.box.size.x(),
                m.box.size.y(), m.box.size.z(), m.top_points.size());
  }
  EXPECT_EQ(r.objects.size(), 2u) << r.message;
}

// ---------------------------------------------------------------- stages on synthetic clouds

/// A synthetic scene-frame cloud: the table top z = 0 over [0.3, 0.9] × [−0.3, 0.3] every 4 mm
/// (grey), and two boxes sampled on their five visible faces every 3 mm: 6 × 4 × 8 cm at
/// (0.62, −0.05) (red) and 5 × 5 × 5 cm at (0.45, 0.15) (blue).
struct SyntheticBox {
  Eigen::Vector3d centre;  // of its base (z unused)
  Eigen::Vector3d size;
  std::array<std::uint8_t, 3> rgb;
};

perception::Cloud syntheticTableCloud(const std::vector<SyntheticBox>& boxes,
                                      std::size_t* table_points) {
  perception::Cloud cloud;
  auto add = [&](const Eigen::Vector3d& p, std::array<std::uint8_t, 3> rgb) {
    cloud.points.push_back(p.cast<float>());
    cloud.rgb.push_back(rgb);
  };
  *table_points = 0;
  for (int i = 0; i <= 150; ++i) {
    for (int j = 0; j <= 150; ++j) {
      const Eigen::Vector3d p(0.3 + 0.004 * i, -0.3 + 0.004 * j, 0.0);
      bool under = false;
      for (const auto& b : boxes) {
        under =
            under ||
            ((p - b.centre).head<2>().cwiseAbs().array() <= 0.5 * b.size.head<2>().array()).all();
      }
      if (under) continue;
      add(p, {128, 128, 128});
      ++*table_points;
    }
  }
  const double step = 0.003;
  for (const auto& b : boxes) {
    const Eigen::Vector3d lo(b.centre.x() - 0.5 * b.size.x(), b.centre.y() - 0.5 * b.size.y(), 0.0);
    const Eigen::Vector3d hi = lo + b.size;
    for (double x = lo.x(); x <= hi.x() + 1e-9; x += step) {
      for (double y = lo.y(); y <= hi.y() + 1e-9; y += step) add({x, y, hi.z()}, b.rgb);  // top
      for (double z = step; z < hi.z(); z += step) {
        add({x, lo.y(), z}, b.rgb);
        add({x, hi.y(), z}, b.rgb);
      }
    }
    for (double y = lo.y(); y <= hi.y() + 1e-9; y += step) {
      for (double z = step; z < hi.z(); z += step) {
        add({lo.x(), y, z}, b.rgb);
        add({hi.x(), y, z}, b.rgb);
      }
    }
  }
  cloud.width = static_cast<int>(cloud.points.size());
  cloud.height = 1;
  return cloud;
}

const std::vector<SyntheticBox> kSyntheticBoxes = {
    {{0.62, -0.05, 0.0}, {0.06, 0.04, 0.08}, {200, 30, 30}},
    {{0.45, 0.15, 0.0}, {0.05, 0.05, 0.05}, {30, 30, 200}},
};

/// Area of a polygon seen from +z (positive when counter-clockwise).
double signedAreaXY(const std::vector<Eigen::Vector3d>& poly) {
  double a2 = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& p = poly[i];
    const auto& q = poly[(i + 1) % poly.size()];
    a2 += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a2;
}

TEST(PerceptionStages, TableAndModelStagesOnASyntheticSceneFrameCloud) {
  std::size_t table_points = 0;
  const perception::Cloud cloud = syntheticTableCloud(kSyntheticBoxes, &table_points);
  PerceptionInput input;
  input.cloud = &cloud;
  input.frame = FrameSource::kScene;
  const PerceptionResult r = perception::perceive(input);
  ASSERT_EQ(r.status, PerceptionStatus::kOk) << r.message;
  // table: the plane z = 0, normal up, its outline the sampled rectangle (less the corners the
  // outlier removal takes), counter-clockwise. Its inliers: the table and the boxes' sides up to
  // plane_threshold_m (which pull the fitted plane up a little).
  EXPECT_GT(r.table.normal.z(), 0.9999);
  EXPECT_NEAR(r.table.d, 0.0, 1e-3);
  EXPECT_NEAR(signedAreaXY(r.table.outline), 0.6 * 0.6, 0.015);
  EXPECT_TRUE(r.camera_to_scene.isApprox(Pose::Identity()));
  const auto tables = static_cast<std::size_t>(
      std::count(r.labels.begin(), r.labels.end(), perception::kLabelTable));
  EXPECT_GE(tables, table_points * 95 / 100);
  // segment + model: one object per box, in order of centroid x, sized as the boxes.
  ASSERT_EQ(r.objects.size(), 2u) << r.message;
  EXPECT_EQ(r.objects[0].name, "o0");
  const std::array<const SyntheticBox*, 2> expected = {&kSyntheticBoxes[1], &kSyntheticBoxes[0]};
  for (std::size_t k = 0; k < 2; ++k) {
    const ObjectModel& m = r.objects[k];
    const SyntheticBox& b = *expected[k];
    EXPECT_NEAR(m.centroid.x(), b.centre.x(), 0.01) << m.name;
    EXPECT_NEAR(m.centroid.y(), b.centre.y(), 0.01) << m.name;
    const double lo = std::min(m.box.size.x(), m.box.size.y()),
                 hi = std::max(m.box.size.x(), m.box.size.y());
    EXPECT_NEAR(lo, std::min(b.size.x(), b.size.y()), 0.008) << m.name;
    EXPECT_NEAR(hi, std::max(b.size.x(), b.size.y()), 0.008) << m.name;
    EXPECT_NEAR(m.top_centroid.z(), b.size.z(), 0.004) << m.name;
    const auto label = perception::kLabelFirstObject + static_cast<int>(k);
    EXPECT_EQ(static_cast<std::size_t>(std::count(r.labels.begin(), r.labels.end(), label)),
              r.object_points[k].size());
  }
  EXPECT_EQ(r.labelled_points.size(), r.filtered_points);
  EXPECT_LE(r.prism_points, r.filtered_points - tables);
}

TEST(PerceptionStages, TableStageDefinesTheSceneFrameOfACameraFrameCloud) {
  std::size_t table_points = 0;
  const perception::Cloud scene_cloud = syntheticTableCloud(kSyntheticBoxes, &table_points);
  // A camera 0.7 m above the table, 0.3 m behind its near edge, looking down at 50°.
  const Eigen::Vector3d eye(0.0, 0.0, 0.7);
  const Eigen::Vector3d z =
      Eigen::Vector3d(std::cos(50 * M_PI / 180), 0.0, -std::sin(50 * M_PI / 180));
  const Eigen::Vector3d x(0.0, -1.0, 0.0);
  Pose camera_to_scene = Pose::Identity();
  camera_to_scene.linear() << x, z.cross(x), z;
  camera_to_scene.translation() = eye;
  perception::Cloud cloud = scene_cloud;
  for (auto& p : cloud.points) p = (camera_to_scene.inverse() * p.cast<double>()).cast<float>();
  PerceptionInput input;
  input.cloud = &cloud;
  input.frame = FrameSource::kTable;
  const PerceptionResult r = perception::perceive(input);
  ASSERT_EQ(r.status, PerceptionStatus::kOk) << r.message;
  // The table found is the scene frame's z = 0, and the frame it defines maps the camera's
  // table points onto it.
  EXPECT_EQ(r.table.normal, Eigen::Vector3d::UnitZ());
  EXPECT_EQ(r.table.d, 0.0);
  EXPECT_NEAR(signedAreaXY(r.table.outline), 0.6 * 0.6, 0.015);
  std::size_t tables = 0;
  for (std::size_t i = 0; i < r.labels.size(); ++i) {
    if (r.labels[i] != perception::kLabelTable) continue;
    ++tables;
    EXPECT_NEAR(r.labelled_points[i].z(), 0.0f, 0.0105f);  // plane_threshold_m
  }
  EXPECT_GE(tables, table_points * 95 / 100);
  // Its up is the real up (towards the camera), the camera 0.7 m above it.
  EXPECT_NEAR(r.camera_to_scene.translation().z(), 0.7, 0.002);
  ASSERT_EQ(r.objects.size(), 2u) << r.message;
  std::vector<double> heights;
  for (const auto& m : r.objects) heights.push_back(m.top_centroid.z());
  std::sort(heights.begin(), heights.end());
  EXPECT_NEAR(heights[0], 0.05, 0.004);
  EXPECT_NEAR(heights[1], 0.08, 0.004);
}

TEST(PerceptionStages, ModelStageDropsSegmentsAtTheTableEdge) {
  // The second box sits on the table's edge (half of it beyond): a segment seen in part.
  std::vector<SyntheticBox> boxes = kSyntheticBoxes;
  boxes[1].centre = Eigen::Vector3d(0.45, 0.3, 0.0);
  std::size_t table_points = 0;
  perception::Cloud cloud = syntheticTableCloud(boxes, &table_points);
  PerceptionInput input;
  input.cloud = &cloud;
  const PerceptionResult r = perception::perceive(input);
  ASSERT_EQ(r.status, PerceptionStatus::kOk) << r.message;
  ASSERT_EQ(r.objects.size(), 1u) << r.message;
  EXPECT_NEAR(r.objects[0].centroid.x(), 0.62, 0.01);
  EXPECT_NE(r.message.find("1 segments at the table's edge dropped"), std::string::npos)
      << r.message;
}

// ---------------------------------------------------------------- bad input

TEST(Perception, EmptyAndAllNaNCloudsAndNoPlaneAreStatuses) {
  perception::Cloud empty;
  PerceptionInput input;
  input.cloud = &empty;
  EXPECT_EQ(perception::perceive(input).status, PerceptionStatus::kEmptyCloud);

  perception::Cloud nans;
  nans.width = 64, nans.height = 48;
  nans.points.assign(64 * 48, Eigen::Vector3f::Constant(std::nanf("")));
  input.cloud = &nans;
  const auto r = perception::perceive(input);
  EXPECT_EQ(r.status, PerceptionStatus::kEmptyCloud);
  EXPECT_NE(r.message.find("finite"), std::string::npos) << r.message;

  // A ball of points: no plane of 500 points within 1 cm.
  perception::Cloud ball;
  for (int i = 0; i < 4000; ++i) {
    const double a = i * 2.399963, b = std::acos(1 - 2 * (i + 0.5) / 4000.0);
    ball.points.emplace_back(static_cast<float>(0.3 * std::sin(b) * std::cos(a)),
                             static_cast<float>(0.3 * std::sin(b) * std::sin(a)),
                             static_cast<float>(0.3 * std::cos(b)));
  }
  ball.width = 4000, ball.height = 1;
  input.cloud = &ball;
  EXPECT_EQ(perception::perceive(input).status, PerceptionStatus::kNoTable);

  EXPECT_THROW(perception::perceive(PerceptionInput{}), tableclear::InvalidArgument);
  perception::PerceptionOptions bad;
  bad.seed_resolution_m = 0.001;
  input.cloud = &ball;
  EXPECT_THROW(perception::perceive(input, bad), tableclear::InvalidArgument);
}

TEST(Perception, OptionsFromJsonNameTheBadKey) {
  const auto o = perception::perceptionOptionsFromJson(
      R"({"plane_threshold_m": 0.02, "crop_min": [0, -1, -1]})", "cfg");
  EXPECT_EQ(o.plane_threshold_m, 0.02);
  EXPECT_EQ(o.crop_min.y(), -1.0);
  try {
    perception::perceptionOptionsFromJson(R"({"plane_treshold_m": 0.02})", "cfg.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::kInvalidContent);
    EXPECT_NE(std::string(e.what()).find("plane_treshold_m"), std::string::npos);
  }
  EXPECT_THROW(perception::perceptionOptionsFromJson(R"({"outlier_neighbours": 1.5})", "c"),
               InputError);
  EXPECT_THROW(perception::perceptionOptionsFromJson(R"({"seed_resolution_m": 0.001})", "c"),
               InputError);
  EXPECT_THROW(perception::perceptionOptionsFromJson("{", "c"), InputError);
}

}  // namespace

// ---------------------------------------------------------------- oblique views (issue 17)

namespace {

/// `scene` seen by `camera` (the scene's own when null) with the Kinect-like noise of `seed`.
PerceptionResult perceiveFrom(Scene scene, const Camera* camera, std::uint32_t seed,
                              const perception::PerceptionOptions& options = {}) {
  if (camera) scene.camera = *camera;
  DepthNoiseOptions noise;
  noise.seed = seed;
  const DepthFrame frame = renderDepth(scene, noise);
  const perception::Cloud cloud = perception::cloudFromDepthFrame(frame);
  PerceptionInput input;
  input.cloud = &cloud;
  input.frame = FrameSource::kCameraPose;
  input.camera_to_scene = frame.camera_to_scene;
  return perception::perceive(input, options);
}

/// The perceived object whose footprint overlaps `truth`'s the most, and that overlap.
std::pair<int, double> bestMatch(const ObjectModel& truth, const PerceptionResult& seen) {
  std::pair<int, double> best{-1, 0.0};
  for (size_t j = 0; j < seen.objects.size(); ++j) {
    const double iou = footprintIoU(truth.footprint, seen.objects[j].footprint);
    if (iou > best.second) best = {static_cast<int>(j), iou};
  }
  return best;
}

TEST(Perception, TallObjectsSeenObliquelyAreOneSegmentEach) {
  // Cartons and bottles 22–26 cm tall from the thesis's sensor pose (22° off the vertical,
  // 0.8 m away): their side faces, seen steeply, used to come out apart from their tops.
  using test::box;
  using test::cylinder;
  const Scene scene = test::sceneOf({box("carton", 0.6, -0.12, {0.07, 0.10, 0.22}),
                                     cylinder("bottle", 0.55, 0.02, 0.035, 0.26),
                                     cylinder("can", 0.7, 0.12, 0.033, 0.12)});
  const Camera overhead = test::overheadCamera();
  const PerfectPerceptionResult truth = perceiveGroundTruth(scene);
  for (const Camera* camera : {static_cast<const Camera*>(nullptr), &overhead}) {
    for (std::uint32_t seed : {1u, 2u, 3u}) {  // consecutive frames of one static scene
      const PerceptionResult seen = perceiveFrom(scene, camera, seed);
      ASSERT_EQ(seen.status, PerceptionStatus::kOk);
      EXPECT_EQ(seen.objects.size(), 3u)
          << (camera ? "overhead" : "oblique") << " seed " << seed << ": " << seen.message;
      for (const auto& t : truth.models) {
        EXPECT_GE(bestMatch(t, seen).second, 0.5) << t.name << " seed " << seed;
      }
    }
  }
  // One carton alone, seen from farther and lower (1.1 m, 40° off the vertical).
  Camera far;
  far.xyz = {1.3, 0.0, 0.85};
  far.look_at = {0.6, 0.0, 0.0};
  const Scene carton = test::sceneOf({box("carton", 0.6, 0.0, {0.07, 0.10, 0.25})});
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    EXPECT_EQ(perceiveFrom(carton, &far, seed).objects.size(), 1u) << "seed " << seed;
  }
}

TEST(Perception, TouchingBoxesOfOneColourAndHeightAreCutBetweenTheNotchesOfTheirFootprint) {
  // Two 5 × 9 × 6 cm boxes of one colour touching along their 9 cm sides, one 2 cm further
  // along than the other: coplanar tops that neither LCCP nor colour can cut, but the joint
  // footprint has a notch either side of the seam.
  using test::box;
  const Scene scene = test::sceneOf(
      {box("a", 0.575, 0.14, {0.05, 0.09, 0.06}), box("b", 0.625, 0.16, {0.05, 0.09, 0.06})});
  const PerfectPerceptionResult truth = perceiveGroundTruth(scene);
  const Camera overhead = test::overheadCamera();
  for (const Camera* camera : {static_cast<const Camera*>(nullptr), &overhead}) {
    for (std::uint32_t seed : {1u, 2u}) {
      const PerceptionResult seen = perceiveFrom(scene, camera, seed);
      EXPECT_EQ(seen.objects.size(), 2u) << seen.message;
      for (const auto& t : truth.models) EXPECT_GE(bestMatch(t, seen).second, 0.5) << t.name;
    }
  }
  // Aligned, there is no notch: one segment, wider than the gripper opens (the loop singulates
  // it, tests/pipeline/test_singulation.cpp).
  const Scene aligned = test::sceneOf(
      {box("a", 0.575, 0.15, {0.05, 0.09, 0.06}), box("b", 0.625, 0.15, {0.05, 0.09, 0.06})});
  EXPECT_EQ(perceiveFrom(aligned, nullptr, 1).objects.size(), 1u);
}

TEST(Perception, TheSeamOfTouchingBoxesOfTwoColoursIsWhereTheyMeet) {
  // Issue 32's 10-object tables: two 6.5 × 14 × 6.4 cm boxes touching along their long sides,
  // one cyan, one red. Supervoxels 2.5 cm across straddle the seam and go whole to one side:
  // one box came out 7.0 cm wide, too wide for the 7 cm gripper, the other 6.4. Refined point by
  // point (PerceptionOptions::seam_band_m), each is within 3 mm of its width. (The ray-cast
  // camera here gave 7.8 and 6.8 cm without it; MuJoCo's in the loop 7.0 and 6.4.)
  using test::box;
  SceneObject a = box("a", 0.55, 0.0, {0.142, 0.065, 0.064});
  SceneObject b = box("b", 0.56, 0.0652, {0.148, 0.065, 0.065});
  a.rgba = {0.49, 0.93, 0.91, 1.0};
  b.rgba = {0.85, 0.25, 0.2, 1.0};
  const Scene scene = test::sceneOf({a, b});
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const PerceptionResult seen = perceiveFrom(scene, nullptr, seed);
    ASSERT_EQ(seen.objects.size(), 2u) << seen.message;
    for (const ObjectModel& m : seen.objects) {
      EXPECT_NEAR(m.box.size.y(), 0.065, 0.003) << m.name << " seed " << seed;
    }
  }
  // Without the refinement one of them is wider than the gripper opens (7.7–7.8 cm measured).
  perception::PerceptionOptions unrefined;
  unrefined.seam_band_m = 0.0;
  const PerceptionResult coarse = perceiveFrom(scene, nullptr, 1, unrefined);
  double widest = 0.0;
  for (const ObjectModel& m : coarse.objects) widest = std::max(widest, m.box.size.y());
  EXPECT_GT(widest, 0.07) << coarse.message;
}

TEST(Perception, TheBaseOfAStackSeenOnBothSidesOfWhatStandsOnItIsOneObject) {
  // A 5 cm wide box across the middle of a 12 × 12 cm base: what is seen of the base's top is
  // two strips, unconnected.
  using test::box;
  const Scene scene = test::sceneOf({box("base", 0.6, 0.0, {0.12, 0.12, 0.05}),
                                     box("top", 0.6, 0.0, {0.05, 0.14, 0.05}, 0.0, 0.05)});
  const Camera overhead = test::overheadCamera();
  for (const Camera* camera : {static_cast<const Camera*>(nullptr), &overhead}) {
    for (std::uint32_t seed : {1u, 2u}) {
      const PerceptionResult seen = perceiveFrom(scene, camera, seed);
      EXPECT_EQ(seen.objects.size(), 2u)
          << (camera ? "overhead" : "oblique") << ": " << seen.message;
    }
  }
}

TEST(Perception, ABoxLeaningOnALowerOneIsOnItSeenObliquely) {
  // Issue 17's case: 6 × 15 × 7 cm tilted 30°, one edge on a 6 cm tall box, one on the table.
  const double tilt = 30.0 * M_PI / 180.0, y0 = -0.08, h = 0.06;
  const Scene scene =
      test::sceneOf({test::leaningBox("leaning", 0.6, y0, {0.06, 0.15, 0.07}, tilt),
                     test::box("support", 0.6, y0 + h / std::tan(tilt) + 0.03, {0.06, 0.06, h})});
  const PerfectPerceptionResult truth = perceiveGroundTruth(scene);
  const Camera overhead = test::overheadCamera();
  for (const Camera* camera : {static_cast<const Camera*>(nullptr), &overhead}) {
    for (std::uint32_t seed : {1u, 2u}) {
      const PerceptionResult seen = perceiveFrom(scene, camera, seed);
      ASSERT_EQ(seen.objects.size(), 2u) << seen.message;
      const int leaning = bestMatch(truth.models[0], seen).first;
      const int support = bestMatch(truth.models[1], seen).first;
      ASSERT_GE(leaning, 0);
      ASSERT_GE(support, 0);
      ASSERT_NE(leaning, support);
      const auto state = geometry::generateState(seen.objects, seen.table).state;
      bool on = false;
      for (const auto& f : state.on) on = on || (f.top == leaning && f.bottom == support);
      EXPECT_TRUE(on) << (camera ? "overhead" : "oblique") << " seed " << seed;
      EXPECT_EQ(state.on.size(), 1u);
    }
  }
}

}  // namespace

namespace tableclear {
namespace {

ExitCode cloudHeaderCode(const std::string& path, bool ply) {
  try {
    perception::checkCloudFile(path, ply);
  } catch (const InputError& e) {
    return e.code();
  }
  return ExitCode::kOk;
}

// PCL 1.13 crashes on a PCD without a header and allocates what a PLY header claims: headers are
// checked against each other and the file's size before PCL sees the bytes.
TEST(CloudHeaders, LyingOrMissingHeadersAreRefusedAndHonestOnesPass) {
  test::TempDir dir;
  const auto file = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir.file(name), std::ios::binary) << text;
    return dir.file(name);
  };
  const std::string pcd = "# c\nVERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  const std::string floats(2 * 12, '\0');
  EXPECT_EQ(cloudHeaderCode(file("a.pcd", pcd + "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n0 0 0\n"
                                                "1 1 1"),
                            false),
            ExitCode::kOk);
  EXPECT_EQ(cloudHeaderCode(
                file("b.pcd", pcd + "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n" + floats), false),
            ExitCode::kOk);
  EXPECT_EQ(cloudHeaderCode(file("c.pcd", pcd + "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n" +
                                              floats.substr(1)),
                            false),
            ExitCode::kMalformedFile);
  EXPECT_EQ(cloudHeaderCode(file("d.pcd", ""), false), ExitCode::kMalformedFile);
  EXPECT_EQ(cloudHeaderCode(file("e.pcd", "\x01\x02\x03\x04"), false), ExitCode::kMalformedFile);
  EXPECT_EQ(
      cloudHeaderCode(file("f.pcd", pcd + "WIDTH 2\nHEIGHT 2\nPOINTS 2\nDATA ascii\n"), false),
      ExitCode::kMalformedFile);
  EXPECT_EQ(
      cloudHeaderCode(file("g.pcd", pcd + "WIDTH 0\nHEIGHT 1\nPOINTS 0\nDATA ascii\n"), false),
      ExitCode::kInvalidContent);
  EXPECT_EQ(cloudHeaderCode(file("h.pcd", pcd + "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA lzma\n"), false),
            ExitCode::kMalformedFile);
  EXPECT_EQ(cloudHeaderCode(file("i.pcd",
                                 "VERSION .7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\n"
                                 "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n0 0 0\n"),
                            false),
            ExitCode::kMalformedFile);
  const std::string ply =
      "ply\nformat binary_little_endian 1.0\ncomment c\nelement vertex 2\n"
      "property float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  EXPECT_EQ(cloudHeaderCode(file("a.ply", ply + floats + std::string(1, '\0')), true),
            ExitCode::kOk);
  EXPECT_EQ(cloudHeaderCode(file("b.ply", ply + floats), true), ExitCode::kMalformedFile);
  EXPECT_EQ(cloudHeaderCode(file("c.ply",
                                 "ply\nformat ascii 1.0\nelement vertex 1000000000\n"
                                 "property float x\nend_header\n0\n"),
                            true),
            ExitCode::kInvalidContent);
  EXPECT_EQ(cloudHeaderCode(file("d.ply",
                                 "ply\nformat ascii 1.0\nelement face 1\n"
                                 "property float x\nend_header\n0\n"),
                            true),
            ExitCode::kMalformedFile);
  EXPECT_EQ(cloudHeaderCode(file("e.ply", "plyx\n"), true), ExitCode::kMalformedFile);
}

// Layouts PCL's PLYReader cannot take (fuzz findings): uchar colours out of the order red, green,
// blue abort in an assert; obj_info num_cols x num_rows is allocated whatever the vertex count;
// an obj_info line with a leading blank aborts in an assert.
TEST(CloudHeaders, PlyColourLayoutsAndOrganisedSizesPclCannotReadAreRefused) {
  test::TempDir dir;
  const auto code = [&](const std::string& name, const std::string& before,
                        const std::vector<std::string>& properties) {
    std::string text = "ply\nformat binary_little_endian 1.0\n" + before + "element vertex 4\n";
    std::size_t row = 0;
    for (const std::string& p : properties) {
      text += "property " + p + "\n";
      row += p.rfind("float", 0) == 0 ? 4 : 1;
    }
    std::ofstream(dir.file(name), std::ios::binary) << text << "end_header\n"
                                                    << std::string(4 * row, '\0');
    return cloudHeaderCode(dir.file(name), true);
  };
  const std::vector<std::string> xyz = {"float x", "float y", "float z"};
  const auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> all = xyz;
    all.insert(all.end(), more.begin(), more.end());
    return all;
  };
  EXPECT_EQ(code("rgb.ply", "", with({"uchar red", "uchar green", "uchar blue"})), ExitCode::kOk);
  EXPECT_EQ(code("rgba.ply", "", with({"uint8 red", "uint8 green", "uint8 blue", "uchar alpha"})),
            ExitCode::kOk);
  EXPECT_EQ(code("diffuse.ply", "",
                 with({"uchar diffuse_red", "uchar diffuse_green", "uchar diffuse_blue"})),
            ExitCode::kOk);
  EXPECT_EQ(code("float_colours.ply", "", with({"float blue", "float red"})), ExitCode::kOk);
  EXPECT_EQ(code("organised.ply", "obj_info num_cols 2\nobj_info num_rows 2\n", xyz),
            ExitCode::kOk);
  EXPECT_EQ(code("bgr.ply", "", with({"uchar blue", "uchar green", "uchar red"})),
            ExitCode::kMalformedFile);
  EXPECT_EQ(code("split.ply", "", with({"uchar red", "float w", "uchar green", "uchar blue"})),
            ExitCode::kMalformedFile);
  EXPECT_EQ(code("alpha.ply", "", with({"uchar alpha"})), ExitCode::kMalformedFile);
  EXPECT_EQ(code("huge.ply", "obj_info num_cols 15000\nobj_info num_rows 15000\n", xyz),
            ExitCode::kMalformedFile);
  EXPECT_EQ(code("rows_only.ply", "obj_info num_rows 100000\n", xyz), ExitCode::kMalformedFile);
  EXPECT_EQ(code("blank.ply", " obj_info hello\n", xyz), ExitCode::kMalformedFile);
}

}  // namespace
}  // namespace tableclear
