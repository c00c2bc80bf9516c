#pragma once
/// \file hand_eye_sim.hpp
/// Simulated hand-eye calibration data (target tableclear::calibration_sim): the MuJoCo world of
/// a scene with its objects removed and the arm (the WAM by default), a chessboard held by the
/// gripper at a fixed, exactly known pose, and N arm configurations that show it to the scene's
/// camera. Each view is the scene camera's RGB image (sim::World::renderView, the arm drawn at
/// the view's joints) and the tool pose the arm's forward kinematics gives (what a real robot
/// reports), optionally with seeded noise. What `tableclear calibrate simulate` writes.
///
/// The views: for each, the board's pose in the camera is drawn (centre 0.45–0.7 m in front of
/// the camera inside the middle of the image, printed face towards it, tilted up to ±35° about
/// its x and y axes and turned up to ±60° about its normal), the TCP pose that puts the board
/// there is solved by IK within the joint limits, and the view is kept when IK succeeds, every
/// joint frame and the whole board stay 2 cm above the table top, and the board (with its white
/// border) projects inside the image. The draws repeat for a given seed.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/pose.hpp"
#include "tableclear/core/scene.hpp"
#include "tableclear/kinematics/robot_model.hpp"
#include "tableclear/stereo/stereo.hpp"

namespace tableclear::calibration {

struct HandEyeSimOptions {
  int views = 12;
  std::uint32_t seed = 1;  ///< every draw (board poses, IK restarts, noise) comes from it
  stereo::ChessboardOptions board{7, 6, 0.025};
  /// The board frame (hand_eye.hpp: centre of the corner grid, on the printed face) in the
  /// gripper (TCP) frame. Default: face along the approach axis, 4 cm beyond the closing point,
  /// shifted and turned a little so that no axis of it is trivially the gripper's.
  Pose board_to_gripper = defaultBoardToGripper();
  /// Noise added to the recorded tool poses (the true ones render the images): Gaussian, per
  /// axis, σ in m, and a rotation about a random axis with σ in degrees. 0: exact.
  double pose_noise_m = 0.0;
  double pose_noise_deg = 0.0;
  /// Throws InvalidArgument naming the first bad field.
  void validate() const;
  static Pose defaultBoardToGripper();
};

struct HandEyeSimView {
  stereo::Image image;             ///< r, g, b, the scene camera's size
  Eigen::VectorXd q;               ///< arm joints, rad
  Pose gripper_to_scene;           ///< true TCP pose, FK(q)
  Pose recorded_gripper_to_scene;  ///< with HandEyeSimOptions' noise (what a robot reports)
};

struct HandEyeSimData {
  std::vector<HandEyeSimView> views;
  stereo::CameraModel camera;  ///< the scene camera's intrinsics, no distortion
  Pose camera_to_scene;        ///< the scene camera's true pose (cameraPose(scene.camera))
  Pose board_to_gripper;       ///< the true board pose in the gripper
};

/// \throws InvalidArgument for invalid options, or when fewer than `views` views can be
///   found (the camera cannot see where the arm reaches); as sim::World for a bad scene.
HandEyeSimData simulateHandEye(const Scene& scene, const kinematics::RobotModel& robot,
                               const HandEyeSimOptions& options);

}  // namespace tableclear::calibration
