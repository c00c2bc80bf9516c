// The benchmark scene generator (generateClutteredScene): deterministic per seed, the thesis's
// kinds and sizes of objects, no two interpenetrating, every one in the camera's view and the
// arm's reach, packed so that most touch or nearly touch a neighbour, stacks where asked.
// Geometry is checked here independently of the generator: exact convex-polygon tests, with a
// cylinder as its circumscribed 32-gon (so the tests are, if anything, stricter).

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "scene_geometry.hpp"
#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/random_scene.hpp"
#include "tableclear/core/scene_io.hpp"

namespace tableclear {
namespace {

using namespace scene_geometry;  // NOLINT(google-build-using-namespace): test helpers

TEST(ClutteredScene, SameSeedSameSceneOtherSeedOtherScene) {
  ClutterSceneOptions o;
  o.objects = 7;
  o.stack_fraction = 0.2;
  const std::string a = sceneToJson(generateClutteredScene(42, o));
  EXPECT_EQ(a, sceneToJson(generateClutteredScene(42, o)));
  EXPECT_NE(a, sceneToJson(generateClutteredScene(43, o)));
  // And it reads back as the same scene.
  EXPECT_EQ(sceneToJson(parseScene(a, "<generated>")), a);
}

TEST(ClutteredScene, ExistingRandomSceneIsUnchanged) {
  // randomClutteredScene keeps its behaviour for bench_state, bench_plan and `state --random`.
  const Scene s = randomClutteredScene(12, 3);
  EXPECT_EQ(s.name.rfind("random12_seed3", 0), 0u);
  EXPECT_EQ(sceneToJson(s), sceneToJson(randomClutteredScene(12, 3)));
}

struct Counts {
  int table_objects = 0;
  int near_neighbour = 0;  // table objects with another within 2 cm
  int stacked = 0;
  int cylinders = 0;
};

/// Checks every property of one scene; adds to `counts`.
void checkScene(const Scene& s, const ClutterSceneOptions& o, Counts& counts) {
  SCOPED_TRACE(s.name);
  ASSERT_EQ(static_cast<int>(s.objects.size()), o.objects);
  const Pose cam = cameraPose(s.camera).inverse();
  const CameraIntrinsics k =
      CameraIntrinsics::fromFovy(s.camera.width, s.camera.height, s.camera.fovy_deg);
  std::vector<Polygon> fps;
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const SceneObject& obj = s.objects[i];
    EXPECT_EQ(obj.name, "obj" + std::to_string(i));
    EXPECT_GE(obj.mass, 0.05 - 1e-12);
    EXPECT_LE(obj.mass, 0.3 + 1e-12);
    // Upright: no roll or pitch (boxes flat, cylinders standing).
    EXPECT_NEAR(obj.pose.linear()(2, 2), 1.0, 1e-12);
    if (obj.shape == ShapeType::kCylinder) {
      ++counts.cylinders;
      EXPECT_GE(2 * obj.radius, 0.03 - 1e-12);
      EXPECT_LE(2 * obj.radius, 0.07 + 1e-12);
      EXPECT_GE(obj.length, 0.04 - 1e-12);
      EXPECT_LE(obj.length, 0.15 + 1e-12);
    } else {
      ASSERT_EQ(obj.shape, ShapeType::kBox);
      EXPECT_GE(obj.size.x(), 0.03 - 1e-12);
      EXPECT_LE(obj.size.x(), 0.07 + 1e-12);
      EXPECT_GE(obj.size.y(), 0.04 - 1e-12);
      EXPECT_LE(obj.size.y(), 0.15 + 1e-12);
      EXPECT_LE(obj.size.x(), obj.size.y() + 1e-12);
      EXPECT_LE(obj.size.z(), obj.size.x() + 1e-12) << "lying flat";
      EXPECT_GE(obj.size.z(), 0.03 - 1e-12);
    }
    fps.push_back(footprint(obj));
    for (const auto& c : fps.back()) {
      EXPECT_GE(c.x(), 0.35 - 1e-9);
      EXPECT_LE(c.x(), 0.85 + 1e-9);
      EXPECT_LE(std::abs(c.y()), 0.25 + 1e-9);
      EXPECT_LE(c.norm(), 0.75 + 1e-9) << "beyond the reach circle";
      for (double z : {bottomOf(obj), topOf(obj)}) {
        const Eigen::Vector3d p = cam * Eigen::Vector3d(c.x(), c.y(), z);
        ASSERT_GT(p.z(), 0);
        const double u = k.fx * p.x() / p.z() + k.cx, v = k.fy * p.y() / p.z() + k.cy;
        EXPECT_TRUE(u >= 0 && v >= 0 && u <= k.width - 1 && v <= k.height - 1)
            << obj.name << " out of view";
      }
    }
  }
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const SceneObject& a = s.objects[i];
    const bool on_table = std::abs(bottomOf(a)) < 1e-9;
    if (!on_table) {
      ++counts.stacked;
      // Exactly one support: a box whose top is this object's bottom, its footprint around ours.
      int supports = 0;
      for (const auto& b : s.objects) {
        if (&b == &a || std::abs(topOf(b) - bottomOf(a)) > 1e-9) continue;
        if (!insidePolygon(a.pose.translation().head<2>(), footprint(b))) continue;
        ++supports;
        EXPECT_EQ(b.shape, ShapeType::kBox);
        EXPECT_LT(std::abs(bottomOf(b)), 1e-9) << "stacks are one level deep";
        for (const auto& c : footprint(a))
          EXPECT_TRUE(insidePolygon(c, footprint(b), 1e-9)) << a.name << " overhangs";
      }
      EXPECT_EQ(supports, 1) << a.name;
    }
    double nearest = 1e9;
    for (std::size_t j = 0; j < s.objects.size(); ++j) {
      if (j == i) continue;
      const SceneObject& b = s.objects[j];
      // Objects whose height ranges overlap must not overlap on the table: no interpenetration.
      const bool levels_overlap = bottomOf(a) < topOf(b) - 1e-9 && bottomOf(b) < topOf(a) - 1e-9;
      if (!levels_overlap) continue;
      ASSERT_TRUE(separated(fps[i], fps[j])) << a.name << " and " << b.name << " interpenetrate";
      EXPECT_GE(distance(fps[i], fps[j]), o.min_gap_m - 1e-6) << a.name << " and " << b.name;
      nearest = std::min(nearest, distance(fps[i], fps[j]));
    }
    if (on_table) {
      ++counts.table_objects;
      if (nearest <= 0.02) ++counts.near_neighbour;
    }
  }
}

TEST(ClutteredScene, ManySeedsGiveValidPackedScenes) {
  Counts counts;
  int scenes = 0;
  for (int n : {3, 5, 7, 10}) {
    for (double stack : {0.0, 0.2}) {
      for (std::uint32_t seed = 1; seed <= 25; ++seed) {
        ClutterSceneOptions o;
        o.objects = n;
        o.stack_fraction = stack;
        const Scene s = generateClutteredScene(seed * 7919u + static_cast<std::uint32_t>(n), o);
        checkScene(s, o, counts);
        ++scenes;
        if (HasFatalFailure()) return;
      }
    }
  }
  // Clutter: most objects on the table touch or nearly touch another (gap ≤ 2 cm).
  EXPECT_GT(counts.near_neighbour, 0.85 * counts.table_objects)
      << counts.near_neighbour << " of " << counts.table_objects;
  // Stacking where asked: round(0.2·n) of n = 1, 1, 1, 2 per scene for 3, 5, 7, 10 objects (a
  // base may be missing, rarely).
  EXPECT_GT(counts.stacked, 0.8 * 25 * (1 + 1 + 1 + 2));
  EXPECT_LE(counts.stacked, 25 * (1 + 1 + 1 + 2));
  // Both kinds appear (cylinder probability 0.3).
  const int total = 25 * 2 * (3 + 5 + 7 + 10);
  EXPECT_GT(counts.cylinders, 0.2 * total);
  EXPECT_LT(counts.cylinders, 0.4 * total);
  EXPECT_EQ(scenes, 200);
}

TEST(ClutteredScene, NoStacksWithoutStackFraction) {
  Counts counts;
  ClutterSceneOptions o;
  o.objects = 8;
  for (std::uint32_t seed = 100; seed < 110; ++seed)
    checkScene(generateClutteredScene(seed, o), o, counts);
  EXPECT_EQ(counts.stacked, 0);
}

TEST(ClutteredScene, BadOptionsThrowNamingTheField) {
  ClutterSceneOptions o;
  o.objects = 0;
  EXPECT_THROW(generateClutteredScene(1, o), tableclear::InvalidArgument);
  o = {};
  o.stack_fraction = 0.7;
  try {
    generateClutteredScene(1, o);
    FAIL();
  } catch (const tableclear::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("stack_fraction"), std::string::npos);
  }
  o = {};
  o.min_gap_m = 0.05;  // above max_gap_m
  EXPECT_THROW(generateClutteredScene(1, o), tableclear::InvalidArgument);
}

TEST(ClutteredScene, NoRoomIsReportedNotLooped) {
  ClutterSceneOptions o;
  o.objects = 60;  // far more than fit in the region
  o.max_attempts = 50;
  EXPECT_THROW(generateClutteredScene(1, o), std::runtime_error);
}

}  // namespace
}  // namespace tableclear
