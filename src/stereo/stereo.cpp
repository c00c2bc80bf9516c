#include "tableclear/stereo/stereo.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "storage_layout.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/core/stopwatch.hpp"

namespace tableclear::stereo {
namespace {

template <typename T>
void require(bool ok, const std::string& what, T value) {
  if (!ok) {
    std::ostringstream s;
    s.imbue(std::locale::classic());
    s << what << ", got " << value;
    throw InvalidArgument(s.str());
  }
}

/// Our Image (r, g, b or grey) as an OpenCV Mat (b, g, r or grey), copied.
cv::Mat toMat(const Image& image) {
  if (image.empty()) return {};
  const int type = image.channels == 1 ? CV_8UC1 : CV_8UC3;
  cv::Mat wrapped(image.height, image.width, type, const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat out;
  if (image.channels == 3) {
    cv::cvtColor(wrapped, out, cv::COLOR_RGB2BGR);
  } else {
    out = wrapped.clone();
  }
  return out;
}

Image fromMat(const cv::Mat& mat) {
  Image out;
  cv::Mat rgb;
  if (mat.channels() == 3) {
    cv::cvtColor(mat, rgb, cv::COLOR_BGR2RGB);
  } else {
    rgb = mat;
  }
  if (!rgb.isContinuous()) rgb = rgb.clone();
  out.width = rgb.cols;
  out.height = rgb.rows;
  out.channels = rgb.channels();
  out.data.assign(rgb.data, rgb.data + rgb.total() * rgb.elemSize());
  return out;
}

cv::Mat grey(const Image& image) {
  cv::Mat m = toMat(image);
  if (m.channels() == 3) cv::cvtColor(m, m, cv::COLOR_BGR2GRAY);
  return m;
}

void checkImage(const Image& image, const std::string& what) {
  if (!(image.width > 0 && image.height > 0 && (image.channels == 1 || image.channels == 3) &&
        image.data.size() == static_cast<size_t>(image.width) * static_cast<size_t>(image.height) *
                                 static_cast<size_t>(image.channels))) {
    throw InvalidArgument(what + ": not a valid 1- or 3-channel image (" +
                          std::to_string(image.width) + "x" + std::to_string(image.height) + "x" +
                          std::to_string(image.channels) + ", " +
                          std::to_string(image.data.size()) + " bytes)");
  }
}

cv::Mat eigenToMat(const Eigen::MatrixXd& m) {
  cv::Mat out(static_cast<int>(m.rows()), static_cast<int>(m.cols()), CV_64F);
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) out.at<double>(r, c) = m(r, c);
  return out;
}

Eigen::MatrixXd matToEigen(const cv::Mat& m) {
  cv::Mat d;
  m.convertTo(d, CV_64F);
  Eigen::MatrixXd out(d.rows, d.cols);
  for (int r = 0; r < d.rows; ++r)
    for (int c = 0; c < d.cols; ++c) out(r, c) = d.at<double>(r, c);
  return out;
}

/// Corner order made canonical (see calibrate()): among the board's symmetries (4 flips, and
/// the transposes for a square board), the one whose rows run most nearly along image +x and
/// columns along +y.
std::vector<cv::Point2f> canonicalCorners(const std::vector<cv::Point2f>& c, int cols, int rows) {
  std::vector<cv::Point2f> best;
  double best_score = -1e9;
  for (int t = 0; t < (cols == rows ? 2 : 1); ++t) {
    for (int fi = 0; fi < 2; ++fi) {
      for (int fj = 0; fj < 2; ++fj) {
        std::vector<cv::Point2f> out(c.size());
        for (int j = 0; j < rows; ++j) {
          for (int i = 0; i < cols; ++i) {
            int a = t ? j : i;
            int b = t ? i : j;
            if (fi) a = cols - 1 - a;
            if (fj) b = rows - 1 - b;
            out[static_cast<size_t>(j * cols + i)] = c[static_cast<size_t>(b * cols + a)];
          }
        }
        const cv::Point2f drow = out[static_cast<size_t>(cols - 1)] - out[0];
        const cv::Point2f dcol = out[static_cast<size_t>((rows - 1) * cols)] - out[0];
        const double score = drow.x / (cv::norm(drow) + 1e-9) + dcol.y / (cv::norm(dcol) + 1e-9);
        if (score > best_score) {
          best_score = score;
          best = std::move(out);
        }
      }
    }
  }
  return best;
}

bool findCorners(const cv::Mat& grey_image, const ChessboardOptions& board,
                 std::vector<cv::Point2f>* corners) {
  const cv::Size pattern(board.cols, board.rows);
  if (!cv::findChessboardCorners(grey_image, pattern, *corners,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
    return false;
  }
  cv::cornerSubPix(grey_image, *corners, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  *corners = canonicalCorners(*corners, board.cols, board.rows);
  return true;
}

CameraModel cameraModel(const cv::Mat& K, const cv::Mat& D, cv::Size size, double rms) {
  CameraModel m;
  m.width = size.width;
  m.height = size.height;
  m.K = matToEigen(K);
  const Eigen::MatrixXd d = matToEigen(D.reshape(1, 1));
  for (int k = 0; k < 5 && k < d.cols(); ++k) m.distortion[k] = d(0, k);
  m.rms_px = rms;
  return m;
}

std::string fileStorageText(const std::function<void(cv::FileStorage&)>& write) {
  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  write(fs);
  return fs.releaseAndGetString();
}

/// A calibration or matcher file larger than this is refused unread (ours are ~2 kB).
constexpr std::uintmax_t kMaxStorageBytes = 16u << 20;

constexpr const char* kCalibrationFormat = "tableclear-stereo-calibration/1";

/// Opens FileStorage text (YAML or XML) read from `path`; errors name the file.
cv::FileStorage openStorage(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::file_size(path, ec) > kMaxStorageBytes && !ec) {
    throw InputError(ExitCode::kMalformedFile, path + ": larger than " +
                                                   std::to_string(kMaxStorageBytes >> 20) +
                                                   " MiB, too large for a calibration file");
  }
  const std::string text = readTextFile(path);  // kFileNotFound
  // OpenCV writes these files in ASCII, and its YAML parser can spin for minutes on a few
  // hundred bytes with non-ASCII ones among "- " entries, valid UTF-8 or not (found by
  // fuzz/fuzz_calibration.cpp: fuzz/regressions/calibration/non_ascii_dashes_hang_opencv.yaml).
  const auto not_ascii = std::find_if(text.begin(), text.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u >= 0x80 || (u < 0x20 && c != '\n' && c != '\r' && c != '\t');
  });
  if (not_ascii != text.end()) {
    const auto at = static_cast<std::size_t>(not_ascii - text.begin());
    const auto line = 1 + std::count(text.begin(), not_ascii, '\n');
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02x",
                  static_cast<unsigned>(static_cast<unsigned char>(*not_ascii)));
    throw InputError(ExitCode::kMalformedFile,
                     path + ":" + std::to_string(line) + ": byte " + std::to_string(at) + " (" +
                         hex +
                         ") is not printable ASCII: a calibration file is ASCII text, as "
                         "OpenCV writes it");
  }
  // Nesting first (its message is the clearer one for 100k brackets), then the layout.
  if (detail::storageDepth(text) > detail::kMaxStorageDepth) {
    throw InputError(
        ExitCode::kMalformedFile,
        path + ": nested more than " + std::to_string(detail::kMaxStorageDepth) + " levels deep");
  }
  if (const std::string problem = detail::yamlLayoutProblem(text); !problem.empty()) {
    throw InputError(ExitCode::kMalformedFile,
                     path + ": " + problem + ": not a file laid out as OpenCV writes it");
  }
  cv::FileStorage fs;
  try {
    fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const cv::Exception& e) {
    throw InputError(ExitCode::kMalformedFile,
                     path + ": not an OpenCV YAML/XML file (" + e.err + ")");
  } catch (const std::length_error&) {
    // OpenCV's parser makes a string of a length read from the file: found by
    // fuzz/fuzz_calibration.cpp (fuzz/regressions/calibration/string_length_error.yaml).
    throw InputError(ExitCode::kMalformedFile, path + ": not an OpenCV YAML/XML file");
  }
  if (!fs.isOpened())
    throw InputError(ExitCode::kMalformedFile, path + ": not an OpenCV YAML/XML file");
  // Every key is looked up with fs[key], which asserts (a cv::Exception, an internal error) when
  // the top level is a sequence or a scalar ("- a: 1"): found by fuzz/fuzz_calibration.cpp.
  if (!fs.root().isMap()) {
    throw InputError(ExitCode::kInvalidContent, path + ": the top level is not a map of keys");
  }
  return fs;
}

cv::Mat readMat(const cv::FileStorage& fs, const std::string& path, const char* key, int rows,
                int cols) {
  cv::Mat m;
  try {
    // OpenCV allocates what `rows` and `cols` say before it reads `data` (48 GB for a `rows`
    // that is not a number: found by fuzz/fuzz_calibration.cpp); every matrix here is small.
    const cv::FileNode node = fs[key];
    if (node.isMap()) {
      for (const char* dim : {"rows", "cols"}) {
        const cv::FileNode n = node[dim];
        if (!n.isInt() || static_cast<int>(n) < 0 || static_cast<int>(n) > 16) {
          throw InputError(ExitCode::kInvalidContent, path + ": key '" + key + "': '" + dim +
                                                          "' must be an integer in [0, 16]");
        }
      }
    }
    node >> m;
  } catch (const cv::Exception& e) {
    throw InputError(ExitCode::kInvalidContent,
                     path + ": key '" + key + "' is not a matrix (" + e.err + ")");
  }
  if (m.empty())
    throw InputError(ExitCode::kInvalidContent, path + ": key '" + key + "' is missing");
  if (m.total() != static_cast<size_t>(rows * cols) || m.channels() != 1) {
    throw InputError(ExitCode::kInvalidContent, path + ": key '" + key + "' must be a " +
                                                    std::to_string(rows) + "x" +
                                                    std::to_string(cols) + " matrix");
  }
  m = m.reshape(1, rows);
  cv::Mat d;
  m.convertTo(d, CV_64F);
  if (!cv::checkRange(d))
    throw InputError(ExitCode::kInvalidContent, path + ": key '" + key + "' is not finite");
  return d;
}

int readInt(const cv::FileStorage& fs, const std::string& path, const char* key, int lo, int hi) {
  const cv::FileNode n = fs[key];
  if (n.empty() || !n.isInt()) {
    throw InputError(ExitCode::kInvalidContent,
                     path + ": key '" + key + "' is missing or not an integer");
  }
  const int v = static_cast<int>(n);  // an integer node holds an int
  if (v < lo || v > hi) {
    throw InputError(ExitCode::kInvalidContent, path + ": key '" + key + "' must be in [" +
                                                    std::to_string(lo) + ", " + std::to_string(hi) +
                                                    "], got " + std::to_string(v));
  }
  return v;
}

double readReal(const cv::FileStorage& fs, const std::string& path, const char* key,
                double fallback) {
  const cv::FileNode n = fs[key];
  if (n.empty()) return fallback;
  if (!n.isReal() && !n.isInt())
    throw InputError(ExitCode::kInvalidContent, path + ": key '" + key + "' is not a number");
  return static_cast<double>(n);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Images

Image readImage(const std::string& path) {
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw InputError(ExitCode::kFileNotFound, "cannot read image " + path);
  }
  cv::Mat m;
  try {
    m = cv::imread(path, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    throw InputError(ExitCode::kMalformedFile, path + ": not a readable image (" + e.err + ")");
  }
  if (m.empty()) throw InputError(ExitCode::kMalformedFile, path + ": not a readable image");
  return fromMat(m);
}

void writePng(const std::string& path, const Image& image) {
  checkImage(image, "writePng(" + path + ")");
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", toMat(image), bytes)) {
    throw InputError(ExitCode::kOutputError, "cannot encode " + path + " as PNG");
  }
  writeFileAtomically(path, std::string(bytes.begin(), bytes.end()));
}

// ---------------------------------------------------------------------------------------------
// Calibration

void ChessboardOptions::validate() const {
  require(cols >= 2 && cols <= 40, "ChessboardOptions::cols (inner corners) must be in [2, 40]",
          cols);
  require(rows >= 2 && rows <= 40, "ChessboardOptions::rows (inner corners) must be in [2, 40]",
          rows);
  require(std::isfinite(square_m) && square_m > 0 && square_m <= 1.0,
          "ChessboardOptions::square_m must be in (0, 1] m", square_m);
}

void CalibrationOptions::validate() const {
  board.validate();
  require(min_views >= 3, "CalibrationOptions::min_views must be >= 3", min_views);
}

const char* calibrationStatusName(CalibrationStatus status) {
  switch (status) {
    case CalibrationStatus::kOk:
      return "ok";
    case CalibrationStatus::kTooFewViews:
      return "too_few_views";
    case CalibrationStatus::kSizeMismatch:
      return "size_mismatch";
  }
  return "?";
}

CalibrationResult calibrate(const std::vector<Image>& images1, const std::vector<Image>& images2,
                            const CalibrationOptions& options) {
  options.validate();
  CalibrationResult result;
  if (images1.size() != images2.size()) {
    result.status = CalibrationStatus::kSizeMismatch;
    result.message = "camera 1 has " + std::to_string(images1.size()) + " images, camera 2 " +
                     std::to_string(images2.size()) + ": pairs must match";
    return result;
  }
  if (images1.empty()) {
    result.status = CalibrationStatus::kTooFewViews;
    result.message = "no images";
    return result;
  }
  const cv::Size size1(images1.front().width, images1.front().height);
  const cv::Size size2(images2.front().width, images2.front().height);
  for (size_t k = 0; k < images1.size(); ++k) {
    checkImage(images1[k], "camera 1 image " + std::to_string(k));
    checkImage(images2[k], "camera 2 image " + std::to_string(k));
    if (cv::Size(images1[k].width, images1[k].height) != size1 ||
        cv::Size(images2[k].width, images2[k].height) != size2) {
      result.status = CalibrationStatus::kSizeMismatch;
      result.message = "image pair " + std::to_string(k) + " differs in size from the first pair";
      return result;
    }
  }

  const ChessboardOptions& b = options.board;
  std::vector<cv::Point3f> board_points;
  for (int j = 0; j < b.rows; ++j)
    for (int i = 0; i < b.cols; ++i)
      board_points.emplace_back(static_cast<float>(i * b.square_m),
                                static_cast<float>(j * b.square_m), 0.0f);

  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> points1;
  std::vector<std::vector<cv::Point2f>> points2;
  for (size_t k = 0; k < images1.size(); ++k) {
    std::vector<cv::Point2f> c1;
    std::vector<cv::Point2f> c2;
    if (!findCorners(grey(images1[k]), b, &c1) || !findCorners(grey(images2[k]), b, &c2)) {
      result.skipped.push_back(static_cast<int>(k));
      continue;
    }
    result.used.push_back(static_cast<int>(k));
    object_points.push_back(board_points);
    points1.push_back(std::move(c1));
    points2.push_back(std::move(c2));
  }
  if (static_cast<int>(result.used.size()) < options.min_views) {
    result.status = CalibrationStatus::kTooFewViews;
    result.message = "the " + std::to_string(b.cols) + "x" + std::to_string(b.rows) +
                     " board was found in both images of " + std::to_string(result.used.size()) +
                     " pairs out of " + std::to_string(images1.size()) + "; at least " +
                     std::to_string(options.min_views) + " are needed";
    return result;
  }

  const int flags =
      options.simple_distortion ? (cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_FIX_K3) : 0;
  const cv::TermCriteria criteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 200, 1e-9);
  cv::Mat K1;
  cv::Mat D1;
  cv::Mat K2;
  cv::Mat D2;
  std::vector<cv::Mat> rv;
  std::vector<cv::Mat> tv;
  const double rms1 =
      cv::calibrateCamera(object_points, points1, size1, K1, D1, rv, tv, flags, criteria);
  const double rms2 =
      cv::calibrateCamera(object_points, points2, size2, K2, D2, rv, tv, flags, criteria);
  cv::Mat R;
  cv::Mat T;
  cv::Mat E;
  cv::Mat F;
  const double rms = cv::stereoCalibrate(object_points, points1, points2, K1, D1, K2, D2, size1, R,
                                         T, E, F, cv::CALIB_FIX_INTRINSIC, criteria);
  StereoCalibration& c = result.calibration;
  c.camera1 = cameraModel(K1, D1, size1, rms1);
  c.camera2 = cameraModel(K2, D2, size2, rms2);
  c.R = matToEigen(R);
  c.T = matToEigen(T);
  c.rms_px = rms;
  c.views = static_cast<int>(result.used.size());
  result.message = "calibrated from " + std::to_string(c.views) + " pairs";
  return result;
}

void saveCalibration(const StereoCalibration& c, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InputError(ExitCode::kOutputError, "cannot create the calibration folder " + dir);
  }
  const std::string text = fileStorageText([&](cv::FileStorage& fs) {
    fs << "format" << kCalibrationFormat;
    fs << "image_width_1" << c.camera1.width << "image_height_1" << c.camera1.height;
    fs << "image_width_2" << c.camera2.width << "image_height_2" << c.camera2.height;
    fs << "K1" << eigenToMat(c.camera1.K) << "D1" << eigenToMat(c.camera1.distortion.transpose());
    fs << "K2" << eigenToMat(c.camera2.K) << "D2" << eigenToMat(c.camera2.distortion.transpose());
    fs << "R" << eigenToMat(c.R) << "T" << eigenToMat(c.T);
    fs << "rms_1_px" << c.camera1.rms_px << "rms_2_px" << c.camera2.rms_px << "rms_stereo_px"
       << c.rms_px;
    fs << "views" << c.views << "baseline_m" << c.baselineM();
    fs << "camera1_to_scene" << eigenToMat(c.camera1_to_scene.matrix());
  });
  writeFileAtomically((std::filesystem::path(dir) / "calibration.yaml").string(), text);
}

StereoCalibration loadCalibration(const std::string& dir_or_file) {
  std::string path = dir_or_file;
  if (std::filesystem::is_directory(path))
    path = (std::filesystem::path(path) / "calibration.yaml").string();
  cv::FileStorage fs = openStorage(path);
  const cv::FileNode format = fs["format"];
  if (!format.empty() &&
      (!format.isString() || static_cast<std::string>(format) != kCalibrationFormat)) {
    throw InputError(ExitCode::kInvalidContent,
                     path + ": key 'format' must be \"" + std::string(kCalibrationFormat) + "\"");
  }
  StereoCalibration c;
  c.camera1.width = readInt(fs, path, "image_width_1", 1, 100000);
  c.camera1.height = readInt(fs, path, "image_height_1", 1, 100000);
  c.camera2.width = readInt(fs, path, "image_width_2", 1, 100000);
  c.camera2.height = readInt(fs, path, "image_height_2", 1, 100000);
  c.camera1.K = matToEigen(readMat(fs, path, "K1", 3, 3));
  c.camera2.K = matToEigen(readMat(fs, path, "K2", 3, 3));
  c.camera1.distortion = matToEigen(readMat(fs, path, "D1", 5, 1));
  c.camera2.distortion = matToEigen(readMat(fs, path, "D2", 5, 1));
  c.R = matToEigen(readMat(fs, path, "R", 3, 3));
  c.T = matToEigen(readMat(fs, path, "T", 3, 1));
  c.camera1.rms_px = readReal(fs, path, "rms_1_px", 0.0);
  c.camera2.rms_px = readReal(fs, path, "rms_2_px", 0.0);
  c.rms_px = readReal(fs, path, "rms_stereo_px", 0.0);
  // A range check before the cast: views: 1e300 as an int is undefined behaviour.
  const double views = readReal(fs, path, "views", 0.0);
  if (!(views >= 0 && views <= 1e6)) {
    throw InputError(ExitCode::kInvalidContent, path + ": key 'views' must be in [0, 1000000]");
  }
  c.views = static_cast<int>(views);
  if (!fs["camera1_to_scene"].empty()) {
    c.camera1_to_scene.matrix() = matToEigen(readMat(fs, path, "camera1_to_scene", 4, 4));
  }
  for (const CameraModel* m : {&c.camera1, &c.camera2}) {
    if (!(m->K(0, 0) > 0 && m->K(1, 1) > 0)) {
      throw InputError(ExitCode::kInvalidContent,
                       path + ": K1/K2 must have positive focal lengths");
    }
  }
  if (!((c.R.transpose() * c.R - Eigen::Matrix3d::Identity()).norm() < 1e-4 &&
        c.R.determinant() > 0)) {
    throw InputError(ExitCode::kInvalidContent, path + ": key 'R' is not a rotation matrix");
  }
  if (!(c.T.norm() > 1e-6))
    throw InputError(ExitCode::kInvalidContent, path + ": key 'T' is zero: no baseline");
  return c;
}

// ---------------------------------------------------------------------------------------------
// Matching

const char* algorithmName(Algorithm algorithm) {
  return algorithm == Algorithm::kBm ? "bm" : "sgbm";
}

Algorithm algorithmFromName(const std::string& name) {
  if (name == "sgbm") return Algorithm::kSgbm;
  if (name == "bm") return Algorithm::kBm;
  throw InvalidArgument("stereo algorithm must be 'sgbm' or 'bm', got '" + name + "'");
}

void MatchOptions::validate() const {
  require(downscale >= 1 && downscale <= 16, "MatchOptions::downscale must be in [1, 16]",
          downscale);
  require(std::isfinite(min_depth_m) && min_depth_m > 0, "MatchOptions::min_depth_m must be > 0",
          min_depth_m);
  require(std::isfinite(max_depth_m) && max_depth_m > min_depth_m,
          "MatchOptions::max_depth_m must exceed min_depth_m", max_depth_m);
  require(block_size >= 1 && block_size <= 51 && block_size % 2 == 1,
          "MatchOptions::block_size must be odd, in [1, 51]", block_size);
  require(algorithm != Algorithm::kBm || block_size >= 5,
          "MatchOptions::block_size must be >= 5 for BM", block_size);
  require(uniqueness >= 0 && uniqueness <= 100, "MatchOptions::uniqueness must be in [0, 100]",
          uniqueness);
  require(speckle_window >= 0, "MatchOptions::speckle_window must be >= 0", speckle_window);
  require(speckle_range >= 0, "MatchOptions::speckle_range must be >= 0", speckle_range);
  require(texture_threshold >= 0, "MatchOptions::texture_threshold must be >= 0",
          texture_threshold);
  require(p1 >= 0 && p2 > p1, "MatchOptions::p2 must exceed p1 (>= 0)", p2);
}

void saveMatchOptions(const MatchOptions& o, const std::string& path) {
  const std::string text = fileStorageText([&](cv::FileStorage& fs) {
    fs << "format"
       << "tableclear-stereo-matcher/1";
    fs << "algorithm" << algorithmName(o.algorithm) << "downscale" << o.downscale;
    fs << "min_depth_m" << o.min_depth_m << "max_depth_m" << o.max_depth_m << "block_size"
       << o.block_size;
    fs << "uniqueness" << o.uniqueness << "speckle_window" << o.speckle_window << "speckle_range"
       << o.speckle_range;
    fs << "texture_threshold" << o.texture_threshold << "p1" << o.p1 << "p2" << o.p2;
  });
  writeFileAtomically(path, text);
}

MatchOptions loadMatchOptions(const std::string& path) {
  cv::FileStorage fs = openStorage(path);
  MatchOptions o;
  if (!fs["algorithm"].empty()) {
    try {
      o.algorithm = algorithmFromName(static_cast<std::string>(fs["algorithm"]));
    } catch (const InvalidArgument& e) {
      throw InputError(ExitCode::kInvalidContent, path + ": " + e.what());
    }
  }
  auto opt_int = [&](const char* key, int* v, int lo, int hi) {
    if (!fs[key].empty()) *v = readInt(fs, path, key, lo, hi);
  };
  opt_int("downscale", &o.downscale, 1, 16);
  opt_int("block_size", &o.block_size, 1, 51);
  opt_int("uniqueness", &o.uniqueness, 0, 100);
  opt_int("speckle_window", &o.speckle_window, 0, 100000);
  opt_int("speckle_range", &o.speckle_range, 0, 1000);
  opt_int("texture_threshold", &o.texture_threshold, 0, 100000);
  opt_int("p1", &o.p1, 0, 100000);
  opt_int("p2", &o.p2, 0, 100000);
  o.min_depth_m = readReal(fs, path, "min_depth_m", o.min_depth_m);
  o.max_depth_m = readReal(fs, path, "max_depth_m", o.max_depth_m);
  try {
    o.validate();
  } catch (const InvalidArgument& e) {
    throw InputError(ExitCode::kInvalidContent, path + ": " + e.what());
  }
  return o;
}

struct StereoMatcher::Impl {
  MatchOptions options;
  StereoCalibration calibration;
  cv::Size size;  ///< input (full) size
  cv::Mat map1x, map1y, map2x, map2y;
  /// How rectified images are turned so that matching runs along rows with positive disparity:
  /// 0 as they are, 1 mirrored left–right, 2 rotated 90° counter-clockwise, 3 clockwise.
  int turn = 0;
  double focal_px = 0.0;  ///< rectified, full size
  double baseline_m = 0.0;
  int min_disparity = 0;  ///< downscaled pixels
  int num_disparities = 16;
  CameraIntrinsics intrinsics;  ///< output (rectified, downscaled)
  Pose camera_to_scene = Pose::Identity();
  cv::Size small;  ///< downscaled size

  cv::Mat rectify(const Image& image, bool second) const {
    cv::Mat out;
    cv::remap(toMat(image), out, second ? map2x : map1x, second ? map2y : map1y, cv::INTER_LINEAR);
    return out;
  }
  cv::Mat shrink(const cv::Mat& m) const {
    if (options.downscale == 1) return m;
    cv::Mat out;
    cv::resize(m, out, small, 0, 0, cv::INTER_AREA);
    return out;
  }
  cv::Mat turnForMatching(const cv::Mat& m) const {
    cv::Mat out;
    switch (turn) {
      case 1:
        cv::flip(m, out, 1);
        return out;
      case 2:
        cv::rotate(m, out, cv::ROTATE_90_COUNTERCLOCKWISE);
        return out;
      case 3:
        cv::rotate(m, out, cv::ROTATE_90_CLOCKWISE);
        return out;
      default:
        return m;
    }
  }
  cv::Mat turnBack(const cv::Mat& m) const {
    cv::Mat out;
    switch (turn) {
      case 1:
        cv::flip(m, out, 1);
        return out;
      case 2:
        cv::rotate(m, out, cv::ROTATE_90_CLOCKWISE);
        return out;
      case 3:
        cv::rotate(m, out, cv::ROTATE_90_COUNTERCLOCKWISE);
        return out;
      default:
        return m;
    }
  }
};

StereoMatcher::StereoMatcher(const StereoCalibration& calibration, const MatchOptions& options)
    : impl_(std::make_unique<Impl>()) {
  options.validate();
  Impl& m = *impl_;
  m.options = options;
  m.calibration = calibration;
  require(calibration.T.allFinite() && calibration.T.norm() > 1e-6,
          "StereoMatcher: the calibration has no baseline", calibration.T.norm());
  require(calibration.camera1.width == calibration.camera2.width &&
              calibration.camera1.height == calibration.camera2.height,
          "StereoMatcher: both cameras must have the same image size; camera 2's width is",
          calibration.camera2.width);
  require(calibration.camera1.width >= 16 && calibration.camera1.height >= 16,
          "StereoMatcher: images must be at least 16x16; width", calibration.camera1.width);
  m.size = cv::Size(calibration.camera1.width, calibration.camera1.height);
  const cv::Mat K1 = eigenToMat(calibration.camera1.K);
  const cv::Mat K2 = eigenToMat(calibration.camera2.K);
  const cv::Mat D1 = eigenToMat(calibration.camera1.distortion.transpose());
  const cv::Mat D2 = eigenToMat(calibration.camera2.distortion.transpose());
  cv::Mat R1, R2, P1, P2, Q;
  // Bouguet's rectification; CALIB_ZERO_DISPARITY puts both principal points at the same place,
  // so disparity 0 is at infinity; alpha 0 keeps only valid pixels (no black borders to match).
  cv::stereoRectify(K1, D1, K2, D2, m.size, eigenToMat(calibration.R), eigenToMat(calibration.T),
                    R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0.0, m.size);
  cv::initUndistortRectifyMap(K1, D1, R1, P1, m.size, CV_32FC1, m.map1x, m.map1y);
  cv::initUndistortRectifyMap(K2, D2, R2, P2, m.size, CV_32FC1, m.map2x, m.map2y);
  const Eigen::MatrixXd p1 = matToEigen(P1);
  const Eigen::MatrixXd p2 = matToEigen(P2);
  m.focal_px = p1(0, 0);
  // P2's fourth column is f·T' (T' the rectified baseline, along x or along y).
  const bool vertical = std::abs(p2(1, 3)) > std::abs(p2(0, 3));
  const double t = (vertical ? p2(1, 3) : p2(0, 3)) / p2(0, 0);
  m.baseline_m = std::abs(t);
  // Camera 2 at +t along the axis makes its features appear at smaller coordinates for t < 0,
  // which is what BM/SGBM expect of their "right" image (disparity = x₁ − x₂ > 0).
  m.turn = vertical ? (t < 0 ? 2 : 3) : (t < 0 ? 0 : 1);

  const int ds = options.downscale;
  m.small = cv::Size(m.size.width / ds, m.size.height / ds);
  require(m.small.width >= 16 && m.small.height >= 16,
          "StereoMatcher: downscaled images would be smaller than 16 px; "
          "downscale",
          ds);
  // Pixel k of the downscaled image covers full pixels [k·ds − ½, (k+1)·ds − ½]: its centre is
  // full pixel k·ds + (ds − 1)/2.
  const double sx = static_cast<double>(m.size.width) / m.small.width;
  const double sy = static_cast<double>(m.size.height) / m.small.height;
  m.intrinsics.width = m.small.width;
  m.intrinsics.height = m.small.height;
  m.intrinsics.fx = p1(0, 0) / sx;
  m.intrinsics.fy = p1(1, 1) / sy;
  m.intrinsics.cx = (p1(0, 2) - 0.5 * (sx - 1.0)) / sx;
  m.intrinsics.cy = (p1(1, 2) - 0.5 * (sy - 1.0)) / sy;
  const double f_small = vertical ? m.intrinsics.fy : m.intrinsics.fx;
  const double d_min = f_small * m.baseline_m / options.max_depth_m;
  const double d_max = f_small * m.baseline_m / options.min_depth_m;
  m.min_disparity = static_cast<int>(std::floor(d_min));
  m.num_disparities =
      std::max(16, static_cast<int>(std::ceil((d_max - m.min_disparity) / 16.0)) * 16);
  // Rectified → raw camera 1: x₁ = R1ᵀ·x_rect.
  m.camera_to_scene = calibration.camera1_to_scene;
  m.camera_to_scene.linear() = calibration.camera1_to_scene.linear() * matToEigen(R1).transpose();
}

StereoMatcher::~StereoMatcher() = default;
StereoMatcher::StereoMatcher(StereoMatcher&&) noexcept = default;
StereoMatcher& StereoMatcher::operator=(StereoMatcher&&) noexcept = default;

DepthFrame StereoMatcher::match(const Image& image1, const Image& image2, MatchTimes* times) const {
  const Impl& m = *impl_;
  checkImage(image1, "stereo match: image 1");
  checkImage(image2, "stereo match: image 2");
  for (const Image* im : {&image1, &image2}) {
    if (im->width != m.size.width || im->height != m.size.height) {
      throw InvalidArgument("stereo match: images must be " + std::to_string(m.size.width) + "x" +
                            std::to_string(m.size.height) + " (the calibration's), got " +
                            std::to_string(im->width) + "x" + std::to_string(im->height));
    }
  }
  auto t0 = std::chrono::steady_clock::now();
  cv::Mat g1 = grey(image1);
  cv::Mat g2 = grey(image2);
  cv::Mat r1;
  cv::Mat r2;
  cv::remap(g1, r1, m.map1x, m.map1y, cv::INTER_LINEAR);
  cv::remap(g2, r2, m.map2x, m.map2y, cv::INTER_LINEAR);
  r1 = m.turnForMatching(m.shrink(r1));
  r2 = m.turnForMatching(m.shrink(r2));
  // BM/SGBM leave the first min + num columns unmatched (the search would leave the image);
  // padding both images by that much on the left keeps every pixel whose match lies inside.
  const int pad = m.min_disparity + m.num_disparities;
  cv::copyMakeBorder(r1, r1, 0, 0, pad, 0, cv::BORDER_REPLICATE);
  cv::copyMakeBorder(r2, r2, 0, 0, pad, 0, cv::BORDER_REPLICATE);
  const double rectify_ms = msSince(t0);

  t0 = std::chrono::steady_clock::now();
  const MatchOptions& o = m.options;
  cv::Mat disparity;  // CV_16S, 4 fractional bits
  if (o.algorithm == Algorithm::kSgbm) {
    const int area = o.block_size * o.block_size;
    auto sgbm = cv::StereoSGBM::create(
        m.min_disparity, m.num_disparities, o.block_size, o.p1 * area, o.p2 * area,
        /*disp12MaxDiff=*/1, /*preFilterCap=*/63, o.uniqueness, o.speckle_window, o.speckle_range,
        cv::StereoSGBM::MODE_SGBM);
    sgbm->compute(r1, r2, disparity);
  } else {
    auto bm = cv::StereoBM::create(m.num_disparities, o.block_size);
    bm->setMinDisparity(m.min_disparity);
    bm->setUniquenessRatio(o.uniqueness);
    bm->setSpeckleWindowSize(o.speckle_window);
    bm->setSpeckleRange(o.speckle_range);
    bm->setTextureThreshold(o.texture_threshold);
    bm->setDisp12MaxDiff(1);
    bm->compute(r1, r2, disparity);
  }
  const double match_ms = msSince(t0);

  t0 = std::chrono::steady_clock::now();
  disparity = m.turnBack(disparity(cv::Rect(pad, 0, disparity.cols - pad, disparity.rows)));
  DepthFrame frame;
  frame.intrinsics = m.intrinsics;
  frame.camera_to_scene = m.camera_to_scene;
  frame.depth_m.assign(static_cast<size_t>(m.small.width) * static_cast<size_t>(m.small.height),
                       std::numeric_limits<float>::quiet_NaN());
  // Reprojection (thesis eq. 4.2.19, Q of the rectified pair): z = f·B / d; x and y follow
  // from the pinhole of the output's intrinsics (DepthFrame::pointInCamera).
  const double f_small = (m.turn >= 2) ? m.intrinsics.fy : m.intrinsics.fx;
  const double fb = f_small * m.baseline_m;
  for (int v = 0; v < disparity.rows; ++v) {
    const auto* row = disparity.ptr<std::int16_t>(v);
    for (int u = 0; u < disparity.cols; ++u) {
      if (row[u] < m.min_disparity * 16) continue;  // no match (OpenCV marks it min − 1)
      const double d = row[u] / 16.0;
      if (d <= 0) continue;
      const double z = fb / d;
      if (z < o.min_depth_m || z > o.max_depth_m) continue;
      frame.depth_m[static_cast<size_t>(v) * static_cast<size_t>(m.small.width) +
                    static_cast<size_t>(u)] = static_cast<float>(z);
    }
  }
  const double reproject_ms = msSince(t0);
  if (times) {
    times->rectify_ms = rectify_ms;
    times->match_ms = match_ms;
    times->reproject_ms = reproject_ms;
  }
  return frame;
}

Image StereoMatcher::rectifiedPreview(const Image& image1, const Image& image2) const {
  const Impl& m = *impl_;
  checkImage(image1, "stereo preview: image 1");
  checkImage(image2, "stereo preview: image 2");
  cv::Mat r1 = m.rectify(image1, false);
  cv::Mat r2 = m.rectify(image2, true);
  if (r1.channels() == 1) cv::cvtColor(r1, r1, cv::COLOR_GRAY2BGR);
  if (r2.channels() == 1) cv::cvtColor(r2, r2, cv::COLOR_GRAY2BGR);
  const bool vertical = m.turn >= 2;
  cv::Mat both;
  if (vertical) {
    cv::vconcat(r1, r2, both);
    for (int u = 16; u < both.cols; u += 32)
      cv::line(both, {u, 0}, {u, both.rows - 1}, {0, 255, 0}, 1);
  } else {
    cv::hconcat(r1, r2, both);
    for (int v = 16; v < both.rows; v += 32)
      cv::line(both, {0, v}, {both.cols - 1, v}, {0, 255, 0}, 1);
  }
  return fromMat(both);
}

Image StereoMatcher::rectifiedReference(const Image& image1) const {
  checkImage(image1, "stereo: image 1");
  return fromMat(impl_->shrink(impl_->rectify(image1, false)));
}

const CameraIntrinsics& StereoMatcher::intrinsics() const { return impl_->intrinsics; }
const Pose& StereoMatcher::cameraToScene() const { return impl_->camera_to_scene; }
int StereoMatcher::minDisparity() const { return impl_->min_disparity; }
int StereoMatcher::numDisparities() const { return impl_->num_disparities; }
const MatchOptions& StereoMatcher::options() const { return impl_->options; }

std::string pcdText(const DepthFrame& frame, const Image& colour) {
  const int w = frame.intrinsics.width;
  const int h = frame.intrinsics.height;
  const bool has_rgb =
      !colour.empty() && colour.width == w && colour.height == h && colour.channels == 3;
  const std::vector<Eigen::Vector3f> points = frame.points(/*scene_frame=*/true);
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s.precision(9);
  s << "# .PCD v0.7 - tableclear stereo (scene frame, metres)\nVERSION 0.7\n";
  s << (has_rgb ? "FIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\n"
                : "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n");
  s << "WIDTH " << w << "\nHEIGHT " << h << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << points.size()
    << "\nDATA ascii\n";
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points[i];
    if (p.allFinite()) {
      s << p.x() << ' ' << p.y() << ' ' << p.z();
    } else {
      s << "nan nan nan";
    }
    if (has_rgb) {
      const std::uint32_t rgb = (static_cast<std::uint32_t>(colour.data[3 * i]) << 16) |
                                (static_cast<std::uint32_t>(colour.data[3 * i + 1]) << 8) |
                                colour.data[3 * i + 2];
      s << ' ' << rgb;
    }
    s << '\n';
  }
  return s.str();
}

}  // namespace tableclear::stereo

namespace tableclear::stereo {
namespace {
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto k = static_cast<std::ptrdiff_t>(std::floor(q * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[static_cast<size_t>(k)];
}
}  // namespace

DepthComparison compareDepth(const DepthFrame& measured, const DepthFrame& truth) {
  DepthComparison c;
  const CameraIntrinsics& m = measured.intrinsics;
  const CameraIntrinsics& t = truth.intrinsics;
  // measured camera → truth camera (a rotation when the optical centres coincide)
  const Pose to_truth = truth.camera_to_scene.inverse() * measured.camera_to_scene;
  std::vector<double> errors;
  std::vector<double> table_errors;
  for (int v = 0; v < m.height; ++v) {
    for (int u = 0; u < m.width; ++u) {
      const Eigen::Vector3d ray((u - m.cx) / m.fx, (v - m.cy) / m.fy, 1.0);
      const Eigen::Vector3d dir = to_truth.linear() * ray;
      if (dir.z() <= 0) continue;
      const Eigen::Vector3d o = to_truth.translation();
      const Eigen::Vector3d far = o + 1.0 * dir;  // a point on the ray, to find its pixel
      const long tu = std::lround(t.fx * far.x() / far.z() + t.cx);
      const long tv = std::lround(t.fy * far.y() / far.z() + t.cy);
      if (tu < 0 || tv < 0 || tu >= t.width || tv >= t.height) continue;
      const float zt = truth.depth_m[static_cast<size_t>(tv) * static_cast<size_t>(t.width) +
                                     static_cast<size_t>(tu)];
      if (!std::isfinite(zt)) continue;
      ++c.truth_pixels;
      const Eigen::Vector3f truth_point =
          truth.pointInCamera(static_cast<int>(tu), static_cast<int>(tv));
      const bool table = std::abs((truth.camera_to_scene * truth_point.cast<double>()).z()) < 0.002;
      if (table) ++c.table_pixels;
      const float zm = measured.depth_m[static_cast<size_t>(v) * static_cast<size_t>(m.width) +
                                        static_cast<size_t>(u)];
      if (!std::isfinite(zm)) continue;
      ++c.covered;
      const Eigen::Vector3d p = to_truth * (ray * static_cast<double>(zm));
      const double err = std::abs(p.z() - static_cast<double>(zt));
      errors.push_back(err);
      if (table) {
        ++c.table_covered;
        table_errors.push_back(err);
      }
    }
  }
  c.median_error_m = percentile(errors, 0.5);
  c.p90_error_m = percentile(errors, 0.9);
  c.table_median_error_m = percentile(table_errors, 0.5);
  c.table_p90_error_m = percentile(table_errors, 0.9);
  return c;
}

}  // namespace tableclear::stereo
