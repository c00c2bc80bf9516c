// The stereo depth source (issue 9): calibration of the simulated vertical rig from rendered
// chessboard views, depth of a rendered scene against the exact depth, rectification of
// horizontal and vertical rigs, and the calibration files.

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/pipeline/stereo_sim_environment.hpp"
#include "tableclear/sim/world.hpp"
#include "tableclear/stereo/stereo.hpp"
#include "temp_dir.hpp"

namespace tableclear {
namespace {

using pipeline::StereoRigOptions;

const std::string kData = TABLECLEAR_DATA_DIR;

/// One calibration of the default rig (12 rendered views), shared by the tests that need it.
const stereo::CalibrationResult& simCalibration() {
  static const stereo::CalibrationResult result = [] {
    const Scene scene = readScene(kData + "/scenes/thesis/simple3_1.json");
    return pipeline::calibrateSimRig(scene, StereoRigOptions{}, stereo::ChessboardOptions{}, 12, 1);
  }();
  return result;
}

stereo::DepthComparison depthOf(const Scene& scene, const StereoRigOptions& rig,
                                const stereo::StereoCalibration& calib,
                                const stereo::MatchOptions& match) {
  sim::SimOptions options;
  options.textured = true;
  sim::World world(scene, options);
  const pipeline::StereoPair pair = pipeline::renderPair(world, scene, rig);
  const stereo::StereoMatcher matcher(calib, match);
  const DepthFrame measured = matcher.match(pair.image1, pair.image2);
  DepthFrame truth;
  world.renderView(pipeline::rigCamera1(scene), &truth, nullptr);
  return stereo::compareDepth(measured, truth);
}

void print(const char* what, const stereo::DepthComparison& c) {
  std::printf(
      "%s: coverage %.3f (table %.3f), error median %.2f mm p90 %.2f mm, table median %.2f mm p90 "
      "%.2f mm\n",
      what, c.coverage(), c.tableCoverage(), 1000 * c.median_error_m, 1000 * c.p90_error_m,
      1000 * c.table_median_error_m, 1000 * c.table_p90_error_m);
}

TEST(StereoCalibration, RecoversTheSimulatedRigFromRenderedChessboards) {
  const stereo::CalibrationResult& r = simCalibration();
  ASSERT_TRUE(r.ok()) << r.message;
  const stereo::StereoCalibration& c = r.calibration;
  std::printf(
      "views %d (skipped %zu), rms: camera 1 %.3f px, camera 2 %.3f px, stereo %.3f px; baseline "
      "%.5f m; "
      "fx %.2f fy %.2f cx %.2f cy %.2f\n",
      c.views, r.skipped.size(), c.camera1.rms_px, c.camera2.rms_px, c.rms_px, c.baselineM(),
      c.camera1.K(0, 0), c.camera1.K(1, 1), c.camera1.K(0, 2), c.camera1.K(1, 2));
  EXPECT_GE(c.views, 10);
  EXPECT_NEAR(c.baselineM(), 0.13, 0.02 * 0.13);
  EXPECT_LT(c.rms_px, 1.0);
  EXPECT_LT(c.camera1.rms_px, 1.0);
  EXPECT_LT(c.camera2.rms_px, 1.0);
  EXPECT_TRUE(c.vertical());
  // Camera 2 stands above camera 1 in the image (−y): x₂ = x₁ − c₂ gives T ≈ (0, +0.13, 0).
  EXPECT_GT(c.T.y(), 0.0);
  // The renderer's pinhole: f = 240 / tan(22.5°), principal point at the centre.
  EXPECT_NEAR(c.camera1.K(0, 0), 579.41, 0.01 * 579.41);
  EXPECT_NEAR(c.camera1.K(0, 2), 319.5, 3.0);
}

TEST(StereoDepth, TablePlaneMedianErrorUnder5mmAt0p7m) {
  const Scene scene = readScene(kData + "/scenes/thesis/simple3_1.json");
  ASSERT_NEAR((cameraPose(scene.camera).translation()).z(), 0.7, 0.05)
      << "the check is for a table about 0.7 m away";
  ASSERT_TRUE(simCalibration().ok());
  stereo::StereoCalibration calib = simCalibration().calibration;
  const stereo::DepthComparison c =
      depthOf(scene, StereoRigOptions{}, calib, stereo::MatchOptions{});
  print("sgbm /2, calibrated", c);
  EXPECT_LT(c.table_median_error_m, 0.005);
  EXPECT_GT(c.tableCoverage(), 0.6);
}

TEST(StereoDepth, HorizontalAndVerticalRigsBothRectifyAndMatch) {
  const Scene scene = readScene(kData + "/scenes/thesis/simple3_1.json");
  for (bool vertical : {true, false}) {
    StereoRigOptions rig;
    rig.vertical = vertical;
    const stereo::StereoCalibration calib = pipeline::exactRigCalibration(scene, rig);
    EXPECT_EQ(calib.vertical(), vertical);
    const stereo::DepthComparison c = depthOf(scene, rig, calib, stereo::MatchOptions{});
    print(vertical ? "vertical, exact calibration" : "horizontal, exact calibration", c);
    EXPECT_LT(c.table_median_error_m, 0.005) << (vertical ? "vertical" : "horizontal");
    EXPECT_GT(c.tableCoverage(), 0.6) << (vertical ? "vertical" : "horizontal");
  }
}

TEST(StereoDepth, BlockMatchingAndDownscaleFourAlsoWork) {
  const Scene scene = readScene(kData + "/scenes/thesis/simple3_1.json");
  const StereoRigOptions rig;
  const stereo::StereoCalibration calib = pipeline::exactRigCalibration(scene, rig);
  stereo::MatchOptions bm;
  bm.algorithm = stereo::Algorithm::kBm;
  bm.block_size = 9;
  const stereo::DepthComparison c_bm = depthOf(scene, rig, calib, bm);
  print("bm /2", c_bm);
  EXPECT_LT(c_bm.table_median_error_m, 0.01);
  stereo::MatchOptions four;
  four.downscale = 4;
  const stereo::DepthComparison c4 = depthOf(scene, rig, calib, four);
  print("sgbm /4", c4);
  EXPECT_LT(c4.table_median_error_m, 0.01);
  const stereo::StereoMatcher m(calib, four);
  EXPECT_EQ(m.intrinsics().width, 160);
  EXPECT_EQ(m.intrinsics().height, 120);
}

TEST(StereoDepth, UntexturedSurfacesGiveNoReliableDepth) {
  // Why the simulated rig is textured (thesis Fig. 6.4): plain colours leave nothing to match,
  // and what SGBM fills in there is wrong by centimetres.
  const Scene scene = readScene(kData + "/scenes/thesis/simple3_1.json");
  const StereoRigOptions rig;
  sim::World world(scene, sim::SimOptions{});
  const pipeline::StereoPair pair = pipeline::renderPair(world, scene, rig);
  const stereo::StereoMatcher matcher(pipeline::exactRigCalibration(scene, rig),
                                      stereo::MatchOptions{});
  DepthFrame truth;
  world.renderView(pipeline::rigCamera1(scene), &truth, nullptr);
  const stereo::DepthComparison c =
      stereo::compareDepth(matcher.match(pair.image1, pair.image2), truth);
  print("untextured", c);
  EXPECT_TRUE(c.tableCoverage() < 0.3 || c.table_median_error_m > 0.02);
}

TEST(StereoFiles, CalibrationRoundTripsThroughYaml) {
  test::TempDir dir;
  ASSERT_TRUE(simCalibration().ok());
  const stereo::StereoCalibration& c = simCalibration().calibration;
  stereo::saveCalibration(c, dir.file("calib"));
  const stereo::StereoCalibration back = stereo::loadCalibration(dir.file("calib"));
  EXPECT_TRUE(back.camera1.K.isApprox(c.camera1.K, 1e-12));
  EXPECT_TRUE(back.camera2.distortion.isApprox(c.camera2.distortion, 1e-12) ||
              c.camera2.distortion.isZero());
  EXPECT_TRUE(back.R.isApprox(c.R, 1e-12));
  EXPECT_TRUE(back.T.isApprox(c.T, 1e-12));
  EXPECT_TRUE(back.camera1_to_scene.matrix().isApprox(c.camera1_to_scene.matrix(), 1e-12));
  EXPECT_DOUBLE_EQ(back.rms_px, c.rms_px);

  stereo::MatchOptions m;
  m.algorithm = stereo::Algorithm::kBm;
  m.downscale = 4;
  m.block_size = 11;
  stereo::saveMatchOptions(m, dir.file("matcher.yaml"));
  const stereo::MatchOptions mb = stereo::loadMatchOptions(dir.file("matcher.yaml"));
  EXPECT_EQ(mb.algorithm, stereo::Algorithm::kBm);
  EXPECT_EQ(mb.downscale, 4);
  EXPECT_EQ(mb.block_size, 11);
}

ExitCode codeOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    std::printf("  -> %s\n", e.what());
    return e.code();
  }
  return ExitCode::kOk;
}

TEST(StereoFiles, BadCalibrationFilesAreNamedErrors) {
  test::TempDir dir;
  EXPECT_EQ(codeOf([&] { stereo::loadCalibration(dir.file("none.yaml")); }),
            ExitCode::kFileNotFound);
  std::ofstream(dir.file("garbage.yaml")) << "this: [is not: yaml\n";
  EXPECT_EQ(codeOf([&] { stereo::loadCalibration(dir.file("garbage.yaml")); }),
            ExitCode::kMalformedFile);
  std::ofstream(dir.file("partial.yaml")) << "%YAML:1.0\n---\nimage_width_1: 640\n";
  EXPECT_EQ(codeOf([&] { stereo::loadCalibration(dir.file("partial.yaml")); }),
            ExitCode::kInvalidContent);
  std::ofstream(dir.file("bad_matcher.yaml")) << "%YAML:1.0\n---\nalgorithm: \"fast\"\n";
  EXPECT_EQ(codeOf([&] { stereo::loadMatchOptions(dir.file("bad_matcher.yaml")); }),
            ExitCode::kInvalidContent);
  EXPECT_EQ(codeOf([&] { stereo::readImage(dir.file("garbage.yaml")); }), ExitCode::kMalformedFile);
  EXPECT_EQ(codeOf([&] { stereo::readImage(dir.file("missing.png")); }), ExitCode::kFileNotFound);
}

// OpenCV's YAML parser recurses per level: nesting is bounded before it parses.
TEST(StereoFiles, DeeplyNestedYamlIsMalformedBeforeOpenCvParsesIt) {
  test::TempDir dir;
  std::ofstream(dir.file("flow.yaml"))
      << "%YAML:1.0\n---\nK1: " << std::string(100000, '[') << std::string(100000, ']') << "\n";
  std::string block = "%YAML:1.0\n---\n";
  for (int i = 0; i < 100; ++i) block += std::string(static_cast<size_t>(i), ' ') + "a:\n";
  std::ofstream(dir.file("block.yaml")) << block;
  for (const char* f : {"flow.yaml", "block.yaml"}) {
    EXPECT_EQ(codeOf([&] { stereo::loadCalibration(dir.file(f)); }), ExitCode::kMalformedFile) << f;
    EXPECT_EQ(codeOf([&] { stereo::loadMatchOptions(dir.file(f)); }), ExitCode::kMalformedFile)
        << f;
  }
  // Comments and quoted brackets do not count.
  std::ofstream(dir.file("quoted.yaml"))
      << "%YAML:1.0\n---\n# [[[[[[\nalgorithm: \"" << std::string(100, '[') << "\"\n";
  EXPECT_EQ(codeOf([&] { stereo::loadMatchOptions(dir.file("quoted.yaml")); }),
            ExitCode::kInvalidContent);
}

// OpenCV's YAML parser loops for minutes on files that stray from the layout it writes (fuzz
// findings: fuzz/regressions/calibration/*loops*): that layout is checked line by line first.
TEST(StereoFiles, OnlyTheLayoutOpenCvWritesReachesItsYamlParser) {
  test::TempDir dir;
  const auto load = [&](const std::string& text) {
    std::ofstream(dir.file("m.yaml"), std::ios::binary) << text;
    try {
      stereo::loadMatchOptions(dir.file("m.yaml"));
    } catch (const InputError& e) {
      const bool layout = std::string(e.what()).find("laid out as OpenCV") != std::string::npos;
      std::printf("  -> %s\n", e.what());
      return layout ? std::string("layout") : std::string("other");
    }
    return std::string("ok");
  };
  // What cv::FileStorage writes (OpenCV 4.6): plain and quoted strings, a matrix whose data wraps
  // onto deeper lines, .Nan; a comment and a CRLF line as a hand edit leaves them.
  const std::string written =
      "%YAML:1.0\n---\nalgorithm: bm\nnote: with space\nempty: \"\"\n# hand edit\r\n"
      "downscale: 2\nM: !!opencv-matrix\n   rows: 2\n   cols: 3\n   dt: d\n"
      "   data: [ 3.3333333333333331e-01, -6.0148159925389768e+02,\n"
      "       .Nan, -1.,\n       5.4621011331962154e+02, 0. ]\nblock_size: 11\n";
  EXPECT_EQ(load(written), "ok");
  EXPECT_EQ(load("%YAML:1.0\nalgorithm: bm\n"), "ok");  // no "---"
  for (const std::string bad :
       {"%YAML:1.0\n   cols: 1\n - - - -0: 640\nimage_he_",  // regressions …loops_opencv_1
        "%YAML:1.0\n   cols: 3\n:U - .0\n---\nYAML",         // regressions …loops_opencv_2
        "%YAML:1.0\n---\nalgorithm:\n   - bm\n",             // a sequence
        "%YAML:1.0\n---\nalgorithm: - bm\n",
        "%YAML:1.0\n---\nnested:\n   a: 1\n",               // a nested map
        "%YAML:1.0\n---\n\talgorithm: bm\n",                // a tab
        "%YAML:1.0\n---\nM: !!opencv-matrix\n  rows: 1\n",  // 2-space fields
        "%YAML:1.0\n---\nM: !!opencv-matrix\n   rows: 1\n   data: [ 1.,\nx: 1\n",
        "%YAML:1.0\n---\nM: !!opencv-matrix\n   data: [ 1. ] x\n",
        "%YAML:1.0\n---\nM: !!opencv-matrix\n   data: [ 1., [ 2. ] ]\n",
        "%YAML:1.0\n---\nM: !!opencv-matrix\n   data: [ 1.,\n",
        "%YAML:1.0\n---\nalgorithm: bm\n---\n",  // a second document
        "%YAML:1.0\n---\nalgorithm: \"b\"m\"\n", "%YAML:1.0\n---\nalgorithm: bm # a comment\n",
        "%YAML:1.0\n---\n  # indented comment\nalgorithm: bm\n",
        "%YAML:1.0\n---\nalgorithm: &anchor bm\n", "%YAML:1.0\n---\n? algorithm\n: bm\n",
        "algorithm: bm\n",               // no directive
        "{\"algorithm\": \"bm\"}\n"}) {  // JSON: OpenCV has a parser
    EXPECT_EQ(load(bad), "layout") << bad;
  }
}

TEST(StereoCalibration, TooFewBoardViewsIsAStatusNotACrash) {
  const Scene scene = readScene(kData + "/scenes/thesis/simple3_1.json");
  sim::World world(scene, sim::SimOptions{});
  const pipeline::StereoPair pair = pipeline::renderPair(world, scene, StereoRigOptions{});
  const std::vector<stereo::Image> a(3, pair.image1);
  const std::vector<stereo::Image> b(3, pair.image2);
  const stereo::CalibrationResult r = stereo::calibrate(a, b, stereo::CalibrationOptions{});
  EXPECT_EQ(r.status, stereo::CalibrationStatus::kTooFewViews);
  EXPECT_EQ(r.skipped.size(), 3u);
  const stereo::CalibrationResult m =
      stereo::calibrate(a, std::vector<stereo::Image>(2, pair.image2), {});
  EXPECT_EQ(m.status, stereo::CalibrationStatus::kSizeMismatch);
}

TEST(StereoMatcher, RejectsBadOptionsAndImages) {
  const Scene scene = readScene(kData + "/scenes/thesis/simple3_1.json");
  const stereo::StereoCalibration calib = pipeline::exactRigCalibration(scene, StereoRigOptions{});
  stereo::MatchOptions bad;
  bad.downscale = 0;
  EXPECT_THROW(stereo::StereoMatcher(calib, bad), tableclear::InvalidArgument);
  bad = {};
  bad.block_size = 4;
  EXPECT_THROW(stereo::StereoMatcher(calib, bad), tableclear::InvalidArgument);
  stereo::StereoCalibration none = calib;
  none.T.setZero();
  EXPECT_THROW(stereo::StereoMatcher(none, {}), tableclear::InvalidArgument);
  const stereo::StereoMatcher m(calib, {});
  stereo::Image small{10, 10, 3, std::vector<std::uint8_t>(300, 0)};
  EXPECT_THROW(m.match(small, small), tableclear::InvalidArgument);
}

}  // namespace
}  // namespace tableclear

namespace tableclear {
namespace {

TEST(SimRig, RenderViewFromTheSceneCameraIsTheExactDepthOfRender) {
  Scene scene = readScene(kData + "/scenes/thesis/simple3_1.json");
  scene.camera.xyz = {0.6, 0.0, 0.7};  // straight down: the vertical rig's baseline along y
  scene.camera.look_at = {0.6, 0.0, 0.0};
  sim::SimOptions options;
  options.camera.noise.enabled = false;
  sim::World world(scene, options);
  const DepthFrame a = world.renderDepth();
  DepthFrame b;
  world.renderView(pipeline::rigCamera1(scene), &b, nullptr);
  ASSERT_EQ(a.depth_m.size(), b.depth_m.size());
  int differ = 0;
  for (size_t i = 0; i < a.depth_m.size(); ++i) {
    const bool both_nan = std::isnan(a.depth_m[i]) && std::isnan(b.depth_m[i]);
    differ += both_nan || std::abs(a.depth_m[i] - b.depth_m[i]) < 1e-6f ? 0 : 1;
  }
  EXPECT_EQ(differ, 0);
  // Camera 2 of the vertical rig sees the table top 0.7 m away too (same orientation).
  DepthFrame c;
  world.renderView(pipeline::rigCamera2(scene, StereoRigOptions{}), &c, nullptr);
  EXPECT_NEAR(c.camera_to_scene.translation().y() - b.camera_to_scene.translation().y(), 0.13,
              1e-9);
  EXPECT_NEAR(c.depth_m[5 * 640 + 5], 0.7, 1e-4);
  EXPECT_THROW(world.renderView(sim::ViewCamera{Pose::Identity(), 1280, 960, 45.0}, &c, nullptr),
               tableclear::InvalidArgument);
  const Pose board = Pose::Identity();
  EXPECT_THROW(world.renderView(pipeline::rigCamera1(scene), &c, nullptr, &board),
               tableclear::InvalidArgument);
}

TEST(SimRig, TexturesChangeThePixelsButNotThePhysics) {
  const Scene scene = readScene(kData + "/scenes/thesis/simple3_1.json");
  sim::SimOptions plain;
  plain.settle_steps = 100;  // enough steps for contacts to matter; fewer keep the test quick
  sim::SimOptions textured = plain;
  textured.textured = true;
  sim::World a(scene, plain);
  sim::World b(scene, textured);
  const auto pa = a.objects();
  const auto pb = b.objects();
  ASSERT_EQ(pa.size(), pb.size());
  for (size_t i = 0; i < pa.size(); ++i)
    EXPECT_TRUE(pa[i].pose.matrix() == pb[i].pose.matrix()) << pa[i].name;
  const sim::RgbImage ia = a.renderRgb();
  const sim::RgbImage ib = b.renderRgb();
  EXPECT_NE(ia.rgb, ib.rgb);
  // Seeded: the same seed gives the same texels, another seed others.
  sim::World b2(scene, textured);
  EXPECT_EQ(b2.renderRgb().rgb, ib.rgb);
  textured.texture_seed = 2;
  sim::World b3(scene, textured);
  EXPECT_NE(b3.renderRgb().rgb, ib.rgb);
}

}  // namespace
}  // namespace tableclear
