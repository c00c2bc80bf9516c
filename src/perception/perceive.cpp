// The perception pipeline (perceive.hpp). The only file that includes PCL's filters, sample
// consensus and segmentation headers.

#include "tableclear/perception/perceive.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/console/print.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/project_inliers.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/extract_polygonal_prism_data.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>
#include <pcl/surface/convex_hull.h>

namespace tableclear::perception {
namespace {

using PointT = pcl::PointXYZRGBA;
using CloudT = pcl::PointCloud<PointT>;
using Clock = std::chrono::steady_clock;

constexpr double kDegToRad = M_PI / 180.0;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

bool finite(const Eigen::Vector3f& p) { return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()); }

bool inBox(const Eigen::Vector3f& p, const PerceptionOptions& o) {
  return p.x() >= o.crop_min.x() && p.y() >= o.crop_min.y() && p.z() >= o.crop_min.z() &&
         p.x() <= o.crop_max.x() && p.y() <= o.crop_max.y() && p.z() <= o.crop_max.z();
}

/// Applies an isometry to every point of a PCL cloud, in place.
void transformInPlace(CloudT* cloud, const Eigen::Isometry3f& t) {
  for (auto& p : *cloud) p.getVector3fMap() = t * p.getVector3fMap();
}

struct PlaneFit {
  pcl::PointIndices::Ptr inliers{new pcl::PointIndices};
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  float d = 0.0f;
};

/// The largest plane that passes the table rules, trying up to plane_max_tries planes: each
/// rejected plane's inliers are set aside and RANSAC runs again on what is left.
bool findTablePlane(const CloudT::Ptr& cloud, FrameSource frame, const PerceptionOptions& o, PlaneFit* out,
                    std::string* why) {
  pcl::SACSegmentation<PointT> seg;
  seg.setOptimizeCoefficients(true);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(o.plane_threshold_m);
  seg.setMaxIterations(o.plane_max_iterations);
  seg.setInputCloud(cloud);
  const bool up_known = frame != FrameSource::kTable;
  if (up_known) {
    // RANSAC only proposes planes within the tilt limit of scene +z.
    seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
    seg.setAxis(Eigen::Vector3f::UnitZ());
    seg.setEpsAngle(o.plane_max_tilt_deg * kDegToRad);
  } else {
    seg.setModelType(pcl::SACMODEL_PLANE);
  }
  pcl::IndicesPtr remaining(new pcl::Indices(cloud->size()));
  for (std::size_t i = 0; i < cloud->size(); ++i) (*remaining)[i] = static_cast<pcl::index_t>(i);

  for (int attempt = 0; attempt < o.plane_max_tries; ++attempt) {
    if (static_cast<int>(remaining->size()) < o.plane_min_inliers) break;
    seg.setIndices(remaining);
    pcl::PointIndices::Ptr inliers(new pcl::PointIndices);
    pcl::ModelCoefficients coefficients;
    seg.segment(*inliers, coefficients);
    if (static_cast<int>(inliers->indices.size()) < o.plane_min_inliers || coefficients.values.size() != 4) {
      *why = "the largest plane left has " + std::to_string(inliers->indices.size()) + " points (at least " +
             std::to_string(o.plane_min_inliers) + " needed)";
      break;
    }
    Eigen::Vector3f n(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
    float d = coefficients.values[3];
    const float len = n.norm();
    n /= len;
    d /= len;
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
    for (const auto i : inliers->indices) centroid += (*cloud)[static_cast<std::size_t>(i)].getVector3fMap();
    centroid /= static_cast<float>(inliers->indices.size());
    bool ok = false;
    if (up_known) {
      if (n.z() < 0) n = -n, d = -d;
      ok = std::acos(std::clamp(static_cast<double>(n.z()), -1.0, 1.0)) <= o.plane_max_tilt_deg * kDegToRad + 1e-9;
      if (!ok) *why = "the planes found are tilted more than plane_max_tilt_deg from +z";
    } else {
      const Eigen::Vector3f to_camera = -centroid;  // camera at the origin
      if (n.dot(to_camera) < 0) n = -n, d = -d;
      const double cos_angle = n.dot(to_camera.normalized());
      ok = std::acos(std::clamp(cos_angle, -1.0, 1.0)) <= o.plane_max_view_angle_deg * kDegToRad;
      if (!ok) *why = "the planes found do not face the camera (plane_max_view_angle_deg)";
    }
    if (ok) {
      out->inliers = inliers;
      out->normal = n;
      out->d = d;
      return true;
    }
    // Set this plane aside and look for the next largest.
    std::vector<char> taken(cloud->size(), 0);
    for (const auto i : inliers->indices) taken[static_cast<std::size_t>(i)] = 1;
    pcl::IndicesPtr rest(new pcl::Indices);
    rest->reserve(remaining->size());
    for (const auto i : *remaining) {
      if (!taken[static_cast<std::size_t>(i)]) rest->push_back(i);
    }
    remaining = rest;
  }
  if (why->empty()) *why = "no plane found";
  return false;
}

/// Scene frame defined by the table (FrameSource::kTable), as camera → scene.
Pose tableFrame(const Eigen::Vector3d& n, double d) {
  const Eigen::Vector3d origin = -d * n;  // the camera centre (0) projected on the plane
  Eigen::Vector3d x = Eigen::Vector3d::UnitZ() - n.z() * n;
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX() - n.x() * n;
  x.normalize();
  const Eigen::Vector3d y = n.cross(x);
  Pose scene_to_camera = Pose::Identity();
  scene_to_camera.linear().col(0) = x;
  scene_to_camera.linear().col(1) = y;
  scene_to_camera.linear().col(2) = n;
  scene_to_camera.translation() = origin;
  return scene_to_camera.inverse();
}

/// A segment of the object candidates: its points (indices) and their centroid.
struct Segment {
  Eigen::Vector3d centroid;
  std::vector<std::size_t> members;
};

/// What the merge rule needs of a segment: its footprint (2D convex hull in table coordinates)
/// and its height range above the table.
struct SegmentShape {
  std::vector<cv::Point2f> hull;
  double area = 0.0;
  double min_height = 0.0, max_height = 0.0;
};

SegmentShape shapeOf(const CloudT& cloud, const Segment& s, const TablePlane& table, const Eigen::Vector3d& e1,
                     const Eigen::Vector3d& e2) {
  std::vector<cv::Point2f> flat;
  flat.reserve(s.members.size());
  SegmentShape shape;
  shape.min_height = 1e300, shape.max_height = -1e300;
  for (const auto i : s.members) {
    const Eigen::Vector3d p = cloud[i].getVector3fMap().cast<double>();
    flat.emplace_back(static_cast<float>(p.dot(e1)), static_cast<float>(p.dot(e2)));
    const double h = table.signedDistance(p);
    shape.min_height = std::min(shape.min_height, h);
    shape.max_height = std::max(shape.max_height, h);
  }
  cv::convexHull(flat, shape.hull);
  shape.area = shape.hull.size() >= 3 ? cv::contourArea(shape.hull) : 0.0;
  return shape;
}

/// An adjacency between two supervoxels (labels) and whether it joins them.
struct LabelEdge {
  std::uint32_t a = 0, b = 0;
  bool joins = false;
};

/// Connected components of `labels` over the joining edges; then every component of at most
/// min_size labels joins its largest neighbour over any edge, smallest components first (ties:
/// the lowest label), until none is left that has a neighbour. Returns label → component (one
/// of its labels). Every choice is made in label order, never in an order that memory decides.
std::map<std::uint32_t, std::uint32_t> groupLabels(const std::vector<std::uint32_t>& labels,
                                                   const std::vector<LabelEdge>& edges, std::uint32_t min_size) {
  std::map<std::uint32_t, std::uint32_t> parent;
  for (const auto l : labels) parent.emplace(l, l);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& e : edges) {
    const std::uint32_t ra = find(e.a), rb = find(e.b);
    if (e.joins && ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);  // order-free result
  }
  if (min_size > 0) {
    std::map<std::uint32_t, std::uint32_t> size;
    for (const auto& [label, unused] : parent) ++size[find(label)];
    std::map<std::uint32_t, std::set<std::uint32_t>> neighbours;
    for (const auto& e : edges) {
      const std::uint32_t sa = find(e.a), sb = find(e.b);
      if (sa == sb) continue;
      neighbours[sa].insert(sb);
      neighbours[sb].insert(sa);
    }
    std::set<std::pair<std::uint32_t, std::uint32_t>> small;  // (size, component), smallest first
    for (const auto& [seg, n] : size) {
      if (n <= min_size && !neighbours[seg].empty()) small.emplace(n, seg);
    }
    while (!small.empty()) {
      const std::uint32_t seg = small.begin()->second;
      small.erase(small.begin());
      std::uint32_t into = 0, into_size = 0;
      for (const auto other : neighbours[seg]) {
        if (size[other] > into_size) into = other, into_size = size[other];
      }
      // seg's neighbours become into's; into grows (and may stop being small).
      small.erase({size[into], into});
      for (const auto other : neighbours[seg]) {
        neighbours[other].erase(seg);
        if (other == into) continue;
        neighbours[other].insert(into);
        neighbours[into].insert(other);
      }
      neighbours.erase(seg);
      size[into] += size[seg];
      size.erase(seg);
      parent[seg] = into;  // both are roots: the merged component keeps into's label
      if (size[into] <= min_size && !neighbours[into].empty()) small.emplace(size[into], into);
    }
  }
  std::map<std::uint32_t, std::uint32_t> component;
  for (const auto& [label, unused] : parent) component[label] = find(label);
  return component;
}

/// Groups supervoxels into segments from LCCP's classified adjacency graph: supervoxels joined
/// by a valid (convex, sane, smooth) edge are one segment, segments of at most
/// min_segment_size supervoxels join their largest neighbour (groupLabels).
///
/// Why not LCCP's own doGrouping/mergeSmallSegments: PCL 1.13 keeps its graph in a boost
/// adjacency_list<setS, setS>, whose vertices iterate in the order of their heap addresses, and
/// its small-segment merge is order-dependent, so the same cloud gave one mug in one process and
/// the mug cut in two or three in another.
std::map<std::uint32_t, std::uint32_t> groupSupervoxels(
    const pcl::LCCPSegmentation<PointT>::SupervoxelAdjacencyList& graph, std::uint32_t min_segment_size,
    std::vector<std::uint32_t>* labels, std::vector<LabelEdge>* edges) {
  for (const auto v : boost::make_iterator_range(boost::vertices(graph))) labels->push_back(graph[v]);
  std::sort(labels->begin(), labels->end());
  for (const auto e : boost::make_iterator_range(boost::edges(graph))) {
    const std::uint32_t a = graph[boost::source(e, graph)], b = graph[boost::target(e, graph)];
    edges->push_back({std::min(a, b), std::max(a, b), graph[e].is_valid});
  }
  std::sort(edges->begin(), edges->end(),
            [](const LabelEdge& x, const LabelEdge& y) { return std::tie(x.a, x.b) < std::tie(y.a, y.b); });
  return groupLabels(*labels, *edges, min_segment_size);
}

/// Touching objects of one height have coplanar tops, which LCCP cannot cut: they come out as
/// one segment too wide for any gripper. Colour can: a segment whose footprint is wider than
/// color_split_width_m across is regrouped with its edges cut where the two supervoxels'
/// chromaticities (r, g, b divided by their sum — shading changes brightness, not
/// chromaticity) differ by more than color_split_distance, or, between two supervoxels that
/// both face up (normals within 30° of the table's: one top lit one way), their brightnesses by
/// more than color_split_brightness of the brighter. Narrower segments, and clouds without
/// colour, are left alone.
void splitWideSegmentsByColour(const std::map<std::uint32_t, pcl::Supervoxel<PointT>::Ptr>& clusters,
                               const pcl::PointCloud<pcl::PointXYZL>& labelled, const std::vector<LabelEdge>& edges,
                               const Eigen::Vector3d& e1, const Eigen::Vector3d& e2, const PerceptionOptions& o,
                               std::map<std::uint32_t, std::uint32_t>* segment_of) {
  if (!(o.color_split_width_m > 0)) return;
  std::map<std::uint32_t, std::vector<cv::Point2f>> footprint;
  for (const auto& p : labelled) {
    const auto it = segment_of->find(p.label);
    if (it == segment_of->end()) continue;
    const Eigen::Vector3d q = p.getVector3fMap().cast<double>();
    footprint[it->second].emplace_back(static_cast<float>(q.dot(e1)), static_cast<float>(q.dot(e2)));
  }
  std::set<std::uint32_t> wide;
  for (const auto& [seg, pts] : footprint) {
    if (pts.size() < 3) continue;
    const cv::RotatedRect r = cv::minAreaRect(pts);
    if (std::min(r.size.width, r.size.height) > o.color_split_width_m) wide.insert(seg);
  }
  if (wide.empty()) return;
  // A supervoxel's mean colour (0–255), chromaticity and brightness; a label without a
  // supervoxel counts as black, with the chromaticity of grey.
  auto rgbOf = [&](std::uint32_t label) -> std::optional<Eigen::Vector3f> {
    const auto it = clusters.find(label);
    if (it == clusters.end()) return std::nullopt;
    const PointT& c = it->second->centroid_;
    return Eigen::Vector3f(static_cast<float>(c.r), static_cast<float>(c.g), static_cast<float>(c.b));
  };
  auto chroma = [&](std::uint32_t label) {
    const auto c = rgbOf(label);
    if (!c) return Eigen::Vector2f(1.0f / 3, 1.0f / 3);
    const float sum = c->sum() + 1.0f;
    return Eigen::Vector2f(c->x() / sum, c->y() / sum);
  };
  auto brightness = [&](std::uint32_t label) { return rgbOf(label).value_or(Eigen::Vector3f::Zero()).sum(); };
  const Eigen::Vector3f up = e1.cross(e2).normalized().cast<float>();
  auto facesUp = [&](std::uint32_t label) {
    const auto it = clusters.find(label);
    if (it == clusters.end()) return false;
    const Eigen::Vector3f nrm = it->second->normal_.getNormalVector3fMap();
    return std::isfinite(nrm.squaredNorm()) && std::abs(nrm.dot(up)) >= 0.866f * nrm.norm();
  };
  std::vector<std::uint32_t> labels;
  for (const auto& [label, seg] : *segment_of) {
    if (wide.count(seg) != 0) labels.push_back(label);
  }
  std::vector<LabelEdge> within;
  for (const auto& e : edges) {
    const std::uint32_t sa = segment_of->at(e.a), sb = segment_of->at(e.b);
    if (sa != sb || wide.count(sa) == 0) continue;
    bool same_colour = (chroma(e.a) - chroma(e.b)).norm() <= o.color_split_distance;
    if (same_colour && o.color_split_brightness < 1.0 && facesUp(e.a) && facesUp(e.b)) {
      const float ba = brightness(e.a), bb = brightness(e.b);
      same_colour = std::abs(ba - bb) <= o.color_split_brightness * std::max({ba, bb, 1.0f});
    }
    within.push_back({e.a, e.b, e.joins && same_colour});
  }
  // Parts of at most min_segment_supervoxels supervoxels (a 3 cm object's top is one or two)
  // join their nearest-coloured neighbouring part only when its colour is close (within twice
  // the thresholds) or is a mix of two neighbours' (a seam): joining the largest neighbour, as
  // groupLabels does, would put a small object touching a big one of another colour straight
  // back into it.
  auto parts = groupLabels(labels, within, 0);
  struct Part {
    std::vector<std::uint32_t> labels;
    Eigen::Vector2f chroma = Eigen::Vector2f::Zero();
    float brightness = 0.0f;
    Eigen::Vector3f rgb = Eigen::Vector3f::Zero();  // mean colour, 0–255
  };
  std::map<std::uint32_t, Part> part_of;
  for (const auto& [label, part] : parts) {
    Part& p = part_of[part];
    const float n = static_cast<float>(p.labels.size());
    p.chroma = (p.chroma * n + chroma(label)) / (n + 1);
    p.brightness = (p.brightness * n + brightness(label)) / (n + 1);
    p.rgb = (p.rgb * n + rgbOf(label).value_or(Eigen::Vector3f::Zero())) / (n + 1);
    p.labels.push_back(label);
  }
  // A supervoxel straddling the seam of two touching objects has a mix of their colours: in
  // RGB, near the segment between them (within 15 of 255).
  auto isMixOf = [](const Part& x, const Part& a, const Part& b) {
    const Eigen::Vector3f ab = b.rgb - a.rgb;
    const float len2 = ab.squaredNorm();
    const float t = len2 > 0 ? std::clamp((x.rgb - a.rgb).dot(ab) / len2, 0.0f, 1.0f) : 0.0f;
    return (x.rgb - (a.rgb + t * ab)).norm() <= 15.0f;
  };
  auto colourDistance = [&](const Part& x, const Part& y) {
    const double dc = (x.chroma - y.chroma).norm() / std::max(o.color_split_distance, 1e-9);
    const double db = std::abs(x.brightness - y.brightness) / std::max({x.brightness, y.brightness, 1.0f}) /
                      std::max(o.color_split_brightness, 1e-9);
    return std::max(dc, o.color_split_brightness < 1.0 ? db : 0.0);
  };
  const auto min_size = static_cast<std::size_t>(std::max(0, o.min_segment_supervoxels));
  for (bool merged = true; merged;) {
    merged = false;
    std::set<std::pair<std::size_t, std::uint32_t>> small;  // (size, part), smallest first
    for (const auto& [id, p] : part_of) {
      if (p.labels.size() <= min_size) small.emplace(p.labels.size(), id);
    }
    for (const auto& [size, id] : small) {
      std::set<std::uint32_t> neighbours;
      for (const auto& e : within) {
        const std::uint32_t pa = parts.at(e.a), pb = parts.at(e.b);
        if (pa == id && pb != id) neighbours.insert(pb);
        if (pb == id && pa != id) neighbours.insert(pa);
      }
      std::uint32_t into = 0;
      double best = 2.0;  // close: within twice the thresholds
      for (const auto other : neighbours) {
        const double d = colourDistance(part_of.at(id), part_of.at(other));
        if (d <= best) best = d, into = other;
      }
      if (into == 0) {  // no close colour: a seam between two others joins the nearer of them
        bool mix = false;
        for (auto i = neighbours.begin(); i != neighbours.end() && !mix; ++i) {
          for (auto j = std::next(i); j != neighbours.end() && !mix; ++j) {
            mix = isMixOf(part_of.at(id), part_of.at(*i), part_of.at(*j));
          }
        }
        double nearest = std::numeric_limits<double>::infinity();
        for (const auto other : neighbours) {
          const double d = colourDistance(part_of.at(id), part_of.at(other));
          if (mix && d < nearest) nearest = d, into = other;
        }
      }
      if (into == 0) continue;
      Part& target = part_of.at(into);
      const Part& gone = part_of.at(id);
      const float na = static_cast<float>(target.labels.size()), nb = static_cast<float>(gone.labels.size());
      target.chroma = (target.chroma * na + gone.chroma * nb) / (na + nb);
      target.brightness = (target.brightness * na + gone.brightness * nb) / (na + nb);
      target.rgb = (target.rgb * na + gone.rgb * nb) / (na + nb);
      for (const auto label : gone.labels) {
        target.labels.push_back(label);
        parts[label] = into;
      }
      part_of.erase(id);
      merged = true;
      break;  // sizes and neighbours changed: start again
    }
  }
  for (const auto& [label, part] : parts) (*segment_of)[label] = part;
}

/// LCCP cuts an object at its concave parts: a mug's inner wall from its outer wall, its handle
/// from its body. Two segments whose footprints overlap by at least merge_overlap_fraction of
/// the smaller one are one object, unless one stands on the other (its lowest point at most
/// stack_tolerance_m below the other's highest). Merges the best pair until none is left;
/// returns how many merges were made.
int mergeOverlappingSegments(const CloudT& cloud, const TablePlane& table, const Eigen::Vector3d& e1,
                             const Eigen::Vector3d& e2, const PerceptionOptions& o, std::vector<Segment>* segments) {
  if (o.merge_overlap_fraction > 1.0) return 0;
  std::vector<SegmentShape> shapes;
  for (const auto& s : *segments) shapes.push_back(shapeOf(cloud, s, table, e1, e2));
  int merges = 0;
  for (;;) {
    double best = 0.0;
    std::size_t bi = 0, bj = 0;
    for (std::size_t i = 0; i < segments->size(); ++i) {
      for (std::size_t j = i + 1; j < segments->size(); ++j) {
        const SegmentShape& a = shapes[i];
        const SegmentShape& b = shapes[j];
        const double smaller = std::min(a.area, b.area);
        if (smaller <= 0) continue;
        const SegmentShape& lower = a.max_height <= b.max_height ? a : b;
        const SegmentShape& upper = a.max_height <= b.max_height ? b : a;
        std::vector<cv::Point2f> inter;
        const double area = cv::intersectConvexConvex(a.hull, b.hull, inter, true);
        const double fraction = std::min(1.0, std::abs(area) / smaller);
        if (upper.min_height >= lower.max_height - o.stack_tolerance_m) continue;  // stacked
        if (fraction >= o.merge_overlap_fraction && fraction > best) best = fraction, bi = i, bj = j;
      }
    }
    if (best <= 0.0) break;
    Segment& keep = (*segments)[bi];
    Segment& gone = (*segments)[bj];
    const double wa = static_cast<double>(keep.members.size()), wb = static_cast<double>(gone.members.size());
    keep.centroid = (wa * keep.centroid + wb * gone.centroid) / (wa + wb);
    keep.members.insert(keep.members.end(), gone.members.begin(), gone.members.end());
    std::sort(keep.members.begin(), keep.members.end());
    segments->erase(segments->begin() + static_cast<std::ptrdiff_t>(bj));
    shapes.erase(shapes.begin() + static_cast<std::ptrdiff_t>(bj));
    shapes[bi] = shapeOf(cloud, keep, table, e1, e2);
    ++merges;
  }
  if (merges > 0) {
    std::sort(segments->begin(), segments->end(), [](const Segment& a, const Segment& b) {
      return a.centroid.x() != b.centroid.x() ? a.centroid.x() < b.centroid.x() : a.centroid.y() < b.centroid.y();
    });
  }
  return merges;
}

}  // namespace

const char* perceptionStatusName(PerceptionStatus status) {
  switch (status) {
    case PerceptionStatus::kOk: return "ok";
    case PerceptionStatus::kEmptyCloud: return "empty_cloud";
    case PerceptionStatus::kNoTable: return "no_table";
  }
  return "unknown";
}

PerceptionResult perceive(const PerceptionInput& input, const PerceptionOptions& o) {
  o.validate();
  if (input.cloud == nullptr) throw std::invalid_argument("perceive: input.cloud is null");
  if (!o.verbose) pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  const Cloud& in = *input.cloud;
  PerceptionResult result;
  const auto t_start = Clock::now();

  // --- filter: crop, thinning, outlier removal
  auto t0 = Clock::now();
  const bool camera_frame_input = input.frame != FrameSource::kScene;
  const Eigen::Isometry3f to_scene =
      input.frame == FrameSource::kCameraPose ? input.camera_to_scene.cast<float>() : Eigen::Isometry3f::Identity();
  const bool box_now = input.frame != FrameSource::kTable;
  // An organised input stays organised (decimated, NaN where a point is dropped): the outlier
  // removal's neighbour search then walks the image (pcl::search::OrganizedNeighbor) instead of
  // building a k-d tree — the same neighbours, found several times faster.
  const bool has_rgb = in.rgb.size() == in.points.size();
  const bool organised = in.organised() && in.width > 0 &&
                         in.points.size() == static_cast<std::size_t>(in.width) * static_cast<std::size_t>(in.height);
  const bool decimate = organised && o.decimation > 1;
  const auto width = static_cast<std::size_t>(std::max(in.width, 1));
  const auto step = decimate ? static_cast<std::size_t>(o.decimation) : std::size_t{1};
  const std::size_t out_width = organised ? (width + step - 1) / step : 0;
  const std::size_t out_height = organised ? (static_cast<std::size_t>(in.height) + step - 1) / step : 0;
  CloudT::Ptr cloud(new CloudT);
  // Index in the input of every point of `cloud` (for the image-border test), while known.
  std::vector<std::size_t> pixel;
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
  pcl::Indices finite_points;  // the points of `cloud` that are not NaN
  finite_points.reserve(organised ? cloud->size() : in.points.size());
  // The part of the image with depth (sensors have dead bands at the edges).
  int u_lo = std::numeric_limits<int>::max(), u_hi = -1, v_lo = std::numeric_limits<int>::max(), v_hi = -1;
  for (std::size_t i = 0; i < in.points.size(); ++i) {
    const Eigen::Vector3f& p = in.points[i];
    if (!finite(p)) continue;
    ++result.input_points;
    if (in.width > 0) {
      const auto u = static_cast<int>(i % width), v = static_cast<int>(i / width);
      u_lo = std::min(u_lo, u), u_hi = std::max(u_hi, u), v_lo = std::min(v_lo, v), v_hi = std::max(v_hi, v);
    }
    if (decimate && ((i / width) % step != 0 || (i % width) % step != 0)) continue;
    if (camera_frame_input) {
      const float r = p.norm();
      if (r < o.min_range_m || r > o.max_range_m) continue;
    }
    const Eigen::Vector3f q = to_scene * p;
    if (box_now && !inBox(q, o)) continue;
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
  if (organised && (o.downsample_leaf_m > 0 || finite_points.size() <= static_cast<std::size_t>(o.outlier_neighbours))) {
    // Compact: the voxel grid and the small-cloud path want the points only.
    CloudT::Ptr compact(new CloudT);
    std::vector<std::size_t> compact_pixel;
    compact->reserve(finite_points.size());
    compact_pixel.reserve(finite_points.size());
    for (std::size_t j = 0; j < finite_points.size(); ++j) {
      const auto k = static_cast<std::size_t>(finite_points[j]);
      compact->push_back((*cloud)[k]);
      compact_pixel.push_back(pixel[k]);
      finite_points[j] = static_cast<pcl::index_t>(j);
    }
    cloud = compact;
    pixel = std::move(compact_pixel);
  }
  if (o.downsample_leaf_m > 0 && !cloud->empty()) {
    CloudT::Ptr thinned(new CloudT);
    pcl::VoxelGrid<PointT> grid;
    grid.setInputCloud(cloud);
    const auto leaf = static_cast<float>(o.downsample_leaf_m);
    grid.setLeafSize(leaf, leaf, leaf);
    grid.filter(*thinned);
    pixel.clear();  // a voxel's centroid is no pixel
    cloud = thinned;
    finite_points.resize(cloud->size());
    for (std::size_t j = 0; j < cloud->size(); ++j) finite_points[j] = static_cast<pcl::index_t>(j);
  }
  if (finite_points.size() > static_cast<std::size_t>(o.outlier_neighbours)) {
    CloudT::Ptr kept(new CloudT);
    pcl::StatisticalOutlierRemoval<PointT> sor;
    sor.setInputCloud(cloud);
    sor.setIndices(pcl::make_shared<pcl::Indices>(std::move(finite_points)));
    sor.setMeanK(o.outlier_neighbours);
    sor.setStddevMulThresh(o.outlier_stddev);
    pcl::Indices kept_indices;
    sor.filter(kept_indices);
    kept->reserve(kept_indices.size());
    std::vector<std::size_t> kept_pixel;
    kept_pixel.reserve(pixel.empty() ? 0 : kept_indices.size());
    for (const auto i : kept_indices) {
      kept->push_back((*cloud)[static_cast<std::size_t>(i)]);
      if (!pixel.empty()) kept_pixel.push_back(pixel[static_cast<std::size_t>(i)]);
    }
    cloud = kept;
    pixel = std::move(kept_pixel);
  }
  result.filtered_points = cloud->size();
  result.timings.filter_ms = msSince(t0);
  if (cloud->size() < 3) {
    result.status = PerceptionStatus::kEmptyCloud;
    result.message = result.input_points == 0
                         ? "the cloud has no finite point"
                         : "no point left after cropping and filtering (" + std::to_string(result.input_points) +
                               " finite points in the input)";
    result.timings.total_ms = msSince(t_start);
    return result;
  }

  // --- table: RANSAC plane, frame, 2D convex hull
  t0 = Clock::now();
  PlaneFit plane;
  std::string why;
  if (!findTablePlane(cloud, input.frame, o, &plane, &why)) {
    result.status = PerceptionStatus::kNoTable;
    result.message = "no table plane: " + why;
    result.timings.table_ms = msSince(t0);
    result.timings.total_ms = msSince(t_start);
    return result;
  }
  Eigen::Vector3d normal = plane.normal.cast<double>();
  double d = plane.d;
  if (input.frame == FrameSource::kTable) {
    const Pose camera_to_scene = tableFrame(normal, d);
    transformInPlace(cloud.get(), camera_to_scene.cast<float>());
    result.camera_to_scene = camera_to_scene;
    normal = Eigen::Vector3d::UnitZ();
    d = 0.0;
  } else if (input.frame == FrameSource::kCameraPose) {
    result.camera_to_scene = input.camera_to_scene;
  }
  result.table.normal = normal;
  result.table.d = d;

  pcl::ModelCoefficients::Ptr coefficients(new pcl::ModelCoefficients);
  coefficients->values = {static_cast<float>(normal.x()), static_cast<float>(normal.y()),
                          static_cast<float>(normal.z()), static_cast<float>(d)};
  CloudT::Ptr projected(new CloudT);
  pcl::ProjectInliers<PointT> project;
  project.setModelType(pcl::SACMODEL_PLANE);
  project.setInputCloud(cloud);
  project.setIndices(plane.inliers);
  project.setModelCoefficients(coefficients);
  project.filter(*projected);
  CloudT::Ptr hull(new CloudT);
  pcl::ConvexHull<PointT> chull;
  chull.setDimension(2);
  chull.setInputCloud(projected);
  chull.reconstruct(*hull);
  if (hull->size() < 3) {
    result.status = PerceptionStatus::kNoTable;
    result.message = "no table plane: its inliers are degenerate (no 2D hull)";
    result.timings.table_ms = msSince(t0);
    result.timings.total_ms = msSince(t_start);
    return result;
  }
  for (const auto& p : *hull) result.table.outline.push_back(result.table.project(p.getVector3fMap().cast<double>()));
  {
    // Counter-clockwise about the normal, as TablePlane::outline promises.
    double area2 = 0.0;
    const auto& poly = result.table.outline;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      area2 += normal.dot(poly[i].cross(poly[(i + 1) % poly.size()]));
    }
    if (area2 < 0) std::reverse(result.table.outline.begin(), result.table.outline.end());
  }
  result.timings.table_ms = msSince(t0);

  // In-plane axes of the table, for footprints.
  const Eigen::Vector3d n_table = result.table.normal;
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX() - n_table.x() * n_table;
  if (e1.norm() < 1e-6) e1 = Eigen::Vector3d::UnitY() - n_table.y() * n_table;
  e1.normalize();
  const Eigen::Vector3d e2 = n_table.cross(e1);

  // --- segment: prism, supervoxels, LCCP
  t0 = Clock::now();
  pcl::PointIndices prism_indices;
  {
    pcl::ExtractPolygonalPrismData<PointT> prism;
    prism.setInputCloud(cloud);
    prism.setInputPlanarHull(hull);
    prism.setHeightLimits(o.prism_min_height_m, o.prism_max_height_m);
    // PCL orients the hull's plane towards the viewpoint: put it far above the table.
    const Eigen::Vector3d vp = result.table.outline.front() + 100.0 * normal;
    prism.setViewPoint(static_cast<float>(vp.x()), static_cast<float>(vp.y()), static_cast<float>(vp.z()));
    prism.segment(prism_indices);
  }
  if (!box_now) {
    // kTable: the crop box applies in the frame the table defined.
    auto& idx = prism_indices.indices;
    idx.erase(std::remove_if(idx.begin(), idx.end(),
                             [&](pcl::index_t i) { return !inBox((*cloud)[static_cast<std::size_t>(i)].getVector3fMap(), o); }),
              idx.end());
  }
  CloudT::Ptr candidates(new CloudT);
  for (const auto i : prism_indices.indices) candidates->push_back((*cloud)[static_cast<std::size_t>(i)]);
  result.prism_points = candidates->size();

  std::vector<std::uint32_t> candidate_label(candidates->size(), 0);
  if (candidates->size() >= static_cast<std::size_t>(o.min_object_points)) {
    pcl::SupervoxelClustering<PointT> super(static_cast<float>(o.voxel_resolution_m),
                                            static_cast<float>(o.seed_resolution_m));
    // The cloud is in the scene frame, not the camera's: no depth-dependent voxel transform.
    super.setUseSingleCameraTransform(false);
    super.setInputCloud(candidates);
    super.setColorImportance(static_cast<float>(o.color_importance));
    super.setSpatialImportance(static_cast<float>(o.spatial_importance));
    super.setNormalImportance(static_cast<float>(o.normal_importance));
    std::map<std::uint32_t, pcl::Supervoxel<PointT>::Ptr> clusters;
    super.extract(clusters);
    if (!clusters.empty()) {
      std::multimap<std::uint32_t, std::uint32_t> adjacency;
      super.getSupervoxelAdjacency(adjacency);
      pcl::LCCPSegmentation<PointT> lccp;
      lccp.setConcavityToleranceThreshold(static_cast<float>(o.concavity_tolerance_deg));
      lccp.setSanityCheck(o.use_sanity_criterion);
      lccp.setSmoothnessCheck(true, static_cast<float>(o.voxel_resolution_m), static_cast<float>(o.seed_resolution_m),
                              static_cast<float>(o.smoothness_threshold));
      lccp.setKFactor(o.use_extended_convexity ? 1 : 0);
      lccp.setMinSegmentSize(0);  // groupSupervoxels merges small segments
      lccp.setInputSupervoxels(clusters, adjacency);
      lccp.segment();
      // LCCP classifies the edges; the grouping is ours (groupSupervoxels says why).
      pcl::LCCPSegmentation<PointT>::SupervoxelAdjacencyList graph;
      lccp.getSVAdjacencyList(graph);
      std::vector<std::uint32_t> sv_labels;
      std::vector<LabelEdge> sv_edges;
      auto segment_of =
          groupSupervoxels(graph, static_cast<std::uint32_t>(o.min_segment_supervoxels), &sv_labels, &sv_edges);
      pcl::PointCloud<pcl::PointXYZL>::Ptr labelled = super.getLabeledCloud();
      splitWideSegmentsByColour(clusters, *labelled, sv_edges, e1, e2, o, &segment_of);
      if (labelled->size() == candidates->size()) {
        for (std::size_t i = 0; i < labelled->size(); ++i) {
          const auto it = segment_of.find((*labelled)[i].label);
          // Label 0: a point no supervoxel took. Segment labels start at 1 like supervoxel labels.
          candidate_label[i] = it == segment_of.end() ? 0 : it->second;
        }
      }
    }
  }
  result.timings.segment_ms = msSince(t0);

  // --- model: one ObjectModel per segment large enough
  t0 = Clock::now();
  std::map<std::uint32_t, std::vector<std::size_t>> segments;
  for (std::size_t i = 0; i < candidate_label.size(); ++i) {
    if (candidate_label[i] != 0) segments[candidate_label[i]].push_back(i);
  }
  std::vector<Segment> kept;
  for (auto& [label, members] : segments) {
    if (static_cast<int>(members.size()) < o.min_object_points) continue;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto i : members) c += (*candidates)[i].getVector3fMap().cast<double>();
    kept.push_back({c / static_cast<double>(members.size()), std::move(members)});
  }
  std::sort(kept.begin(), kept.end(), [](const Segment& a, const Segment& b) {
    return a.centroid.x() != b.centroid.x() ? a.centroid.x() < b.centroid.x() : a.centroid.y() < b.centroid.y();
  });
  std::vector<int> candidate_object(candidates->size(), -1);
  int degenerate = 0;
  int thin = 0, cut = 0, clipped = 0;
  // Image-border test (organised input, pixels known): within border_px of the image's edge.
  const bool border_known = in.organised() && !pixel.empty() && o.image_border_px > 0 &&
                            in.points.size() == static_cast<std::size_t>(in.width) * static_cast<std::size_t>(in.height);
  auto atBorder = [&](std::size_t candidate) {
    const std::size_t px = pixel[static_cast<std::size_t>(prism_indices.indices[candidate])];
    const auto u = static_cast<int>(px % static_cast<std::size_t>(in.width));
    const auto v = static_cast<int>(px / static_cast<std::size_t>(in.width));
    const int b = o.image_border_px;
    return u < u_lo + b || v < v_lo + b || u > u_hi - b || v > v_hi - b;
  };
  const int merged = mergeOverlappingSegments(*candidates, result.table, e1, e2, o, &kept);
  for (const auto& s : kept) {
    if (border_known &&
        static_cast<double>(std::count_if(s.members.begin(), s.members.end(), atBorder)) >=
            std::max(3.0, o.image_border_fraction * static_cast<double>(s.members.size()))) {
      ++clipped;  // cut by the edge of the image: seen in part
      continue;
    }
    std::vector<Eigen::Vector3d> pts;
    pts.reserve(s.members.size());
    for (const auto i : s.members) pts.push_back((*candidates)[i].getVector3fMap().cast<double>());
    // Top-surface points: the highest point of each table cell, what a view from straight above
    // would see (side faces seen obliquely would otherwise weigh on the centroid and the hull).
    std::vector<Eigen::Vector3d> top;
    if (o.top_cell_m > 0) {
      std::unordered_map<std::int64_t, std::size_t> highest;
      highest.reserve(pts.size());
      for (std::size_t k = 0; k < pts.size(); ++k) {
        const auto cu = static_cast<std::int64_t>(std::floor(pts[k].dot(e1) / o.top_cell_m));
        const auto cv = static_cast<std::int64_t>(std::floor(pts[k].dot(e2) / o.top_cell_m));
        const std::int64_t key = (cu << 32) ^ (cv & 0xffffffff);
        const auto [it, fresh] = highest.emplace(key, k);
        if (!fresh && result.table.signedDistance(pts[k]) > result.table.signedDistance(pts[it->second])) {
          it->second = k;
        }
      }
      std::vector<std::size_t> chosen;
      chosen.reserve(highest.size());
      for (const auto& [key, k] : highest) chosen.push_back(k);
      std::sort(chosen.begin(), chosen.end());  // keep the cloud's order: deterministic models
      for (const auto k : chosen) top.push_back(pts[k]);
    } else {
      top = pts;
    }
    const std::string name = "o" + std::to_string(result.objects.size());
    std::string model_why;
    auto model = buildObjectModel(name, std::move(top), result.table, &model_why);
    if (!model) {
      ++degenerate;
      continue;
    }
    if (std::min(model->box.size.x(), model->box.size.y()) < o.min_object_width_m) {
      ++thin;  // a side face or an edge cut off its object, not an object
      continue;
    }
    if (o.table_edge_margin_m > 0 &&
        std::any_of(model->footprint.begin(), model->footprint.end(), [&](const Eigen::Vector3d& p) {
          return !result.table.containsProjection(p, o.table_edge_margin_m);
        })) {
      ++cut;  // at the edge of the table or of the view: seen in part, or beside the table
      continue;
    }
    for (const auto i : s.members) candidate_object[i] = static_cast<int>(result.objects.size());
    result.objects.push_back(std::move(*model));
    result.object_points.push_back(std::move(pts));
  }
  result.timings.model_ms = msSince(t0);
  result.dropped_at_image_border = clipped;

  // Labels of every filtered point.
  result.labelled_points.reserve(cloud->size());
  result.labels.assign(cloud->size(), kLabelNone);
  for (const auto& p : *cloud) result.labelled_points.push_back(p.getVector3fMap());
  for (const auto i : plane.inliers->indices) result.labels[static_cast<std::size_t>(i)] = kLabelTable;
  for (std::size_t k = 0; k < prism_indices.indices.size(); ++k) {
    if (candidate_object[k] >= 0) {
      result.labels[static_cast<std::size_t>(prism_indices.indices[k])] = kLabelFirstObject + candidate_object[k];
    }
  }
  result.timings.total_ms = msSince(t_start);
  result.message = std::to_string(result.objects.size()) + " objects on a table of " +
                   std::to_string(plane.inliers->indices.size()) + " points (" + std::to_string(result.filtered_points) +
                   " points after filtering" +
                   (degenerate > 0 ? ", " + std::to_string(degenerate) + " degenerate segments dropped" : "") +
                   (merged > 0 ? ", " + std::to_string(merged) + " segments merged" : "") +
                   (thin > 0 ? ", " + std::to_string(thin) + " thin segments dropped" : "") +
                   (cut > 0 ? ", " + std::to_string(cut) + " segments at the table's edge dropped" : "") +
                   (clipped > 0 ? ", " + std::to_string(clipped) + " segments at the image's edge dropped" : "") + ")";
  return result;
}

}  // namespace tableclear::perception
