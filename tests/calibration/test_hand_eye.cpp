// Hand-eye calibration (calibration/hand_eye.hpp) on simulated views of a gripper-held board:
// the camera pose comes back within 5 mm and 0.5°, bad input raises the documented errors.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "tableclear/calibration/hand_eye.hpp"
#include "tableclear/calibration/hand_eye_sim.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/sim/world.hpp"

namespace tableclear::calibration {
namespace {

double angleDeg(const Pose& a, const Pose& b) {
  return Eigen::AngleAxisd(Eigen::Matrix3d(a.linear().transpose() * b.linear())).angle() * 180.0 /
         M_PI;
}
double distanceMm(const Pose& a, const Pose& b) {
  return 1000.0 * (a.translation() - b.translation()).norm();
}

/// One simulated data set per seed, shared by the tests (rendering is the slow part).
const HandEyeSimData& simulated(std::uint32_t seed, double noise_m = 0.0, double noise_deg = 0.0) {
  static std::map<std::tuple<std::uint32_t, double, double>, HandEyeSimData> cache;
  const auto key = std::make_tuple(seed, noise_m, noise_deg);
  auto it = cache.find(key);
  if (it == cache.end()) {
    HandEyeSimOptions o;
    o.views = 12;
    o.seed = seed;
    o.pose_noise_m = noise_m;
    o.pose_noise_deg = noise_deg;
    it =
        cache.emplace(key, simulateHandEye(defaultScene(), kinematics::RobotModel::barrettWam(), o))
            .first;
  }
  return it->second;
}

std::vector<stereo::Image> imagesOf(const HandEyeSimData& d) {
  std::vector<stereo::Image> out;
  for (const auto& v : d.views) out.push_back(v.image);
  return out;
}
std::vector<Pose> posesOf(const HandEyeSimData& d) {
  std::vector<Pose> out;
  for (const auto& v : d.views) out.push_back(v.recorded_gripper_to_scene);
  return out;
}

void expectInputError(const std::function<void()>& f, ExitCode code, const std::string& words) {
  try {
    f();
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

class HandEyeSeeds : public ::testing::TestWithParam<std::uint32_t> {};

TEST_P(HandEyeSeeds, RecoversTheCameraPoseWithin5mmAndHalfADegree) {
  const HandEyeSimData& d = simulated(GetParam());
  ASSERT_EQ(d.views.size(), 12u);
  // The three solvers, then auto with refinement (HandEyeOptions::refine).
  for (int variant = 0; variant < 4; ++variant) {
    const HandEyeMethod m = variant == 1   ? HandEyeMethod::kRobotWorld
                            : variant == 2 ? HandEyeMethod::kHandEye
                                           : HandEyeMethod::kAuto;
    HandEyeOptions o;
    o.method = m;
    o.refine = variant == 3;
    const auto t0 = std::chrono::steady_clock::now();
    const HandEyeResult r = calibrateHandEye(imagesOf(d), posesOf(d), d.camera, o);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const double mm = distanceMm(r.camera_to_scene, d.camera_to_scene);
    const double deg = angleDeg(r.camera_to_scene, d.camera_to_scene);
    std::printf(
        "seed %u %-11s%s: camera %.3f mm %.4f deg, board %.3f mm %.4f deg; %zu used, rms %.3f px, "
        "chain %.3f mm %.4f deg; %.0f ms\n",
        GetParam(), handEyeMethodName(m), o.refine ? " refined" : "", mm, deg,
        distanceMm(r.board_to_gripper, d.board_to_gripper),
        angleDeg(r.board_to_gripper, d.board_to_gripper), r.used.size(), r.reprojection_rms_px,
        r.translation_rms_mm, r.rotation_rms_deg, ms);
    EXPECT_LT(mm, 5.0) << handEyeMethodName(m);
    EXPECT_LT(deg, 0.5) << handEyeMethodName(m);
    EXPECT_LT(distanceMm(r.board_to_gripper, d.board_to_gripper), 5.0);
    EXPECT_LT(angleDeg(r.board_to_gripper, d.board_to_gripper), 0.5);
    EXPECT_GE(r.used.size(), 10u);
    EXPECT_EQ(r.used.size() + r.rejected.size(), d.views.size());
    EXPECT_LT(r.reprojection_rms_px, 1.0);
    EXPECT_EQ(r.refined, o.refine);  // on exact data refinement always lowers the error
    if (m == HandEyeMethod::kAuto) {
      ASSERT_EQ(r.candidates.size(), 2u);
      for (const auto& c : r.candidates) EXPECT_LE(r.reprojection_rms_px, c.reprojection_rms_px);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, HandEyeSeeds, ::testing::Values(1u, 2u));

TEST(HandEye, NoisyToolPosesStillGiveAGoodCameraPose) {
  // 0.5 mm and 0.05° per pose: a good industrial arm's repeatability.
  const HandEyeSimData& d = simulated(3, 0.0005, 0.05);
  const HandEyeResult r = calibrateHandEye(imagesOf(d), posesOf(d), d.camera, HandEyeOptions{});
  std::printf("noisy poses: camera %.3f mm %.4f deg, rms %.3f px, chain %.3f mm %.4f deg\n",
              distanceMm(r.camera_to_scene, d.camera_to_scene),
              angleDeg(r.camera_to_scene, d.camera_to_scene), r.reprojection_rms_px,
              r.translation_rms_mm, r.rotation_rms_deg);
  EXPECT_LT(distanceMm(r.camera_to_scene, d.camera_to_scene), 5.0);
  EXPECT_LT(angleDeg(r.camera_to_scene, d.camera_to_scene), 0.5);
  // The residual sees the noise: the chain no longer fits every view exactly.
  EXPECT_GT(r.translation_rms_mm, 0.1);
}

TEST(HandEye, MislabelledPosesAreRefusedNamingTheViews) {
  // Two poses swapped (images matched to the wrong poses): the result must not look good.
  const HandEyeSimData& d = simulated(1);
  std::vector<Pose> poses = posesOf(d);
  std::swap(poses[2], poses[7]);
  expectInputError([&] { calibrateHandEye(imagesOf(d), poses, d.camera, HandEyeOptions{}); },
                   ExitCode::kInvalidContent, "do not agree. Worst views: view 2");
  HandEyeOptions unlimited;
  unlimited.max_reprojection_px = 0.0;
  const HandEyeResult r = calibrateHandEye(imagesOf(d), poses, d.camera, unlimited);
  EXPECT_GT(r.reprojection_rms_px, 10.0);
  EXPECT_GT(r.translation_rms_mm, 10.0);
  // The two swapped views are the worst.
  for (size_t k = 0; k < r.views.size(); ++k) {
    if (k == 2 || k == 7) continue;
    EXPECT_LT(r.views[k].reprojection_rms_px, r.views[2].reprojection_rms_px);
    EXPECT_LT(r.views[k].reprojection_rms_px, r.views[7].reprojection_rms_px);
  }
}

TEST(HandEye, RejectsViewsWithoutTheBoardAndTooFewViews) {
  const HandEyeSimData& d = simulated(1);
  std::vector<stereo::Image> images = imagesOf(d);
  std::vector<Pose> poses = posesOf(d);
  // A blank image: rejected, the rest calibrate.
  std::fill(images[4].data.begin(), images[4].data.end(), std::uint8_t{128});
  const HandEyeResult r = calibrateHandEye(images, poses, d.camera, HandEyeOptions{});
  ASSERT_FALSE(r.rejected.empty());
  EXPECT_EQ(r.rejected.front(), 4);
  EXPECT_EQ(r.views[4].reason, "chessboard not found");
  EXPECT_LT(distanceMm(r.camera_to_scene, d.camera_to_scene), 5.0);
  // Only two usable views.
  images.resize(3);
  poses.resize(3);
  std::fill(images[0].data.begin(), images[0].data.end(), std::uint8_t{0});
  expectInputError([&] { calibrateHandEye(images, poses, d.camera, HandEyeOptions{}); },
                   ExitCode::kInvalidContent, "found in 2 of 3 images");
}

TEST(HandEye, MismatchedCountsAndSizesAreInputErrors) {
  const HandEyeSimData& d = simulated(1);
  std::vector<Pose> poses = posesOf(d);
  poses.pop_back();
  expectInputError([&] { calibrateHandEye(imagesOf(d), poses, d.camera, HandEyeOptions{}); },
                   ExitCode::kInvalidContent, "12 images but 11 tool poses");
  stereo::CameraModel wrong = d.camera;
  wrong.width = 320;
  expectInputError([&] { calibrateHandEye(imagesOf(d), posesOf(d), wrong, HandEyeOptions{}); },
                   ExitCode::kInvalidContent, "intrinsics are for 320x480");
}

TEST(HandEye, DegenerateMotionsAreRefused) {
  HandEyeOptions o;
  std::vector<Pose> poses;
  for (int k = 0; k < 6; ++k) {  // pure translations
    Pose p = Pose::Identity();
    p.translation() = Eigen::Vector3d(0.4 + 0.05 * k, 0.01 * k, 0.3);
    poses.push_back(p);
  }
  EXPECT_NE(rotationDegeneracy(poses, o).find("pure translations"), std::string::npos);
  for (int k = 0; k < 6; ++k)  // rotations about the gripper's z only
    poses[static_cast<size_t>(k)].linear() =
        Eigen::AngleAxisd(0.3 * k, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NE(rotationDegeneracy(poses, o).find("one axis only"), std::string::npos);
  poses[5].linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_EQ(rotationDegeneracy(poses, o), "");

  // Through calibrateHandEye: the board seen in every view, the poses without rotation.
  const HandEyeSimData& d = simulated(1);
  std::vector<Pose> flat = posesOf(d);
  for (Pose& p : flat) p.linear().setIdentity();
  expectInputError([&] { calibrateHandEye(imagesOf(d), flat, d.camera, HandEyeOptions{}); },
                   ExitCode::kInvalidContent, "pure translations");
}

TEST(HandEye, BoardsThatLookTheSameTurnedAreRefused) {
  HandEyeOptions o;
  o.board.cols = 7;
  o.board.rows = 7;
  EXPECT_THROW(o.validate(), tableclear::InvalidArgument);
  o.board.rows = 6;
  EXPECT_NO_THROW(o.validate());
  EXPECT_THROW(handEyeMethodFromName("tsai"), tableclear::InvalidArgument);
  EXPECT_EQ(handEyeMethodFromName("robot-world"), HandEyeMethod::kRobotWorld);
}

TEST(HandEyeSim, SameSeedSameViews) {
  HandEyeSimOptions o;
  o.views = 2;
  o.seed = 7;
  const auto a = simulateHandEye(defaultScene(), kinematics::RobotModel::barrettWam(), o);
  const auto b = simulateHandEye(defaultScene(), kinematics::RobotModel::barrettWam(), o);
  ASSERT_EQ(a.views.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(a.views[k].q, b.views[k].q);
    EXPECT_EQ(a.views[k].image.data, b.views[k].image.data);
  }
}

}  // namespace
}  // namespace tableclear::calibration

namespace tableclear::sim {
namespace {

TEST(RenderViewArm, DrawsTheArmAtTheGivenJointsAndChecksThem) {
  Scene scene = defaultScene();
  scene.objects.clear();
  SimOptions o;
  o.settle_steps = 0;
  o.arm.robot =
      std::make_shared<const kinematics::RobotModel>(kinematics::RobotModel::barrettWam());
  World world(scene, o);
  ViewCamera view;
  view.optical_to_scene = cameraPose(scene.camera);
  view.width = scene.camera.width;
  view.height = scene.camera.height;
  view.fovy_deg = scene.camera.fovy_deg;
  RgbImage home;
  RgbImage reaching;
  RgbImage again;
  world.renderView(view, nullptr, &home);
  // The arm reaching forward over the table, into the overhead camera's view.
  Eigen::VectorXd q = kinematics::RobotModel::wamHome();
  q << 0.0, 0.9, 0.0, 1.2, 0.0, 0.5, 0.0;
  world.renderView(view, nullptr, &reaching, nullptr, &q);
  world.renderView(view, nullptr, &again);
  EXPECT_NE(home.rgb, reaching.rgb);  // the picture shows the arm where q puts it
  EXPECT_EQ(home.rgb, again.rgb);     // and the world's arm did not move
  EXPECT_EQ(world.armConfiguration(), kinematics::RobotModel::wamHome());
  const Eigen::VectorXd short_q = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(world.renderView(view, nullptr, &again, nullptr, &short_q),
               tableclear::InvalidArgument);
  Eigen::VectorXd nan_q = q;
  nan_q[2] = std::nan("");
  EXPECT_THROW(world.renderView(view, nullptr, &again, nullptr, &nan_q),
               tableclear::InvalidArgument);
  World floating(scene, SimOptions{});
  EXPECT_THROW(floating.renderView(view, nullptr, &again, nullptr, &q),
               tableclear::InvalidArgument);
}

}  // namespace
}  // namespace tableclear::sim
