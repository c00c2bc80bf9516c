// Eye-to-hand calibration (hand_eye.hpp): chessboard detection with a colour-decided corner
// order, solvePnP per view, cv::calibrateRobotWorldHandEye and cv::calibrateHandEye, and the
// chain's reprojection error to choose between them.

#include "tableclear/calibration/hand_eye.hpp"
#include "require.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "tableclear/core/error.hpp"

namespace tableclear::calibration {
namespace {

using detail::kDeg;
using detail::require;

cv::Mat greyOf(const stereo::Image& image) {
  const int type = image.channels == 1 ? CV_8UC1 : CV_8UC3;
  cv::Mat wrapped(image.height, image.width, type, const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat out;
  if (image.channels == 3) {
    cv::cvtColor(wrapped, out, cv::COLOR_RGB2GRAY);
  } else {
    out = wrapped.clone();
  }
  return out;
}

/// Mean grey level of the quadrilateral's centre region (a few pixels round its centroid).
double meanAt(const cv::Mat& grey, const cv::Point2f& centre, float radius) {
  const int r = std::max(1, static_cast<int>(radius));
  const int u0 = std::clamp(static_cast<int>(std::lround(centre.x)) - r, 0, grey.cols - 1);
  const int v0 = std::clamp(static_cast<int>(std::lround(centre.y)) - r, 0, grey.rows - 1);
  const int u1 = std::clamp(static_cast<int>(std::lround(centre.x)) + r, 0, grey.cols - 1);
  const int v1 = std::clamp(static_cast<int>(std::lround(centre.y)) + r, 0, grey.rows - 1);
  return cv::mean(grey(cv::Range(v0, v1 + 1), cv::Range(u0, u1 + 1)))[0];
}

/// Corner (i, j) of the grid as found, under one of the four orders that keep the grid's shape.
cv::Point2f at(const std::vector<cv::Point2f>& c, int cols, int rows, int i, int j, int order) {
  if (order & 1) i = cols - 1 - i;
  if (order & 2) j = rows - 1 - j;
  return c[static_cast<size_t>(j * cols + i)];
}

/// The found corners in the board's order (hand_eye.hpp): right-handed as seen by the camera
/// (board z towards it) and the interior square between corners (0, 0) and (1, 1) black.
/// nullopt when no order satisfies both (a board seen from behind, or too blurred to tell).
std::optional<std::vector<cv::Point2f>> boardOrder(const cv::Mat& grey,
                                                   const std::vector<cv::Point2f>& found, int cols,
                                                   int rows) {
  for (int order = 0; order < 4; ++order) {
    const cv::Point2f c00 = at(found, cols, rows, 0, 0, order);
    const cv::Point2f dx = at(found, cols, rows, 1, 0, order) - c00;
    const cv::Point2f dy = at(found, cols, rows, 0, 1, order) - c00;
    // Board x right in the image ⇒ board y up (z towards the camera): dx × dy < 0 (v down).
    if (dx.x * dy.y - dx.y * dy.x >= 0) continue;
    const cv::Point2f c11 = at(found, cols, rows, 1, 1, order);
    const cv::Point2f c21 = at(found, cols, rows, 2, 1, order);
    const float radius = 0.15f * static_cast<float>(std::min(cv::norm(dx), cv::norm(dy)));
    const double first = meanAt(grey, 0.5f * (c00 + c11), radius);
    const double next = meanAt(grey, 0.5f * (dx + c00 + c21), radius);  // its neighbour along x
    if (first >= next) continue;  // the first square must be the darker of the two
    std::vector<cv::Point2f> out;
    out.reserve(found.size());
    for (int j = 0; j < rows; ++j) {
      for (int i = 0; i < cols; ++i) out.push_back(at(found, cols, rows, i, j, order));
    }
    return out;
  }
  return std::nullopt;
}

std::vector<cv::Point3f> boardPoints(const stereo::ChessboardOptions& b) {
  std::vector<cv::Point3f> p;
  for (int j = 0; j < b.rows; ++j) {
    for (int i = 0; i < b.cols; ++i) {
      p.emplace_back(static_cast<float>((i - 0.5 * (b.cols - 1)) * b.square_m),
                     static_cast<float>((j - 0.5 * (b.rows - 1)) * b.square_m), 0.0f);
    }
  }
  return p;
}

struct Camera {
  cv::Mat K;
  cv::Mat D;
};

cv::Mat toCv(const Eigen::Matrix3d& m) {
  cv::Mat out;
  cv::eigen2cv(m, out);
  return out;
}
cv::Mat toCv(const Eigen::Vector3d& v) {
  cv::Mat out;
  cv::eigen2cv(v, out);
  return out;
}
Pose poseOf(const cv::Mat& R, const cv::Mat& t) {
  Eigen::Matrix3d r;
  Eigen::Vector3d v;
  cv::cv2eigen(R, r);
  cv::cv2eigen(t, v);
  Pose p = Pose::Identity();
  p.linear() = r;
  p.translation() = v;
  return p;
}

/// One detected view: its corners (board order) and the board's pose in the camera (solvePnP).
struct Detection {
  std::vector<cv::Point2f> corners;
  Pose board_to_camera = Pose::Identity();
  double pnp_rms_px = 0.0;
};

double rmsPx(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b) {
  double s = 0.0;
  for (size_t k = 0; k < a.size(); ++k) s += std::pow(cv::norm(a[k] - b[k]), 2);
  return std::sqrt(s / static_cast<double>(std::max<size_t>(1, a.size())));
}

std::vector<cv::Point2f> project(const std::vector<cv::Point3f>& points, const Pose& board_to_cam,
                                 const Camera& cam) {
  cv::Mat rvec;
  cv::Rodrigues(toCv(Eigen::Matrix3d(board_to_cam.linear())), rvec);
  std::vector<cv::Point2f> out;
  cv::projectPoints(points, rvec, toCv(Eigen::Vector3d(board_to_cam.translation())), cam.K, cam.D,
                    out);
  return out;
}

std::optional<Detection> detect(const stereo::Image& image, const stereo::ChessboardOptions& b,
                                const Camera& cam, std::string* why) {
  const cv::Mat grey = greyOf(image);
  std::vector<cv::Point2f> found;
  if (!cv::findChessboardCorners(grey, cv::Size(b.cols, b.rows), found,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
    *why = "chessboard not found";
    return std::nullopt;
  }
  cv::cornerSubPix(grey, found, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  std::optional<std::vector<cv::Point2f>> ordered = boardOrder(grey, found, b.cols, b.rows);
  if (!ordered) {
    *why = "chessboard found, but its corner (0, 0) could not be told (seen from behind?)";
    return std::nullopt;
  }
  Detection d;
  d.corners = std::move(*ordered);
  const std::vector<cv::Point3f> points = boardPoints(b);
  cv::Mat rvec;
  cv::Mat tvec;
  if (!cv::solvePnP(points, d.corners, cam.K, cam.D, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE)) {
    *why = "no board pose (solvePnP failed)";
    return std::nullopt;
  }
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  d.board_to_camera = poseOf(R, tvec);
  d.pnp_rms_px = rmsPx(d.corners, project(points, d.board_to_camera, cam));
  return d;
}

double angleDeg(const Eigen::Matrix3d& r) { return Eigen::AngleAxisd(r).angle() / kDeg; }

/// Rotation average of poses' rotations (chordal mean, projected back on SO(3)) and their mean
/// translation.
Pose meanPose(const std::vector<Pose>& poses) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (const Pose& p : poses) {
    sum += p.linear();
    t += p.translation();
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d r = svd.matrixU() * svd.matrixV().transpose();
  if (r.determinant() < 0) {
    Eigen::Matrix3d u = svd.matrixU();
    u.col(2) = -u.col(2);
    r = u * svd.matrixV().transpose();
  }
  Pose out = Pose::Identity();
  out.linear() = r;
  out.translation() = t / static_cast<double>(poses.size());
  return out;
}

HandEyeCandidate solveRobotWorld(const std::vector<Pose>& tools,
                                 const std::vector<Detection>& det) {
  // OpenCV's A·X = Z·B for a camera on the gripper and a fixed "world" target; here the roles
  // swap: its "camera" is our board (on the gripper), its "world" our fixed camera. It wants
  // world→camera (our camera→board) and base→gripper (our inverted tool pose) and gives
  // base→world (our scene→camera) and gripper→camera (our gripper→board).
  std::vector<cv::Mat> r_w2c, t_w2c, r_b2g, t_b2g;
  for (size_t k = 0; k < tools.size(); ++k) {
    const Pose cam_to_board = det[k].board_to_camera.inverse();
    const Pose scene_to_gripper = tools[k].inverse();
    r_w2c.push_back(toCv(Eigen::Matrix3d(cam_to_board.linear())));
    t_w2c.push_back(toCv(Eigen::Vector3d(cam_to_board.translation())));
    r_b2g.push_back(toCv(Eigen::Matrix3d(scene_to_gripper.linear())));
    t_b2g.push_back(toCv(Eigen::Vector3d(scene_to_gripper.translation())));
  }
  cv::Mat r_b2w, t_b2w, r_g2c, t_g2c;
  cv::calibrateRobotWorldHandEye(r_w2c, t_w2c, r_b2g, t_b2g, r_b2w, t_b2w, r_g2c, t_g2c,
                                 cv::CALIB_ROBOT_WORLD_HAND_EYE_SHAH);
  HandEyeCandidate c;
  c.method = HandEyeMethod::kRobotWorld;
  c.camera_to_scene = poseOf(r_b2w, t_b2w).inverse();   // (scene → camera)⁻¹
  c.board_to_gripper = poseOf(r_g2c, t_g2c).inverse();  // (gripper → board)⁻¹
  return c;
}

HandEyeCandidate solveHandEye(const std::vector<Pose>& tools, const std::vector<Detection>& det) {
  // Eye-to-hand (OpenCV's documentation): pass base→gripper where gripper→base is asked for,
  // and the target→camera poses; the result is then camera→base.
  std::vector<cv::Mat> r_g2b, t_g2b, r_t2c, t_t2c;
  for (size_t k = 0; k < tools.size(); ++k) {
    const Pose scene_to_gripper = tools[k].inverse();
    r_g2b.push_back(toCv(Eigen::Matrix3d(scene_to_gripper.linear())));
    t_g2b.push_back(toCv(Eigen::Vector3d(scene_to_gripper.translation())));
    r_t2c.push_back(toCv(Eigen::Matrix3d(det[k].board_to_camera.linear())));
    t_t2c.push_back(toCv(Eigen::Vector3d(det[k].board_to_camera.translation())));
  }
  cv::Mat r_c2b, t_c2b;
  cv::calibrateHandEye(r_g2b, t_g2b, r_t2c, t_t2c, r_c2b, t_c2b, cv::CALIB_HAND_EYE_PARK);
  HandEyeCandidate c;
  c.method = HandEyeMethod::kHandEye;
  c.camera_to_scene = poseOf(r_c2b, t_c2b);
  // board→gripper of each view: gripper⁻¹ · camera · board→camera; their mean.
  std::vector<Pose> each;
  for (size_t k = 0; k < tools.size(); ++k)
    each.push_back(tools[k].inverse() * c.camera_to_scene * det[k].board_to_camera);
  c.board_to_gripper = meanPose(each);
  return c;
}

/// The board's pose in the camera that the chain predicts for view k.
Pose chain(const Pose& camera_to_scene, const Pose& tool, const Pose& board_to_gripper) {
  return camera_to_scene.inverse() * tool * board_to_gripper;
}

double chainRms(const HandEyeCandidate& c, const std::vector<Pose>& tools,
                const std::vector<Detection>& det, const std::vector<cv::Point3f>& points,
                const Camera& cam) {
  double s = 0.0;
  size_t n = 0;
  for (size_t k = 0; k < tools.size(); ++k) {
    const auto p = project(points, chain(c.camera_to_scene, tools[k], c.board_to_gripper), cam);
    const double r = rmsPx(det[k].corners, p);
    s += r * r * static_cast<double>(p.size());
    n += p.size();
  }
  return std::sqrt(s / static_cast<double>(std::max<size_t>(1, n)));
}

/// Every corner's reprojection residual (u, v per corner, view by view) of a candidate.
Eigen::VectorXd residuals(const HandEyeCandidate& c, const std::vector<Pose>& tools,
                          const std::vector<Detection>& det, const std::vector<cv::Point3f>& points,
                          const Camera& cam) {
  Eigen::VectorXd r(static_cast<Eigen::Index>(2 * points.size() * tools.size()));
  Eigen::Index i = 0;
  for (size_t k = 0; k < tools.size(); ++k) {
    const auto p = project(points, chain(c.camera_to_scene, tools[k], c.board_to_gripper), cam);
    for (size_t j = 0; j < p.size(); ++j) {
      r[i++] = p[j].x - det[k].corners[j].x;
      r[i++] = p[j].y - det[k].corners[j].y;
    }
  }
  return r;
}

/// The candidate moved by δ: camera_to_scene · exp(δ₀…₅), board_to_gripper · exp(δ₆…₁₁)
/// (rotation vector, then translation, in each pose's own frame).
HandEyeCandidate perturbed(const HandEyeCandidate& c, const Eigen::Matrix<double, 12, 1>& d) {
  auto step = [](const Eigen::Matrix<double, 6, 1>& v) {
    Pose p = Pose::Identity();
    const double angle = v.head<3>().norm();
    if (angle > 0) p.linear() = Eigen::AngleAxisd(angle, v.head<3>() / angle).toRotationMatrix();
    p.translation() = v.tail<3>();
    return p;
  };
  HandEyeCandidate out = c;
  out.camera_to_scene = c.camera_to_scene * step(d.head<6>());
  out.board_to_gripper = c.board_to_gripper * step(d.tail<6>());
  return out;
}

/// Levenberg–Marquardt on the chain's reprojection error over both poses (12 parameters,
/// forward-difference Jacobian), from the better solver's answer: the least-squares estimate in
/// the image, where the detector's noise is. Stops after 30 steps or when a step gains < 1e-9.
HandEyeCandidate refine(const HandEyeCandidate& start, const std::vector<Pose>& tools,
                        const std::vector<Detection>& det, const std::vector<cv::Point3f>& points,
                        const Camera& cam) {
  HandEyeCandidate c = start;
  Eigen::VectorXd r = residuals(c, tools, det, points, cam);
  double cost = r.squaredNorm();
  double lambda = 1e-3;
  const double h = 1e-5;  // projectPoints works in float: 1e-5 rad moves a corner ≈ 0.005 px
  for (int iter = 0; iter < 30; ++iter) {
    Eigen::MatrixXd J(r.size(), 12);
    for (int k = 0; k < 12; ++k) {
      Eigen::Matrix<double, 12, 1> d = Eigen::Matrix<double, 12, 1>::Zero();
      d[k] = h;
      J.col(k) = (residuals(perturbed(c, d), tools, det, points, cam) - r) / h;
    }
    const Eigen::Matrix<double, 12, 12> A = J.transpose() * J;
    const Eigen::Matrix<double, 12, 1> g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::Matrix<double, 12, 12> damped = A;
      damped.diagonal() *= 1.0 + lambda;
      const Eigen::Matrix<double, 12, 1> d = damped.ldlt().solve(-g);
      const HandEyeCandidate next = perturbed(c, d);
      const Eigen::VectorXd rn = residuals(next, tools, det, points, cam);
      if (rn.allFinite() && rn.squaredNorm() < cost) {
        const double gain = cost - rn.squaredNorm();
        c = next;
        r = rn;
        cost = rn.squaredNorm();
        lambda = std::max(1e-9, lambda / 10);
        improved = true;
        if (gain < 1e-9 * cost) return c;
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  return c;
}

Camera cameraOf(const stereo::CameraModel& camera) {
  require(camera.width > 0 && camera.height > 0,
          "hand-eye: the camera's width and height must be > 0", camera.width);
  require(std::isfinite(camera.K(0, 0)) && camera.K(0, 0) > 0,
          "hand-eye: the camera's fx must be finite and > 0", camera.K(0, 0));
  require(std::isfinite(camera.K(1, 1)) && camera.K(1, 1) > 0,
          "hand-eye: the camera's fy must be finite and > 0", camera.K(1, 1));
  require(camera.K.allFinite() && camera.distortion.allFinite(),
          "hand-eye: the camera's intrinsics and distortion must be finite", 0.0);
  Camera c;
  c.K = toCv(camera.K);
  cv::eigen2cv(Eigen::Matrix<double, 5, 1>(camera.distortion), c.D);
  return c;
}

void checkImages(const std::vector<stereo::Image>& images, const std::vector<Pose>& tools,
                 const stereo::CameraModel& camera) {
  if (images.size() != tools.size()) {
    throw InputError(ExitCode::kInvalidContent, "hand-eye: " + std::to_string(images.size()) +
                                                    " images but " + std::to_string(tools.size()) +
                                                    " tool poses: there must be one per image");
  }
  for (size_t k = 0; k < images.size(); ++k) {
    const stereo::Image& im = images[k];
    const bool ok = (im.channels == 1 || im.channels == 3) &&
                    im.data.size() == static_cast<size_t>(im.width) *
                                          static_cast<size_t>(im.height) *
                                          static_cast<size_t>(im.channels);
    if (!ok || im.width != camera.width || im.height != camera.height) {
      throw InputError(ExitCode::kInvalidContent,
                       "hand-eye: image " + std::to_string(k) + " is " + std::to_string(im.width) +
                           "x" + std::to_string(im.height) + ", the camera's intrinsics are for " +
                           std::to_string(camera.width) + "x" + std::to_string(camera.height));
    }
    if (!tools[k].matrix().allFinite() ||
        !(tools[k].linear().transpose() * tools[k].linear()).isIdentity(1e-6)) {
      throw InputError(ExitCode::kInvalidContent, "hand-eye: tool pose " + std::to_string(k) +
                                                      " is not a finite rigid transform");
    }
  }
}

/// Consistency of the kept candidate, per view and over all.
void score(HandEyeResult* r, const std::vector<Pose>& tools, const std::vector<Detection>& det,
           const std::vector<cv::Point3f>& points, const Camera& cam) {
  double st = 0.0;
  double sr = 0.0;
  for (size_t k = 0; k < r->used.size(); ++k) {
    HandEyeView& v = r->views[static_cast<size_t>(r->used[k])];
    const Pose predicted = chain(r->camera_to_scene, tools[k], r->board_to_gripper);
    v.reprojection_rms_px = rmsPx(det[k].corners, project(points, predicted, cam));
    const Pose diff = predicted.inverse() * det[k].board_to_camera;
    v.translation_error_mm = 1000.0 * diff.translation().norm();
    v.rotation_error_deg = angleDeg(diff.linear());
    st += v.translation_error_mm * v.translation_error_mm;
    sr += v.rotation_error_deg * v.rotation_error_deg;
  }
  const double n = static_cast<double>(std::max<size_t>(1, r->used.size()));
  r->translation_rms_mm = std::sqrt(st / n);
  r->rotation_rms_deg = std::sqrt(sr / n);
}

/// HandEyeOptions::max_reprojection_px, with the worst views named.
void checkAgreement(const HandEyeResult& r, const HandEyeOptions& options,
                    const std::vector<std::string>& names) {
  if (options.max_reprojection_px <= 0 || r.reprojection_rms_px <= options.max_reprojection_px)
    return;
  std::vector<int> worst = r.used;
  std::sort(worst.begin(), worst.end(), [&](int a, int b) {
    return r.views[static_cast<size_t>(a)].reprojection_rms_px >
           r.views[static_cast<size_t>(b)].reprojection_rms_px;
  });
  std::ostringstream s;
  s.precision(3);
  s << "hand-eye: the calibrated camera, gripper and board reproject the corners with "
    << r.reprojection_rms_px << " px RMS (limit " << options.max_reprojection_px
    << " px): the images and the tool poses do not agree. Worst views:";
  for (size_t k = 0; k < worst.size() && k < 3; ++k) {
    const auto i = static_cast<size_t>(worst[k]);
    s << (k ? ", " : " ") << (i < names.size() ? names[i] : "view " + std::to_string(i)) << " "
      << r.views[i].reprojection_rms_px << " px";
  }
  s << " (an image matched to the wrong pose? a pose recorded before the arm settled? a loose "
       "board?)";
  throw InputError(ExitCode::kInvalidContent, s.str());
}

}  // namespace

const char* handEyeMethodName(HandEyeMethod method) {
  switch (method) {
    case HandEyeMethod::kAuto:
      return "auto";
    case HandEyeMethod::kRobotWorld:
      return "robot-world";
    case HandEyeMethod::kHandEye:
      return "hand-eye";
  }
  return "?";
}

HandEyeMethod handEyeMethodFromName(const std::string& name) {
  for (HandEyeMethod m :
       {HandEyeMethod::kAuto, HandEyeMethod::kRobotWorld, HandEyeMethod::kHandEye})
    if (name == handEyeMethodName(m)) return m;
  throw InvalidArgument("hand-eye method '" + name + "': expected auto, robot-world or hand-eye");
}

void HandEyeOptions::validate() const {
  board.validate();
  require(board.cols >= 3 && board.rows >= 3,
          "HandEyeOptions::board: at least 3 inner corners each way",
          std::min(board.cols, board.rows));
  if ((board.cols + board.rows) % 2 == 0) {
    throw InvalidArgument(
        "HandEyeOptions::board: " + std::to_string(board.cols) + "x" + std::to_string(board.rows) +
        " inner corners look the same turned by 180 degrees; use a board whose inner-corner "
        "counts have an odd sum (e.g. 7x6, 9x6)");
  }
  require(min_views >= 3, "HandEyeOptions::min_views must be >= 3", min_views);
  require(std::isfinite(min_rotation_deg) && min_rotation_deg > 0 && min_rotation_deg < 90,
          "HandEyeOptions::min_rotation_deg must be in (0, 90)", min_rotation_deg);
  require(std::isfinite(min_axis_angle_deg) && min_axis_angle_deg > 0 && min_axis_angle_deg < 90,
          "HandEyeOptions::min_axis_angle_deg must be in (0, 90)", min_axis_angle_deg);
  require(!std::isnan(max_reprojection_px), "HandEyeOptions::max_reprojection_px must be a number",
          max_reprojection_px);
}

std::string rotationDegeneracy(const std::vector<Pose>& tools, const HandEyeOptions& options) {
  // Relative rotations between every pair of views (in the first view's gripper frame, where
  // a rotation about a fixed gripper axis has one axis for all pairs).
  std::vector<Eigen::Vector3d> axes;
  for (size_t a = 0; a < tools.size(); ++a) {
    for (size_t b = a + 1; b < tools.size(); ++b) {
      const Eigen::AngleAxisd rel(
          Eigen::Matrix3d(tools[a].linear().transpose() * tools[b].linear()));
      if (rel.angle() < options.min_rotation_deg * kDeg) continue;
      axes.push_back(rel.axis());
    }
  }
  if (axes.empty()) {
    return "the gripper does not rotate between the views (by more than " +
           std::to_string(options.min_rotation_deg) +
           " degrees): pure translations cannot calibrate a camera to a robot; turn the gripper "
           "about at least two different axes";
  }
  const double sin_min = std::sin(options.min_axis_angle_deg * kDeg);
  for (size_t a = 0; a < axes.size(); ++a) {
    for (size_t b = a + 1; b < axes.size(); ++b) {
      if (axes[a].cross(axes[b]).norm() >= sin_min) return "";
    }
  }
  return "the gripper rotates about one axis only between the views: turn it about at least two "
         "non-parallel axes (tilt the board as well as spinning it)";
}

HandEyeResult calibrateHandEye(const std::vector<stereo::Image>& images,
                               const std::vector<Pose>& gripper_to_scene,
                               const stereo::CameraModel& camera, const HandEyeOptions& options,
                               const std::vector<std::string>& view_names) {
  options.validate();
  const Camera cam = cameraOf(camera);
  checkImages(images, gripper_to_scene, camera);
  HandEyeResult r;
  std::vector<Detection> det;
  std::vector<Pose> tools;
  for (size_t k = 0; k < images.size(); ++k) {
    HandEyeView v;
    std::optional<Detection> d;
    try {
      d = detect(images[k], options.board, cam, &v.reason);
    } catch (const cv::Exception& e) {
      v.reason = std::string("OpenCV failed on the image: ") + e.what();
    }
    if (d) {
      v.used = true;
      v.pnp_rms_px = d->pnp_rms_px;
      det.push_back(std::move(*d));
      tools.push_back(gripper_to_scene[k]);
      r.used.push_back(static_cast<int>(k));
    } else {
      r.rejected.push_back(static_cast<int>(k));
    }
    r.views.push_back(v);
  }
  if (static_cast<int>(det.size()) < options.min_views) {
    throw InputError(ExitCode::kInvalidContent,
                     "hand-eye: the chessboard (" + std::to_string(options.board.cols) + "x" +
                         std::to_string(options.board.rows) + " inner corners) was found in " +
                         std::to_string(det.size()) + " of " + std::to_string(images.size()) +
                         " images; at least " + std::to_string(options.min_views) + " are needed");
  }
  if (const std::string why = rotationDegeneracy(tools, options); !why.empty())
    throw InputError(ExitCode::kInvalidContent, "hand-eye: " + why);

  const std::vector<cv::Point3f> points = boardPoints(options.board);
  try {
    if (options.method != HandEyeMethod::kHandEye)
      r.candidates.push_back(solveRobotWorld(tools, det));
    if (options.method != HandEyeMethod::kRobotWorld)
      r.candidates.push_back(solveHandEye(tools, det));
  } catch (const cv::Exception& e) {
    throw InputError(ExitCode::kInvalidContent,
                     std::string("hand-eye: OpenCV's solver failed on these views: ") + e.what());
  }
  size_t best = 0;
  for (size_t k = 0; k < r.candidates.size(); ++k) {
    HandEyeCandidate& c = r.candidates[k];
    const bool finite =
        c.camera_to_scene.matrix().allFinite() && c.board_to_gripper.matrix().allFinite();
    c.reprojection_rms_px =
        finite ? chainRms(c, tools, det, points, cam) : std::numeric_limits<double>::infinity();
    if (!std::isfinite(c.reprojection_rms_px))
      c.reprojection_rms_px = std::numeric_limits<double>::infinity();
    if (c.reprojection_rms_px < r.candidates[best].reprojection_rms_px) best = k;
  }
  if (!std::isfinite(r.candidates[best].reprojection_rms_px)) {
    throw InputError(ExitCode::kInvalidContent,
                     "hand-eye: no solver gave a finite camera pose from these views");
  }
  HandEyeCandidate kept = r.candidates[best];
  if (options.refine) {
    HandEyeCandidate refined = refine(kept, tools, det, points, cam);
    refined.reprojection_rms_px = chainRms(refined, tools, det, points, cam);
    if (refined.reprojection_rms_px < kept.reprojection_rms_px) {
      kept = refined;
      r.refined = true;
    }
  }
  r.method = kept.method;
  r.camera_to_scene = kept.camera_to_scene;
  r.board_to_gripper = kept.board_to_gripper;
  r.reprojection_rms_px = kept.reprojection_rms_px;
  score(&r, tools, det, points, cam);
  checkAgreement(r, options, view_names);
  return r;
}

}  // namespace tableclear::calibration
