#pragma once
/// \file perceive.hpp
/// Perception (docs/design.md "The loop" step 2, thesis §4.3–4.4.1): from one depth observation to
/// the table plane and one ObjectModel per object on it.
///
/// Pipeline: crop (range from the camera, optional scene-frame box) → thinning (image
/// decimation, optional voxel grid) →
/// statistical outlier removal → RANSAC table plane (the largest plane facing up / the camera,
/// normal pointing up) → 2D convex hull of its inliers → polygonal prism above the hull →
/// supervoxels (VCCS) + LCCP → over-segmented objects merged, segments under a minimum size,
/// too thin, or cut by the table's outline dropped → tableclear::
/// buildObjectModel per segment (the same recipe as perfect perception, so both paths feed the
/// same state generation).
///
/// Frames. The output is in the scene frame (table top z ≈ 0, z up). Where that frame comes
/// from is FrameSource: the cloud is already in it, or a camera pose maps the cloud into it, or
/// the table found defines it (see FrameSource::kTable).
///
/// Determinism: every stage is deterministic. RANSAC is PCL's, which seeds its generator with
/// a fixed value (12345) when asked for non-random behaviour, as here.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/object_model.hpp"
#include "tableclear/core/perception_status.hpp"
#include "tableclear/core/pose.hpp"
#include "tableclear/core/termination.hpp"
#include "tableclear/perception/cloud.hpp"

namespace tableclear::perception {

/// Where the scene frame comes from.
enum class FrameSource {
  kScene,       ///< the cloud is already in the scene frame (z up)
  kCameraPose,  ///< PerceptionInput::camera_to_scene maps the cloud (camera frame) to the scene
  /// The cloud is in the camera frame, camera at its origin; the table plane found defines the
  /// scene frame: origin = the camera centre projected on the plane, z = the plane normal
  /// (towards the camera), x = the camera's optical axis (+z) projected on the plane. So a
  /// user's own capture works without calibration.
  kTable,
};

struct PerceptionOptions {
  // --- crop
  double min_range_m = 0.1;  ///< points nearer the camera are dropped (not used with kScene)
  double max_range_m = 3.0;  ///< points farther from the camera are dropped (not with kScene)
  /// Scene-frame box kept (with kTable: applied to the object candidates above the table).
  Eigen::Vector3d crop_min = Eigen::Vector3d::Constant(-1e9);
  Eigen::Vector3d crop_max = Eigen::Vector3d::Constant(1e9);
  // --- thinning
  /// Organised clouds keep every `decimation`-th pixel of every `decimation`-th row (1 = all).
  /// Thinning in the image keeps the sensor's own sampling, so "the largest plane" still means
  /// the plane covering most of the image (a voxel grid would favour far, large planes: on the
  /// mug capture it picks the floor instead of the table). At 0.7 m a 640×480 Kinect's pixels
  /// are 1.2 mm apart: decimation 2 stays well below the 5 mm supervoxel voxels.
  int decimation = 2;
  /// A voxel grid at this leaf size after decimation (0 = off), for dense unorganised clouds.
  double downsample_leaf_m = 0.0;
  // --- statistical outlier removal (thesis: k = 10, 1σ)
  int outlier_neighbours = 10;
  double outlier_stddev = 1.0;
  // --- table plane
  double plane_threshold_m = 0.01;  ///< RANSAC inlier distance
  int plane_max_iterations = 1000;  ///< RANSAC iterations per plane tried
  /// The plane's normal must be within this of scene +z (kScene, kCameraPose), deg.
  double plane_max_tilt_deg = 30.0;
  /// kTable: the plane must face the camera: angle between its normal and the direction to the
  /// camera (from the inliers' centroid) below this, deg.
  double plane_max_view_angle_deg = 80.0;
  int plane_max_tries = 5;      ///< planes tried (largest first) before giving up
  int plane_min_inliers = 500;  ///< smaller planes are no table
  // --- polygonal prism above the table hull (thesis: 1.5 cm to 50 cm)
  double prism_min_height_m = 0.015;
  double prism_max_height_m = 0.5;
  // --- supervoxels (VCCS) and LCCP
  /// VCCS voxel. 8 mm rather than the thesis's 5 mm: on the real stereo capture of the mug the
  /// 5 mm voxels' normals follow the sensor noise and LCCP cuts the mug's rim into two arcs (the
  /// near outer wall and the far inner wall + handle); 8 mm voxels keep it whole. On the
  /// virtual Kinect-like camera the thesis scenes segment identically with either.
  double voxel_resolution_m = 0.005;
  double seed_resolution_m = 0.025;
  /// VCCS weights (thesis §4.3.2: spatial distance, colour, normals). Colour is used where the
  /// cloud has it (a cloud without colour is uniformly grey, so the weight then does nothing):
  /// on the mug capture it keeps the plain mug in one piece on the textured table.
  double color_importance = 0.2;
  double spatial_importance = 1.0;
  double normal_importance = 4.0;
  double concavity_tolerance_deg = 15.0;
  double smoothness_threshold = 0.1;
  int min_segment_supervoxels =
      5;  ///< segments of at most this many supervoxels join their largest neighbour
  /// Extended convexity (LCCP's k = 1): an edge is convex only if it is between convex
  /// neighbours too. On by default: without it a 5 cm cube touching a 6 cm box merges with it
  /// (the 1 cm of visible face between their tops is smoothed away by 2 cm supervoxels).
  bool use_extended_convexity = true;
  bool use_sanity_criterion = true;
  /// Touching objects of one height have coplanar tops that LCCP cannot cut; colour can. A
  /// segment wider than this across (wider than any object the gripper could take: its 7 cm
  /// opening) is cut where neighbouring supervoxels' chromaticities differ by more than
  /// color_split_distance. 0 = never; clouds without colour are never cut.
  double color_split_width_m = 0.075;
  double color_split_distance = 0.02;  ///< chromaticity (r, g) / (r + g + b) difference
  /// Brightness (r + g + b) difference, as a fraction of the brighter, between two upward-facing
  /// supervoxels of a wide segment that cuts it (tops of one orientation are lit alike; side
  /// faces are not compared). >= 1 = never.
  double color_split_brightness = 0.15;
  /// Seams refined point by point (issue 32): a supervoxel straddling the seam of two touching
  /// objects goes whole to one of them, which put a strip of up to half a supervoxel of one
  /// object into the other (two touching 6.5 cm boxes came out 7.0 and 6.4 cm wide: the first
  /// too wide for the 7 cm gripper). Each point within this of another segment then joins that
  /// segment when both are of one colour each (chromaticity spread within color_split_distance),
  /// of different colours (means more than twice color_split_distance apart), and the point's
  /// chromaticity is less than half as far from the other's mean as from its own. 0 = never.
  double seam_band_m = 0.02;
  // --- objects
  int min_object_points = 40;  ///< smaller segments are noise, not objects
  /// Objects are modelled from their top-surface points: the highest point of each cell of this
  /// size on the table (0 = every point of the segment). Side faces seen obliquely then weigh
  /// on the model no more than a view from straight above would let them (as in
  /// perfect_perception.hpp).
  double top_cell_m = 0.003;
  /// Segments whose footprint is narrower than this (oriented box, across) are side faces or
  /// edges cut off an object, and are dropped.
  double min_object_width_m = 0.015;
  /// LCCP cuts an object at its concavities (a mug's inner wall, its handle). Segments whose
  /// footprints overlap by at least this fraction of the smaller footprint are merged into one
  /// object, unless one stands on the other (> 1 = never merge). Seen obliquely, the same holds
  /// for a side face and its top.
  double merge_overlap_fraction = 0.2;
  /// "Stands on": its lowest point at most this far below the other's highest point, and its
  /// highest point more than this above the other's (a top face split from its own side faces
  /// starts where they end too, but does not rise above them).
  double stack_tolerance_m = 0.01;
  /// A segment narrower than this across and taller than wide is a face of an object seen from
  /// the side (a wall), not an object: nothing that narrow is graspable (the gripper closes to
  /// 3 cm), and seen steeply a face loses pixels at its depth jumps, so that its supervoxels do
  /// not connect to its object's top. It joins the nearest segment within wall_merge_gap_m
  /// whose top is as high as its own (within stack_tolerance_m). On the oblique thesis camera
  /// bottles and cartons 25 cm tall otherwise came out as a top and a separate side.
  double wall_max_width_m = 0.03;
  double wall_merge_gap_m = 0.015;  ///< 0 = walls are never merged
  /// What is seen of a stack's base around the object on it can be two strips, unconnected:
  /// two segments whose tops are at one height (stack_tolerance_m) and on both of which the
  /// same segment stands (its footprint within wall_merge_gap_m of theirs) are merged.
  bool merge_stack_base = true;
  /// Touching objects of one colour and height are one segment that neither LCCP nor colour
  /// can cut; where they are not aligned, their joint footprint has a notch on either side of
  /// the seam (the table contact outline). A segment wider than this both ways (no single
  /// object the gripper could take) with two notches at least notch_min_depth_m deep is cut
  /// along the shortest line between two of them that leaves at least a third of its points on
  /// each side, and its parts again. 0 = never.
  double notch_split_width_m = 0.07;
  double notch_min_depth_m = 0.008;
  /// Objects whose footprint comes closer than this to the table outline are dropped: they are
  /// at the edge of the table or of the view, seen in part, or stand beside the table (walls,
  /// furniture) rather than on it (0 = keep them).
  double table_edge_margin_m = 0.01;
  /// Organised input: objects with points within this many pixels of the edge of the image's
  /// part with depth (sensors have dead bands at the edges) are cut by the view, seen in part,
  /// and are dropped (0 = keep them).
  int image_border_px = 8;
  /// ... when at least this fraction of their points is there (a corner clipped off an object
  /// leaves it well modelled).
  double image_border_fraction = 0.05;
  bool verbose = false;  ///< let PCL print its own messages
  /// Throws InvalidArgument naming the first bad field and its value.
  void validate() const;
};

/// Parses a JSON object whose keys are PerceptionOptions' field names (crop_min / crop_max as
/// [x, y, z]) over `base`.
/// \throws InputError kMalformedFile (not JSON), kInvalidContent (unknown key, wrong type or a
///   value validate() rejects), naming `source` and the key.
PerceptionOptions perceptionOptionsFromJson(const std::string& text, const std::string& source,
                                            PerceptionOptions base = {});

/// Sets one option from its JSON field name and a JSON value text ("0.01", "true", "[0,0,0]"),
/// as `--set key=value` on the command line. \throws InputError kUsage naming the key.
void setPerceptionOption(PerceptionOptions* options, const std::string& key,
                         const std::string& value);

/// Names of every field perceptionOptionsFromJson() accepts, for help texts.
std::vector<std::string> perceptionOptionNames();

struct PerceptionInput {
  const Cloud* cloud = nullptr;
  FrameSource frame = FrameSource::kScene;
  Pose camera_to_scene = Pose::Identity();  ///< used with kCameraPose
  /// The caller's termination condition (core/termination.hpp; the loop sets its step's),
  /// checked between the stages: kStopped. Default: never.
  Termination stop;
};

// How a perception ended: core/perception_status.hpp (the loop core reads it without linking
// this module).
using tableclear::PerceptionStatus;
using tableclear::perceptionStatusName;

struct PerceptionTimings {
  double filter_ms = 0.0;   ///< crop, thinning, outlier removal
  double table_ms = 0.0;    ///< RANSAC, hull, frame
  double segment_ms = 0.0;  ///< prism, supervoxels, LCCP
  double model_ms = 0.0;    ///< ObjectModels
  double total_ms = 0.0;
};

/// Point labels of PerceptionResult::labelled_points.
constexpr int kLabelNone = 0;   ///< kept by the filters, neither table nor object
constexpr int kLabelTable = 1;  ///< a table-plane inlier
/// Object i (PerceptionResult::objects[i]) has label kLabelFirstObject + i.
constexpr int kLabelFirstObject = 2;

struct PerceptionResult {
  PerceptionStatus status = PerceptionStatus::kOk;
  std::string message;  ///< what went wrong (status != kOk), or a one-line summary
  TablePlane table;     ///< scene frame; outline = 2D convex hull of the table inliers (CCW)
  std::vector<ObjectModel> objects;  ///< named o0, o1, … in order of centroid x, then y
  /// Object i's segment: all its points (scene frame, after filtering); its model was built from
  /// their top-surface subset (PerceptionOptions::top_cell_m).
  std::vector<std::vector<Eigen::Vector3d>> object_points;
  Pose camera_to_scene = Pose::Identity();  ///< the frame used (identity with kScene)
  /// Every point that survived the filters, scene frame, with its label (kLabel*).
  std::vector<Eigen::Vector3f> labelled_points;
  std::vector<int> labels;
  std::size_t input_points = 0;     ///< finite points in the input
  std::size_t filtered_points = 0;  ///< after crop, thinning and outlier removal
  std::size_t prism_points = 0;     ///< above the table, inside the prism
  int dropped_at_image_border =
      0;  ///< segments dropped as cut by the image's edge (image_border_px)
  PerceptionTimings timings;
};

/// Runs the pipeline. Expected failures (empty cloud, no table) are statuses.
/// \throws InvalidArgument when options are invalid or input.cloud is null.
PerceptionResult perceive(const PerceptionInput& input, const PerceptionOptions& options = {});

/// Writes the labelled points as a binary PCD (fields x y z rgb label; colour by label),
/// atomically (a temporary file in the same folder, renamed). \throws InputError kOutputError.
void writeLabelledCloud(const std::string& path, const PerceptionResult& result);

/// A top-down picture of the segmentation as PNG bytes: table hull grey, each object's points in
/// its own colour with its footprint outlined and its name; about `pixels_per_m` pixels a metre.
std::vector<std::uint8_t> renderTopViewPng(const PerceptionResult& result,
                                           double pixels_per_m = 1000.0);

}  // namespace tableclear::perception
