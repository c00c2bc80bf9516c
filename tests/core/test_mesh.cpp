#include <random>

#include <gtest/gtest.h>

#include "tableclear/core/mesh.hpp"

namespace tableclear {
namespace {

TEST(Mesh, BoxMeshIsClosedAndOutward) {
  const TriangleMesh m = boxMesh({0.1, 0.2, 0.3});
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_NEAR(m.volume(), 0.006, 1e-15);  // positive = outward faces
  EXPECT_TRUE(m.bounds().max().isApprox(Eigen::Vector3d(0.05, 0.1, 0.15)));
}

TEST(Mesh, HullOfACubeCloudIsTheCube) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 8; ++i)
    points.emplace_back(i & 1 ? 0.5 : -0.5, i & 2 ? 0.5 : -0.5, i & 4 ? 0.5 : -0.5);
  for (int i = 0; i < 500; ++i) points.emplace_back(u(rng), u(rng), u(rng));  // interior
  const TriangleMesh hull = convexHull(points);
  EXPECT_EQ(hull.vertices.size(), 8u);
  EXPECT_EQ(hull.triangles.size(), 12u);
  EXPECT_NEAR(hull.volume(), 1.0, 1e-12);
  // Every triangle faces outward: the centre is behind each face.
  for (const auto& t : hull.triangles) {
    const auto& a = hull.vertices[static_cast<size_t>(t[0])];
    const Eigen::Vector3d n = (hull.vertices[static_cast<size_t>(t[1])] - a)
                                  .cross(hull.vertices[static_cast<size_t>(t[2])] - a);
    EXPECT_LT(n.dot(-a), 0.0);
  }
}

TEST(Mesh, HullOfRandomPointsContainsThemAll) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0, 1);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 300; ++i) points.emplace_back(g(rng), 0.3 * g(rng), 2 * g(rng));
  const TriangleMesh hull = convexHull(points);
  ASSERT_FALSE(hull.empty());
  for (const auto& p : points) {
    for (const auto& t : hull.triangles) {
      const auto& a = hull.vertices[static_cast<size_t>(t[0])];
      const Eigen::Vector3d n = (hull.vertices[static_cast<size_t>(t[1])] - a)
                                    .cross(hull.vertices[static_cast<size_t>(t[2])] - a);
      ASSERT_LE(n.normalized().dot(p - a), 1e-9);
    }
  }
}

TEST(Mesh, DegenerateHullsAreEmptyWithAReason) {
  std::string why;
  EXPECT_TRUE(convexHull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, &why).empty());
  EXPECT_NE(why.find("fewer than 4"), std::string::npos);
  std::vector<Eigen::Vector3d> flat;
  for (int i = 0; i < 20; ++i) flat.emplace_back(i % 5, i / 5, 0.0);
  EXPECT_TRUE(convexHull(flat, &why).empty());
  EXPECT_NE(why.find("coplanar"), std::string::npos);
}

TEST(Mesh, Hull2dIsCounterClockwise) {
  std::vector<Eigen::Vector2d> points{{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {0.2, 0.7}};
  const auto hull = convexHull2d(points);
  ASSERT_EQ(hull.size(), 4u);
  double area2 = 0;
  for (size_t i = 0; i < hull.size(); ++i) {
    const auto& a = hull[i];
    const auto& b = hull[(i + 1) % hull.size()];
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  EXPECT_NEAR(area2, 2.0, 1e-12);
  std::string why;
  EXPECT_TRUE(convexHull2d({{0, 0}, {1, 1}, {2, 2}, {3, 3}}, &why).empty());
  EXPECT_NE(why.find("collinear"), std::string::npos);
}

}  // namespace
}  // namespace tableclear
