#pragma once

/// Overlap of two footprints seen from above, as the perception tests and `tableclear stereo
/// compare` measure segmentation quality.

#include <vector>

#include <Eigen/Core>

namespace tableclear {

/// Intersection over union of two convex footprints, counter-clockwise seen from above (x, y;
/// z ignored), on a raster of `cell_m` cells. 0 when either has fewer than 3 points.
double footprintIoU(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                    double cell_m = 0.001);

}  // namespace tableclear
