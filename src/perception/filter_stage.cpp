// perceive()'s filter stage (stages.hpp): crop, thinning, outlier removal.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>

#include "stages.hpp"

namespace tableclear::perception::stages {
namespace {

bool finite(const Eigen::Vector3f& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

/// The input's points after the crop and the decimation, and what the later filters need.
struct Cropped {
  CloudT::Ptr cloud{new CloudT};
  /// Index in the input of every point of `cloud` (for the image-border test), while known.
  std::vector<std::size_t> pixel;
  pcl::Indices finite_points;  ///< the points of `cloud` that are not NaN
  bool organised = false;      ///< `cloud` is organised (the input was)
  std::size_t input_points = 0;
  ImageExtent extent;
};

/// Crop and decimation. An organised input stays organised (decimated, NaN where a point is
/// dropped): the outlier removal's neighbour search then walks the image
/// (pcl::search::OrganizedNeighbor) instead of building a k-d tree — the same neighbours, found
/// several times faster.
Cropped cropInput(const PerceptionInput& input, const PerceptionOptions& o) {
  const Cloud& in = *input.cloud;
  Cropped c;
  const bool camera_frame_input = input.frame != FrameSource::kScene;
  const Eigen::Isometry3f to_scene = input.frame == FrameSource::kCameraPose
                                         ? input.camera_to_scene.cast<float>()
                                         : Eigen::Isometry3f::Identity();
  const bool box_now = input.frame != FrameSource::kTable;
  const bool has_rgb = in.rgb.size() == in.points.size();
  const bool organised =
      in.organised() && in.width > 0 &&
      in.points.size() == static_cast<std::size_t>(in.width) * static_cast<std::size_t>(in.height);
  const bool decimate = organised && o.decimation > 1;
  const auto width = static_cast<std::size_t>(std::max(in.width, 1));
  const auto step = decimate ? static_cast<std::size_t>(o.decimation) : std::size_t{1};
  const std::size_t out_width = organised ? (width + step - 1) / step : 0;
  const std::size_t out_height =
      organised ? (static_cast<std::size_t>(in.height) + step - 1) / step : 0;
  c.organised = organised;
  CloudT::Ptr& cloud = c.cloud;
  std::vector<std::size_t>& pixel = c.pixel;
  PointT nan_point;
  nan_point.x = nan_point.y = nan_point.z = std::numeric_limits<float>::quiet_NaN();
  if (organised) {
    cloud->resize(out_width * out_height, nan_point);
    cloud->width = static_cast<std::uint32_t>(out_width);
    cloud->height = static_cast<std::uint32_t>(out_height);
    cloud->is_dense = false;
    pixel.assign(cloud->size(), 0);
  } else {
    cloud->reserve(in.points.size());
    pixel.reserve(in.points.size());
  }
  pcl::Indices& finite_points = c.finite_points;
  finite_points.reserve(organised ? cloud->size() : in.points.size());
  int& u_lo = c.extent.u_lo;
  int& u_hi = c.extent.u_hi;
  int& v_lo = c.extent.v_lo;
  int& v_hi = c.extent.v_hi;
  for (std::size_t i = 0; i < in.points.size(); ++i) {
    const Eigen::Vector3f& p = in.points[i];
    if (!finite(p)) continue;
    ++c.input_points;
    if (in.width > 0) {
      const auto u = static_cast<int>(i % width), v = static_cast<int>(i / width);
      u_lo = std::min(u_lo, u), u_hi = std::max(u_hi, u), v_lo = std::min(v_lo, v),
      v_hi = std::max(v_hi, v);
    }
    if (decimate && ((i / width) % step != 0 || (i % width) % step != 0)) continue;
    if (camera_frame_input) {
      const float r = p.norm();
      if (r < o.min_range_m || r > o.max_range_m) continue;
    }
    const Eigen::Vector3f q = to_scene * p;
    if (box_now && !inCropBox(q, o)) continue;
    PointT pt;
    pt.getVector3fMap() = q;
    if (has_rgb) {
      pt.r = in.rgb[i][0], pt.g = in.rgb[i][1], pt.b = in.rgb[i][2];
    } else {
      pt.r = pt.g = pt.b = 128;
    }
    pt.a = 255;
    if (organised) {
      const std::size_t k = ((i / width) / step) * out_width + (i % width) / step;
      (*cloud)[k] = pt;
      pixel[k] = i;
      finite_points.push_back(static_cast<pcl::index_t>(k));
    } else {
      finite_points.push_back(static_cast<pcl::index_t>(cloud->size()));
      cloud->push_back(pt);
      pixel.push_back(i);
    }
  }
  return c;
}

/// Drops the NaN points of an organised cloud: the voxel grid and the small-cloud path want the
/// points only.
void compactCloud(Cropped* c) {
  CloudT::Ptr compact(new CloudT);
  std::vector<std::size_t> compact_pixel;
  compact->reserve(c->finite_points.size());
  compact_pixel.reserve(c->finite_points.size());
  for (std::size_t j = 0; j < c->finite_points.size(); ++j) {
    const auto k = static_cast<std::size_t>(c->finite_points[j]);
    compact->push_back((*c->cloud)[k]);
    compact_pixel.push_back(c->pixel[k]);
    c->finite_points[j] = static_cast<pcl::index_t>(j);
  }
  c->cloud = compact;
  c->pixel = std::move(compact_pixel);
}

/// The voxel grid of downsample_leaf_m. A voxel's centroid is no pixel: the pixels are lost.
void voxelGridThin(Cropped* c, const PerceptionOptions& o) {
  CloudT::Ptr thinned(new CloudT);
  pcl::VoxelGrid<PointT> grid;
  grid.setInputCloud(c->cloud);
  const auto leaf = static_cast<float>(o.downsample_leaf_m);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.filter(*thinned);
  c->pixel.clear();
  c->cloud = thinned;
  c->finite_points.resize(c->cloud->size());
  for (std::size_t j = 0; j < c->cloud->size(); ++j)
    c->finite_points[j] = static_cast<pcl::index_t>(j);
}

/// Statistical outlier removal over the finite points; the result is compact.
void removeOutliers(Cropped* c, const PerceptionOptions& o) {
  CloudT::Ptr kept(new CloudT);
  pcl::StatisticalOutlierRemoval<PointT> sor;
  sor.setInputCloud(c->cloud);
  sor.setIndices(pcl::make_shared<pcl::Indices>(std::move(c->finite_points)));
  sor.setMeanK(o.outlier_neighbours);
  sor.setStddevMulThresh(o.outlier_stddev);
  pcl::Indices kept_indices;
  sor.filter(kept_indices);
  kept->reserve(kept_indices.size());
  std::vector<std::size_t> kept_pixel;
  kept_pixel.reserve(c->pixel.empty() ? 0 : kept_indices.size());
  for (const auto i : kept_indices) {
    kept->push_back((*c->cloud)[static_cast<std::size_t>(i)]);
    if (!c->pixel.empty()) kept_pixel.push_back(c->pixel[static_cast<std::size_t>(i)]);
  }
  c->cloud = kept;
  c->pixel = std::move(kept_pixel);
}

}  // namespace

bool inCropBox(const Eigen::Vector3f& p, const PerceptionOptions& o) {
  return p.x() >= o.crop_min.x() && p.y() >= o.crop_min.y() && p.z() >= o.crop_min.z() &&
         p.x() <= o.crop_max.x() && p.y() <= o.crop_max.y() && p.z() <= o.crop_max.z();
}

FilterStage filterStage(const PerceptionInput& input, const PerceptionOptions& o) {
  Cropped c = cropInput(input, o);
  if (c.organised && (o.downsample_leaf_m > 0 ||
                      c.finite_points.size() <= static_cast<std::size_t>(o.outlier_neighbours))) {
    compactCloud(&c);
  }
  if (o.downsample_leaf_m > 0 && !c.cloud->empty()) voxelGridThin(&c, o);
  if (c.finite_points.size() > static_cast<std::size_t>(o.outlier_neighbours))
    removeOutliers(&c, o);
  FilterStage out;
  out.cloud = c.cloud;
  out.pixel = std::move(c.pixel);
  out.input_points = c.input_points;
  out.depth_extent = c.extent;
  if (out.cloud->size() < 3) {
    out.status = PerceptionStatus::kEmptyCloud;
    out.message = out.input_points == 0
                      ? "the cloud has no finite point"
                      : "no point left after cropping and filtering (" +
                            std::to_string(out.input_points) + " finite points in the input)";
  }
  return out;
}

}  // namespace tableclear::perception::stages
