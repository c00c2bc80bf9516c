// The perception benchmark's scenes (core/benchmark_scenes.hpp): deterministic, in their
// categories, every object in every benchmark camera's view and resting without interpenetration.

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tableclear/core/benchmark_scenes.hpp"
#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/error.hpp"

namespace {

using namespace tableclear;

const std::vector<BenchmarkScene>& benchmark() {
  static const std::vector<BenchmarkScene> scenes = perceptionBenchmarkScenes(60, 1);
  return scenes;
}

/// Points on the object's surface: every triangle of its mesh sampled on a barycentric grid.
std::vector<Eigen::Vector3d> surfaceSamples(const SceneObject& o) {
  const TriangleMesh mesh = o.surfaceMesh(48);
  std::vector<Eigen::Vector3d> out;
  const int n = 12;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) {
        out.push_back(a + (b - a) * (i / double(n)) + (c - a) * (j / double(n)));
      }
    }
  }
  return out;
}

/// How deep `p` is inside object `o` (m; <= 0 outside).
double depthInside(const SceneObject& o, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = o.pose.inverse() * p;
  if (o.shape == ShapeType::kBox) {
    return (0.5 * o.size - q.cwiseAbs()).minCoeff();
  }
  return std::min(o.radius - q.head<2>().norm(), 0.5 * o.length - std::abs(q.z()));
}

double lowestZ(const SceneObject& o) {
  double z = 1e9;
  for (const auto& v : o.surfaceMesh(48).vertices) z = std::min(z, v.z());
  return z;
}

double highestZ(const SceneObject& o) {
  double z = -1e9;
  for (const auto& v : o.surfaceMesh(48).vertices) z = std::max(z, v.z());
  return z;
}

bool sameScene(const Scene& a, const Scene& b) {
  if (a.name != b.name || a.objects.size() != b.objects.size()) return false;
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    const SceneObject &x = a.objects[i], &y = b.objects[i];
    if (x.shape != y.shape || x.size != y.size || x.radius != y.radius || x.length != y.length ||
        !x.pose.isApprox(y.pose, 0.0) || x.rgba != y.rgba)
      return false;
  }
  return true;
}

TEST(BenchmarkScenes, AreDeterministicAndAPrefixOfALargerBenchmark) {
  const auto again = perceptionBenchmarkScenes(12, 1);
  for (std::size_t i = 0; i < again.size(); ++i) {
    EXPECT_TRUE(sameScene(again[i].scene, benchmark()[i].scene)) << i;
    EXPECT_EQ(again[i].seed, benchmark()[i].seed);
  }
  const auto other = perceptionBenchmarkScenes(12, 2);
  int differ = 0;
  for (std::size_t i = 0; i < other.size(); ++i)
    differ += !sameScene(other[i].scene, again[i].scene);
  EXPECT_EQ(differ, 12);
  EXPECT_THROW(perceptionBenchmarkScene("floating", 1), tableclear::InvalidArgument);
  EXPECT_THROW(perceptionBenchmarkCamera("ceiling"), tableclear::InvalidArgument);
  EXPECT_EQ(perceptionBenchmarkCamera("oblique").camera.xyz, Camera{}.xyz);
}

TEST(BenchmarkScenes, CycleThroughTheCategoriesWithThreeToTenObjects) {
  const auto& categories = perceptionBenchmarkCategories();
  ASSERT_EQ(categories.size(), 6u);
  std::map<std::string, int> per_category;
  std::set<int> counts;
  for (const auto& b : benchmark()) {
    EXPECT_EQ(b.category, categories[static_cast<std::size_t>(b.index) % 6]);
    EXPECT_EQ(b.scene.name.rfind(b.category + "_" + std::to_string(b.index), 0), 0u)
        << b.scene.name;
    const int n = static_cast<int>(b.scene.objects.size());
    EXPECT_GE(n, 3) << b.scene.name;
    EXPECT_LE(n, 10) << b.scene.name;
    counts.insert(n);
    ++per_category[b.category];
  }
  for (const auto& c : categories) EXPECT_EQ(per_category[c], 10) << c;
  EXPECT_GE(counts.size(), 6u);  // the counts spread over 3..10
}

TEST(BenchmarkScenes, EveryObjectIsOnTheTableInTheRegionAndInEveryView) {
  const BenchmarkSceneOptions o;
  for (const auto& c : perceptionBenchmarkCameras()) {
    const Pose to_camera = cameraPose(c.camera).inverse();
    const auto k = CameraIntrinsics::fromFovy(c.camera.width, c.camera.height, c.camera.fovy_deg);
    for (const auto& b : benchmark()) {
      for (const auto& obj : b.scene.objects) {
        for (const auto& v : obj.surfaceMesh(48).vertices) {
          ASSERT_TRUE(k.projectsInside(to_camera * v, 10.0))
              << b.scene.name << " " << obj.name << " leaves the " << c.name << " view";
          ASSERT_GE((v - c.camera.xyz).norm(), 0.44) << b.scene.name << " " << obj.name;
          ASSERT_GE(v.z(), -1e-9) << b.scene.name << " " << obj.name << " below the table";
          ASSERT_GE(v.x(), o.region_min.x() - 1e-6) << b.scene.name << " " << obj.name;
          ASSERT_LE(v.x(), o.region_max.x() + 1e-6) << b.scene.name << " " << obj.name;
          ASSERT_LE(std::abs(v.y()), o.region_max.y() + 1e-6) << b.scene.name << " " << obj.name;
        }
      }
    }
  }
}

TEST(BenchmarkScenes, ObjectsRestWithoutInterpenetration) {
  int stacked = 0;
  for (const auto& b : benchmark()) {
    const auto& objects = b.scene.objects;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const auto samples = surfaceSamples(objects[i]);
      for (std::size_t j = 0; j < objects.size(); ++j) {
        if (i == j) continue;
        double deepest = 0.0;
        for (const auto& p : samples) deepest = std::max(deepest, depthInside(objects[j], p));
        EXPECT_LT(deepest, 0.001) << b.scene.name << ": " << objects[i].name << " inside "
                                  << objects[j].name;
      }
      // Resting: on the table, or its bottom on another's top (a stack).
      const double low = lowestZ(objects[i]);
      bool supported = std::abs(low) < 1e-6;
      for (std::size_t j = 0; j < objects.size() && !supported; ++j) {
        supported = j != i && std::abs(highestZ(objects[j]) - low) < 1e-6;
        stacked += supported;
      }
      EXPECT_TRUE(supported) << b.scene.name << ": " << objects[i].name << " floats at " << low;
    }
  }
  EXPECT_GE(stacked, 10);  // every stacks scene has one
}

TEST(BenchmarkScenes, TheLeaningBoxRestsOnItsSupportAndTheTable) {
  int leaning = 0;
  for (const auto& b : benchmark()) {
    if (b.category != "leaning") continue;
    // The tilted box: its long axis 30° up from the table.
    const auto it =
        std::find_if(b.scene.objects.begin(), b.scene.objects.end(), [](const SceneObject& o) {
          return std::abs(o.pose.linear().col(2).z()) < 0.99 && o.shape == ShapeType::kBox;
        });
    ASSERT_NE(it, b.scene.objects.end()) << b.scene.name;
    ++leaning;
    const SceneObject& box = *it;
    EXPECT_EQ(box.size, Eigen::Vector3d(0.15, 0.06, 0.07));
    EXPECT_NEAR(std::asin(box.pose.linear().col(0).z()), 30 * M_PI / 180, 1e-9);
    EXPECT_NEAR(lowestZ(box), 0.0, 1e-9);
    // A 6 cm tall box touches it: some point of its top edge lies on the leaning box's
    // bottom face (depth 0), none inside it.
    const SceneObject& support = *(it + 1);
    EXPECT_NEAR(support.size.z(), 0.06, 1e-12);
    double closest = 1e9;
    for (const auto& p : surfaceSamples(support)) {
      closest = std::min(closest, std::abs(depthInside(box, p)));
    }
    EXPECT_LT(closest, 0.001) << b.scene.name;
  }
  EXPECT_EQ(leaning, 10);
}

TEST(BenchmarkScenes, TouchingSameColourRowsShareColourAndHeightAndTouch) {
  for (const auto& b : benchmark()) {
    if (b.category != "touching_same_colour") continue;
    int touching_pairs = 0;
    const auto& objects = b.scene.objects;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      for (std::size_t j = i + 1; j < objects.size(); ++j) {
        if (objects[i].rgba != objects[j].rgba) continue;
        EXPECT_EQ(objects[i].size.z(), objects[j].size.z()) << b.scene.name;
        const Eigen::Vector3d d = objects[i].pose.translation() - objects[j].pose.translation();
        const double gap = std::abs(d.dot(objects[i].pose.linear().col(0))) -
                           0.5 * (objects[i].size.x() + objects[j].size.x());
        touching_pairs += std::abs(gap) < 1e-9;
      }
    }
    EXPECT_GE(touching_pairs, 1) << b.scene.name;
  }
}

TEST(BenchmarkScenes, ToppledCylindersLieOnTheirSide) {
  int lying = 0;
  for (const auto& b : benchmark()) {
    for (const auto& o : b.scene.objects) {
      if (o.shape != ShapeType::kCylinder || std::abs(o.pose.linear().col(2).z()) > 1e-9) continue;
      ++lying;
      EXPECT_NEAR(o.pose.translation().z(), o.radius, 1e-12) << b.scene.name;
    }
  }
  EXPECT_GE(lying, 10);
}

}  // namespace
