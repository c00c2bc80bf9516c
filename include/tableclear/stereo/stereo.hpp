#pragma once
/// \file stereo.hpp
/// A stereo rig of two cameras as a depth source (docs/design.md module `stereo`; thesis § 4.2):
/// chessboard calibration of each camera, stereo calibration, Bouguet rectification (for a
/// horizontal or a vertical rig), BM or SGBM matching on images downscaled by a factor, and
/// reprojection of the disparity into a DepthFrame, the type the loop and perception already
/// consume, so that a rig replaces the Kinect-like camera without any change downstream.
///
/// Frames. "Camera 1" (left in a horizontal rig, the reference) gives the output's viewpoint.
/// Every camera frame is the optical one of depth_camera.hpp (z forward, x right, y down,
/// metres). StereoCalibration::R, T map camera-1 coordinates to camera-2 coordinates
/// (x₂ = R·x₁ + T, OpenCV's convention), so camera 2's centre in camera-1 coordinates is −Rᵀ·T.
/// The rectified camera-1 frame is camera 1 rotated by R1 (x_rect = R1·x₁); the output
/// DepthFrame is in that frame, with camera_to_scene = camera1_to_scene · R1ᵀ.
///
/// Vertical rigs (the thesis's): when the baseline runs along the image's y axis more than its
/// x axis, rectification makes the epipolar lines columns; the rectified images are rotated
/// by 90° so that BM / SGBM (which search along rows) can match them, and the disparity is
/// rotated back. Any sign of the baseline is handled (images mirrored as needed).
///
/// OpenCV stays inside src/stereo: this header speaks Eigen and our types. Files are OpenCV
/// FileStorage YAML (calibration.yaml, matcher.yaml), readable by any OpenCV program.

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/pose.hpp"

namespace tableclear::stereo {

/// An 8-bit image, row-major, top row first: 1 channel (grey) or 3 (r, g, b).
struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<std::uint8_t> data;  ///< data[channels·(v·width + u) + c]
  bool empty() const { return data.empty(); }
};

/// Reads a PNG / JPEG / … (anything OpenCV's imgcodecs decodes) as r, g, b.
/// \throws InputError kFileNotFound (missing or unreadable), kMalformedFile (not an image).
Image readImage(const std::string& path);
/// Writes a PNG atomically (no partial file). \throws InputError kOutputError.
void writePng(const std::string& path, const Image& image);

/// The calibration target: inner corners (cols × rows) and the side of a square.
struct ChessboardOptions {
  int cols = 7;              ///< inner corners per row
  int rows = 7;              ///< inner corners per column
  double square_m = 0.0625;  ///< the thesis's board (appendix: 7 × 7, 0.0625 m)
  /// Throws InvalidArgument naming the bad field.
  void validate() const;
};

/// One camera's pinhole + distortion (OpenCV's 5-coefficient model k1 k2 p1 p2 k3).
struct CameraModel {
  int width = 0;
  int height = 0;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 5, 1> distortion = Eigen::Matrix<double, 5, 1>::Zero();
  double rms_px = 0.0;  ///< reprojection error of its own calibration (cv::calibrateCamera)
};

struct StereoCalibration {
  CameraModel camera1;  ///< reference (left, or top in a vertical rig)
  CameraModel camera2;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< camera 1 → camera 2 (x₂ = R·x₁ + T)
  Eigen::Vector3d T = Eigen::Vector3d::Zero();      ///< metres
  double rms_px = 0.0;  ///< stereo reprojection error (cv::stereoCalibrate), pixels
  int views = 0;        ///< chessboard pairs used
  /// Camera 1's optical frame in the scene frame: where the rig stands. Calibration cannot
  /// know it (it comes from the rig's mounting, as a Kinect's extrinsics do); identity until set.
  Pose camera1_to_scene = Pose::Identity();

  double baselineM() const { return T.norm(); }
  /// The baseline runs along image y more than x (thesis's rig): matched on rotated images.
  bool vertical() const { return std::abs(T.y()) > std::abs(T.x()); }
};

/// Why a calibration did or did not produce a result.
enum class CalibrationStatus {
  kOk,
  kTooFewViews,   ///< fewer than CalibrationOptions::min_views pairs with the board in both images
  kSizeMismatch,  ///< images of one camera differ in size, or the lists differ in length
};
const char* calibrationStatusName(CalibrationStatus status);

struct CalibrationOptions {
  ChessboardOptions board;
  int min_views = 5;  ///< pairs where both images show the whole board
  /// Zero tangential distortion and k3 (CALIB_ZERO_TANGENT_DIST | CALIB_FIX_K3): a handful of
  /// views cannot pin down 5 coefficients, and spurious ones bend the rectification. Off for a
  /// real lens with strong distortion and many views.
  bool simple_distortion = true;
  void validate() const;
};

struct CalibrationResult {
  CalibrationStatus status = CalibrationStatus::kOk;
  std::string message;
  StereoCalibration calibration;
  std::vector<int> used;     ///< indices of the pairs used
  std::vector<int> skipped;  ///< pairs where the board was not found in one or both images
  bool ok() const { return status == CalibrationStatus::kOk; }
};

/// Calibrates each camera from its chessboard views (cv::findChessboardCorners + cornerSubPix,
/// cv::calibrateCamera), then the pair (cv::stereoCalibrate with CALIB_FIX_INTRINSIC). Pair k
/// is images1[k] with images2[k], taken at the same instant.
/// Corner order is made canonical in each image (first corner nearest the image's top-left,
/// rows running right), because a square board's detection order is otherwise ambiguous and
/// the two images of a pair must agree.
/// \throws InvalidArgument for invalid options.
CalibrationResult calibrate(const std::vector<Image>& images1, const std::vector<Image>& images2,
                            const CalibrationOptions& options);

/// Writes DIR/calibration.yaml (cv::FileStorage): K1, D1, K2, D2, R, T, sizes, errors,
/// camera1_to_scene. Creates DIR. \throws InputError kOutputError.
void saveCalibration(const StereoCalibration& calibration, const std::string& dir);
/// Reads DIR/calibration.yaml (or a path to a .yaml/.xml file itself).
/// \throws InputError kFileNotFound, kMalformedFile (not FileStorage), kInvalidContent (a key
///   missing or of the wrong shape, named in the message).
StereoCalibration loadCalibration(const std::string& dir_or_file);

enum class Algorithm { kSgbm, kBm };
const char* algorithmName(Algorithm algorithm);
/// "sgbm" or "bm". \throws InvalidArgument naming the value.
Algorithm algorithmFromName(const std::string& name);

/// Matching parameters (thesis § 4.2: SGBM or BM on images downscaled by 4 for speed).
struct MatchOptions {
  Algorithm algorithm = Algorithm::kSgbm;
  /// Images (and the rectified cameras) are shrunk by this factor before matching; the output
  /// DepthFrame has the downscaled size. 1 = full resolution.
  int downscale = 2;
  /// Disparity search range in downscaled pixels is chosen from the depth range:
  /// [f·B/max_depth_m, f·B/min_depth_m], rounded out to multiples of 16.
  double min_depth_m = 0.4;
  double max_depth_m = 1.5;
  int block_size = 5;          ///< matching window (odd; BM needs ≥ 5)
  int uniqueness = 10;         ///< % margin of the best match over the second (both)
  int speckle_window = 100;    ///< speckle filter: regions smaller than this (px) are dropped
  int speckle_range = 2;       ///< … when their disparity varies by more than this
  int texture_threshold = 10;  ///< BM: minimum texture in the window
  /// SGBM smoothness penalties P1 = p1·channels·block², P2 = p2·channels·block² (OpenCV's
  /// recommended 8 and 32).
  int p1 = 8;
  int p2 = 32;
  /// Throws InvalidArgument naming the bad field.
  void validate() const;
};

/// Writes / reads the matcher parameters as FileStorage YAML (thesis: bm_parameters.yml).
/// Same guarantees and error codes as saveCalibration / loadCalibration.
void saveMatchOptions(const MatchOptions& options, const std::string& path);
MatchOptions loadMatchOptions(const std::string& path);

/// Wall-clock times of one match (not deterministic, unlike everything else).
struct MatchTimes {
  double rectify_ms = 0.0;  ///< remap + downscale + rotation
  double match_ms = 0.0;    ///< BM / SGBM
  double reproject_ms = 0.0;
  double totalMs() const { return rectify_ms + match_ms + reproject_ms; }
};

/// Rectifies, matches and reprojects pairs of one calibrated rig. Rectification maps are made
/// once (construction). Immutable after construction; match() is const and thread-compatible.
class StereoMatcher {
 public:
  /// Images to match must have camera 1's calibrated size.
  /// \throws InvalidArgument for invalid options, a calibration without a baseline or
  ///   with different image sizes for the two cameras.
  explicit StereoMatcher(const StereoCalibration& calibration, const MatchOptions& options = {});
  ~StereoMatcher();
  StereoMatcher(StereoMatcher&&) noexcept;
  StereoMatcher& operator=(StereoMatcher&&) noexcept;

  /// Depth of the rectified camera-1 view at the downscaled size: optical z, metres, NaN
  /// where there is no match or the depth is outside [min_depth_m, max_depth_m].
  /// \throws InvalidArgument for images of the wrong size.
  DepthFrame match(const Image& image1, const Image& image2, MatchTimes* times = nullptr) const;

  /// The rectified pair at full size, side by side (horizontal rig) or stacked (vertical), with
  /// epipolar lines drawn every 32 px: equal features must lie on the same line (a visual check,
  /// thesis Fig. 4.15).
  Image rectifiedPreview(const Image& image1, const Image& image2) const;
  /// Camera 1's rectified colour at the DepthFrame's pixels (downscaled), for a coloured cloud.
  Image rectifiedReference(const Image& image1) const;

  /// The output's intrinsics (rectified, downscaled) and pose.
  const CameraIntrinsics& intrinsics() const;
  const Pose& cameraToScene() const;
  /// Disparity search range in downscaled pixels: [min, min + num).
  int minDisparity() const;
  int numDisparities() const;
  const MatchOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// ASCII PCD (organised width × height, fields x y z rgb) of a frame's points in the scene frame
/// (camera_to_scene applied), NaN where there is no depth; `colour` (same size as the frame,
/// 3 channels) or empty. What `tableclear stereo match --out` writes; readCloud() reads it.
std::string pcdText(const DepthFrame& frame, const Image& colour);

}  // namespace tableclear::stereo

namespace tableclear::stereo {

/// How a measured depth frame compares with the exact one (evaluation of a depth source).
struct DepthComparison {
  int truth_pixels = 0;  ///< measured pixels whose ray sees something in the truth frame
  int covered = 0;       ///< … of which have a measured depth
  int table_pixels = 0;  ///< measured pixels whose truth is the table top (|z_scene| < 2 mm)
  int table_covered = 0;
  double median_error_m = std::numeric_limits<double>::quiet_NaN();  ///< |z − z_true|, all covered
  double p90_error_m = std::numeric_limits<double>::quiet_NaN();
  double table_median_error_m = std::numeric_limits<double>::quiet_NaN();  ///< table top only
  double table_p90_error_m = std::numeric_limits<double>::quiet_NaN();
  double coverage() const {
    return truth_pixels ? static_cast<double>(covered) / truth_pixels : 0.0;
  }
  double tableCoverage() const {
    return table_pixels ? static_cast<double>(table_covered) / table_pixels : 0.0;
  }
};

/// Compares `measured` with `truth` (exact depth, e.g. World::renderView) of a camera with the
/// same optical centre (a rotation between the two frames is allowed: the rectified and the
/// raw camera 1). Each measured pixel's ray is taken into the truth camera and the truth depth
/// is read at the nearest pixel; the error is the difference of the two depths along that ray,
/// in the truth camera's z. Pixels whose ray leaves the truth image are not counted.
DepthComparison compareDepth(const DepthFrame& measured, const DepthFrame& truth);

}  // namespace tableclear::stereo
