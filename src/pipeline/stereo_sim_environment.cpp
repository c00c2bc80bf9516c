#include "tableclear/pipeline/stereo_sim_environment.hpp"

#include <chrono>
#include <cmath>
#include <random>
#include <string>

#include <Eigen/Geometry>

#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/error.hpp"

namespace tableclear::pipeline {

void StereoRigOptions::validate() const {
  if (!(std::isfinite(baseline_m) && baseline_m > 0.001 && baseline_m < 2.0)) {
    throw InvalidArgument("StereoRigOptions::baseline_m must be in (0.001, 2) m, got " +
                          std::to_string(baseline_m));
  }
}

sim::ViewCamera rigCamera1(const Scene& scene) {
  sim::ViewCamera view;
  view.optical_to_scene = cameraPose(scene.camera);
  view.width = scene.camera.width;
  view.height = scene.camera.height;
  view.fovy_deg = scene.camera.fovy_deg;
  return view;
}

sim::ViewCamera rigCamera2(const Scene& scene, const StereoRigOptions& rig) {
  rig.validate();
  sim::ViewCamera view = rigCamera1(scene);
  const Eigen::Vector3d along =
      rig.vertical ? Eigen::Vector3d(0, -rig.baseline_m, 0) : Eigen::Vector3d(rig.baseline_m, 0, 0);
  view.optical_to_scene.translation() += view.optical_to_scene.linear() * along;
  return view;
}

stereo::StereoCalibration exactRigCalibration(const Scene& scene, const StereoRigOptions& rig) {
  stereo::StereoCalibration c;
  const CameraIntrinsics k =
      CameraIntrinsics::fromFovy(scene.camera.width, scene.camera.height, scene.camera.fovy_deg);
  c.camera1.width = c.camera2.width = k.width;
  c.camera1.height = c.camera2.height = k.height;
  c.camera1.K << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1;
  c.camera2.K = c.camera1.K;
  const sim::ViewCamera c1 = rigCamera1(scene);
  const sim::ViewCamera c2 = rigCamera2(scene, rig);
  c.T = -(c1.optical_to_scene.inverse() * c2.optical_to_scene.translation());  // x₂ = x₁ − c₂
  c.camera1_to_scene = c1.optical_to_scene;
  return c;
}

stereo::Image toStereoImage(const sim::RgbImage& image) {
  stereo::Image out;
  out.width = image.width;
  out.height = image.height;
  out.channels = 3;
  out.data = image.rgb;
  return out;
}

StereoPair renderPair(sim::World& world, const Scene& scene, const StereoRigOptions& rig) {
  sim::RgbImage a;
  sim::RgbImage b;
  world.renderView(rigCamera1(scene), nullptr, &a);
  world.renderView(rigCamera2(scene, rig), nullptr, &b);
  return {toStereoImage(a), toStereoImage(b)};
}

std::vector<StereoPair> renderCalibrationViews(const Scene& scene, const StereoRigOptions& rig,
                                               const stereo::ChessboardOptions& board, int views,
                                               std::uint32_t seed) {
  rig.validate();
  board.validate();
  if (views < 1)
    throw InvalidArgument("renderCalibrationViews: views must be >= 1, got " +
                          std::to_string(views));
  // An empty room: no table, no objects, no bin in sight; only the board.
  Scene room = scene;
  room.objects.clear();
  room.table.center = Eigen::Vector2d(1000.0, 1000.0);
  room.bin.xyz = Eigen::Vector3d(1000.0, -1000.0, 0.0);
  sim::SimOptions options;
  options.settle_steps = 0;
  options.chessboard.enabled = true;
  options.chessboard.cols = board.cols;
  options.chessboard.rows = board.rows;
  options.chessboard.square_m = board.square_m;
  sim::World world(room, options);

  const sim::ViewCamera cam1 = rigCamera1(scene);
  const sim::ViewCamera cam2 = rigCamera2(scene, rig);
  const CameraIntrinsics k = CameraIntrinsics::fromFovy(cam1.width, cam1.height, cam1.fovy_deg);
  const Eigen::Vector3d c2 =
      cam1.optical_to_scene.inverse() * cam2.optical_to_scene.translation();  // cam-1 frame
  // Distance at which the board (with its border) spans 60 % of the common field of view.
  const double ex = (board.cols + 3) * board.square_m;
  const double ey = (board.rows + 3) * board.square_m;
  const double half_w = 0.5 * cam1.width / k.fx;  // tan of the half field of view
  const double half_h = 0.5 * cam1.height / k.fy;
  const double z_nominal = std::max((ex / 0.6 + std::abs(c2.x())) / (2 * half_w),
                                    (ey / 0.6 + std::abs(c2.y())) / (2 * half_h));

  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto inside = [&](const Eigen::Vector3d& p) {
    const double margin = 8.0;
    if (p.z() <= 0.05) return false;
    const double u = k.fx * p.x() / p.z() + k.cx;
    const double v = k.fy * p.y() / p.z() + k.cy;
    return u > margin && v > margin && u < k.width - 1 - margin && v < k.height - 1 - margin;
  };
  std::vector<StereoPair> out;
  for (int view = 0; view < views; ++view) {
    Pose board_in_cam = Pose::Identity();
    bool found = false;
    for (int attempt = 0; attempt < 2000 && !found; ++attempt) {
      const double z = z_nominal * (1.0 + 0.125 * (unit(rng) + 1.0));
      const Eigen::Vector3d centre(0.5 * c2.x() + 0.15 * z * unit(rng),
                                   0.5 * c2.y() + 0.1 * z * unit(rng), z);
      const double deg = M_PI / 180.0;
      const Eigen::Matrix3d r =
          (Eigen::AngleAxisd(15 * deg * unit(rng), Eigen::Vector3d::UnitZ()) *
           Eigen::AngleAxisd(25 * deg * unit(rng), Eigen::Vector3d::UnitX()) *
           Eigen::AngleAxisd(25 * deg * unit(rng), Eigen::Vector3d::UnitY()))
              .toRotationMatrix() *
          Eigen::Vector3d(1, -1, -1).asDiagonal();  // printed face towards the camera
      board_in_cam.linear() = r;
      board_in_cam.translation() = centre;
      found = true;
      for (double sx : {-0.5, 0.5}) {
        for (double sy : {-0.5, 0.5}) {
          const Eigen::Vector3d p = board_in_cam * Eigen::Vector3d(sx * ex, sy * ey, 0.0);
          if (!inside(p) || !inside(p - c2)) found = false;
        }
      }
    }
    if (!found) {
      throw InvalidArgument("renderCalibrationViews: the board does not fit both cameras' views");
    }
    const Pose board_to_scene = cam1.optical_to_scene * board_in_cam;
    sim::RgbImage a;
    sim::RgbImage b;
    world.renderView(cam1, nullptr, &a, &board_to_scene);
    world.renderView(cam2, nullptr, &b, &board_to_scene);
    out.push_back({toStereoImage(a), toStereoImage(b)});
  }
  return out;
}

stereo::CalibrationResult calibrateSimRig(const Scene& scene, const StereoRigOptions& rig,
                                          const stereo::ChessboardOptions& board, int views,
                                          std::uint32_t seed) {
  const std::vector<StereoPair> pairs = renderCalibrationViews(scene, rig, board, views, seed);
  std::vector<stereo::Image> a;
  std::vector<stereo::Image> b;
  for (const auto& p : pairs) {
    a.push_back(p.image1);
    b.push_back(p.image2);
  }
  stereo::CalibrationOptions options;
  options.board = board;
  stereo::CalibrationResult result = stereo::calibrate(a, b, options);
  result.calibration.camera1_to_scene = cameraPose(scene.camera);
  return result;
}

namespace {
sim::SimOptions textured(sim::SimOptions options) {
  options.textured = true;
  return options;
}
const stereo::StereoCalibration& checkedCalibration(const stereo::StereoCalibration& c,
                                                    const Scene& scene) {
  if (c.camera1.width != scene.camera.width || c.camera1.height != scene.camera.height) {
    throw InvalidArgument(
        "stereo: the calibration is for " + std::to_string(c.camera1.width) + "x" +
        std::to_string(c.camera1.height) + " images, the scene's camera makes " +
        std::to_string(scene.camera.width) + "x" + std::to_string(scene.camera.height));
  }
  return c;
}
}  // namespace

StereoSimEnvironment::StereoSimEnvironment(const Scene& scene, sim::SimOptions options,
                                           const StereoRigOptions& rig,
                                           const stereo::StereoCalibration& calibration,
                                           const stereo::MatchOptions& match)
    : SimEnvironment(scene, textured(options), options.camera.noise),
      scene_(scene),
      rig_(rig),
      matcher_(checkedCalibration(calibration, scene), match) {
  rig_.validate();
}

DepthFrame StereoSimEnvironment::observe() {
  const auto t0 = std::chrono::steady_clock::now();
  pair_ = renderPair(world(), scene_, rig_);
  render_ms_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return matcher_.match(pair_.image1, pair_.image2, &match_times_);
}

}  // namespace tableclear::pipeline
