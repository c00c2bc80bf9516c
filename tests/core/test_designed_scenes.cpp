// The designed scenes (generateDesignedScene): deterministic per seed; for every arrangement
// and many seeds no two objects interpenetrate, every corner is in the camera's view and the
// arm's reach, the objects are graspable sizes; and each arrangement has the property it was
// designed for (one-colour block with 2–4 mm gaps, bridges on two supports, objects near the
// table's edge, partners 1–3 mm apart). Geometry checked independently of the generator
// (tests/support/scene_geometry.hpp). Physical rest in MuJoCo: tests/sim/test_designed_rest.cpp.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scene_geometry.hpp"
#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/designed_scenes.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/scene_io.hpp"

namespace tableclear {
namespace {

using namespace scene_geometry;  // NOLINT(google-build-using-namespace): test helpers

/// Objects start up to 0.6 mm above what they stand on (they drop there when simulated).
constexpr double kDropTol = 0.001;

bool levelsOverlap(const SceneObject& a, const SceneObject& b) {
  return bottomOf(a) < topOf(b) - 1e-9 && bottomOf(b) < topOf(a) - 1e-9;
}

/// Smallest width of the object on the table (box: its shorter side; cylinder: diameter).
double acrossOf(const SceneObject& o) {
  return o.shape == ShapeType::kCylinder ? 2 * o.radius : std::min(o.size.x(), o.size.y());
}

/// The properties every designed scene has.
void checkCommon(const Scene& s, Arrangement a) {
  SCOPED_TRACE(s.name);
  EXPECT_EQ(s.name.rfind(std::string("designed_") + arrangementName(a) + "_seed", 0), 0u);
  ASSERT_GE(s.objects.size(), 5u);
  ASSERT_LE(s.objects.size(), 8u);
  const Pose cam = cameraPose(s.camera).inverse();
  const CameraIntrinsics k =
      CameraIntrinsics::fromFovy(s.camera.width, s.camera.height, s.camera.fovy_deg);
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const SceneObject& obj = s.objects[i];
    EXPECT_EQ(obj.name, "obj" + std::to_string(i));
    EXPECT_GE(obj.mass, 0.05 - 1e-12);
    EXPECT_LE(obj.mass, 0.3 + 1e-12);
    EXPECT_NEAR(obj.pose.linear()(2, 2), 1.0, 1e-12) << "upright";
    EXPECT_LE(acrossOf(obj), 0.07 + 1e-12) << obj.name << " wider than the gripper opens";
    EXPECT_GE(acrossOf(obj), 0.03 - 1e-12) << obj.name << " narrower than the gripper closes";
    EXPECT_GT(bottomOf(obj), 0.0) << "no face exactly on the table's (MuJoCo)";
    for (const auto& c : footprint(obj)) {
      EXPECT_LE(c.norm(), 0.75 + 1e-9) << obj.name << " beyond the reach circle";
      EXPECT_TRUE(s.table.contains(c)) << obj.name << " off the table";
      for (double z : {bottomOf(obj), topOf(obj)}) {
        EXPECT_TRUE(k.projectsInside(cam * Eigen::Vector3d(c.x(), c.y(), z), 8.0 - 1e-6))
            << obj.name << " out of view";
      }
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (!levelsOverlap(obj, s.objects[j])) continue;
      EXPECT_TRUE(separated(footprint(obj), footprint(s.objects[j])))
          << obj.name << " and " << s.objects[j].name << " interpenetrate";
    }
  }
  // Every object off the table rests on something: its centre above an object whose top it
  // touches.
  for (const auto& top : s.objects) {
    if (bottomOf(top) < kDropTol) continue;
    const bool resting = std::any_of(s.objects.begin(), s.objects.end(), [&](const auto& b) {
      return bottomOf(top) > topOf(b) && bottomOf(top) - topOf(b) < kDropTol;
    });
    EXPECT_TRUE(resting) << top.name << " floats";
  }
}

const std::vector<std::uint32_t> kSeeds = {1, 2, 3, 7, 11, 42, 99, 123, 1000, 65537};

std::vector<Scene> scenesOf(Arrangement a) {
  std::vector<Scene> out;
  for (std::uint32_t seed : kSeeds) out.push_back(generateDesignedScene(a, seed));
  for (std::uint32_t seed = 200; seed < 240; ++seed) out.push_back(generateDesignedScene(a, seed));
  return out;
}

TEST(DesignedScenes, NamesRoundTripAndBadNamesSayWhatIsValid) {
  for (Arrangement a : allArrangements()) EXPECT_EQ(arrangementFromName(arrangementName(a)), a);
  EXPECT_STREQ(arrangementName(Arrangement::kPackedBlock), "packed-block");
  EXPECT_STREQ(arrangementName(Arrangement::kCollidingPair), "colliding-pair");
  try {
    arrangementFromName("stacked");
    FAIL();
  } catch (const tableclear::InvalidArgument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'stacked'"), std::string::npos) << what;
    EXPECT_NE(what.find("near-edge"), std::string::npos) << what;
  }
}

TEST(DesignedScenes, SameSeedSameSceneOtherSeedOtherScene) {
  for (Arrangement a : allArrangements()) {
    SCOPED_TRACE(arrangementName(a));
    const std::string one = sceneToJson(generateDesignedScene(a, 5));
    EXPECT_EQ(one, sceneToJson(generateDesignedScene(a, 5)));
    EXPECT_NE(one, sceneToJson(generateDesignedScene(a, 6)));
    // It reads back as the same scene (a yaw through rpy may change in its last bit).
    const Scene back = parseScene(one, "<generated>");
    const Scene gen = generateDesignedScene(a, 5);
    ASSERT_EQ(back.objects.size(), gen.objects.size());
    for (std::size_t i = 0; i < gen.objects.size(); ++i)
      EXPECT_TRUE(back.objects[i].pose.isApprox(gen.objects[i].pose, 1e-12));
  }
}

TEST(DesignedScenes, EveryArrangementValidForManySeeds) {
  for (Arrangement a : allArrangements()) {
    std::vector<int> counts(9, 0);
    for (const Scene& s : scenesOf(a)) {
      checkCommon(s, a);
      if (HasFatalFailure()) return;
      ++counts[std::min<std::size_t>(s.objects.size(), 8)];
    }
    // The count varies with the seed: at least two different counts in 50 scenes.
    EXPECT_GE(std::count_if(counts.begin(), counts.end(), [](int c) { return c > 0; }), 2)
        << arrangementName(a);
  }
}

/// The boxes of the scene's most common colour.
std::vector<const SceneObject*> blockOf(const Scene& s) {
  std::vector<const SceneObject*> best;
  for (const auto& a : s.objects) {
    std::vector<const SceneObject*> same;
    for (const auto& b : s.objects) {
      if (b.rgba == a.rgba) same.push_back(&b);
    }
    if (same.size() > best.size()) best = same;
  }
  return best;
}

TEST(DesignedScenes, PackedBlockIsOneColourWithTightGaps) {
  for (const Scene& s : scenesOf(Arrangement::kPackedBlock)) {
    SCOPED_TRACE(s.name);
    const auto block = blockOf(s);
    ASSERT_GE(block.size(), 5u) << "a grid of at least 2×3 less a corner";
    for (const SceneObject* b : block) {
      EXPECT_EQ(b->shape, ShapeType::kBox);
      EXPECT_TRUE(b->size.isApprox(block[0]->size)) << "same size";
      // Each block box has a neighbour in the block 1–4 mm away, none closer than 1 mm.
      double nearest = 1e9;
      for (const SceneObject* c : block) {
        if (c == b) continue;
        const double d = distance(footprint(*b), footprint(*c));
        EXPECT_GE(d, 0.001) << b->name << " and " << c->name;
        nearest = std::min(nearest, d);
      }
      EXPECT_LE(nearest, 0.004) << b->name;
    }
    // Its other objects are unlike the block's colour.
    for (const auto& o : s.objects) {
      if (o.rgba == block[0]->rgba) continue;
      EXPECT_GE((o.rgba - block[0]->rgba).head<3>().norm(), 0.35 - 1e-9) << o.name;
    }
  }
}

TEST(DesignedScenes, LongAcrossHasBridgesOnTwoSupports) {
  for (const Scene& s : scenesOf(Arrangement::kLongAcross)) {
    SCOPED_TRACE(s.name);
    int bridges = 0;
    for (const auto& top : s.objects) {
      if (bottomOf(top) < kDropTol) continue;
      ++bridges;
      ASSERT_EQ(top.shape, ShapeType::kBox);
      const double length = std::max(top.size.x(), top.size.y());
      EXPECT_GE(length, 0.18 - 1e-9);
      EXPECT_LE(length, 0.25 + 1e-9);
      EXPECT_NEAR(top.size.z(), 0.03, 1e-12);
      int supports = 0;
      for (const auto& b : s.objects) {
        if (!(bottomOf(top) > topOf(b) && bottomOf(top) - topOf(b) < kDropTol)) continue;
        if (separated(footprint(top), footprint(b))) continue;
        ++supports;
        // The bridge covers the middle of each support: its weight lies between them.
        EXPECT_TRUE(insidePolygon(b.pose.translation().head<2>(), footprint(top))) << b.name;
      }
      EXPECT_EQ(supports, 2) << top.name;
    }
    EXPECT_GE(bridges, 1);
    EXPECT_LE(bridges, 2);
  }
}

TEST(DesignedScenes, NearEdgeObjectsAreTwoToSixCentimetresFromTheEdge) {
  for (const Scene& s : scenesOf(Arrangement::kNearEdge)) {
    SCOPED_TRACE(s.name);
    const double edge = s.table.center.y() + 0.5 * s.table.size.y();
    for (const auto& o : s.objects) {
      double to_edge = 1e9;
      for (const auto& c : footprint(o)) to_edge = std::min(to_edge, edge - c.y());
      // A cylinder's 32-gon sticks out of it by < 0.2 mm.
      EXPECT_GE(to_edge, 0.02 - 0.0003) << o.name;
      EXPECT_LE(to_edge, 0.06) << o.name;
    }
  }
}

TEST(DesignedScenes, CollidingPairsTouchTheirPartner) {
  for (const Scene& s : scenesOf(Arrangement::kCollidingPair)) {
    SCOPED_TRACE(s.name);
    // Long boxes (longer than the gripper opens), each 1–3 mm from exactly one other long box.
    int paired = 0;
    for (const auto& a : s.objects) {
      if (a.shape != ShapeType::kBox || std::max(a.size.x(), a.size.y()) < 0.08 - 1e-9) continue;
      int partners = 0;
      for (const auto& b : s.objects) {
        if (&a == &b || b.shape != ShapeType::kBox) continue;
        const double d = distance(footprint(a), footprint(b));
        EXPECT_GE(d, 0.0008 - 1e-6) << a.name << " and " << b.name;
        if (d <= 0.003 + 1e-6) ++partners;
      }
      paired += partners == 1 ? 1 : 0;
    }
    EXPECT_GE(paired, 4) << "two or three pairs";
  }
}

TEST(DesignedScenes, BadOptionsThrowNamingTheField) {
  DesignedSceneOptions o;
  o.edge_gap_min_m = 0.07;
  try {
    generateDesignedScene(Arrangement::kNearEdge, 1, o);
    FAIL();
  } catch (const tableclear::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("edge_gap_min_m"), std::string::npos) << e.what();
  }
  o = {};
  o.region_max = Eigen::Vector2d(0.3, 0.0);  // below region_min
  EXPECT_THROW(generateDesignedScene(Arrangement::kPackedBlock, 1, o), tableclear::InvalidArgument);
  o = {};
  o.reach_radius_m = 0.2;  // nothing fits
  o.max_layouts = 5;
  EXPECT_THROW(generateDesignedScene(Arrangement::kLongAcross, 1, o), std::runtime_error);
}

}  // namespace
}  // namespace tableclear
