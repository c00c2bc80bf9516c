#pragma once
/// \file evaluation.hpp
/// How good perception is (issue 17): one perceived frame scored against a scene's ground truth,
/// and the perception benchmark — the generated scenes of core/benchmark_scenes.hpp seen by the
/// virtual RGB-D camera from each benchmark camera pose, two noisy frames each, perceived and
/// scored — plus the real captures whose object counts are known. `tableclear perception-bench`
/// is the command line of runPerceptionBenchmark(); tuning code calls it directly.
///
/// Scoring (scorePerception). Truth is perceiveGroundTruth(scene): its models and footprints
/// (what a camera straight above would see; a stack's base is its whole top, a leaning box its
/// projection). Footprints are compared seen from above, exactly (convex polygon clipping):
///  - matched: truth and perceived objects paired one-to-one, greedily, highest footprint IoU
///    first (ties: lower truth index, then lower perceived index), pairs with IoU ≥ match_iou;
///    precision = matched / perceived, recall = matched / truth;
///  - over_segmented: truth objects with ≥ 2 perceived "parts" — a perceived object is a part of
///    truth T when ≥ part_inside_fraction of its footprint lies inside T's and the overlap is
///    ≥ part_min_fraction of T's footprint; perceived objects matched to another truth object
///    do not count (the top of a stack lies inside its base's footprint), and a perceived object
///    is a part of one truth object at most (the one it overlaps most);
///  - under_segmented: perceived objects "containing" ≥ 2 truth objects — P contains T when
///    ≥ part_inside_fraction of T's footprint lies inside P's and the overlap is ≥
///    part_min_fraction of P's; truth objects matched to another perceived object do not count,
///    and a truth object is contained in one perceived object at most (the one overlapping most);
///  - facts: on, block_grasp, block_push of geometry::generateState on the matched truth models
///    and on their perceived partners (renamed as the truth; a perceived push direction is mapped
///    to the truth's nearest), as in tests/perception/test_perception.cpp: facts_total = facts
///    true on either side, facts_agree = true on both;
///  - hidden: with a camera given, truth objects of which less than min_visible_fraction of the
///    top surface (perceiveGroundTruth's top points) is in sight of the camera are left out of
///    `truth`; a perceived object matched to one is left out of `perceived` (neither a hit nor a
///    false positive: a camera cannot be asked to see what is behind something else).
///
/// Threads: runPerceptionBenchmark perceives scenes on `threads` threads; its rows and totals do
/// not depend on the thread count (timings aside).

#include <cstdint>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/core/scene.hpp"
#include "tableclear/perception/perceive.hpp"

namespace tableclear::perception {

struct ScoreOptions {
  double match_iou = 0.5;             ///< footprint IoU a match needs
  double part_inside_fraction = 0.5;  ///< see over_segmented / under_segmented
  double part_min_fraction = 0.1;     ///< see over_segmented / under_segmented
  /// Truth objects with less of their top in sight of the camera are hidden (needs camera_xyz).
  double min_visible_fraction = 0.5;
  /// The camera centre, scene frame: when set, hidden truth objects are left out (see above).
  std::optional<Eigen::Vector3d> camera_xyz;
  bool facts = true;  ///< compute the fact agreement (generateState twice per frame)
  /// Throws InvalidArgument naming the bad field.
  void validate() const;
};

struct PerceptionScore {
  int truth = 0;      ///< truth objects in sight (perceiveGroundTruth's models, less hidden ones)
  int hidden = 0;     ///< truth objects left out as hidden from the camera
  int perceived = 0;  ///< perceived objects, less those matched to a hidden truth object
  int matched = 0;
  int over_segmented = 0;   ///< truth objects split over ≥ 2 perceived objects
  int under_segmented = 0;  ///< perceived objects spanning ≥ 2 truth objects
  int facts_total = 0;      ///< facts true for the truth or the perceived models (matched ones)
  int facts_agree = 0;      ///< ... true for both
  double iou_sum = 0.0;     ///< sum of the matched pairs' IoU
  /// Per truth model (perceiveGroundTruth order): the perceived object matched to it, or −1.
  std::vector<int> truth_to_perceived;
  std::vector<std::string> truth_names;  ///< the scene's names of those models
  std::vector<bool> truth_hidden;        ///< per truth model
  std::vector<double> truth_best_iou;    ///< per truth model: its best IoU with any perceived
  /// Facts on one side only, "on obj3 obj1 (truth only)" (for reports and debugging).
  std::vector<std::string> fact_differences;

  /// 1 when nothing was perceived (and nothing wrongly).
  double precision() const;
  /// 1 when there was nothing to find.
  double recall() const;
  double factAgreement() const;  ///< facts_agree / facts_total (1 when there are none)
};

/// Scores one perception result against the scene it saw (see the file comment).
/// \throws InvalidArgument for invalid options.
PerceptionScore scorePerception(const Scene& truth, const PerceptionResult& seen,
                                const ScoreOptions& options = {});
/// The same with the scene's perceiveGroundTruth() already at hand (it is the slow part when a
/// scene is scored many times).
PerceptionScore scorePerception(const Scene& truth, const PerfectPerceptionResult& truth_models,
                                const PerceptionResult& seen, const ScoreOptions& options = {});

/// The facts (on, block_grasp, block_push) geometry::generateState finds for `models` on
/// `table`, as strings in the models' names ("on a b", "block_grasp a b", "block_push a b 2").
/// With `directions_of` (ground-truth models matched one to one with `models`), a push
/// direction of model i is written as the direction of directions_of[i] closest to it: the
/// principal axes of perceived points may come out in another order or sense.
std::set<std::string> factStrings(const std::vector<ObjectModel>& models, const TablePlane& table,
                                  const std::vector<ObjectModel>* directions_of = nullptr);

/// A top-down picture (PNG) of a scored frame, for looking at misses: the perceived points in
/// their segment's colour with their footprints, the truth footprints (green matched, red
/// missed, grey hidden) named with their best IoU, and `title` with the counts beneath.
std::vector<std::uint8_t> scoreViewPng(const PerfectPerceptionResult& truth,
                                       const PerceptionResult& seen, const PerceptionScore& score,
                                       const std::string& title);

/// True when perceived frames `a` and `b` (two frames of one static scene) give the same number
/// of objects, paired one-to-one at footprint IoU ≥ `iou`.
bool sameObjects(const PerceptionResult& a, const PerceptionResult& b, double iou = 0.5);

// ------------------------------------------------------------------------ the benchmark

struct BenchmarkOptions {
  int scenes = 100;        ///< perceptionBenchmarkScenes(scenes, seed)
  std::uint32_t seed = 1;  ///< the scenes' and (mixed with each frame's place) the noise's seed
  /// Camera poses by name (perceptionBenchmarkCameras(): overhead, oblique, far_oblique).
  std::vector<std::string> cameras = {"overhead", "oblique"};
  /// Only the scenes of these categories (of the `scenes` generated; empty = all).
  std::vector<std::string> categories;
  int frames = 2;   ///< noisy frames per scene and camera (stability compares the first two)
  int threads = 2;  ///< worker threads (0 = one per hardware thread)
  PerceptionOptions perception;
  ScoreOptions score;  ///< camera_xyz is set per camera
  /// The depth noise of every frame; its seed is replaced per frame (frameNoiseSeed).
  DepthNoiseOptions noise;
  RenderColourOptions colour;  ///< frames are 640×480, 45° vertical field of view
  /// When set, every frame that missed or added an object writes its scoreViewPng() here as
  /// <scene>_<camera>_f<frame>.png, and its scene as <scene>.json (tableclear-scene/1: `tableclear
  /// render` and `perceive` take it). The folder must exist.
  std::string debug_dir;
  /// Throws InvalidArgument naming the bad field (an unknown camera or category too).
  void validate() const;
};

/// The noise seed of frame `frame` of scene `scene_index` from camera `camera_index` (position in
/// BenchmarkOptions::cameras): seed·10⁶ + 1000·scene_index + 10·camera_index + frame + 1, mod 2³².
std::uint32_t frameNoiseSeed(std::uint32_t seed, int scene_index, int camera_index, int frame);

/// One perceived frame.
struct BenchmarkFrame {
  int scene_index = 0;
  std::string scene;  ///< the scene's name
  std::string category;
  std::string camera;
  int frame = 0;
  std::uint32_t noise_seed = 0;
  PerceptionStatus status = PerceptionStatus::kOk;
  std::string message;  ///< perception's message
  PerceptionScore score;
  double perceive_ms = 0.0;  ///< PerceptionResult::timings.total_ms
  double render_ms = 0.0;    ///< ray casting and noise (not part of perception)
};

/// One scene seen from one camera: did its first two frames give the same objects?
struct BenchmarkStability {
  int scene_index = 0;
  std::string camera;
  bool stable = false;
  int objects_first = 0, objects_second = 0;
};

/// Totals over a set of frames.
struct BenchmarkTotals {
  std::string camera;
  std::string category;  ///< "all" for a camera's totals
  int scenes = 0;
  int frames = 0;
  int failed_frames = 0;  ///< status != kOk (no table found: nothing perceived)
  int truth = 0, hidden = 0, perceived = 0, matched = 0;
  int over_segmented = 0, under_segmented = 0;
  int facts_total = 0, facts_agree = 0;
  int stable = 0, stability_checked = 0;  ///< scenes whose two frames gave the same objects
  double iou_sum = 0.0;
  double median_ms = 0.0, max_ms = 0.0;  ///< perceive time per frame
  double precision() const;
  double recall() const;
  double factAgreement() const;
  double stability() const;  ///< stable / stability_checked (1 when none)
  double meanIoU() const;    ///< over matched pairs
};

struct BenchmarkResult {
  /// Scene by scene (benchmark order), then camera (options order), then frame.
  std::vector<BenchmarkFrame> frames;
  std::vector<BenchmarkStability> stability;  ///< scene by scene, then camera
  std::vector<BenchmarkTotals> per_camera;    ///< options.cameras order
  /// Camera by camera, then category (perceptionBenchmarkCategories() order; those present).
  std::vector<BenchmarkTotals> per_category;
  double wall_s = 0.0;
  int threads = 1;
};

/// Called after each scene (all its cameras and frames), from the worker that did it, one call
/// at a time: (scenes done, scenes in all, the scene's frames).
using BenchmarkProgress =
    std::function<void(int done, int total, const std::vector<BenchmarkFrame>& scene_frames)>;

/// Generates the scenes, renders `frames` noisy frames per scene and camera, perceives them
/// (FrameSource::kCameraPose) and scores them. \throws InvalidArgument for bad options.
BenchmarkResult runPerceptionBenchmark(const BenchmarkOptions& options = {},
                                       const BenchmarkProgress& progress = {});

/// Totals of a subset of frames (and of the stability records of the same scenes and camera).
BenchmarkTotals totalsOf(const std::vector<const BenchmarkFrame*>& frames,
                         const std::vector<const BenchmarkStability*>& stability);

// ------------------------------------------------------------------------ real captures

/// A real capture of the repository's data/captures (PCL's test data) whose object count is known.
struct RealCapture {
  std::string file;         ///< name in the folder
  std::string description;  ///< what is on the table
  int objects = 0;          ///< how many objects perception should find
};
/// frame_20121214T142255.814212.pcd (an open laptop and a printed cardboard box on a carpet
/// floor: 2) and table_scene_mug_stereo_textured.pcd (a mug on a textured table: 1), both in
/// the camera frame (FrameSource::kTable).
const std::vector<RealCapture>& knownRealCaptures();

struct RealCaptureResult {
  RealCapture capture;
  PerceptionStatus status = PerceptionStatus::kOk;
  std::string message;
  int perceived = 0;
  bool right = false;  ///< status kOk and perceived == capture.objects
  double perceive_ms = 0.0;
};

/// Perceives every known capture found in `folder` (missing files are skipped).
/// \throws InputError when `folder` is not a folder or a file cannot be read.
std::vector<RealCaptureResult> perceiveRealCaptures(const std::string& folder,
                                                    const PerceptionOptions& options = {});

// ------------------------------------------------------------------------ reports

/// Targets of issue 17 for precision and recall, per camera pose.
constexpr double kPrecisionTarget = 0.95;
constexpr double kRecallTarget = 0.95;

/// What the report says about how it was made.
struct BenchmarkReportInfo {
  std::string command;  ///< the command line that reproduces it
  std::string machine;  ///< e.g. "2 hardware threads"
};

/// One row per frame: scene, category, camera, frame, noise seed, status, truth, hidden,
/// perceived, matched, over, under, facts_total, facts_agree, mean IoU, perceive_ms, render_ms.
std::string benchmarkCsv(const BenchmarkResult& result);
/// Markdown: the command, per-camera totals with the targets marked met/missed, per-camera ×
/// category tables, the real captures, and the frames that missed objects.
std::string benchmarkMarkdown(const BenchmarkResult& result,
                              const std::vector<RealCaptureResult>& real,
                              const BenchmarkReportInfo& info);
/// JSON (format "tableclear-perception-bench/1"): totals per camera and per category, stability,
/// the real captures, the targets and whether they are met.
std::string benchmarkSummaryJson(const BenchmarkResult& result,
                                 const std::vector<RealCaptureResult>& real,
                                 const BenchmarkReportInfo& info);
/// The headline table (per camera: scenes, precision, recall, over, under, facts, stability,
/// median and max ms), for the terminal.
std::string benchmarkHeadline(const BenchmarkResult& result);

}  // namespace tableclear::perception
