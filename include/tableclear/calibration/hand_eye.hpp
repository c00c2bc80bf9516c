#pragma once
/// \file hand_eye.hpp
/// Camera-to-robot ("hand-eye") calibration for a fixed camera and a chessboard carried by the
/// gripper (eye-to-hand): from N images of the board and the N gripper poses the robot reported
/// when each was taken, the camera's pose in the robot's (scene) frame and the board's pose in
/// the gripper frame. The first thing a user with a real arm does (docs/cli.md, `calibrate`).
///
/// Frames (all right-handed, metres):
///  - scene / base: the frame the tool poses are given in (tableclear's scene frame; the robot's
///    base frame when the robot stands at the scene origin, as by default);
///  - gripper: whatever frame the robot reports for its tool (tableclear: the TCP, gripper.hpp);
///  - camera: the optical frame of depth_camera.hpp (z forward, x right, y down);
///  - board: origin at the centre of the inner-corner grid, on the printed face; x along the
///    board's columns of inner corners (`cols` of them), y along its rows, z out of the printed
///    face (towards a camera that sees it). Inner corner (i, j) is at
///    ((i − (cols − 1)/2)·square, (j − (rows − 1)/2)·square, 0).
///
/// Which of the board's two ends is corner (0, 0) is decided by colour: the square inside the
/// grid between corners (0, 0) and (1, 1) is black. A board whose inner-corner counts have an odd
/// sum (e.g. 7 × 6, 9 × 6) has a black square there at one end and a white one at the other, so
/// every view names the same corner (0, 0); with an even sum (7 × 7, 8 × 6) the two ends look
/// alike and a view could be read turned by 180°, which ruins hand-eye calibration: such boards
/// are refused (ChessboardOptions::validate is not enough: HandEyeOptions::validate says so).
///
/// Solvers (OpenCV 4.6, kept inside src/calibration): `robot-world` is
/// cv::calibrateRobotWorldHandEye (Shah 2013), which solves camera→base and gripper→board
/// together from A·X = Z·B; `hand-eye` is cv::calibrateHandEye (Park–Martin) for the eye-to-hand
/// case (inverted robot poses, base→gripper, as OpenCV's documentation says), which gives the
/// camera→base pose only; the board's pose in the gripper is then averaged over the views.
/// `auto` (the default) runs both and keeps the one whose chain camera ← base ← gripper ← board
/// reprojects the detected corners better. Neither wins always: on simulated views (12 views,
/// exact tool poses) both are within 0.3 mm and 0.02° of the truth, robot-world better on one
/// seed, hand-eye on another (docs/cli.md gives the numbers); robot-world's gripper→board comes
/// from the same least-squares problem, hand-eye's from an average, and the chain's
/// reprojection error is the measure that both can be judged by.

#include <string>
#include <vector>

#include "tableclear/core/error.hpp"
#include "tableclear/core/pose.hpp"
#include "tableclear/stereo/stereo.hpp"

namespace tableclear::calibration {

enum class HandEyeMethod { kAuto, kRobotWorld, kHandEye };
/// "auto", "robot-world", "hand-eye".
const char* handEyeMethodName(HandEyeMethod method);
/// \throws InvalidArgument naming the value.
HandEyeMethod handEyeMethodFromName(const std::string& name);

struct HandEyeOptions {
  /// Inner corners cols × rows (cols + rows odd, see the file comment) and the square, m.
  stereo::ChessboardOptions board{7, 6, 0.025};
  HandEyeMethod method = HandEyeMethod::kAuto;
  int min_views = 3;  ///< views with the board found; fewer is an InputError
  /// Two tool rotations count as different when the rotation between them exceeds this, and two
  /// such relative rotations' axes as non-parallel when they are this far apart (either sense).
  /// Hand-eye calibration needs rotations about at least two non-parallel axes.
  double min_rotation_deg = 5.0;
  double min_axis_angle_deg = 10.0;
  /// The result is refused (InputError) when the chain reprojects the corners worse than this,
  /// px RMS: the images and poses do not agree (mislabelled, a pose recorded before the arm
  /// settled, a loose board). Two swapped poses of 12 give ≈ 80 px; tool poses with 1 mm and
  /// 0.1° of noise ≈ 1.5 px. ≤ 0: no limit.
  double max_reprojection_px = 10.0;
  /// Refine the kept solver's answer by Levenberg–Marquardt on the chain's reprojection error
  /// over both poses (kept only when it lowers that error). Off by default: it trusts the tool
  /// poses completely, which pays only when they are far more precise than the corner detector.
  /// Measured on simulated views: with exact tool poses it brings the camera from 0.17–0.19 mm
  /// to 0.03–0.06 mm; with tool-pose noise of 0.5 mm and 0.05° it makes it worse (0.2–0.5 mm,
  /// 0.02–0.03° → 0.6–1.6 mm, 0.2–0.3°), and with 1 mm and 0.1° it exceeds 0.5°.
  bool refine = false;
  /// Throws InvalidArgument naming the first bad field.
  void validate() const;
};

/// What became of one view.
struct HandEyeView {
  bool used = false;
  std::string reason;                ///< why not used ("chessboard not found", …); empty if used
  double pnp_rms_px = 0.0;           ///< corners vs the board's own best pose (solvePnP)
  double reprojection_rms_px = 0.0;  ///< corners vs the calibrated chain (camera ← … ← board)
  double rotation_error_deg = 0.0;   ///< solvePnP's board pose vs the chain's
  double translation_error_mm = 0.0;
};

/// One solver's answer (HandEyeResult::candidates).
struct HandEyeCandidate {
  HandEyeMethod method = HandEyeMethod::kRobotWorld;
  Pose camera_to_scene = Pose::Identity();
  Pose board_to_gripper = Pose::Identity();
  double reprojection_rms_px = 0.0;
};

struct HandEyeResult {
  /// The camera's optical frame in the scene frame (what perception's camera_to_scene is).
  Pose camera_to_scene = Pose::Identity();
  /// The board frame in the gripper frame.
  Pose board_to_gripper = Pose::Identity();
  HandEyeMethod method = HandEyeMethod::kRobotWorld;  ///< the solver kept
  bool refined = false;            ///< HandEyeOptions::refine ran and lowered the error
  std::vector<HandEyeView> views;  ///< one per input view
  std::vector<int> used;           ///< indices of the views used
  std::vector<int> rejected;       ///< … and of those that were not
  /// Consistency of the result: every used corner reprojected through the chain (pixels, RMS),
  /// and the RMS over views of the difference between each view's own board pose (solvePnP) and
  /// the chain's (mm, degrees). On exact data these are ≈ the corner detector's noise.
  double reprojection_rms_px = 0.0;
  double translation_rms_mm = 0.0;
  double rotation_rms_deg = 0.0;
  std::vector<HandEyeCandidate> candidates;  ///< every solver run (auto: both)
};

/// Calibrates from views k = 0 … N−1: images[k] taken while the robot reported its gripper at
/// gripper_to_scene[k]. Images are r, g, b or grey (stereo::Image), all of `camera`'s size; the
/// camera's intrinsics and distortion (OpenCV's k1 k2 p1 p2 k3) are known beforehand (`stereo
/// calibrate`, the maker's values, or the simulator's).
/// \param[in] view_names names of the views for messages (e.g. the image files); empty: "view k"
/// \throws InputError kInvalidContent: counts differ, an image is not the camera's size, fewer
///   than min_views views show the board, the tool rotations are degenerate (pure
///   translations, or rotations about one axis only), or the result reprojects worse than
///   max_reprojection_px (the message names the worst views). \throws InvalidArgument for
///   invalid options or camera (non-positive focal length, no size).
HandEyeResult calibrateHandEye(const std::vector<stereo::Image>& images,
                               const std::vector<Pose>& gripper_to_scene,
                               const stereo::CameraModel& camera, const HandEyeOptions& options,
                               const std::vector<std::string>& view_names = {});

/// The tool rotations' degeneracy, as calibrateHandEye checks it: empty when the rotations
/// span at least two non-parallel axes, else why not (a sentence).
std::string rotationDegeneracy(const std::vector<Pose>& gripper_to_scene,
                               const HandEyeOptions& options);

}  // namespace tableclear::calibration
