// perceive()'s segment stage (stages.hpp): prism, supervoxels + LCCP, grouping, colour split.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include <pcl/segmentation/extract_polygonal_prism_data.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "stages.hpp"

namespace tableclear::perception::stages {
namespace {

using Clusters = std::map<std::uint32_t, pcl::Supervoxel<PointT>::Ptr>;
using LabelMap = std::map<std::uint32_t, std::uint32_t>;

/// An adjacency between two supervoxels (labels) and whether it joins them.
struct LabelEdge {
  std::uint32_t a = 0, b = 0;
  bool joins = false;
};

/// The root of x's component (path halving).
std::uint32_t findRoot(LabelMap* parent, std::uint32_t x) {
  while ((*parent)[x] != x) x = (*parent)[x] = (*parent)[(*parent)[x]];
  return x;
}

/// Every component of at most min_size labels joins its largest neighbour over any edge,
/// smallest components first (ties: the lowest label), until none is left that has a
/// neighbour (groupLabels).
void mergeSmallComponents(const std::vector<LabelEdge>& edges, std::uint32_t min_size,
                          LabelMap* parent) {
  std::map<std::uint32_t, std::uint32_t> size;
  for (const auto& [label, unused] : *parent) ++size[findRoot(parent, label)];
  std::map<std::uint32_t, std::set<std::uint32_t>> neighbours;
  for (const auto& e : edges) {
    const std::uint32_t sa = findRoot(parent, e.a), sb = findRoot(parent, e.b);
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
    (*parent)[seg] = into;  // both are roots: the merged component keeps into's label
    if (size[into] <= min_size && !neighbours[into].empty()) small.emplace(size[into], into);
  }
}

/// Connected components of `labels` over the joining edges; then every component of at most
/// min_size labels joins its largest neighbour over any edge (mergeSmallComponents). Returns
/// label → component (one of its labels). Every choice is made in label order, never in an
/// order that memory decides.
LabelMap groupLabels(const std::vector<std::uint32_t>& labels, const std::vector<LabelEdge>& edges,
                     std::uint32_t min_size) {
  LabelMap parent;
  for (const auto l : labels) parent.emplace(l, l);
  for (const auto& e : edges) {
    const std::uint32_t ra = findRoot(&parent, e.a), rb = findRoot(&parent, e.b);
    if (e.joins && ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);  // order-free result
  }
  if (min_size > 0) mergeSmallComponents(edges, min_size, &parent);
  LabelMap component;
  for (const auto& [label, unused] : parent) component[label] = findRoot(&parent, label);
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
LabelMap groupSupervoxels(const pcl::LCCPSegmentation<PointT>::SupervoxelAdjacencyList& graph,
                          std::uint32_t min_segment_size, std::vector<std::uint32_t>* labels,
                          std::vector<LabelEdge>* edges) {
  for (const auto v : boost::make_iterator_range(boost::vertices(graph)))
    labels->push_back(graph[v]);
  std::sort(labels->begin(), labels->end());
  for (const auto e : boost::make_iterator_range(boost::edges(graph))) {
    const std::uint32_t a = graph[boost::source(e, graph)], b = graph[boost::target(e, graph)];
    edges->push_back({std::min(a, b), std::max(a, b), graph[e].is_valid});
  }
  std::sort(edges->begin(), edges->end(), [](const LabelEdge& x, const LabelEdge& y) {
    return std::tie(x.a, x.b) < std::tie(y.a, y.b);
  });
  return groupLabels(*labels, *edges, min_segment_size);
}

/// The segments whose footprint (points of `labelled` projected on e1, e2) is wider than
/// color_split_width_m across.
std::set<std::uint32_t> wideSegments(const pcl::PointCloud<pcl::PointXYZL>& labelled,
                                     const LabelMap& segment_of, const Eigen::Vector3d& e1,
                                     const Eigen::Vector3d& e2, const PerceptionOptions& o) {
  std::map<std::uint32_t, std::vector<cv::Point2f>> footprint;
  for (const auto& p : labelled) {
    const auto it = segment_of.find(p.label);
    if (it == segment_of.end()) continue;
    const Eigen::Vector3d q = p.getVector3fMap().cast<double>();
    footprint[it->second].emplace_back(static_cast<float>(q.dot(e1)),
                                       static_cast<float>(q.dot(e2)));
  }
  std::set<std::uint32_t> wide;
  for (const auto& [seg, pts] : footprint) {
    if (pts.size() < 3) continue;
    const cv::RotatedRect r = cv::minAreaRect(pts);
    if (std::min(r.size.width, r.size.height) > o.color_split_width_m) wide.insert(seg);
  }
  return wide;
}

/// Chromaticity of a colour (0–255 per channel): (r, g) / (r + g + b), brightness left out
/// (shading changes it, not the hue). The 1 keeps black finite.
Eigen::Vector2f chromaOf(const Eigen::Vector3f& rgb) {
  const float sum = rgb.sum() + 1.0f;
  return Eigen::Vector2f(rgb.x() / sum, rgb.y() / sum);
}

/// A supervoxel's mean colour (0–255), chromaticity and brightness, and whether it faces up; a
/// label without a supervoxel counts as black, with the chromaticity of grey.
class SupervoxelColours {
 public:
  SupervoxelColours(const Clusters& clusters, const Eigen::Vector3f& up)
      : clusters_(clusters), up_(up) {}

  std::optional<Eigen::Vector3f> rgb(std::uint32_t label) const {
    const auto it = clusters_.find(label);
    if (it == clusters_.end()) return std::nullopt;
    const PointT& c = it->second->centroid_;
    return Eigen::Vector3f(static_cast<float>(c.r), static_cast<float>(c.g),
                           static_cast<float>(c.b));
  }
  Eigen::Vector2f chroma(std::uint32_t label) const {
    const auto c = rgb(label);
    if (!c) return Eigen::Vector2f(1.0f / 3, 1.0f / 3);
    return chromaOf(*c);
  }
  float brightness(std::uint32_t label) const {
    return rgb(label).value_or(Eigen::Vector3f::Zero()).sum();
  }
  /// Normal within 30° of the table's.
  bool facesUp(std::uint32_t label) const {
    const auto it = clusters_.find(label);
    if (it == clusters_.end()) return false;
    const Eigen::Vector3f nrm = it->second->normal_.getNormalVector3fMap();
    return std::isfinite(nrm.squaredNorm()) && std::abs(nrm.dot(up_)) >= 0.866f * nrm.norm();
  }

 private:
  const Clusters& clusters_;
  Eigen::Vector3f up_;
};

/// The edges inside wide segments, joining only where both supervoxels are of one colour:
/// chromaticities within color_split_distance and, for two upward-facing supervoxels,
/// brightnesses within color_split_brightness of the brighter.
std::vector<LabelEdge> edgesWithinWide(const std::vector<LabelEdge>& edges,
                                       const LabelMap& segment_of,
                                       const std::set<std::uint32_t>& wide,
                                       const SupervoxelColours& colours,
                                       const PerceptionOptions& o) {
  std::vector<LabelEdge> within;
  for (const auto& e : edges) {
    const std::uint32_t sa = segment_of.at(e.a), sb = segment_of.at(e.b);
    if (sa != sb || wide.count(sa) == 0) continue;
    bool same_colour = (colours.chroma(e.a) - colours.chroma(e.b)).norm() <= o.color_split_distance;
    if (same_colour && o.color_split_brightness < 1.0 && colours.facesUp(e.a) &&
        colours.facesUp(e.b)) {
      const float ba = colours.brightness(e.a), bb = colours.brightness(e.b);
      same_colour = std::abs(ba - bb) <= o.color_split_brightness * std::max({ba, bb, 1.0f});
    }
    within.push_back({e.a, e.b, e.joins && same_colour});
  }
  return within;
}

/// A part of a wide segment after the colour cut: its supervoxels and their mean colour.
struct Part {
  std::vector<std::uint32_t> labels;
  Eigen::Vector2f chroma = Eigen::Vector2f::Zero();
  float brightness = 0.0f;
  Eigen::Vector3f rgb = Eigen::Vector3f::Zero();  // mean colour, 0–255
};

std::map<std::uint32_t, Part> partsOf(const LabelMap& parts, const SupervoxelColours& colours) {
  std::map<std::uint32_t, Part> part_of;
  for (const auto& [label, part] : parts) {
    Part& p = part_of[part];
    const float n = static_cast<float>(p.labels.size());
    p.chroma = (p.chroma * n + colours.chroma(label)) / (n + 1);
    p.brightness = (p.brightness * n + colours.brightness(label)) / (n + 1);
    p.rgb = (p.rgb * n + colours.rgb(label).value_or(Eigen::Vector3f::Zero())) / (n + 1);
    p.labels.push_back(label);
  }
  return part_of;
}

/// A supervoxel straddling the seam of two touching objects has a mix of their colours: in
/// RGB, near the segment between them (within 15 of 255).
bool isMixOf(const Part& x, const Part& a, const Part& b) {
  const Eigen::Vector3f ab = b.rgb - a.rgb;
  const float len2 = ab.squaredNorm();
  const float t = len2 > 0 ? std::clamp((x.rgb - a.rgb).dot(ab) / len2, 0.0f, 1.0f) : 0.0f;
  return (x.rgb - (a.rgb + t * ab)).norm() <= 15.0f;
}

/// Colour difference of two parts in units of the split thresholds (the larger of chromaticity
/// and, where brightness cuts, brightness).
double colourDistance(const Part& x, const Part& y, const PerceptionOptions& o) {
  const double dc = (x.chroma - y.chroma).norm() / std::max(o.color_split_distance, 1e-9);
  const double db = std::abs(x.brightness - y.brightness) /
                    std::max({x.brightness, y.brightness, 1.0f}) /
                    std::max(o.color_split_brightness, 1e-9);
  return std::max(dc, o.color_split_brightness < 1.0 ? db : 0.0);
}

/// The parts next to part `id` over the edges within wide segments.
std::set<std::uint32_t> neighbourParts(std::uint32_t id, const std::vector<LabelEdge>& within,
                                       const LabelMap& parts) {
  std::set<std::uint32_t> neighbours;
  for (const auto& e : within) {
    const std::uint32_t pa = parts.at(e.a), pb = parts.at(e.b);
    if (pa == id && pb != id) neighbours.insert(pb);
    if (pb == id && pa != id) neighbours.insert(pa);
  }
  return neighbours;
}

/// The neighbour a small part joins (0: none): the nearest-coloured within twice the
/// thresholds, else, when the part is a mix of two neighbours' colours (a seam), the nearer.
std::uint32_t joinTarget(const Part& part, const std::set<std::uint32_t>& neighbours,
                         const std::map<std::uint32_t, Part>& part_of, const PerceptionOptions& o) {
  std::uint32_t into = 0;
  double best = 2.0;  // close: within twice the thresholds
  for (const auto other : neighbours) {
    const double d = colourDistance(part, part_of.at(other), o);
    if (d <= best) best = d, into = other;
  }
  if (into != 0) return into;
  // No close colour: a seam between two others joins the nearer of them.
  bool mix = false;
  for (auto i = neighbours.begin(); i != neighbours.end() && !mix; ++i) {
    for (auto j = std::next(i); j != neighbours.end() && !mix; ++j) {
      mix = isMixOf(part, part_of.at(*i), part_of.at(*j));
    }
  }
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto other : neighbours) {
    const double d = colourDistance(part, part_of.at(other), o);
    if (mix && d < nearest) nearest = d, into = other;
  }
  return into;
}

/// Part `id` joins part `into`: colours averaged by size, labels moved.
void joinPart(std::uint32_t id, std::uint32_t into, LabelMap* parts,
              std::map<std::uint32_t, Part>* part_of) {
  Part& target = part_of->at(into);
  const Part& gone = part_of->at(id);
  const float na = static_cast<float>(target.labels.size()),
              nb = static_cast<float>(gone.labels.size());
  target.chroma = (target.chroma * na + gone.chroma * nb) / (na + nb);
  target.brightness = (target.brightness * na + gone.brightness * nb) / (na + nb);
  target.rgb = (target.rgb * na + gone.rgb * nb) / (na + nb);
  for (const auto label : gone.labels) {
    target.labels.push_back(label);
    (*parts)[label] = into;
  }
  part_of->erase(id);
}

/// Joins the first small part (smallest first) that has a neighbour to join (joinTarget);
/// returns whether one did.
bool joinOneSmallPart(const std::vector<LabelEdge>& within, std::size_t min_size,
                      const PerceptionOptions& o, LabelMap* parts,
                      std::map<std::uint32_t, Part>* part_of) {
  std::set<std::pair<std::size_t, std::uint32_t>> small;  // (size, part), smallest first
  for (const auto& [id, p] : *part_of) {
    if (p.labels.size() <= min_size) small.emplace(p.labels.size(), id);
  }
  for (const auto& [size, id] : small) {
    const std::uint32_t into =
        joinTarget(part_of->at(id), neighbourParts(id, within, *parts), *part_of, o);
    if (into == 0) continue;
    joinPart(id, into, parts, part_of);
    return true;  // sizes and neighbours changed: start again
  }
  return false;
}

/// Touching objects of one height have coplanar tops, which LCCP cannot cut: they come out as
/// one segment too wide for any gripper. Colour can: a segment whose footprint is wider than
/// color_split_width_m across is regrouped with its edges cut where the two supervoxels'
/// chromaticities (r, g, b divided by their sum — shading changes brightness, not
/// chromaticity) differ by more than color_split_distance, or, between two supervoxels that
/// both face up (normals within 30° of the table's: one top lit one way), their brightnesses by
/// more than color_split_brightness of the brighter. Narrower segments, and clouds without
/// colour, are left alone.
///
/// Parts of at most min_segment_supervoxels supervoxels (a 3 cm object's top is one or two)
/// then join their nearest-coloured neighbouring part only when its colour is close (within
/// twice the thresholds) or is a mix of two neighbours' (a seam): joining the largest
/// neighbour, as groupLabels does, would put a small object touching a big one of another
/// colour straight back into it.
void splitWideSegmentsByColour(const Clusters& clusters,
                               const pcl::PointCloud<pcl::PointXYZL>& labelled,
                               const std::vector<LabelEdge>& edges, const Eigen::Vector3d& e1,
                               const Eigen::Vector3d& e2, const PerceptionOptions& o,
                               LabelMap* segment_of) {
  if (!(o.color_split_width_m > 0)) return;
  const std::set<std::uint32_t> wide = wideSegments(labelled, *segment_of, e1, e2, o);
  if (wide.empty()) return;
  const SupervoxelColours colours(clusters, e1.cross(e2).normalized().cast<float>());
  std::vector<std::uint32_t> labels;
  for (const auto& [label, seg] : *segment_of) {
    if (wide.count(seg) != 0) labels.push_back(label);
  }
  const std::vector<LabelEdge> within = edgesWithinWide(edges, *segment_of, wide, colours, o);
  LabelMap parts = groupLabels(labels, within, 0);
  std::map<std::uint32_t, Part> part_of = partsOf(parts, colours);
  const auto min_size = static_cast<std::size_t>(std::max(0, o.min_segment_supervoxels));
  while (joinOneSmallPart(within, min_size, o, &parts, &part_of)) {
  }
  for (const auto& [label, part] : parts) (*segment_of)[label] = part;
}

/// A point's chromaticity (chromaOf); none for a point too dark to have one.
std::optional<Eigen::Vector2f> pointChroma(const PointT& p) {
  const Eigen::Vector3f rgb(static_cast<float>(p.r), static_cast<float>(p.g),
                            static_cast<float>(p.b));
  if (rgb.sum() < 30.0f) return std::nullopt;
  return chromaOf(rgb);
}

/// A segment's colour: the median of its points' chromaticities (per channel) and their median
/// distance from it. Medians, because the segments this is for hold a strip of their
/// neighbour: a mean and a standard deviation would take its colour in.
struct SegmentColour {
  Eigen::Vector2f median = Eigen::Vector2f::Zero();
  float spread = 0.0f;
  std::size_t count = 0;
};

float medianOf(std::vector<float> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

std::map<std::uint32_t, SegmentColour> segmentColours(
    const std::vector<std::uint32_t>& label,
    const std::vector<std::optional<Eigen::Vector2f>>& chroma) {
  std::map<std::uint32_t, std::vector<Eigen::Vector2f>> of;
  for (std::size_t i = 0; i < label.size(); ++i)
    if (label[i] != 0 && chroma[i]) of[label[i]].push_back(*chroma[i]);
  std::map<std::uint32_t, SegmentColour> out;
  for (const auto& [l, cs] : of) {
    std::vector<float> x, y;
    for (const auto& c : cs) x.push_back(c.x()), y.push_back(c.y());
    SegmentColour& sc = out[l];
    sc.median = Eigen::Vector2f(medianOf(x), medianOf(y));
    std::vector<float> d;
    for (const auto& c : cs) d.push_back((c - sc.median).norm());
    sc.spread = medianOf(d);
    sc.count = cs.size();
  }
  return out;
}

/// PerceptionOptions::seam_band_m: the points of a seam, reassigned by colour. Decided on the
/// labels as they were, then applied: the order of the points does not matter.
void refineSeamsByColour(const CloudT& cloud, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                         const PerceptionOptions& o, std::vector<std::uint32_t>* label) {
  if (!(o.seam_band_m > 0) || cloud.size() != label->size()) return;
  std::vector<std::optional<Eigen::Vector2f>> chroma(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if ((*label)[i] != 0) chroma[i] = pointChroma(cloud[i]);
  const std::map<std::uint32_t, SegmentColour> colour = segmentColours(*label, chroma);
  const auto distance = static_cast<float>(o.color_split_distance);
  auto uniform = [&](std::uint32_t l) {
    const auto it = colour.find(l);
    return it != colour.end() &&
           it->second.count >= static_cast<std::size_t>(o.min_object_points) &&
           it->second.spread <= distance;
  };
  // The labels in each cell of the table plane, a band wide.
  const double cell = o.seam_band_m;
  auto key = [](std::int64_t u, std::int64_t v) { return (u << 32) ^ (v & 0xffffffff); };
  auto cellOf = [&](const PointT& p) {
    const Eigen::Vector3d q = p.getVector3fMap().cast<double>();
    return std::pair<std::int64_t, std::int64_t>(
        static_cast<std::int64_t>(std::floor(q.dot(e1) / cell)),
        static_cast<std::int64_t>(std::floor(q.dot(e2) / cell)));
  };
  std::map<std::int64_t, std::set<std::uint32_t>> labels_in;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if ((*label)[i] == 0) continue;
    const auto [u, v] = cellOf(cloud[i]);
    labels_in[key(u, v)].insert((*label)[i]);
  }
  std::vector<std::uint32_t> refined = *label;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::uint32_t own = (*label)[i];
    if (own == 0 || !chroma[i] || !uniform(own)) continue;
    const auto [u, v] = cellOf(cloud[i]);
    std::set<std::uint32_t> near;
    for (std::int64_t du = -1; du <= 1; ++du) {
      for (std::int64_t dv = -1; dv <= 1; ++dv) {
        const auto it = labels_in.find(key(u + du, v + dv));
        if (it != labels_in.end()) near.insert(it->second.begin(), it->second.end());
      }
    }
    const Eigen::Vector2f own_colour = colour.at(own).median;
    float best = 0.5f * (*chroma[i] - own_colour).norm();
    for (const std::uint32_t other : near) {
      if (other == own || !uniform(other)) continue;
      const Eigen::Vector2f other_colour = colour.at(other).median;
      if ((other_colour - own_colour).norm() <= 2.0f * distance) continue;
      const float d = (*chroma[i] - other_colour).norm();
      if (d < best) best = d, refined[i] = other;
    }
  }
  *label = std::move(refined);
}

/// Indices in `cloud` of the points in the polygonal prism above the table's hull, inside the
/// crop box when `crop` (FrameSource::kTable: the box applies in the frame the table defined).
pcl::PointIndices prismIndices(const CloudT::Ptr& cloud, const TableStage& table, bool crop,
                               const PerceptionOptions& o) {
  pcl::PointIndices prism_indices;
  {
    pcl::ExtractPolygonalPrismData<PointT> prism;
    prism.setInputCloud(cloud);
    prism.setInputPlanarHull(table.hull);
    prism.setHeightLimits(o.prism_min_height_m, o.prism_max_height_m);
    // PCL orients the hull's plane towards the viewpoint: put it far above the table.
    const Eigen::Vector3d vp = table.table.outline.front() + 100.0 * table.table.normal;
    prism.setViewPoint(static_cast<float>(vp.x()), static_cast<float>(vp.y()),
                       static_cast<float>(vp.z()));
    prism.segment(prism_indices);
  }
  if (crop) {
    auto& idx = prism_indices.indices;
    idx.erase(std::remove_if(idx.begin(), idx.end(),
                             [&](pcl::index_t i) {
                               return !inCropBox(
                                   (*cloud)[static_cast<std::size_t>(i)].getVector3fMap(), o);
                             }),
              idx.end());
  }
  return prism_indices;
}

/// LCCP's classification of the supervoxels' adjacency (convex, sane, smooth edges are valid).
pcl::LCCPSegmentation<PointT>::SupervoxelAdjacencyList classifyAdjacency(
    const Clusters& clusters, const std::multimap<std::uint32_t, std::uint32_t>& adjacency,
    const PerceptionOptions& o) {
  pcl::LCCPSegmentation<PointT> lccp;
  lccp.setConcavityToleranceThreshold(static_cast<float>(o.concavity_tolerance_deg));
  lccp.setSanityCheck(o.use_sanity_criterion);
  lccp.setSmoothnessCheck(true, static_cast<float>(o.voxel_resolution_m),
                          static_cast<float>(o.seed_resolution_m),
                          static_cast<float>(o.smoothness_threshold));
  lccp.setKFactor(o.use_extended_convexity ? 1 : 0);
  lccp.setMinSegmentSize(0);  // groupSupervoxels merges small segments
  lccp.setInputSupervoxels(clusters, adjacency);
  lccp.segment();
  // LCCP classifies the edges; the grouping is ours (groupSupervoxels says why).
  pcl::LCCPSegmentation<PointT>::SupervoxelAdjacencyList graph;
  lccp.getSVAdjacencyList(graph);
  return graph;
}

/// Segment label of every candidate (0: none) from supervoxels, LCCP, grouping and colour split.
std::vector<std::uint32_t> supervoxelSegments(const CloudT::Ptr& candidates,
                                              const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                                              const PerceptionOptions& o) {
  std::vector<std::uint32_t> candidate_label(candidates->size(), 0);
  if (candidates->size() < static_cast<std::size_t>(o.min_object_points)) return candidate_label;
  pcl::SupervoxelClustering<PointT> super(static_cast<float>(o.voxel_resolution_m),
                                          static_cast<float>(o.seed_resolution_m));
  // The cloud is in the scene frame, not the camera's: no depth-dependent voxel transform.
  super.setUseSingleCameraTransform(false);
  super.setInputCloud(candidates);
  super.setColorImportance(static_cast<float>(o.color_importance));
  super.setSpatialImportance(static_cast<float>(o.spatial_importance));
  super.setNormalImportance(static_cast<float>(o.normal_importance));
  Clusters clusters;
  super.extract(clusters);
  if (clusters.empty()) return candidate_label;
  std::multimap<std::uint32_t, std::uint32_t> adjacency;
  super.getSupervoxelAdjacency(adjacency);
  const auto graph = classifyAdjacency(clusters, adjacency, o);
  std::vector<std::uint32_t> sv_labels;
  std::vector<LabelEdge> sv_edges;
  auto segment_of = groupSupervoxels(graph, static_cast<std::uint32_t>(o.min_segment_supervoxels),
                                     &sv_labels, &sv_edges);
  pcl::PointCloud<pcl::PointXYZL>::Ptr labelled = super.getLabeledCloud();
  splitWideSegmentsByColour(clusters, *labelled, sv_edges, e1, e2, o, &segment_of);
  if (labelled->size() == candidates->size()) {
    for (std::size_t i = 0; i < labelled->size(); ++i) {
      const auto it = segment_of.find((*labelled)[i].label);
      // Label 0: a point no supervoxel took. Segment labels start at 1 like supervoxel labels.
      candidate_label[i] = it == segment_of.end() ? 0 : it->second;
    }
  }
  return candidate_label;
}

}  // namespace

SegmentStage segmentStage(const CloudT::Ptr& cloud, const TableStage& table, bool crop_candidates,
                          const PerceptionOptions& o) {
  SegmentStage out;
  out.prism = prismIndices(cloud, table, crop_candidates, o);
  out.candidates.reset(new CloudT);
  for (const auto i : out.prism.indices)
    out.candidates->push_back((*cloud)[static_cast<std::size_t>(i)]);
  out.label = supervoxelSegments(out.candidates, table.e1, table.e2, o);
  refineSeamsByColour(*out.candidates, table.e1, table.e2, o, &out.label);
  return out;
}

}  // namespace tableclear::perception::stages
