// `tableclear stereo …`: the stereo rig as a depth source (thesis § 4.2, docs/stereo.md).
//   calibrate           chessboard image lists → DIR/calibration.yaml + rectified previews
//   match               a pair of images + a calibration → a point cloud (PCD, scene frame)
//   render-calibration  the simulated rig's chessboard views (PNG pairs + the two lists)
//   render              the simulated rig's view of a scene (a PNG pair, textured)
//   compare             Kinect-like camera vs stereo rig on scenes: coverage, depth error,
//                       time per frame, segmentation quality scored as `perception-bench`
//                       scores it (perception::scorePerception; the table of docs/stereo.md)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "commands.hpp"
#include "path_list.hpp"
#include "run_environment.hpp"
#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/core/stopwatch.hpp"
#include "tableclear/perception/cloud.hpp"
#include "tableclear/perception/evaluation.hpp"
#include "tableclear/perception/perceive.hpp"
#include "tableclear/pipeline/stereo_sim_environment.hpp"
#include "tableclear/sim/world.hpp"
#include "tableclear/stereo/stereo.hpp"

namespace tableclear::cli {
namespace {

namespace fs = std::filesystem;

struct StereoArgs {
  // calibrate
  std::string left_list, right_list, board = "7x7", out, scene_path;
  double square_m = 0.0625;
  int min_views = 5;
  // match
  std::string left_image, right_image, calib, algo = "sgbm", params;
  int downscale = 2;
  // render-calibration / render
  int views = 12;
  unsigned seed = 1;
  bool horizontal = false;
  double baseline_m = 0.13;
  // compare
  std::vector<std::string> scenes;
  bool quiet = false;
};

stereo::ChessboardOptions boardOf(const StereoArgs& a) {
  stereo::ChessboardOptions b;
  int cols = 0;
  int rows = 0;
  char x = 0;
  std::istringstream s(a.board);
  if (!(s >> cols >> x >> rows) || (x != 'x' && x != 'X') || !s.eof()) {
    throw InputError(ExitCode::kUsage,
                     "--board " + a.board + ": expected COLSxROWS inner corners, e.g. 7x7");
  }
  b.cols = cols;
  b.rows = rows;
  b.square_m = a.square_m;
  try {
    b.validate();
  } catch (const InvalidArgument& e) {
    throw InputError(ExitCode::kUsage, std::string("--board/--square: ") + e.what());
  }
  return b;
}

stereo::MatchOptions matchOptionsOf(const StereoArgs& a, bool downscale_given, bool algo_given) {
  stereo::MatchOptions m;
  if (!a.params.empty()) m = stereo::loadMatchOptions(a.params);
  if (algo_given || a.params.empty()) m.algorithm = stereo::algorithmFromName(a.algo);
  if (downscale_given || a.params.empty()) m.downscale = a.downscale;
  return m;
}

Scene sceneOf(const std::string& path) { return path.empty() ? defaultScene() : readScene(path); }

pipeline::StereoRigOptions rigOf(const StereoArgs& a) {
  pipeline::StereoRigOptions rig;
  rig.vertical = !a.horizontal;
  rig.baseline_m = a.baseline_m;
  return rig;
}

int runCalibrate(const StereoArgs& a) {
  const stereo::ChessboardOptions board = boardOf(a);
  const std::vector<std::string> left = readPathList(a.left_list);
  const std::vector<std::string> right = readPathList(a.right_list);
  if (left.size() != right.size()) {
    throw InputError(ExitCode::kInvalidContent,
                     a.left_list + " lists " + std::to_string(left.size()) + " images, " +
                         a.right_list + " " + std::to_string(right.size()) +
                         ": they must list the same pairs");
  }
  std::vector<stereo::Image> im1;
  std::vector<stereo::Image> im2;
  for (size_t k = 0; k < left.size(); ++k) {
    im1.push_back(stereo::readImage(left[k]));
    im2.push_back(stereo::readImage(right[k]));
  }
  stereo::CalibrationOptions options;
  options.board = board;
  options.min_views = a.min_views;
  const auto t0 = std::chrono::steady_clock::now();
  stereo::CalibrationResult r = stereo::calibrate(im1, im2, options);
  const double ms = msSince(t0);
  if (!r.ok()) throw InputError(ExitCode::kInvalidContent, "stereo calibrate: " + r.message);
  if (!a.scene_path.empty())
    r.calibration.camera1_to_scene = cameraPose(readScene(a.scene_path).camera);
  const stereo::StereoCalibration& c = r.calibration;
  // Previews first, calibration.yaml last: a folder with a calibration is a complete one.
  const OutputFolder folder(a.out);  // removed again if still empty after a failure
  const stereo::StereoMatcher matcher(c, stereo::MatchOptions{});
  std::vector<std::string> previews;
  for (size_t k = 0; k < r.used.size() && k < 3; ++k) {
    const auto i = static_cast<size_t>(r.used[k]);
    const std::string path = (fs::path(a.out) / fmt::format("rectified_{:02d}.png", i)).string();
    stereo::writePng(path, matcher.rectifiedPreview(im1[i], im2[i]));
    previews.push_back(path);
  }
  stereo::saveCalibration(c, a.out);
  if (!a.quiet) {
    fmt::print("board {}x{} inner corners, {} m squares: found in {} of {} pairs", board.cols,
               board.rows, board.square_m, c.views, left.size());
    if (!r.skipped.empty()) {
      std::string s;
      for (int k : r.skipped) s += " " + left[static_cast<size_t>(k)];
      fmt::print(" (not found:{})", s);
    }
    fmt::print("\nreprojection error: camera 1 {:.3f} px, camera 2 {:.3f} px, stereo {:.3f} px\n",
               c.camera1.rms_px, c.camera2.rms_px, c.rms_px);
    fmt::print(
        "camera 1: fx {:.2f} fy {:.2f} cx {:.2f} cy {:.2f}; camera 2: fx {:.2f} fy {:.2f} cx "
        "{:.2f} cy {:.2f}\n",
        c.camera1.K(0, 0), c.camera1.K(1, 1), c.camera1.K(0, 2), c.camera1.K(1, 2),
        c.camera2.K(0, 0), c.camera2.K(1, 1), c.camera2.K(0, 2), c.camera2.K(1, 2));
    fmt::print("baseline {:.5f} m (T = {:.5f} {:.5f} {:.5f}), {} rig; calibrated in {:.0f} ms\n",
               c.baselineM(), c.T.x(), c.T.y(), c.T.z(), c.vertical() ? "vertical" : "horizontal",
               ms);
    for (const auto& p : previews) fmt::print("rectified preview: {}\n", p);
    fmt::print("wrote {}\n", (fs::path(a.out) / "calibration.yaml").string());
  }
  return 0;
}

int runMatch(const StereoArgs& a, bool downscale_given, bool algo_given) {
  if (fs::path(a.out).extension() != ".pcd") {
    throw InputError(ExitCode::kUsage, "--out " + a.out + ": expected a file ending in .pcd");
  }
  const stereo::StereoCalibration c = stereo::loadCalibration(a.calib);
  const stereo::MatchOptions options = matchOptionsOf(a, downscale_given, algo_given);
  const stereo::Image im1 = stereo::readImage(a.left_image);
  const stereo::Image im2 = stereo::readImage(a.right_image);
  if (im1.width != c.camera1.width || im1.height != c.camera1.height ||
      im2.width != c.camera2.width || im2.height != c.camera2.height) {
    throw InputError(
        ExitCode::kInvalidContent,
        fmt::format("images are {}x{} and {}x{}, the calibration is for {}x{}", im1.width,
                    im1.height, im2.width, im2.height, c.camera1.width, c.camera1.height));
  }
  // A calibration that loads but cannot rectify (e.g. two image sizes) is invalid content.
  std::unique_ptr<stereo::StereoMatcher> made;
  try {
    made = std::make_unique<stereo::StereoMatcher>(c, options);
  } catch (const InvalidArgument& e) {
    throw InputError(ExitCode::kInvalidContent, a.calib + ": " + e.what());
  }
  const stereo::StereoMatcher& matcher = *made;
  stereo::MatchTimes times;
  const DepthFrame frame = matcher.match(im1, im2, &times);
  size_t valid = 0;
  for (float z : frame.depth_m) valid += std::isfinite(z) ? 1 : 0;
  writeFileAtomically(a.out, stereo::pcdText(frame, matcher.rectifiedReference(im1)));
  if (!a.quiet) {
    fmt::print(
        "{} on {}x{} (downscale {}), disparities [{}, {}): {} of {} pixels with depth ({:.1f} %)\n",
        stereo::algorithmName(options.algorithm), frame.intrinsics.width, frame.intrinsics.height,
        options.downscale, matcher.minDisparity(),
        matcher.minDisparity() + matcher.numDisparities(), valid, frame.depth_m.size(),
        100.0 * static_cast<double>(valid) / static_cast<double>(frame.depth_m.size()));
    fmt::print("time: rectify {:.1f} ms, match {:.1f} ms, reproject {:.1f} ms (total {:.1f} ms)\n",
               times.rectify_ms, times.match_ms, times.reproject_ms, times.totalMs());
    fmt::print("wrote {}\n", a.out);
  }
  return 0;
}

int runRenderCalibration(const StereoArgs& a) {
  const Scene scene = sceneOf(a.scene_path);
  const stereo::ChessboardOptions board = boardOf(a);
  if (a.views < 1 || a.views > 200)
    throw InputError(ExitCode::kUsage, "--views must be in [1, 200]");
  const auto pairs = pipeline::renderCalibrationViews(scene, rigOf(a), board, a.views, a.seed);
  const OutputFolder folder(a.out);  // removed again if still empty after a failure
  std::string l;
  std::string r;
  for (size_t k = 0; k < pairs.size(); ++k) {
    const std::string ln = fmt::format("left_{:02d}.png", k);
    const std::string rn = fmt::format("right_{:02d}.png", k);
    stereo::writePng((fs::path(a.out) / ln).string(), pairs[k].image1);
    stereo::writePng((fs::path(a.out) / rn).string(), pairs[k].image2);
    l += ln + "\n";
    r += rn + "\n";
  }
  writeFileAtomically((fs::path(a.out) / "left.txt").string(), l);
  writeFileAtomically((fs::path(a.out) / "right.txt").string(), r);
  if (!a.quiet) {
    fmt::print(
        "{} chessboard pairs ({}x{} inner corners, {} m) of the {} rig, baseline {} m: "
        "{}/left.txt, right.txt\n",
        pairs.size(), board.cols, board.rows, board.square_m,
        a.horizontal ? "horizontal" : "vertical", a.baseline_m, a.out);
  }
  return 0;
}

int runRenderScene(const StereoArgs& a) {
  const Scene scene = sceneOf(a.scene_path);
  sim::SimOptions options;
  options.textured = true;
  sim::World world(scene, options);
  const pipeline::StereoPair pair = pipeline::renderPair(world, scene, rigOf(a));
  const OutputFolder folder(a.out);  // removed again if still empty after a failure
  stereo::writePng((fs::path(a.out) / "left.png").string(), pair.image1);
  stereo::writePng((fs::path(a.out) / "right.png").string(), pair.image2);
  if (!a.quiet)
    fmt::print("wrote {}/left.png and right.png (camera 1 = the scene's camera)\n", a.out);
  return 0;
}

// ---------------------------------------------------------------- compare

struct SensorRow {
  stereo::DepthComparison depth;
  double frame_ms = 0.0;  ///< producing the depth frame (render + noise, or render 2 + match)
  double match_ms = 0.0;  ///< stereo only: rectify + match + reproject
  double perceive_ms = 0.0;
  /// perception::scorePerception, as `perception-bench` scores a frame: truth and perceived
  /// objects paired one-to-one at footprint IoU ≥ 0.5, truth objects hidden from the camera
  /// left out, the facts of the matched ones compared (2–3 ms a frame).
  perception::PerceptionScore score;
  double centroid_err_m = 0.0;  ///< mean over the matched pairs (score.truth_to_perceived)
  std::string status;
  double meanIoU() const {  ///< mean footprint IoU of the matched pairs (perception-bench's)
    return score.matched ? score.iou_sum / score.matched : std::nan("");
  }
};

void segmentation(const DepthFrame& frame, const Scene& scene, const PerfectPerceptionResult& truth,
                  int downscale, SensorRow* row) {
  const perception::Cloud cloud = perception::cloudFromDepthFrame(frame);
  perception::PerceptionInput input;
  input.cloud = &cloud;
  input.frame = perception::FrameSource::kCameraPose;
  input.camera_to_scene = frame.camera_to_scene;
  const auto t0 = std::chrono::steady_clock::now();
  // As `run --sensor stereo` (stereoPerceptionDecimation).
  perception::PerceptionOptions options;
  if (downscale > 1)
    options.decimation = pipeline::stereoPerceptionDecimation(options.decimation, downscale);
  const perception::PerceptionResult seen = perception::perceive(input, options);
  row->perceive_ms = msSince(t0);
  row->status = perception::perceptionStatusName(seen.status);
  // As runPerceptionBenchmark: hidden objects judged from the camera that took the frame — for
  // both sensors the scene's camera (camera 1 of the rig).
  perception::ScoreOptions score;
  score.camera_xyz = scene.camera.xyz;
  row->score = perception::scorePerception(scene, truth, seen, score);
  double err = 0.0;
  for (size_t t = 0; t < truth.models.size(); ++t) {
    const int p = row->score.truth_to_perceived[t];
    if (p < 0 || row->score.truth_hidden[t]) continue;
    err += (seen.objects[static_cast<size_t>(p)].centroid - truth.models[t].centroid).norm();
  }
  row->centroid_err_m = row->score.matched ? err / row->score.matched : std::nan("");
}

const char* const kCompareHeader =
    "| scene | sensor | coverage (table) | depth err median / p90 | table err median / p90 | "
    "frame ms (match ms) | objects found / true | matched | over / under | centroid err | "
    "mean IoU of matched | facts agree | perceive ms |\n"
    "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";

std::string orDash(double v, const char* format) {
  return std::isfinite(v) ? fmt::format(fmt::runtime(format), v) : std::string("–");
}

std::string compareLine(const std::string& scene, const std::string& sensor, const SensorRow& r,
                        bool is_stereo) {
  const perception::PerceptionScore& s = r.score;
  std::string objects = r.status == "ok" ? std::to_string(s.perceived) : r.status;
  objects += " / " + std::to_string(s.truth);
  if (s.hidden > 0) objects += fmt::format(" (+{} hidden)", s.hidden);
  return fmt::format(
      "| {} | {} | {:.1f} % ({:.1f} %) | {:.1f} / {:.1f} mm | {:.1f} / {:.1f} mm | {:.0f}{} | {} | "
      "{} | {} / {} | {} | {} | {} / {} | {:.0f} |\n",
      scene, sensor, 100 * r.depth.coverage(), 100 * r.depth.tableCoverage(),
      1000 * r.depth.median_error_m, 1000 * r.depth.p90_error_m,
      1000 * r.depth.table_median_error_m, 1000 * r.depth.table_p90_error_m, r.frame_ms,
      is_stereo ? fmt::format(" ({:.0f})", r.match_ms) : std::string(), objects, s.matched,
      s.over_segmented, s.under_segmented, orDash(1000 * r.centroid_err_m, "{:.1f} mm"),
      orDash(r.meanIoU(), "{:.2f}"), s.facts_agree, s.facts_total, r.perceive_ms);
}

int runCompare(const StereoArgs& a, bool downscale_given, bool algo_given) {
  if (a.scenes.empty())
    throw InputError(ExitCode::kUsage, "stereo compare: give at least one scene file");
  std::vector<Scene> scenes;
  for (const auto& p : a.scenes) scenes.push_back(readScene(p));
  const stereo::MatchOptions match = matchOptionsOf(a, downscale_given, algo_given);
  const pipeline::StereoRigOptions rig = rigOf(a);
  std::string out = kCompareHeader;
  std::map<std::string, stereo::StereoCalibration> calibrations;  // per camera setup
  for (size_t s = 0; s < scenes.size(); ++s) {
    const Scene& scene = scenes[s];
    stereo::StereoCalibration calib;
    if (!a.calib.empty()) {
      calib = stereo::loadCalibration(a.calib);
      calib.camera1_to_scene = cameraPose(scene.camera);
    } else {
      const stereo::CalibrationResult r =
          pipeline::calibrateSimRig(scene, rig, boardOf(a), a.views, a.seed);
      if (!r.ok())
        throw InputError(ExitCode::kInvalidContent,
                         "stereo compare: calibration failed: " + r.message);
      calib = r.calibration;
      if (!a.quiet) {
        fmt::print("{}: calibrated from {} rendered views, baseline {:.5f} m, rms {:.3f} px\n",
                   scene.name, calib.views, calib.baselineM(), calib.rms_px);
      }
    }
    const PerfectPerceptionResult truth = perceiveGroundTruth(scene);
    sim::SimOptions options;
    options.textured = true;
    options.camera.noise.seed = a.seed;
    sim::World world(scene, options);
    DepthFrame exact;
    world.renderView(pipeline::rigCamera1(scene), &exact, nullptr);

    SensorRow kinect;
    auto t0 = std::chrono::steady_clock::now();
    const DepthFrame k_frame = world.renderDepth();
    kinect.frame_ms = msSince(t0);
    kinect.depth = stereo::compareDepth(k_frame, exact);
    segmentation(k_frame, scene, truth, 1, &kinect);

    SensorRow st;
    const stereo::StereoMatcher matcher(calib, match);
    t0 = std::chrono::steady_clock::now();
    const pipeline::StereoPair pair = pipeline::renderPair(world, scene, rig);
    stereo::MatchTimes times;
    const DepthFrame s_frame = matcher.match(pair.image1, pair.image2, &times);
    st.frame_ms = msSince(t0);
    st.match_ms = times.totalMs();
    st.depth = stereo::compareDepth(s_frame, exact);
    segmentation(s_frame, scene, truth, match.downscale, &st);

    out += compareLine(scene.name, "Kinect-like", kinect, false);
    out += compareLine(
        scene.name,
        fmt::format("stereo {} /{}", stereo::algorithmName(match.algorithm), match.downscale), st,
        true);
  }
  fmt::print("{}", out);
  if (!a.out.empty()) {
    writeFileAtomically(a.out, out);
    if (!a.quiet) fmt::print("wrote {}\n", a.out);
  }
  return 0;
}

}  // namespace

Command addStereoCommand(CLI::App& app) {
  auto a = std::make_shared<StereoArgs>();
  CLI::App* cmd = app.add_subcommand("stereo", describe("stereo"));
  cmd->require_subcommand(1);

  CLI::App* cal =
      cmd->add_subcommand("calibrate", "Calibrate a stereo rig from chessboard image pairs");
  cal->add_option("--left", a->left_list, "text file listing camera 1's images, one per line")
      ->required();
  cal->add_option("--right", a->right_list,
                  "text file listing camera 2's images, same pairs, same order")
      ->required();
  cal->add_option("--board", a->board, "inner corners COLSxROWS")->capture_default_str();
  cal->add_option("--square", a->square_m, "side of a square, m")->capture_default_str();
  cal->add_option("--min-views", a->min_views, "pairs with the board found in both images needed")
      ->capture_default_str()
      ->check(CLI::Range(3, 1000));
  cal->add_option("--scene", a->scene_path,
                  "set camera 1's pose in the scene frame from this scene's camera");
  cal->add_option("--out", a->out, "folder for calibration.yaml and rectified_NN.png")->required();
  cal->add_flag("-q,--quiet", a->quiet, "print nothing on success");

  auto add_match_options = [a](CLI::App* sub) {
    sub->add_option("--algo", a->algo, "sgbm (semi-global) or bm (block matching)")
        ->capture_default_str()
        ->check(CLI::IsMember({"sgbm", "bm"}));
    sub->add_option("--downscale", a->downscale, "match images shrunk by this factor")
        ->capture_default_str()
        ->check(CLI::Range(1, 16));
    sub->add_option("--params", a->params,
                    "matcher parameters (OpenCV YAML, as written by the library)");
  };
  CLI::App* match =
      cmd->add_subcommand("match", "Match a stereo pair into a point cloud (scene frame)");
  match->add_option("left", a->left_image, "camera 1's image")->required();
  match->add_option("right", a->right_image, "camera 2's image")->required();
  match->add_option("--calib", a->calib, "calibration folder (or its calibration.yaml)")
      ->required();
  add_match_options(match);
  match->add_option("--out", a->out, "point cloud, .pcd (organised, x y z rgb)")->required();
  match->add_flag("-q,--quiet", a->quiet, "print nothing on success");

  auto add_rig_options = [a](CLI::App* sub) {
    sub->add_flag("--horizontal", a->horizontal,
                  "cameras side by side (default: one above the other, the thesis's)");
    sub->add_option("--baseline", a->baseline_m, "distance between the cameras, m")
        ->capture_default_str();
  };
  CLI::App* rc =
      cmd->add_subcommand("render-calibration", "Render the simulated rig's chessboard views");
  rc->add_option("scene", a->scene_path,
                 "scene whose camera is camera 1 (default: the embedded scene)");
  rc->add_option("--views", a->views, "number of pairs")->capture_default_str();
  rc->add_option("--seed", a->seed, "seeds the board poses")->capture_default_str();
  rc->add_option("--board", a->board, "inner corners COLSxROWS")->capture_default_str();
  rc->add_option("--square", a->square_m, "side of a square, m")->capture_default_str();
  add_rig_options(rc);
  rc->add_option("--out", a->out, "folder for left_NN.png, right_NN.png, left.txt, right.txt")
      ->required();
  rc->add_flag("-q,--quiet", a->quiet, "print nothing on success");

  CLI::App* rs =
      cmd->add_subcommand("render", "Render the simulated rig's view of a scene (textured)");
  rs->add_option("scene", a->scene_path, "scene file (default: the embedded scene)");
  add_rig_options(rs);
  rs->add_option("--out", a->out, "folder for left.png and right.png")->required();
  rs->add_flag("-q,--quiet", a->quiet, "print nothing on success");

  CLI::App* cmp =
      cmd->add_subcommand("compare", "Kinect-like camera vs stereo rig on scenes (markdown table)");
  cmp->add_option("scenes", a->scenes, "scene files")->required();
  cmp->add_option("--calib", a->calib,
                  "calibration folder (default: calibrate from rendered chessboard views)");
  cmp->add_option("--views", a->views, "rendered chessboard views when calibrating")
      ->capture_default_str();
  cmp->add_option("--seed", a->seed, "seeds the board poses and the Kinect-like noise")
      ->capture_default_str();
  add_match_options(cmp);
  add_rig_options(cmp);
  cmp->add_option("--out", a->out, "also write the table to this file");
  cmp->add_flag("-q,--quiet", a->quiet, "print only the table");

  return [a, cal, match, rc, rs, cmp] {
    if (cal->parsed()) return runCalibrate(*a);
    const bool ds = (match->parsed() ? match : cmp)->count("--downscale") > 0;
    const bool al = (match->parsed() ? match : cmp)->count("--algo") > 0;
    if (match->parsed()) return runMatch(*a, ds, al);
    if (rc->parsed()) return runRenderCalibration(*a);
    if (rs->parsed()) return runRenderScene(*a);
    if (cmp->parsed()) return runCompare(*a, ds, al);
    return static_cast<int>(ExitCode::kUsage);
  };
}

}  // namespace tableclear::cli
