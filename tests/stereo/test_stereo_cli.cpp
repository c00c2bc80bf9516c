// `tableclear stereo …` and `tableclear run --sensor stereo` end to end on the real binary:
// the simulated rig's chessboard views → calibrate → match a rendered scene → a cloud whose
// table points lie on z = 0; bad input gets its documented exit code and leaves no file; a
// thesis scene is cleared with the stereo rig as the only depth source.

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/perception/cloud.hpp"
#include "temp_dir.hpp"

namespace tableclear {
namespace {

namespace fs = std::filesystem;
using test::runCli;

const std::string kThesis = std::string(TABLECLEAR_DATA_DIR) + "/scenes/thesis/";

/// Rendered chessboard views + their calibration, made once for the suite.
const std::string& calibrationDir() {
  static const std::string dir = [] {
    const fs::path d =
        fs::temp_directory_path() / ("tableclear_stereo_cli_" + std::to_string(::getpid()));
    const test::CliRun views = runCli("stereo render-calibration " + kThesis +
                                      "simple3_1.json --views 12 --out " + (d / "views").string());
    EXPECT_EQ(views.code, 0) << views.output;
    const test::CliRun cal = runCli("stereo calibrate --left " + (d / "views/left.txt").string() +
                                    " --right " + (d / "views/right.txt").string() +
                                    " --board 7x7 --square 0.0625 --out " + (d / "calib").string());
    EXPECT_EQ(cal.code, 0) << cal.output;
    std::printf("%s", cal.output.c_str());
    EXPECT_NE(cal.output.find("baseline 0.1"), std::string::npos) << cal.output;
    EXPECT_NE(cal.output.find("reprojection error"), std::string::npos) << cal.output;
    return (d / "calib").string();
  }();
  return dir;
}

class StereoCli : public ::testing::Test {
 protected:
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(fs::path(calibrationDir()).parent_path(), ec);
  }
};

TEST_F(StereoCli, CalibrateWritesYamlAndRectifiedPreviews) {
  const fs::path d(calibrationDir());
  EXPECT_TRUE(fs::exists(d / "calibration.yaml"));
  EXPECT_TRUE(fs::exists(d / "rectified_00.png"));
  std::ifstream yaml(d / "calibration.yaml");
  std::string first;
  std::getline(yaml, first);
  EXPECT_EQ(first, "%YAML:1.0");  // OpenCV FileStorage
}

TEST_F(StereoCli, MatchedCloudPutsTheTableOnZeroInTheSceneFrame) {
  test::TempDir tmp;
  const test::CliRun render =
      runCli("stereo render " + kThesis + "simple3_1.json --out " + tmp.file("pair"));
  ASSERT_EQ(render.code, 0) << render.output;
  // The calibration does not know where the rig stands: --scene gives camera 1's pose.
  const test::CliRun cal =
      runCli("stereo calibrate --left " +
             (fs::path(calibrationDir()).parent_path() / "views/left.txt").string() + " --right " +
             (fs::path(calibrationDir()).parent_path() / "views/right.txt").string() + " --scene " +
             kThesis + "simple3_1.json -q --out " + tmp.file("calib"));
  ASSERT_EQ(cal.code, 0) << cal.output;
  for (const char* algo : {"sgbm", "bm"}) {
    const std::string out = tmp.file(std::string("cloud_") + algo + ".pcd");
    const test::CliRun match =
        runCli("stereo match " + tmp.file("pair/left.png") + " " + tmp.file("pair/right.png") +
               " --calib " + tmp.file("calib") + " --algo " + algo + " --downscale 4 --out " + out);
    ASSERT_EQ(match.code, 0) << match.output;
    std::printf("%s", match.output.c_str());
    const perception::Cloud cloud = perception::readCloud(out);
    EXPECT_EQ(cloud.width, 160);
    EXPECT_EQ(cloud.height, 120);
    int on_table = 0;
    int finite = 0;
    for (const auto& p : cloud.points) {
      if (!p.allFinite()) continue;
      ++finite;
      on_table += std::abs(p.z()) < 0.01 ? 1 : 0;
    }
    EXPECT_GT(finite, 160 * 120 / 2) << algo;
    EXPECT_GT(on_table, finite / 2) << algo << ": most points are table, at z = 0";
  }
}

TEST_F(StereoCli, BadInputGetsItsExitCodeAndWritesNothing) {
  test::TempDir tmp;
  const std::string calib = calibrationDir();
  // 31: a list that is not there
  test::CliRun r = runCli("stereo calibrate --left " + tmp.file("no.txt") + " --right " +
                          tmp.file("no.txt") + " --out " + tmp.file("c1"));
  EXPECT_EQ(r.code, 31) << r.output;
  EXPECT_FALSE(fs::exists(tmp.file("c1")));
  // 30: a board that is not COLSxROWS
  r = runCli("stereo calibrate --left a --right b --board 7by7 --out " + tmp.file("c2"));
  EXPECT_EQ(r.code, 30) << r.output;
  // 33: images without a chessboard
  ASSERT_EQ(runCli("stereo render " + kThesis + "simple3_1.json -q --out " + tmp.file("pair")).code,
            0);
  {
    std::ofstream l(tmp.file("l.txt"));
    std::ofstream rr(tmp.file("r.txt"));
    for (int k = 0; k < 5; ++k) l << "pair/left.png\n", rr << "pair/right.png\n";
  }
  r = runCli("stereo calibrate --left " + tmp.file("l.txt") + " --right " + tmp.file("r.txt") +
             " --out " + tmp.file("c3"));
  EXPECT_EQ(r.code, 33) << r.output;
  EXPECT_NE(r.output.find("board"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(tmp.file("c3/calibration.yaml")));
  // 32: an image that is not an image
  std::ofstream(tmp.file("junk.png")) << "not a png";
  r = runCli("stereo match " + tmp.file("junk.png") + " " + tmp.file("pair/right.png") +
             " --calib " + calib + " --out " + tmp.file("x.pcd"));
  EXPECT_EQ(r.code, 32) << r.output;
  EXPECT_FALSE(fs::exists(tmp.file("x.pcd")));
  // 31: no calibration there
  r = runCli("stereo match " + tmp.file("pair/left.png") + " " + tmp.file("pair/right.png") +
             " --calib " + tmp.file("nothing") + " --out " + tmp.file("x.pcd"));
  EXPECT_EQ(r.code, 31) << r.output;
  // 30: not a .pcd; unknown algorithm
  r = runCli("stereo match " + tmp.file("pair/left.png") + " " + tmp.file("pair/right.png") +
             " --calib " + calib + " --out " + tmp.file("x.ply"));
  EXPECT_EQ(r.code, 30) << r.output;
  r = runCli("stereo match " + tmp.file("pair/left.png") + " " + tmp.file("pair/right.png") +
             " --calib " + calib + " --algo fast --out " + tmp.file("x.pcd"));
  EXPECT_EQ(r.code, 30) << r.output;
  // 33: a calibration file with a key missing
  std::ofstream(tmp.file("bad.yaml")) << "%YAML:1.0\n---\nimage_width_1: 640\n";
  r = runCli("stereo match " + tmp.file("pair/left.png") + " " + tmp.file("pair/right.png") +
             " --calib " + tmp.file("bad.yaml") + " --out " + tmp.file("x.pcd"));
  EXPECT_EQ(r.code, 33) << r.output;
  EXPECT_FALSE(fs::exists(tmp.file("x.pcd")));
  // 30: stereo needs rendered images
  r = runCli("run " + kThesis + "simple3_1.json --sensor stereo --physics kinematic --out " +
             tmp.file("run"));
  EXPECT_EQ(r.code, 30) << r.output;
  // 31: run with a calibration folder that is not there, before any simulation
  r = runCli("run " + kThesis + "simple3_1.json --sensor stereo --calib " + tmp.file("nothing") +
             " --out " + tmp.file("run"));
  EXPECT_EQ(r.code, 31) << r.output;
  EXPECT_FALSE(fs::exists(tmp.file("run/summary.json")));
}

// The rig mounted straight above the workspace, 0.7 m up (where the scenes' default camera was
// until issue 16): from the thesis's oblique Kinect pose, the default now, its matching loses
// one of the three objects (docs/stereo.md).
TEST_F(StereoCli, ThesisSceneIsClearedWithTheStereoRig) {
  test::TempDir tmp;
  nlohmann::json scene = nlohmann::json::parse(readTextFile(kThesis + "simple3_1.json"));
  scene["camera"] = {{"xyz", {0.6, 0.0, 0.7}}, {"look_at", {0.6, 0.0, 0.0}}};
  std::ofstream(tmp.file("overhead.json")) << scene.dump();
  const test::CliRun r =
      runCli("run " + tmp.file("overhead.json") + " --sensor stereo --out " + tmp.file("run"));
  std::printf("%s", r.output.c_str());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("CLEARED"), std::string::npos);
  EXPECT_NE(r.output.find("sensor stereo"), std::string::npos);
  EXPECT_NE(r.output.find("calibrated from rendered views"), std::string::npos);
  EXPECT_TRUE(fs::exists(tmp.file("run/summary.json")));
}

}  // namespace
}  // namespace tableclear
