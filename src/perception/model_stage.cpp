// perceive()'s model stage (stages.hpp): segments, merges, one ObjectModel per segment.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "stages.hpp"
#include "tableclear/core/footprint.hpp"

namespace tableclear::perception::stages {
namespace {

/// What the merge rule needs of a segment: its footprint (2D convex hull in table coordinates)
/// and its height range above the table.
struct SegmentShape {
  std::vector<cv::Point2f> flat;  ///< every point in table coordinates
  std::vector<float> heights;     ///< and its height above the table
  std::vector<cv::Point2f> hull;
  double area = 0.0;
  double width = 0.0;  ///< across: the shorter side of the footprint's minimum-area rectangle
  double min_height = 0.0, max_height = 0.0;
  /// A face of an object seen from the side rather than an object: narrower than anything the
  /// gripper could close on, and standing up (taller than wide).
  bool wall(const PerceptionOptions& o) const {
    return width < o.wall_max_width_m && max_height - min_height > width;
  }
};

SegmentShape shapeOf(const CloudT& cloud, const Segment& s, const TablePlane& table,
                     const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) {
  SegmentShape shape;
  shape.flat.reserve(s.members.size());
  shape.heights.reserve(s.members.size());
  shape.min_height = 1e300, shape.max_height = -1e300;
  for (const auto i : s.members) {
    const Eigen::Vector3d p = cloud[i].getVector3fMap().cast<double>();
    shape.flat.emplace_back(static_cast<float>(p.dot(e1)), static_cast<float>(p.dot(e2)));
    const double h = table.signedDistance(p);
    shape.heights.push_back(static_cast<float>(h));
    shape.min_height = std::min(shape.min_height, h);
    shape.max_height = std::max(shape.max_height, h);
  }
  cv::convexHull(shape.flat, shape.hull);
  shape.area = shape.hull.size() >= 3 ? cv::contourArea(shape.hull) : 0.0;
  if (shape.hull.size() >= 3) {
    const cv::RotatedRect r = cv::minAreaRect(shape.hull);
    shape.width = std::min(r.size.width, r.size.height);
  }
  return shape;
}

/// The overlap of two convex hulls: core/footprint.hpp's convexOverlap (exact also for the side
/// face of a cylinder seen obliquely, whose footprint is a sliver at the rim of its top's — the
/// case this merge exists for, and one cv::intersectConvexConvex returns as empty).
std::vector<cv::Point2f> overlapPolygon(const std::vector<cv::Point2f>& a,
                                        const std::vector<cv::Point2f>& b) {
  const auto toEigen = [](const std::vector<cv::Point2f>& p) {
    std::vector<Eigen::Vector2d> e;
    e.reserve(p.size());
    for (const cv::Point2f& q : p) e.emplace_back(q.x, q.y);
    return e;
  };
  std::vector<cv::Point2f> overlap;
  for (const Eigen::Vector2d& q : convexOverlap(toEigen(a), toEigen(b))) {
    overlap.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.y()));
  }
  return overlap;
}

/// The q-quantile (0–1) of the heights of `shape`'s points inside `region`; nullopt when none is.
std::optional<float> heightQuantileIn(const SegmentShape& shape,
                                      const std::vector<cv::Point2f>& region, double q) {
  std::vector<float> inside;
  for (std::size_t k = 0; k < shape.flat.size(); ++k) {
    if (cv::pointPolygonTest(region, shape.flat[k], false) >= 0) inside.push_back(shape.heights[k]);
  }
  if (inside.empty()) return std::nullopt;
  const auto at = inside.begin() + static_cast<std::ptrdiff_t>(
                                       std::lround(q * static_cast<double>(inside.size() - 1)));
  std::nth_element(inside.begin(), at, inside.end());
  return *at;
}

/// Over their overlap, nearly all of `upper`'s points lie more than stack_tolerance_m above
/// nearly all of `lower`'s (10th against 90th percentile): two objects, one over the other
/// (a box leaning on a lower one), not one object cut in two (a mug's inner and outer wall,
/// a top and its side face, whose heights there interleave or meet).
bool apartInHeight(const SegmentShape& lower, const SegmentShape& upper,
                   const std::vector<cv::Point2f>& overlap, const PerceptionOptions& o) {
  const std::optional<float> lo = heightQuantileIn(lower, overlap, 0.9);
  const std::optional<float> hi = heightQuantileIn(upper, overlap, 0.1);
  return lo && hi && *hi > *lo + o.stack_tolerance_m;
}

/// Distance between two convex footprints (0 when they overlap), from each one's vertices to
/// the other's outline.
double footprintGap(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b) {
  if (a.size() < 3 || b.size() < 3) return std::numeric_limits<double>::infinity();
  double gap = std::numeric_limits<double>::infinity();
  for (const auto* pair : {&a, &b}) {
    const std::vector<cv::Point2f>& from = *pair;
    const std::vector<cv::Point2f>& to = pair == &a ? b : a;
    for (const auto& p : from) {
      const double d = cv::pointPolygonTest(to, p, true);  // > 0 inside
      gap = std::min(gap, std::max(0.0, -d));
    }
  }
  return gap;
}

/// Segments in order of centroid x, then y.
void sortByCentroid(std::vector<Segment>* segments) {
  std::sort(segments->begin(), segments->end(), [](const Segment& a, const Segment& b) {
    return a.centroid.x() != b.centroid.x() ? a.centroid.x() < b.centroid.x()
                                            : a.centroid.y() < b.centroid.y();
  });
}

/// The pair of segments to merge: the largest overlap fraction, at least merge_overlap_fraction,
/// of two segments neither stacked nor one leaning on the other; best = 0 when there is none.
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
      const std::vector<cv::Point2f> overlap = overlapPolygon(a.hull, b.hull);
      if (overlap.empty()) continue;
      const double fraction = std::min(1.0, cv::contourArea(overlap) / smaller);
      if (fraction < o.merge_overlap_fraction || fraction <= pair.best) continue;
      // Stacked: the upper one starts where the lower one ends, and rises above it. A top face
      // split from its side faces (seen obliquely) starts where they end too, but does not rise
      // above them.
      if (upper.min_height >= lower.max_height - o.stack_tolerance_m &&
          upper.max_height > lower.max_height + o.stack_tolerance_m) {
        continue;
      }
      if (apartInHeight(lower, upper, overlap, o)) continue;  // leaning on it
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

/// A cut of a segment's footprint between two of its notches: the line from `a` to `b`
/// (table coordinates) and the fraction of the points on its left.
struct NotchCut {
  cv::Point2f a, b;
  double left_fraction = 0.0;
};

/// The notches of a footprint: the convexity defects of the outline of its points rasterised at
/// `cell` (closed by one cell, so that the sensor's sampling leaves no holes) at least
/// `min_depth` deep, as points in table coordinates.
std::vector<cv::Point2f> footprintNotches(const std::vector<cv::Point2f>& flat, double cell,
                                          double min_depth) {
  float u0 = 1e30f, v0 = 1e30f, u1 = -1e30f, v1 = -1e30f;
  for (const auto& p : flat) {
    u0 = std::min(u0, p.x), v0 = std::min(v0, p.y), u1 = std::max(u1, p.x), v1 = std::max(v1, p.y);
  }
  const int cols = static_cast<int>((u1 - u0) / cell) + 5,
            rows = static_cast<int>((v1 - v0) / cell) + 5;
  if (cols > 2000 || rows > 2000) return {};
  cv::Mat mask = cv::Mat::zeros(rows, cols, CV_8UC1);
  for (const auto& p : flat) {
    mask.at<std::uint8_t>(static_cast<int>((p.y - v0) / cell) + 2,
                          static_cast<int>((p.x - u0) / cell) + 2) = 255;
  }
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  if (contours.empty()) return {};
  const auto& outline = *std::max_element(
      contours.begin(), contours.end(),
      [](const auto& x, const auto& y) { return cv::contourArea(x) < cv::contourArea(y); });
  std::vector<int> hull;
  cv::convexHull(outline, hull, false, false);
  std::vector<cv::Vec4i> defects;
  if (hull.size() >= 3 && outline.size() >= 4) cv::convexityDefects(outline, hull, defects);
  std::vector<cv::Point2f> notches;
  for (const auto& d : defects) {
    if (d[3] / 256.0 * cell < min_depth) continue;
    const cv::Point& q = outline[static_cast<std::size_t>(d[2])];
    notches.emplace_back(u0 + static_cast<float>((q.x - 2 + 0.5) * cell),
                         v0 + static_cast<float>((q.y - 2 + 0.5) * cell));
  }
  return notches;
}

/// The shortest cut between two notches that leaves at least a third of the points on each
/// side; nullopt when there is none.
std::optional<NotchCut> notchCut(const std::vector<cv::Point2f>& flat,
                                 const std::vector<cv::Point2f>& notches) {
  std::optional<NotchCut> best;
  double best_length = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < notches.size(); ++i) {
    for (std::size_t j = i + 1; j < notches.size(); ++j) {
      const cv::Point2f a = notches[i], b = notches[j];
      const double length = cv::norm(b - a);
      if (!(length > 0) || length >= best_length) continue;
      std::size_t left = 0;
      for (const auto& p : flat) left += (b - a).cross(p - a) > 0 ? 1 : 0;
      const double f = static_cast<double>(left) / static_cast<double>(flat.size());
      if (f < 1.0 / 3.0 || f > 2.0 / 3.0) continue;
      best = NotchCut{a, b, f};
      best_length = length;
    }
  }
  return best;
}

/// Touching objects of one colour and height make one segment that LCCP cannot cut (coplanar
/// tops) and colour cannot either; where they are not aligned their joint footprint has a
/// notch on either side of the seam. A segment wider than notch_split_width_m both ways (no
/// single object the gripper could take) with two notches at least notch_min_depth_m deep is
/// cut along the shortest line between two of them that leaves a third of its points or more
/// on each side; the parts are cut again the same way. Returns how many cuts were made.
int splitAtNotches(const CloudT& cloud, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                   const PerceptionOptions& o, std::vector<Segment>* segments) {
  if (!(o.notch_split_width_m > 0)) return 0;
  int cuts = 0;
  for (std::size_t k = 0; k < segments->size(); ++k) {
    Segment& s = (*segments)[k];
    std::vector<cv::Point2f> flat;
    for (const auto i : s.members) {
      const Eigen::Vector3d p = cloud[i].getVector3fMap().cast<double>();
      flat.emplace_back(static_cast<float>(p.dot(e1)), static_cast<float>(p.dot(e2)));
    }
    if (flat.size() < 3) continue;
    const cv::RotatedRect r = cv::minAreaRect(flat);
    if (std::min(r.size.width, r.size.height) <= o.notch_split_width_m) continue;
    const auto cut = notchCut(flat, footprintNotches(flat, 0.004, o.notch_min_depth_m));
    if (!cut) continue;
    Segment left, right;
    for (std::size_t m = 0; m < s.members.size(); ++m) {
      Segment& side = (cut->b - cut->a).cross(flat[m] - cut->a) > 0 ? left : right;
      side.members.push_back(s.members[m]);
    }
    for (Segment* part : {&left, &right}) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (const auto i : part->members) c += cloud[i].getVector3fMap().cast<double>();
      part->centroid = c / static_cast<double>(part->members.size());
    }
    s = std::move(left);
    segments->push_back(std::move(right));
    ++cuts;
    --k;  // cut the left part again, if it has notches of its own
  }
  if (cuts > 0) sortByCentroid(segments);
  return cuts;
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

/// Merges segment j into segment i (centroid weighted by points), keeping `shapes` in step.
void mergeInto(std::size_t i, std::size_t j, const CloudT& cloud, const TablePlane& table,
               const Eigen::Vector3d& e1, const Eigen::Vector3d& e2, std::vector<Segment>* segments,
               std::vector<SegmentShape>* shapes) {
  Segment& keep = (*segments)[i];
  Segment& gone = (*segments)[j];
  const double wa = static_cast<double>(keep.members.size()),
               wb = static_cast<double>(gone.members.size());
  keep.centroid = (wa * keep.centroid + wb * gone.centroid) / (wa + wb);
  keep.members.insert(keep.members.end(), gone.members.begin(), gone.members.end());
  std::sort(keep.members.begin(), keep.members.end());
  (*shapes)[i] = shapeOf(cloud, keep, table, e1, e2);
  segments->erase(segments->begin() + static_cast<std::ptrdiff_t>(j));
  shapes->erase(shapes->begin() + static_cast<std::ptrdiff_t>(j));
}

/// The wall (SegmentShape::wall) to merge and where: the wall and the segment nearest to it
/// within wall_merge_gap_m whose top is at least as high as the wall's (less stack_tolerance_m),
/// smallest wall first; nullopt when none is left.
std::optional<std::pair<std::size_t, std::size_t>> wallToMerge(
    const std::vector<SegmentShape>& shapes, const std::vector<Segment>& segments,
    const PerceptionOptions& o) {
  std::optional<std::pair<std::size_t, std::size_t>> best;
  std::size_t best_size = std::numeric_limits<std::size_t>::max();
  for (std::size_t w = 0; w < shapes.size(); ++w) {
    if (!shapes[w].wall(o) || segments[w].members.size() >= best_size) continue;
    double nearest = o.wall_merge_gap_m;
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      if (k == w || shapes[k].max_height < shapes[w].max_height - o.stack_tolerance_m) continue;
      const double gap = footprintGap(shapes[w].hull, shapes[k].hull);
      if (gap <= nearest) nearest = gap, best = std::make_pair(k, w);
    }
    if (best && best->second == w) best_size = segments[w].members.size();
  }
  return best;
}

/// Whether `top` stands on `base`: starts where it ends (stack_tolerance_m) and rises above
/// it, their footprints within wall_merge_gap_m of each other.
bool standsOn(const SegmentShape& top, const SegmentShape& base, const PerceptionOptions& o) {
  return top.min_height >= base.max_height - o.stack_tolerance_m &&
         top.max_height > base.max_height + o.stack_tolerance_m &&
         footprintGap(top.hull, base.hull) <= o.wall_merge_gap_m;
}

/// Two pieces of one stack's base to merge: an object on a larger one hides the middle of its
/// top, and what is seen of the base's top can be two strips, one each side, unconnected. Two
/// segments whose tops are at one height (within half stack_tolerance_m: one surface), on both
/// of which one and the same segment stands, lying between them (the hull of the two covers
/// half its footprint or more), are one base. nullopt when there are none.
std::optional<std::pair<std::size_t, std::size_t>> basePiecesToMerge(
    const std::vector<SegmentShape>& shapes, const PerceptionOptions& o) {
  for (std::size_t a = 0; a < shapes.size(); ++a) {
    for (std::size_t b = a + 1; b < shapes.size(); ++b) {
      if (std::abs(shapes[a].max_height - shapes[b].max_height) > 0.5 * o.stack_tolerance_m) {
        continue;
      }
      std::vector<cv::Point2f> both = shapes[a].hull, joint;
      both.insert(both.end(), shapes[b].hull.begin(), shapes[b].hull.end());
      cv::convexHull(both, joint);
      for (std::size_t c = 0; c < shapes.size(); ++c) {
        if (c == a || c == b || !standsOn(shapes[c], shapes[a], o) ||
            !standsOn(shapes[c], shapes[b], o)) {
          continue;
        }
        const std::vector<cv::Point2f> covered = overlapPolygon(shapes[c].hull, joint);
        if (!covered.empty() && cv::contourArea(covered) >= 0.5 * shapes[c].area) {
          return std::make_pair(a, b);
        }
      }
    }
  }
  return std::nullopt;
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
    mergeInto(pair.i, pair.j, cloud, table, e1, e2, segments, &shapes);
    ++merges;
  }
  // Side faces the sensor sees steeply come out apart from their object's top: a face whose
  // depth changes fast across the image loses pixels at the depth jumps, so the gap between
  // them leaves the supervoxels unconnected.
  while (o.wall_merge_gap_m > 0) {
    const auto wall = wallToMerge(shapes, *segments, o);
    if (!wall) break;
    const std::size_t into = wall->first, gone = wall->second;
    mergeInto(into, gone, cloud, table, e1, e2, segments, &shapes);
    ++merges;
  }
  while (o.merge_stack_base) {
    const auto pieces = basePiecesToMerge(shapes, o);
    if (!pieces) break;
    mergeInto(pieces->first, pieces->second, cloud, table, e1, e2, segments, &shapes);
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
  out.notch_cuts = splitAtNotches(candidates, table.e1, table.e2, o, &kept);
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
