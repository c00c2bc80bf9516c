#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "tableclear/core/footprint.hpp"

namespace tableclear {
namespace {

using Polygon = std::vector<Eigen::Vector2d>;

/// A square of side `side` centred at (cx, cy), turned by `yaw`, counter-clockwise.
Polygon square(double cx, double cy, double side, double yaw = 0.0) {
  Polygon p;
  for (int k = 0; k < 4; ++k) {
    const double a = yaw + M_PI / 4 + k * M_PI / 2;
    p.emplace_back(cx + side / std::sqrt(2.0) * std::cos(a),
                   cy + side / std::sqrt(2.0) * std::sin(a));
  }
  return p;
}

std::vector<Eigen::Vector3d> lifted(const Polygon& p, double z = 0.7) {
  std::vector<Eigen::Vector3d> q;
  for (const auto& v : p) q.emplace_back(v.x(), v.y(), z);
  return q;
}

Polygon reversed(Polygon p) { return Polygon(p.rbegin(), p.rend()); }

TEST(Footprint, SignedAreaIsPositiveCounterClockwise) {
  EXPECT_NEAR(signedArea(square(0.3, -0.2, 0.1)), 0.01, 1e-15);
  EXPECT_NEAR(signedArea(reversed(square(0.3, -0.2, 0.1))), -0.01, 1e-15);
  EXPECT_EQ(signedArea({}), 0.0);
  EXPECT_EQ(signedArea({{0, 0}, {1, 1}}), 0.0);
}

TEST(Footprint, OverlapOfConvexPolygonsIsExact) {
  // Two unit squares, one moved by (0.5, 0.25): overlap 0.5 × 0.75, in either orientation.
  const Polygon a = square(0, 0, 1), b = square(0.5, 0.25, 1);
  for (const Polygon& x : {a, reversed(a)}) {
    for (const Polygon& y : {b, reversed(b)}) {
      const Polygon o = convexOverlap(x, y);
      EXPECT_NEAR(signedArea(o), 0.375, 1e-12);  // counter-clockwise out
    }
  }
  // A square and the same square turned by 45°: a regular octagon of area 8(√2 − 1)·(s/2)².
  EXPECT_NEAR(signedArea(convexOverlap(square(0, 0, 2), square(0, 0, 2, M_PI / 4))),
              8 * (std::sqrt(2.0) - 1), 1e-12);
  // Inside: the smaller one; apart, touching along an edge, or degenerate: nothing.
  EXPECT_NEAR(signedArea(convexOverlap(square(0, 0, 2), square(0.2, 0.1, 0.5, 0.3))), 0.25, 1e-12);
  EXPECT_TRUE(convexOverlap(a, square(3, 0, 1)).empty());
  EXPECT_TRUE(convexOverlap(a, square(1, 0, 1)).empty());
  EXPECT_TRUE(convexOverlap(a, {{0, 0}, {1, 1}}).empty());
}

TEST(Footprint, OverlapKeepsASliverAlongTheOtherRim) {
  // The case perception's merge needs (a cylinder's side face seen obliquely): a thin polygon
  // whose long edge runs along the other's edge, 1 mm inside it.
  const Polygon top = square(0, 0, 0.08);
  const Polygon sliver = {{-0.04, -0.04}, {0.04, -0.04}, {0.04, -0.039}, {-0.04, -0.039}};
  EXPECT_NEAR(signedArea(convexOverlap(sliver, top)), 0.08 * 0.001, 1e-12);
  EXPECT_NEAR(signedArea(convexOverlap(top, sliver)), 0.08 * 0.001, 1e-12);
}

TEST(Footprint, IoUIsExactAndIgnoresHeightAndOrientation) {
  // The 45° octagon: IoU = 8(√2 − 1) / (8 − 8(√2 − 1)) = 1/√2.
  const auto a = lifted(square(0.6, 0.1, 2)),
             b = lifted(reversed(square(0.6, 0.1, 2, M_PI / 4)), 0.9);
  EXPECT_NEAR(footprintIoU(a, b), 1 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(footprintIoU(b, a), 1 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(footprintIoU(a, a), 1.0, 1e-12);
  // Unit squares moved by (0.5, 0.25): 0.375 / (2 − 0.375).
  EXPECT_NEAR(footprintIoU(lifted(square(0, 0, 1)), lifted(square(0.5, 0.25, 1))), 0.375 / 1.625,
              1e-12);
  EXPECT_EQ(footprintIoU(a, {}), 0.0);
  EXPECT_EQ(footprintIoU(lifted({{0, 0}, {1, 0}, {2, 0}}), lifted({{0, 0}, {1, 0}, {2, 0}})), 0.0);
}

}  // namespace
}  // namespace tableclear
