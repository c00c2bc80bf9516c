#pragma once
/// \file stages.hpp
/// The stages of perceive() (perceive.hpp), inside the perception module: filter → table →
/// segment → model. Each takes what it needs and returns what it found in a struct of its own;
/// perceive() only runs them in order, times them and turns a stage's failure into the
/// result's status. Internal header: it speaks PCL, which stays inside src/perception.

#include <climits>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <pcl/PointIndices.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Core>

#include "tableclear/core/object_model.hpp"
#include "tableclear/core/pose.hpp"
#include "tableclear/perception/perceive.hpp"

namespace tableclear::perception::stages {

using PointT = pcl::PointXYZRGBA;
using CloudT = pcl::PointCloud<PointT>;

constexpr double kDegToRad = M_PI / 180.0;

/// The part of an organised input's image that has depth (sensors have dead bands at the
/// edges): the pixel bounds of its finite points, inclusive. Empty (lo > hi) when unknown.
struct ImageExtent {
  int u_lo = INT_MAX, u_hi = -1, v_lo = INT_MAX, v_hi = -1;
};

// --- filter: crop, thinning, outlier removal

struct FilterStage {
  PerceptionStatus status = PerceptionStatus::kOk;  ///< kEmptyCloud when under 3 points are left
  std::string message;                              ///< why, when status != kOk
  /// The points kept, scene frame (camera frame with FrameSource::kTable: the table defines
  /// the scene frame later). Organised (NaN where dropped) only while the outlier removal
  /// needed it; never null.
  CloudT::Ptr cloud;
  /// Index in the input of every point of `cloud`; empty when not known (voxel grid).
  std::vector<std::size_t> pixel;
  std::size_t input_points = 0;  ///< finite points of the input
  ImageExtent depth_extent;      ///< organised inputs only
};

/// Whether a scene-frame point is inside PerceptionOptions' crop box.
bool inCropBox(const Eigen::Vector3f& p, const PerceptionOptions& o);

/// Crop (range from the camera; the scene-frame box unless the table defines the frame),
/// image decimation, optional voxel grid and statistical outlier removal.
FilterStage filterStage(const PerceptionInput& input, const PerceptionOptions& o);

// --- table: RANSAC plane, frame, 2D convex hull

struct TableStage {
  PerceptionStatus status =
      PerceptionStatus::kOk;  ///< kNoTable when no plane passes, or its hull is degenerate
  std::string message;        ///< why, when status != kOk
  bool plane_found = false;   ///< a plane passed the table rules (even if its hull then failed)
  pcl::PointIndices::Ptr inliers{new pcl::PointIndices};  ///< the plane's points (filtered cloud)
  /// Scene frame. Once the plane is found: normal and d; once its hull is: the outline too.
  TablePlane table;
  /// The frame used, set with FrameSource::kTable (from the plane) and kCameraPose (the input's).
  std::optional<Pose> camera_to_scene;
  CloudT::Ptr
      hull;  ///< the 2D convex hull of the inliers projected on the plane (when status == kOk)
  /// In-plane axes of the table (footprints are drawn in them), e2 = normal × e1.
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX(), e2 = Eigen::Vector3d::UnitY();
};

/// The largest plane that passes the table rules, its frame and hull. With FrameSource::kTable
/// the plane defines the scene frame and `cloud` is moved into it (in place).
TableStage tableStage(const CloudT::Ptr& cloud, const PerceptionInput& input,
                      const PerceptionOptions& o);

// --- segment: prism, supervoxels + LCCP, grouping, colour split

struct SegmentStage {
  pcl::PointIndices prism;  ///< indices in the filtered cloud of the object candidates
  CloudT::Ptr candidates;   ///< their points, in that order; never null
  /// Segment label of every candidate (0: none; labels start at 1 like supervoxel labels).
  std::vector<std::uint32_t> label;
};

/// The candidates (the points in the prism above the table's hull, inside the crop box when
/// it was not applied by the filter) cut into segments: supervoxels, LCCP's edge
/// classification, our grouping of them and the colour split of too-wide segments.
SegmentStage segmentStage(const CloudT::Ptr& cloud, const TableStage& table, bool crop_candidates,
                          const PerceptionOptions& o);

// --- model: segments, merges, one ObjectModel per segment

/// A segment of the object candidates: its points (indices) and their centroid.
struct Segment {
  Eigen::Vector3d centroid;
  std::vector<std::size_t> members;
};

/// The labelled candidates as segments of at least min_object_points points, in order of
/// centroid x, then y.
std::vector<Segment> collectSegments(const CloudT& candidates,
                                     const std::vector<std::uint32_t>& label,
                                     const PerceptionOptions& o);

/// LCCP cuts an object at its concave parts: a mug's inner wall from its outer wall, its handle
/// from its body. Two segments whose footprints overlap by at least merge_overlap_fraction of
/// the smaller one are one object, unless one stands on the other (its lowest point at most
/// stack_tolerance_m below the other's highest). Merges the best pair until none is left;
/// returns how many merges were made.
int mergeOverlappingSegments(const CloudT& cloud, const TablePlane& table,
                             const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                             const PerceptionOptions& o, std::vector<Segment>* segments);

/// The image-border test of organised inputs: whether a candidate lies within image_border_px
/// of the edge of the image's part with depth.
struct ImageBorder {
  bool known = false;  ///< organised input, pixels known, image_border_px > 0
  int width = 0;       ///< of the input image
  int border_px = 0;
  ImageExtent extent;
  const std::vector<std::size_t>* pixel = nullptr;  ///< FilterStage::pixel
  const pcl::Indices* prism = nullptr;              ///< SegmentStage::prism.indices

  bool at(std::size_t candidate) const;
};

struct ModelStage {
  std::vector<ObjectModel> objects;                         ///< named o0, o1, …
  std::vector<std::vector<Eigen::Vector3d>> object_points;  ///< each object's segment points
  std::vector<int> candidate_object;  ///< object index of every candidate, -1 for none
  int merged = 0;                     ///< merges of overlapping segments
  int notch_cuts = 0;                 ///< cuts of too-wide segments between footprint notches
  int degenerate = 0;                 ///< segments without a model
  int thin = 0;                       ///< narrower than min_object_width_m
  int cut = 0;                        ///< closer than table_edge_margin_m to the table's outline
  int clipped = 0;                    ///< cut by the image's edge
};

/// Segments (collectSegments), their merges, then one ObjectModel per segment from its
/// top-surface points, dropping the segments cut by the image's edge, degenerate, too thin or
/// at the table's edge.
ModelStage modelStage(const SegmentStage& segments, const TableStage& table,
                      const ImageBorder& border, const PerceptionOptions& o);

}  // namespace tableclear::perception::stages
