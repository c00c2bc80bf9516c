// `tableclear perceive`: from a depth observation (PCD, PLY or 16-bit depth PNG) to the table and
// one object model per object on it (tableclear-objects/1).

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "camera_pose_file.hpp"
#include "commands.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/core/objects_json.hpp"
#include "tableclear/perception/cloud.hpp"
#include "tableclear/perception/perceive.hpp"

namespace tableclear::cli {
namespace {

struct PerceiveArgs {
  std::string cloud_path;
  std::vector<double> camera_pose;  // x y z qx qy qz qw
  std::string camera_pose_file;
  bool camera_frame = false;
  std::vector<double> intrinsics;  // fx fy cx cy
  double depth_scale_m = 0.001;
  std::string config_path;
  std::vector<std::string> set;
  std::string json_out;
  std::string labels_out;
  std::string png_out;
  bool quiet = false;
  bool verbose = false;
};

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void printSummary(const perception::PerceptionResult& r) {
  fmt::print("table: normal ({:.3f}, {:.3f}, {:.3f}), d {:.4f}, hull of {} points\n",
             r.table.normal.x(), r.table.normal.y(), r.table.normal.z(), r.table.d,
             r.table.outline.size());
  fmt::print("{} objects ({} input points, {} after filtering, {} above the table)\n",
             r.objects.size(), r.input_points, r.filtered_points, r.prism_points);
  fmt::print("{:<6} {:>24} {:>24} {:>7}\n", "object", "centroid (m)", "size (m)", "points");
  for (const auto& m : r.objects) {
    fmt::print("{:<6} ({:>6.3f}, {:>6.3f}, {:>6.3f}) ({:>6.3f}, {:>6.3f}, {:>6.3f}) {:>7}\n",
               m.name, m.centroid.x(), m.centroid.y(), m.centroid.z(), m.box.size.x(),
               m.box.size.y(), m.box.size.z(), m.top_points.size());
  }
  fmt::print("time (ms): filter {:.1f}, table {:.1f}, segment {:.1f}, model {:.1f}, total {:.1f}\n",
             r.timings.filter_ms, r.timings.table_ms, r.timings.segment_ms, r.timings.model_ms,
             r.timings.total_ms);
}

int runPerceive(const PerceiveArgs& args) {
  const int pose_sources = (!args.camera_pose.empty() ? 1 : 0) +
                           (!args.camera_pose_file.empty() ? 1 : 0) + (args.camera_frame ? 1 : 0);
  if (pose_sources > 1) {
    throw InputError(ExitCode::kUsage,
                     "give at most one of --camera-pose, --camera-pose-file, --camera-frame");
  }
  perception::PerceptionOptions options;
  if (!args.config_path.empty()) {
    options =
        perception::perceptionOptionsFromJson(readTextFile(args.config_path), args.config_path);
  }
  for (const auto& kv : args.set) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos)
      throw InputError(ExitCode::kUsage, "--set expects KEY=VALUE, got '" + kv + "'");
    perception::setPerceptionOption(&options, kv.substr(0, eq), kv.substr(eq + 1));
  }
  if (args.verbose) options.verbose = true;
  try {
    options.validate();
  } catch (const InvalidArgument& e) {
    throw InputError(ExitCode::kUsage, e.what());
  }

  perception::PerceptionInput input;
  if (!args.camera_pose.empty()) {
    input.frame = perception::FrameSource::kCameraPose;
    input.camera_to_scene = poseFrom7(args.camera_pose, "--camera-pose");
  } else if (!args.camera_pose_file.empty()) {
    input.frame = perception::FrameSource::kCameraPose;
    input.camera_to_scene = readPoseFile(args.camera_pose_file);
  } else if (args.camera_frame) {
    input.frame = perception::FrameSource::kTable;
  }

  perception::Cloud cloud;
  if (lowerExtension(args.cloud_path) == ".png") {
    if (args.intrinsics.size() != 4) {
      throw InputError(ExitCode::kUsage, "a depth PNG needs --intrinsics fx fy cx cy");
    }
    CameraIntrinsics k;
    k.fx = args.intrinsics[0], k.fy = args.intrinsics[1], k.cx = args.intrinsics[2],
    k.cy = args.intrinsics[3];
    cloud = perception::readDepthPng(args.cloud_path, k, args.depth_scale_m);
  } else {
    cloud = perception::readCloud(args.cloud_path, options.verbose);
  }
  if (cloud.size() == 0)
    throw InputError(ExitCode::kInvalidContent, args.cloud_path + ": the cloud has no points");
  input.cloud = &cloud;
  const perception::PerceptionResult result = perception::perceive(input, options);
  if (result.status != perception::PerceptionStatus::kOk) {
    throw InputError(ExitCode::kInvalidContent, args.cloud_path + ": " + result.message);
  }

  // Render every output before writing any; if a later write fails, remove the earlier ones.
  std::string json_text;
  if (!args.json_out.empty()) {
    ObjectsDocument doc;
    doc.source = args.cloud_path;
    doc.camera_to_scene = result.camera_to_scene;
    doc.table = result.table;
    doc.objects = result.objects;
    const perception::PerceptionTimings& t = result.timings;
    doc.timings = {t.filter_ms, t.table_ms, t.segment_ms, t.model_ms, t.total_ms};
    json_text = objectsToJson(doc);
  }
  std::string png_text;
  if (!args.png_out.empty()) {
    const auto png = perception::renderTopViewPng(result);
    png_text.assign(png.begin(), png.end());
  }
  if (!args.quiet) printSummary(result);
  std::vector<std::string> written;
  try {
    if (!args.labels_out.empty()) {
      perception::writeLabelledCloud(args.labels_out, result);
      written.push_back(args.labels_out);
    }
    if (!args.json_out.empty()) {
      writeFileAtomically(args.json_out, json_text);
      written.push_back(args.json_out);
    }
    if (!args.png_out.empty()) {
      writeFileAtomically(args.png_out, png_text);
      written.push_back(args.png_out);
    }
  } catch (...) {
    std::error_code ec;
    for (const auto& p : written) std::filesystem::remove(p, ec);
    throw;
  }
  if (!args.quiet) {
    for (const auto& p : written) fmt::print("wrote {}\n", p);
  }
  return 0;
}

}  // namespace

Command addPerceiveCommand(CLI::App& app) {
  auto args = std::make_shared<PerceiveArgs>();
  CLI::App* cmd = app.add_subcommand("perceive", describe("perceive"));
  cmd->add_option("cloud", args->cloud_path,
                  "PCD or PLY point cloud, or 16-bit depth PNG in millimetres (needs --intrinsics)")
      ->required();
  cmd->add_option("--camera-pose", args->camera_pose,
                  "camera → scene pose: x y z qx qy qz qw (the cloud is in the camera frame)")
      ->expected(7);
  cmd->add_option("--camera-pose-file", args->camera_pose_file,
                  "the same as a JSON file {\"xyz\": [...], \"quaternion_xyzw\": [...]}");
  cmd->add_flag(
      "--camera-frame", args->camera_frame,
      "the cloud is in the camera frame, camera at its origin: the table found defines the scene "
      "frame (z up along its normal). Without any pose option the cloud is taken as already in "
      "the scene frame");
  cmd->add_option("--intrinsics", args->intrinsics,
                  "pinhole intrinsics of a depth PNG: fx fy cx cy (pixels)")
      ->expected(4);
  cmd->add_option("--depth-scale", args->depth_scale_m, "metres per depth PNG unit")
      ->capture_default_str();
  cmd->add_option("--config", args->config_path,
                  "JSON object of perception options (field names as --set)");
  std::string names;
  for (const auto& n : perception::perceptionOptionNames())
    names += (names.empty() ? "" : ", ") + n;
  cmd->add_option("--set", args->set,
                  "set one perception option, KEY=JSON_VALUE (repeatable). Keys: " + names);
  cmd->add_option("--json", args->json_out, "write the tableclear-objects/1 document to this file");
  cmd->add_option(
      "--labels", args->labels_out,
      "write the filtered cloud as PCD with a label per point (0 none, 1 table, 2+i object o<i>)");
  cmd->add_option("--png", args->png_out, "write a top-down picture of the segmentation (PNG)");
  cmd->add_flag("-q,--quiet", args->quiet, "print nothing on success");
  cmd->add_flag("-v,--verbose", args->verbose, "let PCL print its own messages");
  return [args] { return runPerceive(*args); };
}

}  // namespace tableclear::cli
