// `tableclear calibrate …`: camera-to-robot calibration (calibration/hand_eye.hpp, docs/cli.md).
//   hand-eye  images of a gripper-held chessboard + the tool poses → the camera pose file that
//             `perceive --camera-pose-file` and `run --camera-pose-file` read
//   simulate  such images and poses from the simulated WAM, to try the flow (and the tests)

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/core.h>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "camera_pose_file.hpp"
#include "commands.hpp"
#include "core/json_reader.hpp"
#include "path_list.hpp"
#include "scene_state.hpp"
#include "tableclear/calibration/hand_eye.hpp"
#include "tableclear/calibration/hand_eye_sim.hpp"
#include "tableclear/calibration/tool_poses.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/core/scene_io.hpp"

namespace tableclear::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct CalibrateArgs {
  std::string images, poses, board = "7x6", intrinsics, out, method = "auto", compare;
  double square_m = 0.025;
  double max_error_px = calibration::HandEyeOptions{}.max_reprojection_px;
  bool refine = false;
  // simulate
  std::string scene_path;
  int views = 12;
  unsigned seed = 1;
  double pose_noise_mm = 0.0;
  double pose_noise_deg = 0.0;
  bool quiet = false;
};

stereo::ChessboardOptions boardOf(const CalibrateArgs& a) {
  stereo::ChessboardOptions b;
  char x = 0;
  std::istringstream s(a.board);
  if (!(s >> b.cols >> x >> b.rows) || (x != 'x' && x != 'X') || !s.eof()) {
    throw InputError(ExitCode::kUsage,
                     "--board " + a.board + ": expected COLSxROWS inner corners, e.g. 7x6");
  }
  b.square_m = a.square_m;
  return b;
}

bool isImageFile(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" ||
         ext == ".tiff";
}

/// DIR: its image files, by name; otherwise a list file, one path per line (relative to the
/// list's folder; blank lines and '#' comments skipped).
std::vector<std::string> imagePaths(const std::string& where) {
  std::vector<std::string> out;
  std::error_code ec;
  if (fs::is_directory(where, ec)) {
    for (const auto& e : fs::directory_iterator(where, ec)) {
      if (e.is_regular_file() && isImageFile(e.path())) out.push_back(e.path().string());
    }
    std::sort(out.begin(), out.end());
    if (out.empty()) throw InputError(ExitCode::kInvalidContent, where + ": holds no image file");
    return out;
  }
  return readPathList(where);
}

/// --intrinsics: a JSON file (what `calibrate simulate` writes), a stereo calibration.yaml
/// (its camera 1), or "fx,fy,cx,cy[,k1,k2,p1,p2,k3]" (the size is the images').
stereo::CameraModel intrinsicsOf(const std::string& spec, int width, int height) {
  stereo::CameraModel c;
  c.width = width;
  c.height = height;
  std::error_code ec;
  if (!fs::exists(spec, ec) && spec.find(',') != std::string::npos) {
    std::vector<double> v;
    std::istringstream s(spec);
    std::string item;
    while (std::getline(s, item, ',')) {
      try {
        size_t used = 0;
        v.push_back(std::stod(item, &used));
        if (used != item.size()) throw InvalidArgument(item);
      } catch (const std::exception&) {
        throw InputError(ExitCode::kUsage,
                         "--intrinsics " + spec + ": '" + item + "' is not a number");
      }
    }
    if (v.size() != 4 && v.size() != 9)
      throw InputError(
          ExitCode::kUsage,
          "--intrinsics " + spec + ": expected fx,fy,cx,cy or fx,fy,cx,cy,k1,k2,p1,p2,k3");
    c.K << v[0], 0, v[2], 0, v[1], v[3], 0, 0, 1;
    for (size_t k = 4; k < v.size(); ++k) c.distortion[static_cast<int>(k - 4)] = v[k];
    return c;
  }
  const std::string ext = fs::path(spec).extension().string();
  if (ext == ".yaml" || ext == ".yml" || ext == ".xml")
    return stereo::loadCalibration(spec).camera1;
  const JsonReader r(spec);
  const json doc = r.parse(readTextFile(spec));
  auto get = [&](const char* key) {
    if (!doc.is_object() || !doc.contains(key) || !doc[key].is_number())
      throw r.bad(key, "a number");
    return doc[key].get<double>();
  };
  c.K << get("fx"), 0, get("cx"), 0, get("fy"), get("cy"), 0, 0, 1;
  // Range checks before the casts (1e300 as an int is undefined) and before the solver sees them:
  // a bad value in a file is the file's content (33), not the command line.
  for (const char* key : {"width", "height"}) {
    const double v = get(key);
    if (!(v >= 1 && v <= 8192 && v == std::floor(v))) throw r.bad(key, "an integer in [1, 8192]");
  }
  for (const char* key : {"fx", "fy"}) {
    if (!(get(key) > 0)) throw r.bad(key, "a positive focal length in pixels");
  }
  c.width = static_cast<int>(get("width"));
  c.height = static_cast<int>(get("height"));
  if (doc.contains("distortion")) {
    const json& d = doc["distortion"];
    if (!d.is_array() || d.size() > 5) throw r.bad("distortion", "up to 5 numbers k1 k2 p1 p2 k3");
    for (size_t k = 0; k < d.size(); ++k) {
      if (!d[k].is_number()) throw r.bad("distortion", "numbers");
      c.distortion[static_cast<int>(k)] = d[k].get<double>();
    }
  }
  return c;
}

double degBetween(const Pose& a, const Pose& b) {
  return Eigen::AngleAxisd(Eigen::Matrix3d(a.linear().transpose() * b.linear())).angle() * 180.0 /
         EIGEN_PI;
}

json reportJson(const calibration::HandEyeResult& r, const std::vector<std::string>& names,
                const stereo::ChessboardOptions& board) {
  json views = json::array();
  for (size_t k = 0; k < r.views.size(); ++k) {
    const auto& v = r.views[k];
    json e = {{"image", fs::path(names[k]).filename().string()}, {"used", v.used}};
    if (v.used) {
      e["reprojection_rms_px"] = v.reprojection_rms_px;
      e["translation_error_mm"] = v.translation_error_mm;
      e["rotation_error_deg"] = v.rotation_error_deg;
    } else {
      e["reason"] = v.reason;
    }
    views.push_back(e);
  }
  json candidates = json::array();
  for (const auto& c : r.candidates) {
    candidates.push_back({{"method", calibration::handEyeMethodName(c.method)},
                          {"reprojection_rms_px", c.reprojection_rms_px},
                          {"camera_to_scene", poseJson(c.camera_to_scene)}});
  }
  return {{"method", calibration::handEyeMethodName(r.method)},
          {"refined", r.refined},
          {"board", {{"cols", board.cols}, {"rows", board.rows}, {"square_m", board.square_m}}},
          {"views_used", r.used.size()},
          {"views_rejected", r.rejected.size()},
          {"reprojection_rms_px", r.reprojection_rms_px},
          {"translation_rms_mm", r.translation_rms_mm},
          {"rotation_rms_deg", r.rotation_rms_deg},
          {"board_to_gripper", poseJson(r.board_to_gripper)},
          {"candidates", candidates},
          {"views", views}};
}

void printResult(const calibration::HandEyeResult& r, const std::vector<std::string>& names,
                 double ms) {
  fmt::print("board found in {} of {} images", r.used.size(), r.views.size());
  for (int k : r.rejected) {
    fmt::print("\n  not used: {} ({})", fs::path(names[static_cast<size_t>(k)]).filename().string(),
               r.views[static_cast<size_t>(k)].reason);
  }
  fmt::print("\n");
  for (const auto& c : r.candidates) {
    fmt::print("{:<12} reprojection {:.3f} px{}\n", calibration::handEyeMethodName(c.method),
               c.reprojection_rms_px, c.method == r.method ? "  (kept)" : "");
  }
  if (r.refined) {
    fmt::print("refined      reprojection {:.3f} px  (Levenberg-Marquardt on both poses)\n",
               r.reprojection_rms_px);
  }
  const Eigen::Vector3d t = r.camera_to_scene.translation();
  const Eigen::Vector3d z = r.camera_to_scene.linear().col(2);
  fmt::print("camera at ({:.4f}, {:.4f}, {:.4f}) m looking along ({:.3f}, {:.3f}, {:.3f})\n", t.x(),
             t.y(), t.z(), z.x(), z.y(), z.z());
  const Eigen::Vector3d b = r.board_to_gripper.translation();
  fmt::print("board in the gripper at ({:.4f}, {:.4f}, {:.4f}) m\n", b.x(), b.y(), b.z());
  fmt::print(
      "consistency: reprojection {:.3f} px RMS; each view's board pose vs the chain {:.2f} mm, "
      "{:.3f} deg RMS; {:.0f} ms\n",
      r.reprojection_rms_px, r.translation_rms_mm, r.rotation_rms_deg, ms);
}

int runHandEye(const CalibrateArgs& a) {
  calibration::HandEyeOptions options;
  options.board = boardOf(a);
  options.max_reprojection_px = a.max_error_px;
  options.refine = a.refine;
  try {
    options.method = calibration::handEyeMethodFromName(a.method);
    options.validate();
  } catch (const InvalidArgument& e) {
    throw InputError(ExitCode::kUsage, std::string("--board/--square/--method: ") + e.what());
  }
  const std::vector<std::string> paths = imagePaths(a.images);
  const std::map<std::string, Pose> by_name = calibration::readToolPoses(a.poses);
  std::vector<stereo::Image> images;
  std::vector<Pose> poses;
  std::set<std::string> names;
  for (const std::string& p : paths) {
    const std::string name = fs::path(p).filename().string();
    if (!names.insert(name).second)
      throw InputError(ExitCode::kInvalidContent,
                       a.images + ": two images named " + name + " (poses are matched by name)");
    const auto it = by_name.find(name);
    if (it == by_name.end())
      throw InputError(ExitCode::kInvalidContent, a.poses + ": no pose for the image " + name);
    poses.push_back(it->second);
    images.push_back(stereo::readImage(p));
  }
  // Poses whose image is not among the images (a list that leaves some out) are not used.
  const size_t unused_poses = by_name.size() - names.size();
  const stereo::CameraModel camera = intrinsicsOf(a.intrinsics, images[0].width, images[0].height);
  const auto t0 = std::chrono::steady_clock::now();
  calibration::HandEyeResult r;
  try {
    std::vector<std::string> view_names;
    for (const std::string& p : paths) view_names.push_back(fs::path(p).filename().string());
    r = calibration::calibrateHandEye(images, poses, camera, options, view_names);
  } catch (const InvalidArgument& e) {
    throw InputError(ExitCode::kInvalidContent, a.intrinsics + ": " + e.what());
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  writeFileAtomically(a.out,
                      cameraPoseFileText(r.camera_to_scene, reportJson(r, paths, options.board)));
  if (!a.quiet) {
    printResult(r, paths, ms);
    if (unused_poses > 0)
      fmt::print("{} poses of {} name no image of {}: not used\n", unused_poses, a.poses, a.images);
    if (!a.compare.empty()) {
      const Pose truth = readPoseFile(a.compare);
      fmt::print("vs {}: {:.2f} mm, {:.3f} deg\n", a.compare,
                 1000.0 * (r.camera_to_scene.translation() - truth.translation()).norm(),
                 degBetween(r.camera_to_scene, truth));
    }
    fmt::print("wrote {}\n", a.out);
  }
  return 0;
}

json intrinsicsJson(const stereo::CameraModel& c) {
  return {{"format", "tableclear-intrinsics/1"},
          {"width", c.width},
          {"height", c.height},
          {"fx", c.K(0, 0)},
          {"fy", c.K(1, 1)},
          {"cx", c.K(0, 2)},
          {"cy", c.K(1, 2)},
          {"distortion", {0.0, 0.0, 0.0, 0.0, 0.0}}};
}

int runSimulate(const CalibrateArgs& a) {
  const Scene scene = a.scene_path.empty() ? defaultScene() : readScene(a.scene_path);
  const kinematics::RobotModel robot = sceneRobot(scene);
  calibration::HandEyeSimOptions o;
  o.views = a.views;
  o.seed = a.seed;
  o.board = boardOf(a);
  o.pose_noise_m = 0.001 * a.pose_noise_mm;
  o.pose_noise_deg = a.pose_noise_deg;
  calibration::HandEyeSimData d;
  try {
    o.validate();
    d = calibration::simulateHandEye(scene, robot, o);
  } catch (const InvalidArgument& e) {
    throw InputError(ExitCode::kUsage, std::string("calibrate simulate: ") + e.what());
  }
  const OutputFolder folder(a.out);  // removed again if still empty after a failure
  json poses = json::array();
  for (size_t k = 0; k < d.views.size(); ++k) {
    const std::string name = fmt::format("view_{:02d}.png", k);
    stereo::writePng((fs::path(a.out) / name).string(), d.views[k].image);
    json e = poseJson(d.views[k].recorded_gripper_to_scene);
    e["image"] = name;
    e["joints_rad"] =
        std::vector<double>(d.views[k].q.data(), d.views[k].q.data() + d.views[k].q.size());
    poses.push_back(e);
  }
  const fs::path out(a.out);
  writeFileAtomically((out / "intrinsics.json").string(), intrinsicsJson(d.camera).dump(2) + "\n");
  writeFileAtomically(
      (out / "true_camera_pose.json").string(),
      cameraPoseFileText(d.camera_to_scene,
                         {{"note", "the simulator's true camera pose, to compare with"},
                          {"board_to_gripper", poseJson(d.board_to_gripper)}}));
  // The poses last: a folder with poses.json is complete.
  const json doc = {{"format", "tableclear-tool-poses/1"},
                    {"frame", "scene"},
                    {"pose_noise_mm", a.pose_noise_mm},
                    {"pose_noise_deg", a.pose_noise_deg},
                    {"poses", poses}};
  writeFileAtomically((out / "poses.json").string(), doc.dump(2) + "\n");
  if (!a.quiet) {
    fmt::print(
        "{} views of a {}x{} board ({} m squares) held by the gripper; wrote {}/view_*.png, "
        "poses.json, intrinsics.json, true_camera_pose.json\n",
        d.views.size(), o.board.cols, o.board.rows, o.board.square_m, a.out);
    fmt::print(
        "next: tableclear calibrate hand-eye --images {0} --poses {0}/poses.json --board {1} "
        "--square {2} --intrinsics {0}/intrinsics.json --out {0}/camera_pose.json "
        "--compare {0}/true_camera_pose.json\n",
        a.out, a.board, a.square_m);
  }
  return 0;
}

void addBoardOptions(CLI::App* c, CalibrateArgs* a) {
  c->add_option("--board", a->board, "inner corners COLSxROWS (COLS + ROWS odd, e.g. 7x6)")
      ->capture_default_str();
  c->add_option("--square", a->square_m, "side of a square, m")->capture_default_str();
  c->add_flag("-q,--quiet", a->quiet, "print nothing on success");
}

}  // namespace

Command addCalibrateCommand(CLI::App& app) {
  auto a = std::make_shared<CalibrateArgs>();
  CLI::App* cmd = app.add_subcommand("calibrate", describe("calibrate"));
  cmd->require_subcommand(1);
  CLI::App* he = cmd->add_subcommand(
      "hand-eye", "Camera pose in the robot's frame from images of a gripper-held chessboard");
  he->add_option("--images", a->images, "folder of images, or a file listing them")->required();
  he->add_option("--poses", a->poses, "tool poses, JSON (docs/cli.md), matched by image name")
      ->required();
  he->add_option("--intrinsics", a->intrinsics,
                 "intrinsics.json, a stereo calibration.yaml, or fx,fy,cx,cy[,k1,k2,p1,p2,k3]")
      ->required();
  he->add_option("--out", a->out, "camera pose file to write (perceive/run --camera-pose-file)")
      ->required();
  he->add_option("--method", a->method, "auto, robot-world or hand-eye")->capture_default_str();
  he->add_option("--max-error-px", a->max_error_px,
                 "refuse a result that reprojects worse than this, px RMS (0: no limit)")
      ->capture_default_str();
  he->add_flag("--refine", a->refine,
               "Levenberg-Marquardt on the reprojection error after the solver: better only when "
               "the tool poses are far more precise than the image (docs/cli.md)");
  he->add_option("--compare", a->compare, "a camera pose file to print the difference from");
  addBoardOptions(he, a.get());
  CLI::App* sim = cmd->add_subcommand(
      "simulate", "Images and tool poses of the simulated arm showing a chessboard to the camera");
  sim->add_option("--out", a->out, "folder to write view_NN.png, poses.json, intrinsics.json")
      ->required();
  sim->add_option("--scene", a->scene_path, "scene (its camera and robot; default scene)");
  sim->add_option("--views", a->views, "arm configurations")->capture_default_str();
  sim->add_option("--seed", a->seed, "seeds the board poses and the noise")->capture_default_str();
  sim->add_option("--pose-noise-mm", a->pose_noise_mm, "σ of the recorded tool positions, mm")
      ->capture_default_str();
  sim->add_option("--pose-noise-deg", a->pose_noise_deg, "σ of the recorded tool rotations, deg")
      ->capture_default_str();
  addBoardOptions(sim, a.get());
  return [a, he, sim]() {
    if (he->parsed()) return runHandEye(*a);
    if (sim->parsed()) return runSimulate(*a);
    return static_cast<int>(ExitCode::kUsage);
  };
}

}  // namespace tableclear::cli
