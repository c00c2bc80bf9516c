#pragma once

/// Convex polygons seen from above (x, y): the areas and overlaps that perception's segment
/// merge, its scoring (`tableclear stereo compare`, tests/perception) and the push rollout's
/// footprints need. One implementation, so that "how much two footprints overlap" means the same
/// everywhere.

#include <vector>

#include <Eigen/Core>

namespace tableclear {

/// Signed area of a simple polygon: positive when counter-clockwise. 0 below 3 vertices.
double signedArea(const std::vector<Eigen::Vector2d>& polygon);

/// A footprint (z ignored) as a polygon seen from above, counter-clockwise.
std::vector<Eigen::Vector2d> polygonFromAbove(const std::vector<Eigen::Vector3d>& footprint);

/// The part of the convex polygon `a` inside the convex polygon `b` (Sutherland–Hodgman), exact
/// also where their edges run along each other (a sliver at the rim of the other), which OpenCV's
/// cv::intersectConvexConvex returns as empty. Either orientation in; counter-clockwise out;
/// empty when the overlap has no area (apart, or touching only) or either has < 3 vertices.
std::vector<Eigen::Vector2d> convexOverlap(std::vector<Eigen::Vector2d> a,
                                           std::vector<Eigen::Vector2d> b);

/// Intersection over union of two convex footprints seen from above (z ignored), exact. Either
/// orientation; 0 when either has fewer than 3 points or both have no area.
double footprintIoU(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b);

}  // namespace tableclear
