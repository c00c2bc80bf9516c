// `tableclear calibrate simulate | hand-eye` and `run --camera-pose-file`, end to end through the
// real binary: the written camera pose file is accurate, bad input gets the documented exit
// codes and no output file, and `run` perceives with the pose it is given.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "temp_dir.hpp"

namespace tableclear::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json readJson(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

Eigen::Isometry3d poseOf(const json& doc) {
  const auto& t = doc.at("xyz");
  const auto& q = doc.at("quaternion_xyzw");
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::Quaterniond(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(),
                                  q[2].get<double>())
                   .normalized()
                   .toRotationMatrix();
  p.translation() = Eigen::Vector3d(t[0].get<double>(), t[1].get<double>(), t[2].get<double>());
  return p;
}

/// One simulated folder for the suite (rendering takes seconds).
class CalibrateCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() /
                        ("tableclear_calibrate_cli_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    const CliRun r =
        runCli("calibrate simulate --out " + dir_->string() + " --views 10 --seed 4 -q");
    ASSERT_EQ(r.code, 0) << r.output;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static std::string in(const std::string& name) { return (*dir_ / name).string(); }
  static std::string handEye(const std::string& images, const std::string& poses,
                             const std::string& out, const std::string& extra = "") {
    return "calibrate hand-eye --images " + images + " --poses " + poses +
           " --board 7x6 --square " + "0.025 --intrinsics " + in("intrinsics.json") + " --out " +
           out + " " + extra;
  }
  static fs::path* dir_;
};
fs::path* CalibrateCli::dir_ = nullptr;

TEST_F(CalibrateCli, WritesACameraPoseFileWithin5mmAndHalfADegree) {
  TempDir t;
  const std::string out = t.file("camera_pose.json");
  const CliRun r = runCli(
      handEye(dir_->string(), in("poses.json"), out, "--compare " + in("true_camera_pose.json")));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("board found in 10 of 10 images"), std::string::npos) << r.output;
  const json doc = readJson(out);
  EXPECT_EQ(doc.at("format"), "tableclear-camera-pose/1");
  EXPECT_EQ(doc.at("views").size(), 10u);
  EXPECT_EQ(doc.at("candidates").size(), 2u);
  const Eigen::Isometry3d est = poseOf(doc);
  const Eigen::Isometry3d truth = poseOf(readJson(in("true_camera_pose.json")));
  const double mm = 1000.0 * (est.translation() - truth.translation()).norm();
  const double deg =
      Eigen::AngleAxisd(Eigen::Matrix3d(est.linear().transpose() * truth.linear())).angle() *
      180.0 / M_PI;
  std::printf("calibrate hand-eye (CLI): %.3f mm, %.4f deg from the true camera pose\n", mm, deg);
  EXPECT_LT(mm, 5.0);
  EXPECT_LT(deg, 0.5);
}

TEST_F(CalibrateCli, BadInputGetsItsExitCodeAndNoOutput) {
  TempDir t;
  const std::string out = t.file("camera_pose.json");
  // An image without a pose (the poses file lists one image fewer): 33.
  json poses = readJson(in("poses.json"));
  poses["poses"].erase(poses["poses"].begin() + 3);
  writeText(t.file("missing.json"), poses.dump());
  CliRun r = runCli(handEye(dir_->string(), t.file("missing.json"), out));
  EXPECT_EQ(r.code, 33) << r.output;
  EXPECT_NE(r.output.find("no pose for the image view_03.png"), std::string::npos) << r.output;
  // Two images only (a list file): fewer than 3 views, 33.
  writeText(t.file("two.txt"), in("view_00.png") + "\n" + in("view_01.png") + "\n");
  r = runCli(handEye(t.file("two.txt"), in("poses.json"), out));
  EXPECT_EQ(r.code, 33) << r.output;
  EXPECT_NE(r.output.find("at least 3 are needed"), std::string::npos) << r.output;
  // A pose that is not a rigid transform: 33.
  poses = readJson(in("poses.json"));
  poses["poses"][0].erase("xyz");
  poses["poses"][0].erase("quaternion_xyzw");
  poses["poses"][0]["matrix"] = {{2, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  writeText(t.file("scaled.json"), poses.dump());
  r = runCli(handEye(dir_->string(), t.file("scaled.json"), out));
  EXPECT_EQ(r.code, 33) << r.output;
  EXPECT_NE(r.output.find("poses[0].matrix"), std::string::npos) << r.output;
  // Two images' poses swapped (mislabelled): the result is refused, naming them: 33.
  poses = readJson(in("poses.json"));
  std::swap(poses["poses"][2]["image"], poses["poses"][6]["image"]);
  writeText(t.file("swapped.json"), poses.dump());
  r = runCli(handEye(dir_->string(), t.file("swapped.json"), out));
  EXPECT_EQ(r.code, 33) << r.output;
  EXPECT_NE(r.output.find("do not agree"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("view_02.png"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("view_06.png"), std::string::npos) << r.output;
  // Not JSON: 32; missing: 31; a board that looks the same turned by 180°: 30.
  writeText(t.file("broken.json"), "{\"poses\": [");
  EXPECT_EQ(runCli(handEye(dir_->string(), t.file("broken.json"), out)).code, 32);
  EXPECT_EQ(runCli(handEye(dir_->string(), t.file("none.json"), out)).code, 31);
  r = runCli("calibrate hand-eye --images " + dir_->string() + " --poses " + in("poses.json") +
             " --board 7x7 --intrinsics " + in("intrinsics.json") + " --out " + out);
  EXPECT_EQ(r.code, 30) << r.output;
  // All rotations removed from the poses: degenerate, 33.
  poses = readJson(in("poses.json"));
  for (auto& p : poses["poses"]) p["quaternion_xyzw"] = {0, 0, 0, 1};
  writeText(t.file("flat.json"), poses.dump());
  r = runCli(handEye(dir_->string(), t.file("flat.json"), out));
  EXPECT_EQ(r.code, 33) << r.output;
  EXPECT_NE(r.output.find("pure translations"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

/// The first iteration's perceived object centroids of a one-iteration run.
std::vector<Eigen::Vector3d> firstCentroids(const std::string& run_dir) {
  std::ifstream in(run_dir + "/trace.jsonl");
  std::string line;
  std::getline(in, line);
  std::vector<Eigen::Vector3d> out;
  const json doc = json::parse(line);
  for (const auto& o : doc.at("objects")) {
    const auto& c = o.at("centroid");
    out.emplace_back(c[0].get<double>(), c[1].get<double>(), c[2].get<double>());
  }
  return out;
}

TEST_F(CalibrateCli, RunPerceivesWithTheGivenCameraPose) {
  TempDir t;
  const std::string pose = t.file("camera_pose.json");
  ASSERT_EQ(runCli(handEye(dir_->string(), in("poses.json"), pose, "-q")).code, 0);
  const std::string common = "run --max-iterations 1 --arm floating --no-noise -q --out ";
  // 12: the iteration limit (a one-iteration run does not clear the table).
  ASSERT_EQ(runCli(common + t.file("true")).code, 12);
  const CliRun r = runCli(common + t.file("calibrated") + " --camera-pose-file " + pose);
  ASSERT_EQ(r.code, 12) << r.output;
  // A camera pose 3 cm off along scene x: what perception sees moves by 3 cm.
  json shifted = readJson(pose);
  shifted["xyz"][0] = shifted["xyz"][0].get<double>() + 0.03;
  writeText(t.file("shifted.json"), shifted.dump());
  ASSERT_EQ(
      runCli(common + t.file("shifted") + " --camera-pose-file " + t.file("shifted.json")).code,
      12);
  const auto a = firstCentroids(t.file("true"));
  const auto b = firstCentroids(t.file("calibrated"));
  const auto c = firstCentroids(t.file("shifted"));
  ASSERT_FALSE(a.empty());
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_LT((a[k] - b[k]).norm(), 0.005) << k;
    EXPECT_NEAR(c[k].x() - a[k].x(), 0.03, 0.005) << k;
  }
  // The kinematic world's ray caster cannot take it: a usage error.
  EXPECT_EQ(runCli("run --physics kinematic --max-iterations 1 -q --out " + t.file("k") +
                   " --camera-pose-file " + pose)
                .code,
            30);
}

}  // namespace
}  // namespace tableclear::test
