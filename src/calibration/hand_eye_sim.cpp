// Simulated hand-eye calibration views (hand_eye_sim.hpp): the arm shows a gripper-held
// chessboard to the scene camera; images rendered by the MuJoCo world, tool poses by FK.

#include "tableclear/calibration/hand_eye_sim.hpp"
#include "require.hpp"

#include <cmath>
#include <memory>
#include <random>
#include <sstream>

#include <Eigen/Geometry>

#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/kinematics/ik.hpp"
#include "tableclear/sim/world.hpp"

namespace tableclear::calibration {
namespace {

using detail::kDeg;
using detail::require;

/// The board body's frame (sim: centre of the plate, ChessboardTarget) from the calibration
/// board frame (on the printed face, kChessboardFaceZ above it).
Pose bodyFromBoard(const Pose& board_to_scene) {
  return board_to_scene * Eigen::Translation3d(0.0, 0.0, -sim::kChessboardFaceZ);
}

struct Draw {
  std::mt19937 rng;
  std::uniform_real_distribution<double> unit{-1.0, 1.0};
  double operator()() { return unit(rng); }
};

/// A board pose in the camera frame as the file comment describes.
Pose drawBoardInCamera(Draw& draw, const CameraIntrinsics& k) {
  const double z = 0.575 + 0.125 * draw();
  const double u = k.cx + 0.2 * k.width * draw();
  const double v = k.cy + 0.2 * k.height * draw();
  Pose p = Pose::Identity();
  p.translation() = Eigen::Vector3d((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
  p.linear() = (Eigen::AngleAxisd(60 * kDeg * draw(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(35 * kDeg * draw(), Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(35 * kDeg * draw(), Eigen::Vector3d::UnitY()))
                   .toRotationMatrix() *
               Eigen::Vector3d(1, -1, -1).asDiagonal();  // printed face (z) towards the camera
  return p;
}

/// The board with its one-square white border inside the image (8 px margin), and above the
/// table top.
bool boardVisible(const Pose& board_to_camera, const Pose& camera_to_scene,
                  const CameraIntrinsics& k, const stereo::ChessboardOptions& b) {
  const double ex = 0.5 * (b.cols + 3) * b.square_m;
  const double ey = 0.5 * (b.rows + 3) * b.square_m;
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-1.0, 1.0}) {
      const Eigen::Vector3d p = board_to_camera * Eigen::Vector3d(sx * ex, sy * ey, 0.0);
      if (!k.projectsInside(p, 8.0)) return false;
      if ((camera_to_scene * p).z() < 0.02) return false;
    }
  }
  return true;
}

bool armAboveTable(const kinematics::RobotModel& robot, const Eigen::VectorXd& q,
                   std::vector<Pose>* frames) {
  robot.jointFrames(q, frames);
  for (size_t j = 1; j < frames->size(); ++j) {
    if (frames->at(j).translation().z() < 0.02) return false;
  }
  return true;
}

Pose noisy(const Pose& pose, const HandEyeSimOptions& o, std::mt19937& rng) {
  if (o.pose_noise_m == 0.0 && o.pose_noise_deg == 0.0) return pose;
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d axis(n(rng), n(rng), n(rng));
  const double angle = o.pose_noise_deg * kDeg * n(rng);
  Pose out = pose;
  out.translation() += o.pose_noise_m * Eigen::Vector3d(n(rng), n(rng), n(rng));
  if (axis.norm() > 1e-12)
    out.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix() * pose.linear();
  return out;
}

}  // namespace

Pose HandEyeSimOptions::defaultBoardToGripper() {
  Pose p = Pose::Identity();
  p.translation() = Eigen::Vector3d(0.012, -0.008, 0.04);
  p.linear() = rotationFromRpy(Eigen::Vector3d(0.03, -0.02, 0.35));
  return p;
}

void HandEyeSimOptions::validate() const {
  board.validate();
  require(views >= 1 && views <= 500, "HandEyeSimOptions::views must be in [1, 500]", views);
  require(std::isfinite(pose_noise_m) && pose_noise_m >= 0 && pose_noise_m < 0.1,
          "HandEyeSimOptions::pose_noise_m must be in [0, 0.1)", pose_noise_m);
  require(std::isfinite(pose_noise_deg) && pose_noise_deg >= 0 && pose_noise_deg < 10,
          "HandEyeSimOptions::pose_noise_deg must be in [0, 10)", pose_noise_deg);
  require(board_to_gripper.matrix().allFinite() &&
              (board_to_gripper.linear().transpose() * board_to_gripper.linear()).isIdentity(1e-9),
          "HandEyeSimOptions::board_to_gripper must be a rigid transform", 0.0);
}

HandEyeSimData simulateHandEye(const Scene& scene, const kinematics::RobotModel& robot,
                               const HandEyeSimOptions& options) {
  options.validate();
  Scene empty = scene;
  empty.objects.clear();
  sim::SimOptions so;
  so.settle_steps = 0;
  so.arm.robot = std::make_shared<const kinematics::RobotModel>(robot);
  so.chessboard.enabled = true;
  so.chessboard.cols = options.board.cols;
  so.chessboard.rows = options.board.rows;
  so.chessboard.square_m = options.board.square_m;
  sim::World world(empty, so);

  HandEyeSimData data;
  data.camera_to_scene = cameraPose(scene.camera);
  data.board_to_gripper = options.board_to_gripper;
  const CameraIntrinsics k =
      CameraIntrinsics::fromFovy(scene.camera.width, scene.camera.height, scene.camera.fovy_deg);
  data.camera.width = k.width;
  data.camera.height = k.height;
  data.camera.K << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1;
  sim::ViewCamera view;
  view.optical_to_scene = data.camera_to_scene;
  view.width = k.width;
  view.height = k.height;
  view.fovy_deg = scene.camera.fovy_deg;

  Draw draw{std::mt19937(options.seed)};
  std::mt19937 noise_rng(options.seed ^ 0x5bd1e995u);
  kinematics::IkWorkspace ws(robot);
  kinematics::IkOptions ik;
  ik.max_restarts = 20;
  std::vector<Pose> frames;
  const Pose gripper_from_board = options.board_to_gripper.inverse();
  for (int attempt = 0;
       attempt < 400 * options.views && static_cast<int>(data.views.size()) < options.views;
       ++attempt) {
    const Pose board_in_cam = drawBoardInCamera(draw, k);
    if (!boardVisible(board_in_cam, data.camera_to_scene, k, options.board)) continue;
    const Pose tcp = data.camera_to_scene * board_in_cam * gripper_from_board;
    ik.seed = options.seed + static_cast<std::uint32_t>(attempt);
    const kinematics::IkResult r = kinematics::solveIk(robot, tcp, robot.home(), ik, ws);
    if (r.status != kinematics::IkStatus::kSolved || !armAboveTable(robot, r.q, &frames)) continue;
    HandEyeSimView v;
    v.q = r.q;
    v.gripper_to_scene = kinematics::forwardKinematics(robot, r.q, ws);
    v.recorded_gripper_to_scene = noisy(v.gripper_to_scene, options, noise_rng);
    const Pose body = bodyFromBoard(v.gripper_to_scene * options.board_to_gripper);
    sim::RgbImage rgb;
    world.renderView(view, nullptr, &rgb, &body, &v.q);
    v.image.width = rgb.width;
    v.image.height = rgb.height;
    v.image.channels = 3;
    v.image.data = std::move(rgb.rgb);
    data.views.push_back(std::move(v));
  }
  if (static_cast<int>(data.views.size()) < options.views) {
    throw InvalidArgument("simulateHandEye: found only " + std::to_string(data.views.size()) +
                          " of " + std::to_string(options.views) +
                          " views where the arm shows the board to the camera");
  }
  return data;
}

}  // namespace tableclear::calibration
