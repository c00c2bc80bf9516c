// perceive()'s model stage (stages.hpp): segments, merges, one ObjectModel per segment.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "stages.hpp"

namespace tableclear::perception::stages {
namespace {

/// What the merge rule needs of a segment: its footprint (2D convex hull in table coordinates)
/// and its height range above the table.
struct SegmentShape {
  std::vector<cv::Point2f> hull;
  double area = 0.0;
  double min_height = 0.0, max_height = 0.0;
};

SegmentShape shapeOf(const CloudT& cloud, const Segment& s, const TablePlane& table,
                     const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) {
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

/// Segments in order of centroid x, then y.
void sortByCentroid(std::vector<Segment>* segments) {
  std::sort(segments->begin(), segments->end(), [](const Segment& a, const Segment& b) {
    return a.centroid.x() != b.centroid.x() ? a.centroid.x() < b.centroid.x()
                                            : a.centroid.y() < b.centroid.y();
  });
}

/// The pair of segments to merge: the largest overlap fraction, at least merge_overlap_fraction,
/// of two segments not stacked; best = 0 when there is none.
struct MergePair {
  double best = 0.0;
  std::size_t i = 0, j = 0;
};

MergePair bestMergePair(const std::vector<SegmentShape>& shapes, const PerceptionOptions& o) {
  MergePair pair;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    for (std::size_t j = i + 1; j < shapes.size(); ++j) {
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
      if (fraction >= o.merge_overlap_fraction && fraction > pair.best)
        pair.best = fraction, pair.i = i, pair.j = j;
    }
  }
  return pair;
}

/// Top-surface points: the highest point of each table cell, what a view from straight above
/// would see (side faces seen obliquely would otherwise weigh on the centroid and the hull).
std::vector<Eigen::Vector3d> topSurface(const std::vector<Eigen::Vector3d>& pts,
                                        const TableStage& table, const PerceptionOptions& o) {
  if (!(o.top_cell_m > 0)) return pts;
  std::unordered_map<std::int64_t, std::size_t> highest;
  highest.reserve(pts.size());
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const auto cu = static_cast<std::int64_t>(std::floor(pts[k].dot(table.e1) / o.top_cell_m));
    const auto cv = static_cast<std::int64_t>(std::floor(pts[k].dot(table.e2) / o.top_cell_m));
    const std::int64_t key = (cu << 32) ^ (cv & 0xffffffff);
    const auto [it, fresh] = highest.emplace(key, k);
    if (!fresh &&
        table.table.signedDistance(pts[k]) > table.table.signedDistance(pts[it->second])) {
      it->second = k;
    }
  }
  std::vector<std::size_t> chosen;
  chosen.reserve(highest.size());
  for (const auto& [key, k] : highest) chosen.push_back(k);
  std::sort(chosen.begin(), chosen.end());  // keep the cloud's order: deterministic models
  std::vector<Eigen::Vector3d> top;
  for (const auto k : chosen) top.push_back(pts[k]);
  return top;
}

/// Why a segment makes no object.
enum class Drop { kNone, kImageBorder, kDegenerate, kThin, kTableEdge };

/// The object of one segment, or why it is dropped.
Drop modelSegment(const Segment& s, const CloudT& candidates, const TableStage& table,
                  const ImageBorder& border, const std::string& name, const PerceptionOptions& o,
                  std::vector<Eigen::Vector3d>* pts, std::optional<ObjectModel>* model) {
  if (border.known &&
      static_cast<double>(std::count_if(s.members.begin(), s.members.end(), [&](std::size_t i) {
        return border.at(i);
      })) >= std::max(3.0, o.image_border_fraction * static_cast<double>(s.members.size()))) {
    return Drop::kImageBorder;  // cut by the edge of the image: seen in part
  }
  pts->reserve(s.members.size());
  for (const auto i : s.members) pts->push_back(candidates[i].getVector3fMap().cast<double>());
  std::string model_why;
  *model = buildObjectModel(name, topSurface(*pts, table, o), table.table, &model_why);
  if (!*model) return Drop::kDegenerate;
  if (std::min((*model)->box.size.x(), (*model)->box.size.y()) < o.min_object_width_m) {
    return Drop::kThin;  // a side face or an edge cut off its object, not an object
  }
  if (o.table_edge_margin_m > 0 &&
      std::any_of((*model)->footprint.begin(), (*model)->footprint.end(),
                  [&](const Eigen::Vector3d& p) {
                    return !table.table.containsProjection(p, o.table_edge_margin_m);
                  })) {
    return Drop::kTableEdge;  // at the edge of the table or of the view: seen in part, or beside
                              // the table
  }
  return Drop::kNone;
}

}  // namespace

std::vector<Segment> collectSegments(const CloudT& candidates,
                                     const std::vector<std::uint32_t>& label,
                                     const PerceptionOptions& o) {
  std::map<std::uint32_t, std::vector<std::size_t>> segments;
  for (std::size_t i = 0; i < label.size(); ++i) {
    if (label[i] != 0) segments[label[i]].push_back(i);
  }
  std::vector<Segment> kept;
  for (auto& [l, members] : segments) {
    if (static_cast<int>(members.size()) < o.min_object_points) continue;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto i : members) c += candidates[i].getVector3fMap().cast<double>();
    kept.push_back({c / static_cast<double>(members.size()), std::move(members)});
  }
  sortByCentroid(&kept);
  return kept;
}

int mergeOverlappingSegments(const CloudT& cloud, const TablePlane& table,
                             const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                             const PerceptionOptions& o, std::vector<Segment>* segments) {
  if (o.merge_overlap_fraction > 1.0) return 0;
  std::vector<SegmentShape> shapes;
  for (const auto& s : *segments) shapes.push_back(shapeOf(cloud, s, table, e1, e2));
  int merges = 0;
  for (;;) {
    const MergePair pair = bestMergePair(shapes, o);
    if (pair.best <= 0.0) break;
    Segment& keep = (*segments)[pair.i];
    Segment& gone = (*segments)[pair.j];
    const double wa = static_cast<double>(keep.members.size()),
                 wb = static_cast<double>(gone.members.size());
    keep.centroid = (wa * keep.centroid + wb * gone.centroid) / (wa + wb);
    keep.members.insert(keep.members.end(), gone.members.begin(), gone.members.end());
    std::sort(keep.members.begin(), keep.members.end());
    segments->erase(segments->begin() + static_cast<std::ptrdiff_t>(pair.j));
    shapes.erase(shapes.begin() + static_cast<std::ptrdiff_t>(pair.j));
    shapes[pair.i] = shapeOf(cloud, keep, table, e1, e2);
    ++merges;
  }
  if (merges > 0) sortByCentroid(segments);
  return merges;
}

bool ImageBorder::at(std::size_t candidate) const {
  const std::size_t px = (*pixel)[static_cast<std::size_t>((*prism)[candidate])];
  const auto u = static_cast<int>(px % static_cast<std::size_t>(width));
  const auto v = static_cast<int>(px / static_cast<std::size_t>(width));
  const int b = border_px;
  return u < extent.u_lo + b || v < extent.v_lo + b || u > extent.u_hi - b || v > extent.v_hi - b;
}

ModelStage modelStage(const SegmentStage& segments, const TableStage& table,
                      const ImageBorder& border, const PerceptionOptions& o) {
  ModelStage out;
  const CloudT& candidates = *segments.candidates;
  std::vector<Segment> kept = collectSegments(candidates, segments.label, o);
  out.candidate_object.assign(candidates.size(), -1);
  out.merged = mergeOverlappingSegments(candidates, table.table, table.e1, table.e2, o, &kept);
  for (const auto& s : kept) {
    std::vector<Eigen::Vector3d> pts;
    std::optional<ObjectModel> model;
    const std::string name = "o" + std::to_string(out.objects.size());
    switch (modelSegment(s, candidates, table, border, name, o, &pts, &model)) {
      case Drop::kImageBorder:
        ++out.clipped;
        continue;
      case Drop::kDegenerate:
        ++out.degenerate;
        continue;
      case Drop::kThin:
        ++out.thin;
        continue;
      case Drop::kTableEdge:
        ++out.cut;
        continue;
      case Drop::kNone:
        break;
    }
    for (const auto i : s.members) out.candidate_object[i] = static_cast<int>(out.objects.size());
    out.objects.push_back(std::move(*model));
    out.object_points.push_back(std::move(pts));
  }
  return out;
}

}  // namespace tableclear::perception::stages
