// Tests of the MuJoCo world: real physics and real (OSMesa) rendering, no mocks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/geometry/waypoints.hpp"
#include "tableclear/sim/world.hpp"

namespace tableclear::sim {
namespace {

const std::string kThesisDir = std::string(TABLECLEAR_DATA_DIR) + "/scenes/thesis/";

SceneObject box(const std::string& name, const Eigen::Vector3d& size, const Eigen::Vector3d& xyz,
                double yaw = 0.0) {
  SceneObject o;
  o.name = name;
  o.shape = ShapeType::kBox;
  o.size = size;
  o.pose = poseFromXyzRpy(xyz, Eigen::Vector3d(0, 0, yaw));
  o.rgba = Eigen::Vector4d(0.9, 0.2, 0.1, 1.0);
  o.mass = 0.15;
  return o;
}

Scene oneObjectScene(const SceneObject& object) {
  Scene s;
  s.name = "one_" + object.name;
  s.objects.push_back(object);
  return s;
}

/// Gripper frame with approach straight down and the closing direction `closing` (on the table).
Pose downPose(const Eigen::Vector3d& closing_point, const Eigen::Vector3d& closing) {
  Pose p = Pose::Identity();
  const Eigen::Vector3d z(0, 0, -1);
  const Eigen::Vector3d y = closing.normalized();
  p.linear().col(0) = y.cross(z);
  p.linear().col(1) = y;
  p.linear().col(2) = z;
  p.translation() = closing_point;
  return p;
}

Pose raised(Pose p, double dz) {
  p.translation().z() += dz;
  return p;
}

/// The 5 push waypoints of a push along +x: closed fingers' front face `gap` behind x_back, the
/// front face then travelling to x_back + push (so the object moves by about `push`).
std::vector<geometry::Waypoint> pushAlongX(double x_back, double y, double z, double push,
                                           const geometry::GripperParams& g = {}) {
  const double gap = 0.05;
  const double start = x_back - gap - 0.5 * g.depth_m;
  const Pose pushing = downPose(Eigen::Vector3d(start, y, z), Eigen::Vector3d::UnitY());
  Pose final_pose = pushing;
  final_pose.translation().x() += gap + push;
  Pose midway = pushing;
  midway.translation() = 0.5 * (pushing.translation() + final_pose.translation());
  return {{"pre-push", raised(pushing, 0.3)},
          {"pushing", pushing},
          {"midway", midway},
          {"final", final_pose},
          {"post-push", raised(final_pose, 0.3)}};
}

/// Grasp waypoints of object `index` of `scene` through the real state generator (perfect
/// perception → generateState → graspWaypoints), as the pipeline will produce them.
std::vector<geometry::Waypoint> plannedGrasp(const Scene& scene, int index, bool* fits = nullptr) {
  const PerfectPerceptionResult seen = perceiveGroundTruth(scene);
  const auto it = std::find(seen.model_to_scene.begin(), seen.model_to_scene.end(), index);
  EXPECT_NE(it, seen.model_to_scene.end());
  const auto model = static_cast<size_t>(it - seen.model_to_scene.begin());
  const geometry::StateResult state = geometry::generateState(seen.models, seen.table);
  if (fits) *fits = state.objects[model].grasp.fits;
  return geometry::graspWaypoints(state.objects[model].grasp, seen.table);
}

double translationError(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm();
}
double rotationError(const Pose& a, const Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

class ThesisScenes : public ::testing::TestWithParam<const char*> {};

TEST_P(ThesisScenes, ObjectsSettleNearTheirScenePoses) {
  const Scene scene = readScene(kThesisDir + GetParam() + ".json");
  const World world(scene);
  const std::vector<ObjectPose> now = world.objects();
  ASSERT_EQ(now.size(), scene.objects.size());
  for (size_t i = 0; i < now.size(); ++i) {
    SCOPED_TRACE(scene.objects[i].name);
    EXPECT_LT(translationError(now[i].pose, scene.objects[i].pose), 0.01);
    EXPECT_LT(rotationError(now[i].pose, scene.objects[i].pose), 0.1);
    EXPECT_EQ(now[i].placement, Placement::kOnTable);
  }
  EXPECT_EQ(world.currentScene().objects.size(), scene.objects.size());
  EXPECT_NEAR(world.simTime(), world.options().settle_steps * world.options().timestep_s, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Sim, ThesisScenes,
                         ::testing::Values("comparison1", "simple3_1", "simple4_1", "simple5_1"));

/// Fraction of pixels where both frames have depth within `tol` of each other, among those
/// where the reference has depth; and the fraction where exactly one of the two is NaN.
struct Agreement {
  double within = 0.0;
  double nan_mismatch = 0.0;
  double median_abs_m = 0.0;
};

Agreement compare(const DepthFrame& a, const DepthFrame& reference, double tol) {
  Agreement r;
  size_t valid = 0, close = 0, mismatch = 0;
  std::vector<double> diffs;
  for (size_t i = 0; i < reference.depth_m.size(); ++i) {
    const bool fa = std::isfinite(a.depth_m[i]);
    const bool fr = std::isfinite(reference.depth_m[i]);
    if (fa != fr) ++mismatch;
    if (!fr) continue;
    ++valid;
    if (fa) {
      const double d = std::abs(static_cast<double>(a.depth_m[i]) - reference.depth_m[i]);
      diffs.push_back(d);
      if (d <= tol) ++close;
    }
  }
  r.within = valid ? static_cast<double>(close) / static_cast<double>(valid) : 0.0;
  r.nan_mismatch = static_cast<double>(mismatch) / static_cast<double>(reference.depth_m.size());
  if (!diffs.empty()) {
    std::nth_element(diffs.begin(), diffs.begin() + static_cast<long>(diffs.size() / 2),
                     diffs.end());
    r.median_abs_m = diffs[diffs.size() / 2];
  }
  return r;
}

TEST(SimCamera, DepthAgreesWithRayCastGroundTruth) {
  for (const char* name : {"comparison1", "simple5_1"}) {
    SCOPED_TRACE(name);
    Scene scene = readScene(kThesisDir + name + ".json");
    SimOptions options;
    options.camera.noise.enabled = false;
    World world(scene, options);
    const DepthFrame rendered = world.renderDepth();
    DepthNoiseOptions exact;
    exact.enabled = false;
    const DepthFrame truth = renderDepth(world.currentScene(), exact);
    ASSERT_EQ(rendered.depth_m.size(), truth.depth_m.size());
    EXPECT_EQ(rendered.intrinsics.width, truth.intrinsics.width);
    EXPECT_TRUE(rendered.camera_to_scene.isApprox(truth.camera_to_scene));
    const Agreement a = compare(rendered, truth, 0.003);
    std::printf(
        "[ figures ] %s: %.2f %% of pixels within 3 mm of the ray cast, median |dz| %.3f mm, "
        "NaN mismatch %.3f %%\n",
        name, 100 * a.within, 1000 * a.median_abs_m, 100 * a.nan_mismatch);
    EXPECT_GT(a.within, 0.97);
    EXPECT_LT(a.median_abs_m, 0.0005);
    EXPECT_LT(a.nan_mismatch, 0.01);
  }
}

TEST(SimCamera, BackgroundIsNaNAndTheGripperIsNotSeen) {
  Scene scene = oneObjectScene(box("red", {0.05, 0.05, 0.05}, {0.75, 0.0, 0.025}));
  scene.camera.xyz = Eigen::Vector3d(0.75, 0.0, 1.5);  // sees past the table's ±0.5 m sides
  scene.camera.look_at = Eigen::Vector3d(0.75, 0.0, 0.0);
  scene.bin.xyz = Eigen::Vector3d(0.75, -2.0, 0.0);  // out of view
  SimOptions options;
  options.camera.noise.enabled = false;  // compared with exact ray casting
  World world(scene, options);
  DepthFrame depth;
  RgbImage rgb;
  world.render(&depth, &rgb);
  DepthNoiseOptions exact;
  exact.enabled = false;
  const DepthFrame truth = renderDepth(world.currentScene(), exact);
  const Agreement a = compare(depth, truth, 0.003);
  size_t nan = 0;
  for (float z : depth.depth_m) nan += std::isnan(z) ? 1 : 0;
  EXPECT_GT(nan, depth.depth_m.size() / 10);  // the strips beyond the table
  EXPECT_LT(a.nan_mismatch, 0.005);
  EXPECT_GT(a.within, 0.98);

  // RGB: same size, top row first: the red box is at the image centre.
  ASSERT_EQ(rgb.width, scene.camera.width);
  ASSERT_EQ(rgb.rgb.size(), static_cast<size_t>(3 * rgb.width * rgb.height));
  const size_t c = 3 * (static_cast<size_t>(rgb.height / 2) * static_cast<size_t>(rgb.width) +
                        static_cast<size_t>(rgb.width / 2));
  EXPECT_GT(rgb.rgb[c], rgb.rgb[c + 1] + 50);
  EXPECT_GT(rgb.rgb[c], rgb.rgb[c + 2] + 50);

  // A push brings the gripper right over the box; afterwards it is parked and the view is as
  // before (the box moved, so compare with the new ground truth).
  world.push(pushAlongX(0.725, 0.0, 0.0275, 0.05));
  const DepthFrame after = world.renderDepth();
  EXPECT_GT(compare(after, renderDepth(world.currentScene(), exact), 0.003).within, 0.98);
}

TEST(SimCamera, ImageRowsStartAtTheTop) {
  // A tall box placed towards the image's top (−y of the optical frame, in the scene): its top
  // face must appear in the top half of the depth image, and the mirrored row must see the table.
  Camera overhead;  // straight down from 0.7 m, the image's rows along scene y
  overhead.xyz = {0.6, 0.0, 0.7};
  overhead.look_at = {0.6, 0.0, 0.0};
  const Pose camera = cameraPose(overhead);
  const Eigen::Vector3d up = -camera.linear().col(1);
  const Eigen::Vector3d centre = Eigen::Vector3d(0.75, 0.0, 0.1) + 0.15 * up;
  Scene scene = oneObjectScene(box("tall", {0.06, 0.06, 0.2}, centre));
  scene.camera = overhead;
  World world(scene);
  const DepthFrame depth = world.renderDepth();
  const CameraIntrinsics& k = depth.intrinsics;
  const Eigen::Vector3d top =
      depth.camera_to_scene.inverse() * (centre + Eigen::Vector3d(0, 0, 0.1));
  const int u = static_cast<int>(std::lround(k.fx * top.x() / top.z() + k.cx));
  const int v = static_cast<int>(std::lround(k.fy * top.y() / top.z() + k.cy));
  ASSERT_LT(v, k.height / 2 - 50);
  EXPECT_NEAR(depth.depth_m[static_cast<size_t>(v * k.width + u)], 0.5, 0.002);
  EXPECT_NEAR(depth.depth_m[static_cast<size_t>((k.height - 1 - v) * k.width + u)], 0.7, 0.002);
}

TEST(SimPush, IsolatedBoxMovesAlongThePush) {
  const SceneObject object = box("box", {0.05, 0.05, 0.05}, {0.7, 0.0, 0.025});
  World world(oneObjectScene(object));
  const Pose start = world.objects()[0].pose;
  const ActionOutcome out = world.push(pushAlongX(0.675, 0.0, 0.0275, 0.10));
  ASSERT_EQ(out.status, ActionStatus::kDone) << out.message;
  const Eigen::Vector3d d = out.objects[0].after.translation() - start.translation();
  std::printf(
      "[ figures ] push 0.10 m along +x: moved (%.4f, %.4f, %.4f) m, yaw %.2f deg, "
      "%.1f s simulated in %.2f s\n",
      d.x(), d.y(), d.z(), rotationError(start, out.objects[0].after) * 180 / M_PI, out.sim_seconds,
      out.wall_seconds);
  EXPECT_NEAR(d.x(), 0.10, 0.015);
  EXPECT_LT(std::abs(d.y()), 0.01);
  EXPECT_LT(std::abs(d.z()), 0.002);
  EXPECT_EQ(out.moved, std::vector<int>{0});
  EXPECT_TRUE(out.fell.empty());
  EXPECT_TRUE(out.in_bin.empty());
  EXPECT_EQ(out.target, -1);
  EXPECT_GT(out.sim_seconds, 5.0);
  EXPECT_NEAR(world.simTime(),
              world.options().settle_steps * world.options().timestep_s + out.sim_seconds, 1e-6);
}

// World::setStop: a push stops mid-motion when the termination condition says so (checked
// every 64 physics steps: the predicate's 3rd call is some 128 steps in), the box moved part of
// the way; a default Termination runs the same push whole.
TEST(SimPush, TheCallersStopEndsThePushWhereItIs) {
  const SceneObject object = box("box", {0.05, 0.05, 0.05}, {0.7, 0.0, 0.025});
  World whole(oneObjectScene(object));
  const ActionOutcome full = whole.push(pushAlongX(0.675, 0.0, 0.0275, 0.10));
  ASSERT_EQ(full.status, ActionStatus::kDone) << full.message;

  World world(oneObjectScene(object));
  int calls = 0;
  world.setStop(Termination::when([&calls] { return ++calls >= 3; }));
  const ActionOutcome cut = world.push(pushAlongX(0.675, 0.0, 0.0275, 0.10));
  EXPECT_EQ(cut.status, ActionStatus::kStopped);
  EXPECT_STREQ(actionStatusName(cut.status), "stopped");
  EXPECT_EQ(calls, 3);
  EXPECT_LT(cut.sim_seconds, full.sim_seconds / 2);
  ASSERT_EQ(cut.objects.size(), 1u);  // the outcome reports the world as it was left

  world.setStop(Termination());
  EXPECT_EQ(world.push(pushAlongX(0.675, 0.0, 0.0275, 0.10)).status, ActionStatus::kDone);
}

TEST(SimPush, ObjectPushedOffTheTableFalls) {
  // 0.05 m from the far edge (x = 1.35), pushed 0.15 m: it leaves the table.
  World world(oneObjectScene(box("edge", {0.05, 0.05, 0.05}, {1.30, 0.0, 0.025})));
  const ActionOutcome out = world.push(pushAlongX(1.275, 0.0, 0.0275, 0.15));
  EXPECT_EQ(out.fell, std::vector<int>{0});
  EXPECT_EQ(world.objects()[0].placement, Placement::kFell);
  EXPECT_TRUE(world.currentScene().objects.empty());
}

TEST(SimGrasp, IsolatedBoxLandsInTheBin) {
  const Scene scene = oneObjectScene(box("box", {0.05, 0.08, 0.05}, {0.7, 0.1, 0.025}, 0.4));
  bool fits = false;
  const auto waypoints = plannedGrasp(scene, 0, &fits);
  ASSERT_TRUE(fits);
  World world(scene);
  const ActionOutcome out = world.grasp(waypoints);
  std::printf("[ figures ] grasp: status %s, %.1f s simulated in %.2f s\n",
              actionStatusName(out.status), out.sim_seconds, out.wall_seconds);
  EXPECT_EQ(out.status, ActionStatus::kDone) << out.message;
  EXPECT_EQ(out.target, 0);
  EXPECT_EQ(out.in_bin, std::vector<int>{0});
  EXPECT_TRUE(out.fell.empty());
  EXPECT_EQ(world.objects()[0].placement, Placement::kInBin);
  EXPECT_TRUE(world.currentScene().objects.empty());
}

TEST(SimGrasp, ThesisScenesGraspsThePlannerAllowsLandInTheBin) {
  // Every object that fits the gripper and has nothing on it is grasped in a fresh world from
  // the state generator's own waypoints, blocked or not (the thesis scenes are cluttered: no
  // object is unblocked at the start). Physics decides; the bar is statistical: most land in
  // the bin, and no other object falls off the table.
  int tried = 0, landed = 0, others_fell = 0;
  for (const char* name : {"comparison1", "simple3_1", "simple4_1", "simple5_1"}) {
    const Scene scene = readScene(kThesisDir + name + ".json");
    const World settled(scene);
    const Scene start = settled.currentScene();
    const PerfectPerceptionResult seen = perceiveGroundTruth(start);
    const geometry::StateResult state = geometry::generateState(seen.models, seen.table);
    for (size_t m = 0; m < seen.models.size(); ++m) {
      const auto id = static_cast<symbolic::ObjectId>(m);
      if (!state.state.objects[m].grasp_feasible) continue;
      bool free = true;
      for (const auto& f : state.state.on) free = free && f.bottom != id;
      if (!free) continue;
      World world(scene);
      const ActionOutcome out =
          world.grasp(geometry::graspWaypoints(state.objects[m].grasp, seen.table));
      const int object = seen.model_to_scene[m];
      ++tried;
      landed += out.target == object && out.succeeded() ? 1 : 0;
      for (int f : out.fell) others_fell += f != object ? 1 : 0;
      std::printf("[ figures ] %s: grasp %s -> %s%s\n", name,
                  scene.objects[static_cast<size_t>(object)].name.c_str(),
                  actionStatusName(out.status),
                  out.message.empty() ? "" : (" (" + out.message + ")").c_str());
    }
  }
  std::printf("[ figures ] thesis scenes: %d of %d allowed grasps landed in the bin\n", landed,
              tried);
  ASSERT_GE(tried, 6);
  EXPECT_GE(4 * landed, 3 * tried);  // 13 of 16 with the defaults
  EXPECT_EQ(others_fell, 0);
}

TEST(SimGrasp, UprightCylinderLandsInTheBin) {
  SceneObject can;
  can.name = "can";
  can.shape = ShapeType::kCylinder;
  can.radius = 0.025;
  can.length = 0.10;
  can.pose = poseFromXyzRpy({0.8, -0.1, 0.05}, Eigen::Vector3d::Zero());
  can.mass = 0.2;
  const Scene scene = oneObjectScene(can);
  World world(scene);
  const ActionOutcome out = world.grasp(plannedGrasp(scene, 0));
  EXPECT_EQ(out.status, ActionStatus::kDone) << out.message;
  EXPECT_EQ(out.in_bin, std::vector<int>{0});
}

TEST(SimGrasp, BoxTooWideForTheGripperStaysOut) {
  // 0.10 m across the closing direction: the open fingers (0.07 m apart) land on its top.
  const Scene scene = oneObjectScene(box("wide", {0.12, 0.10, 0.05}, {0.7, 0.0, 0.025}));
  const std::vector<geometry::Waypoint> waypoints = {
      {"approach", downPose({0.7, 0.0, 0.1275}, Eigen::Vector3d::UnitY())},
      {"grasp", downPose({0.7, 0.0, 0.0275}, Eigen::Vector3d::UnitY())},
      {"post-grasp", downPose({0.7, 0.0, 0.3275}, Eigen::Vector3d::UnitY())}};
  World world(scene);
  const ActionOutcome out = world.grasp(waypoints);
  EXPECT_EQ(out.status, ActionStatus::kNotInBin);
  EXPECT_FALSE(out.message.empty());
  EXPECT_EQ(out.target, 0);
  EXPECT_TRUE(out.in_bin.empty());
  EXPECT_EQ(world.objects()[0].placement, Placement::kOnTable);
}

TEST(SimGrasp, SecondObjectIsUntouched) {
  Scene scene = oneObjectScene(box("target", {0.05, 0.05, 0.05}, {0.6, 0.0, 0.025}));
  scene.objects.push_back(box("bystander", {0.06, 0.06, 0.06}, {0.9, 0.2, 0.03}));
  World world(scene);
  const Pose bystander = world.objects()[1].pose;
  const ActionOutcome out = world.grasp(plannedGrasp(scene, 0));
  EXPECT_EQ(out.status, ActionStatus::kDone) << out.message;
  EXPECT_EQ(out.in_bin, std::vector<int>{0});
  EXPECT_LT(translationError(world.objects()[1].pose, bystander), 1e-3);
  ASSERT_EQ(world.currentScene().objects.size(), 1u);
  EXPECT_EQ(world.currentScene().objects[0].name, "bystander");
}

TEST(SimWorld, DeterministicBitForBit) {
  const Scene scene = readScene(kThesisDir + "simple3_1.json");
  std::vector<std::vector<ObjectPose>> runs;
  std::vector<double> times;
  for (int run = 0; run < 2; ++run) {
    World world(scene);
    const auto& o = scene.objects[0];
    const double back = o.pose.translation().x() - 0.05;
    world.push(pushAlongX(back, o.pose.translation().y(), 0.03, 0.05));
    world.grasp(plannedGrasp(world.currentScene(), 1));
    if (run == 1) world.renderDepth();  // rendering must not change the physics
    world.push(pushAlongX(back, o.pose.translation().y(), 0.03, 0.02));
    runs.push_back(world.objects());
    times.push_back(world.simTime());
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  EXPECT_EQ(times[0], times[1]);
  for (size_t i = 0; i < runs[0].size(); ++i) {
    EXPECT_TRUE(runs[0][i].pose.matrix() == runs[1][i].pose.matrix()) << runs[0][i].name;
    EXPECT_EQ(runs[0][i].placement, runs[1][i].placement);
  }
}

TEST(SimWorld, MeshObjectIsSimulatedByItsHull) {
  SceneObject wedge;
  wedge.name = "wedge";
  wedge.shape = ShapeType::kMesh;
  wedge.mesh_file = "<in memory>";
  // A triangular prism, origin at the centre of its base.
  for (double x : {-0.03, 0.03}) {
    wedge.mesh.vertices.emplace_back(x, -0.03, 0.0);
    wedge.mesh.vertices.emplace_back(x, 0.03, 0.0);
    wedge.mesh.vertices.emplace_back(x, 0.0, 0.05);
  }
  wedge.mesh.triangles.emplace_back(0, 1, 2);  // deliberately incomplete: only vertices count
  wedge.pose = poseFromXyzRpy({0.7, 0.0, 0.0}, Eigen::Vector3d::Zero());
  const World world(oneObjectScene(wedge));
  EXPECT_LT(translationError(world.objects()[0].pose, wedge.pose), 0.003);
  EXPECT_EQ(world.objects()[0].placement, Placement::kOnTable);
  ASSERT_FALSE(world.notes().empty());
  EXPECT_NE(world.notes()[0].find("convex hull"), std::string::npos);
}

TEST(SimWorld, BadMeshPathIsAnInputError) {
  SceneObject o;
  o.name = "ghost";
  o.shape = ShapeType::kMesh;
  o.mesh_file = "/nonexistent/ghost.obj";
  try {
    World world(oneObjectScene(o));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::kFileNotFound);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ghost.obj"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ghost"), std::string::npos);
  }
}

TEST(SimWorld, FlatMeshIsAnInputError) {
  SceneObject flat;
  flat.name = "flat";
  flat.shape = ShapeType::kMesh;
  flat.mesh_file = "flat.obj";
  for (double x : {0.0, 0.05})
    for (double y : {0.0, 0.05}) flat.mesh.vertices.emplace_back(x, y, 0.0);  // coplanar
  flat.pose = poseFromXyzRpy({0.7, 0.0, 0.01}, Eigen::Vector3d::Zero());
  try {
    World world(oneObjectScene(flat));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::kInvalidContent);
    EXPECT_NE(std::string(e.what()).find("no volume"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("flat"), std::string::npos) << e.what();
  }
}

TEST(SimWorld, BadShapeValuesAreInputErrors) {
  Scene scene = oneObjectScene(box("flat", {0.05, 0.0, 0.05}, {0.7, 0.0, 0.025}));
  EXPECT_THROW(World{scene}, InputError);
  scene.objects[0].size.y() = 0.05;
  scene.objects[0].mass = -1.0;
  try {
    World world(scene);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mass"), std::string::npos) << e.what();
  }
}

TEST(SimWorld, BadArgumentsThrow) {
  SimOptions bad;
  bad.speed_mps = 0.0;
  EXPECT_THROW(bad.validate(), tableclear::InvalidArgument);
  EXPECT_THROW(World(Scene{}, bad), tableclear::InvalidArgument);

  World world(oneObjectScene(box("box", {0.05, 0.05, 0.05}, {0.7, 0.0, 0.025})));
  auto push = pushAlongX(0.675, 0.0, 0.0275, 0.1);
  EXPECT_THROW(world.grasp(push), tableclear::InvalidArgument);  // 5 waypoints for a grasp
  push.pop_back();
  EXPECT_THROW(world.push(push), tableclear::InvalidArgument);
  push = pushAlongX(0.675, 0.0, 0.0275, 0.1);
  push[2].pose.translation().x() = std::nan("");
  EXPECT_THROW(world.push(push), tableclear::InvalidArgument);
  EXPECT_NEAR(world.simTime(), world.options().settle_steps * world.options().timestep_s, 1e-9);
}

TEST(SimWorld, OverlongMotionHitsTheTimeLimit) {
  SimOptions options;
  options.max_action_sim_s = 5.0;
  World world(oneObjectScene(box("box", {0.05, 0.05, 0.05}, {0.7, 0.0, 0.025})), options);
  const ActionOutcome out = world.push(pushAlongX(0.675, 0.0, 0.0275, 0.1));
  EXPECT_EQ(out.status, ActionStatus::kTimeLimit);
  EXPECT_TRUE(out.moved.empty());
  EXPECT_EQ(out.sim_seconds, 0.0);
}

}  // namespace
}  // namespace tableclear::sim
