#include <cmath>

#include <gtest/gtest.h>

#include "scene_builder.hpp"
#include "tableclear/core/object_model.hpp"
#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/core/random_scene.hpp"
#include "tableclear/core/raycast.hpp"

namespace tableclear {
namespace {

using test::box;
using test::cylinder;
using test::sceneOf;

TEST(Raycast, HitsBoxCylinderAndTheNearestObject) {
  const Scene s =
      sceneOf({box("b", 0.5, 0.0, {0.1, 0.1, 0.1}), cylinder("c", 0.8, 0.0, 0.03, 0.2)});
  const SceneRaycaster caster(s);
  auto hit = caster.cast({0.5, 0.0, 1.0}, {0, 0, -1});
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->object, 0);
  EXPECT_NEAR(hit->distance, 0.9, 1e-12);
  hit = caster.cast({0.8, 0.02, 1.0}, {0, 0, -1});
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->object, 1);
  EXPECT_NEAR(hit->distance, 0.8, 1e-12);
  // Sideways through both: the box first.
  hit = caster.cast({0.0, 0.0, 0.05}, {1, 0, 0});
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->object, 0);
  EXPECT_NEAR(hit->distance, 0.45, 1e-12);
  // The cylinder's curved side.
  hit = caster.cast({0.8, -1.0, 0.1}, {0, 1, 0});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 1.0 - 0.03, 1e-12);
  EXPECT_FALSE(caster.cast({0.2, 0.3, 1.0}, {0, 0, -1}));
}

TEST(ObjectModel, BoxModelMatchesTheBox) {
  const Scene s = sceneOf({box("b", 0.6, 0.1, {0.05, 0.12, 0.06}, 0.5)});
  const auto seen = perceiveGroundTruth(s);
  ASSERT_EQ(seen.models.size(), 1u);
  const ObjectModel& m = seen.models[0];
  const double step = PerfectPerceptionOptions{}.grid_step_m;
  // Sampling loses less than one grid step per dimension.
  EXPECT_NEAR(m.box.size.x(), 0.12, 2 * step);
  EXPECT_NEAR(m.box.size.y(), 0.05, 2 * step);
  EXPECT_NEAR(m.box.size.z(), 0.06, 1e-9);
  EXPECT_NEAR(m.centroid.x(), 0.6, step);
  EXPECT_NEAR(m.centroid.y(), 0.1, step);
  EXPECT_NEAR(m.centroid.z(), 0.03, 1e-9);
  EXPECT_NEAR(m.top_centroid.z(), 0.06, 1e-9);
  // Principal axis along the box's 12 cm side: yaw 0.5 turns its y axis to (−sin, cos).
  EXPECT_NEAR(std::abs(m.axis1.dot(Eigen::Vector3d(-std::sin(0.5), std::cos(0.5), 0))), 1.0, 1e-3);
  EXPECT_GT(m.axis1.x(), 0.0);  // sign rule
  EXPECT_TRUE(m.axis2.isApprox(Eigen::Vector3d::UnitZ().cross(m.axis1), 1e-12));
  EXPECT_NEAR(m.hull.volume(), 0.05 * 0.12 * 0.06, 0.05 * 0.12 * 0.06 * 0.15);
  EXPECT_EQ(m.top_points.size(), m.projected_points.size());
  for (const auto& p : m.projected_points) ASSERT_EQ(p.z(), 0.0);
}

TEST(ObjectModel, SquareTopUsesTheMinimumRectangleAxes) {
  // PCA is undefined on a square; the axes must follow its edges so the gripper fits across.
  const Scene s = sceneOf({box("cube", 0.6, 0.0, {0.06, 0.06, 0.06}, 0.2)});
  const auto seen = perceiveGroundTruth(s);
  ASSERT_EQ(seen.models.size(), 1u);
  const double c =
      std::abs(seen.models[0].axis1.dot(Eigen::Vector3d(std::cos(0.2), std::sin(0.2), 0)));
  const double sn =
      std::abs(seen.models[0].axis1.dot(Eigen::Vector3d(-std::sin(0.2), std::cos(0.2), 0)));
  EXPECT_NEAR(std::max(c, sn), 1.0, 1e-3);
  EXPECT_LT(seen.models[0].box.size.y(), 0.061);
}

TEST(ObjectModel, StandingCylinder) {
  const Scene s = sceneOf({cylinder("can", 0.7, -0.1, 0.025, 0.1)});
  const auto seen = perceiveGroundTruth(s);
  ASSERT_EQ(seen.models.size(), 1u);
  EXPECT_NEAR(seen.models[0].box.size.y(), 0.05, 0.005);
  EXPECT_NEAR(seen.models[0].top_centroid.z(), 0.1, 1e-9);
  EXPECT_NEAR(seen.models[0].centroid.x(), 0.7, 0.002);
}

TEST(ObjectModel, StackOccludesTheObjectBelow) {
  const Scene s = sceneOf({box("bottom", 0.6, 0.0, {0.12, 0.16, 0.04}),
                           box("top", 0.6, 0.0, {0.05, 0.07, 0.04}, 0.0, 0.04)});
  const auto seen = perceiveGroundTruth(s);
  ASSERT_EQ(seen.models.size(), 2u);
  // No point of the bottom box lies under the top box.
  for (const auto& p : seen.models[0].top_points) {
    ASSERT_FALSE(std::abs(p.x() - 0.6) < 0.024 && std::abs(p.y()) < 0.034) << p.transpose();
    ASSERT_NEAR(p.z(), 0.04, 1e-9);
  }
  EXPECT_TRUE(footprintContains(seen.models[0], seen.table, Eigen::Vector3d(0.6, 0.0, 0.0)));
}

TEST(ObjectModel, DegenerateInputIsRejectedWithAReason) {
  TablePlane table;
  std::string why;
  EXPECT_FALSE(buildObjectModel("x", {{0, 0, 0.1}, {1, 0, 0.1}}, table, &why));
  EXPECT_NE(why.find("fewer than 3"), std::string::npos);
  EXPECT_FALSE(buildObjectModel("x", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, table, &why));
  EXPECT_NE(why.find("above the table"), std::string::npos);
  EXPECT_FALSE(buildObjectModel("x", {{0, 0, 0.1}, {0.1, 0, 0.1}, {0.2, 0, 0.1}}, table, &why));
  EXPECT_NE(why.find("degenerate"), std::string::npos);
  EXPECT_FALSE(buildObjectModel("x", {{0, 0, NAN}, {0.1, 0, 0.1}, {0.2, 0.1, 0.1}}, table, &why));
}

TEST(ObjectModel, TableOutlineContainment) {
  const auto seen = perceiveGroundTruth(sceneOf({}));
  EXPECT_TRUE(seen.table.containsProjection({0.75, 0.0, 0.3}));
  EXPECT_FALSE(seen.table.containsProjection({1.36, 0.0, 0.0}));
  EXPECT_FALSE(seen.table.containsProjection({1.34, 0.0, 0.0}, 0.02));
}

TEST(RandomScene, DeterministicAndWithinTheTable) {
  const Scene a = randomClutteredScene(16, 5), b = randomClutteredScene(16, 5);
  ASSERT_EQ(a.objects.size(), 16u);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_TRUE(a.objects[i].pose.isApprox(b.objects[i].pose));
    EXPECT_TRUE(a.table.contains(a.objects[i].pose.translation().head<2>()));
  }
  EXPECT_FALSE(randomClutteredScene(16, 6).objects[0].pose.isApprox(a.objects[0].pose));
}

}  // namespace
}  // namespace tableclear

namespace tableclear {
namespace {

TEST(PerfectPerception, HullPrefilterIsExact) {
  // The grid pre-filter must not change any hull: rebuild every model from all its points.
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const Scene scene = randomClutteredScene(12, seed);
    const auto seen = perceiveGroundTruth(scene);
    for (const auto& m : seen.models) {
      const auto full = buildObjectModel(m.name, m.top_points, seen.table);
      ASSERT_TRUE(full);
      EXPECT_NEAR(full->hull.volume(), m.hull.volume(), 1e-12) << m.name;
      EXPECT_EQ(full->hull.vertices.size(), m.hull.vertices.size()) << m.name;
      EXPECT_TRUE(full->box.size.isApprox(m.box.size, 1e-12)) << m.name;
    }
  }
}

}  // namespace
}  // namespace tableclear
