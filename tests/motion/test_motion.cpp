// Motion planning (issue 16, item 3): arm-vs-scene collision with FCL and collision-free joint
// paths with OMPL RRT-Connect + shortcutting, against the table slab and a tall object.

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tableclear/core/error.hpp"
#include "tableclear/kinematics/ik.hpp"
#include "tableclear/kinematics/robot_model.hpp"
#include "tableclear/motion/motion.hpp"

namespace tableclear::motion {
namespace {

using kinematics::IkOptions;
using kinematics::IkStatus;
using kinematics::IkWorkspace;
using kinematics::RobotModel;

Eigen::VectorXd q7(double a, double b, double c, double d, double e, double f, double g) {
  Eigen::VectorXd q(7);
  q << a, b, c, d, e, f, g;
  return q;
}

CollisionWorld tableOnly() {
  CollisionWorld world;
  world.addTableSlab(0.15, 1.35, -0.5, 0.5);
  return world;
}

/// 8 × 8 cm footprint, 30 cm tall, as a convex hull of its corners (a perceived object).
std::vector<Eigen::Vector3d> tallBoxHull(const Eigen::Vector2d& centre) {
  std::vector<Eigen::Vector3d> v;
  for (double dx : {-0.04, 0.04})
    for (double dy : {-0.04, 0.04})
      for (double z : {0.0, 0.30}) v.emplace_back(centre.x() + dx, centre.y() + dy, z);
  return v;
}

/// Every segment of a path free at a resolution finer than the planner's.
void expectPathFree(const RobotModel& wam, const CollisionWorld& world, const PathResult& r,
                    const Eigen::VectorXd& start, const Eigen::VectorXd& goal) {
  ASSERT_EQ(r.status, PathResult::Status::kSolved) << r.message;
  ASSERT_GE(r.waypoints.size(), 2u);
  EXPECT_TRUE(r.waypoints.front().isApprox(start));
  EXPECT_TRUE(r.waypoints.back().isApprox(goal));
  for (std::size_t i = 0; i + 1 < r.waypoints.size(); ++i) {
    EXPECT_TRUE(wam.withinLimits(r.waypoints[i]));
    std::string what;
    EXPECT_FALSE(segmentCollides(wam, world, r.waypoints[i], r.waypoints[i + 1], 0.002, &what))
        << "segment " << i << ": " << what;
  }
}

/// The tall box at (0.6, 0): the arm low over the table at q1 = ±0.5 is free on either side,
/// at q1 = 0 the wrist is inside it.
struct TallBoxScene {
  RobotModel wam = RobotModel::barrettWam();
  CollisionWorld world = tableOnly();
  Eigen::VectorXd start = q7(0.5, 1.2, 0, 1.6, 0, 0.3, 0);
  Eigen::VectorXd goal = q7(-0.5, 1.2, 0, 1.6, 0, 0.3, 0);
  TallBoxScene() { world.addConvex("tall_box", tallBoxHull({0.60, 0.0})); }
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

TEST(CollisionWorld, HomeIsFreeOfTheTableAndAFreeTable) {
  const RobotModel wam = RobotModel::barrettWam();
  std::string what;
  EXPECT_FALSE(tableOnly().armCollides(wam, RobotModel::wamHome(), &what)) << what;
  EXPECT_FALSE(CollisionWorld().armCollides(wam, RobotModel::wamHome(), &what)) << what;
  // The arm pushed down through the table collides, and says with what.
  EXPECT_TRUE(tableOnly().armCollides(wam, q7(0, 1.6, 0, 1.0, 0, 0, 0), &what));
  EXPECT_NE(what.find("table"), std::string::npos) << what;
}

TEST(CollisionWorld, RejectsDegenerateHullsAndBadBoxes) {
  CollisionWorld world;
  EXPECT_THROW(world.addConvex("flat", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}),
               tableclear::InvalidArgument);
  EXPECT_THROW(world.addBox("thin", Pose::Identity(), {0.1, 0.0, 0.1}),
               tableclear::InvalidArgument);
  EXPECT_THROW(world.addBox("", Pose::Identity(), {0.1, 0.1, 0.1}), tableclear::InvalidArgument);
  EXPECT_EQ(world.size(), 0);
  PathPlannerOptions bad;
  bad.resolution_rad = 0.0;
  EXPECT_THROW(bad.validate(), tableclear::InvalidArgument);
}

TEST(CollisionWorld, AnAllowedContactIsIgnoredAndARemovedObstacleIsGone) {
  const RobotModel wam = RobotModel::barrettWam();
  const Eigen::VectorXd q = q7(0, 1.6, 0, 1.0, 0, 0, 0);  // through the table
  CollisionWorld world = tableOnly();
  std::string what;
  ASSERT_TRUE(world.armCollides(wam, q, &what));
  const std::string link = what.substr(0, what.find(" vs "));
  // Allowing one link leaves the others (the hand goes through the table with several).
  CollisionWorld allowed = world;
  for (const auto& g : wam.linkGeometry()) allowed.allowContact(g.link, "table");
  EXPECT_FALSE(allowed.armCollides(wam, q, &what)) << what;
  CollisionWorld one = world;
  one.allowContact(link, "table");
  std::string other;
  if (one.armCollides(wam, q, &other)) EXPECT_EQ(other.find(link + " vs"), std::string::npos);
  EXPECT_TRUE(world.armCollides(wam, q));  // the original is unchanged
  // add() appends, remove() takes away by name.
  CollisionWorld two;
  two.add(world);
  two.add(two);
  EXPECT_EQ(two.size(), 2);
  EXPECT_TRUE(two.remove("table"));
  EXPECT_EQ(two.size(), 1);
  EXPECT_FALSE(two.remove("nothing"));
  EXPECT_THROW(two.allowContact("", "table"), tableclear::InvalidArgument);
}

TEST(CollisionWorld, ACarriedObjectMovesWithTheToolAndHitsWhatTheGripperClears) {
  const RobotModel wam = RobotModel::barrettWam();
  IkWorkspace ws(wam);
  // The TCP 8 cm above the table, pointing down.
  Pose down = Pose::Identity();
  down.linear() << -1, 0, 0, 0, 1, 0, 0, 0, -1;
  down.translation() = Eigen::Vector3d(0.6, 0.0, 0.08);
  const auto ik = kinematics::solveIk(wam, down, wam.home(), IkOptions{}, ws);
  ASSERT_EQ(ik.status, IkStatus::kSolved);
  CollisionWorld world = tableOnly();
  std::string what;
  EXPECT_FALSE(world.armCollides(wam, ik.q, &what)) << what;
  // A 12 cm tall box held at its top (TCP frame: +z points down into the table).
  std::vector<Eigen::Vector3d> box;
  for (double x : {-0.02, 0.02})
    for (double y : {-0.02, 0.02})
      for (double z : {-0.01, 0.11}) box.emplace_back(x, y, z);
  world.attachToTool("held", box);
  EXPECT_TRUE(world.armCollides(wam, ik.q, &what));
  EXPECT_EQ(what, "carried held vs table");
  // Carried into the arm itself: a slab reaching back along the forearm.
  CollisionWorld empty;
  std::vector<Eigen::Vector3d> slab;
  for (double x : {-0.5, 0.5})
    for (double y : {-0.5, 0.5})
      for (double z : {-0.6, -0.3}) slab.emplace_back(x, y, z);
  empty.attachToTool("slab", slab);
  EXPECT_TRUE(empty.armCollides(wam, ik.q, &what));
  EXPECT_EQ(what.rfind("carried slab vs wam_", 0), 0u) << what;
}

TEST(PathPlanner, FreeStraightSegmentIsReturnedDirectly) {
  const RobotModel wam = RobotModel::barrettWam();
  const CollisionWorld world = tableOnly();
  const Eigen::VectorXd goal = q7(0.5, 1.2, 0, 1.6, 0, 0.3, 0);
  const PathResult r = planPath(wam, world, RobotModel::wamHome(), goal);
  expectPathFree(wam, world, r, RobotModel::wamHome(), goal);
  EXPECT_TRUE(r.direct);
  EXPECT_EQ(r.waypoints.size(), 2u);
}

TEST(PathPlanner, TallObjectIsAvoidedWhereTheStraightSegmentSweepsIt) {
  const TallBoxScene scene;
  std::string what;
  ASSERT_FALSE(scene.world.armCollides(scene.wam, scene.start, &what)) << what;
  ASSERT_FALSE(scene.world.armCollides(scene.wam, scene.goal, &what)) << what;
  ASSERT_TRUE(segmentCollides(scene.wam, scene.world, scene.start, scene.goal, 0.02, &what));
  EXPECT_NE(what.find("tall_box"), std::string::npos) << what;
  std::vector<double> ms;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    PathPlannerOptions options;
    options.seed = seed;
    const PathResult r = planPath(scene.wam, scene.world, scene.start, scene.goal, options);
    expectPathFree(scene.wam, scene.world, r, scene.start, scene.goal);
    EXPECT_FALSE(r.direct);
    EXPECT_GE(r.waypoints.size(), 3u);
    ms.push_back(r.planning_ms);
  }
  // Also from home, the usual start of an action.
  const PathResult from_home = planPath(scene.wam, scene.world, RobotModel::wamHome(), scene.goal);
  expectPathFree(scene.wam, scene.world, from_home, RobotModel::wamHome(), scene.goal);
  ms.push_back(from_home.planning_ms);
  std::printf("[ motion ] planning time median %.1f ms over %zu plans\n", median(ms), ms.size());
}

TEST(PathPlanner, StartOrGoalInCollisionIsReportedWithTheObstacle) {
  const TallBoxScene scene;
  const Eigen::VectorXd inside = q7(0, 1.2, 0, 1.6, 0, 0.3, 0);
  const PathResult a = planPath(scene.wam, scene.world, inside, scene.goal);
  EXPECT_EQ(a.status, PathResult::Status::kStartInCollision);
  EXPECT_NE(a.message.find("tall_box"), std::string::npos) << a.message;
  EXPECT_TRUE(a.waypoints.empty());
  const PathResult b = planPath(scene.wam, scene.world, scene.start, inside);
  EXPECT_EQ(b.status, PathResult::Status::kGoalInCollision);
  EXPECT_NE(b.message.find("tall_box"), std::string::npos) << b.message;
  EXPECT_STREQ(pathStatusName(a.status), "start_in_collision");
}

TEST(PathPlanner, SameSeedGivesTheSamePath) {
  const TallBoxScene scene;
  PathPlannerOptions options;
  options.seed = 42;
  const PathResult a = planPath(scene.wam, scene.world, scene.start, scene.goal, options);
  // Something else planned in between must not change the next plan.
  options.seed = 7;
  (void)planPath(scene.wam, scene.world, scene.goal, scene.start, options);
  options.seed = 42;
  const PathResult b = planPath(scene.wam, scene.world, scene.start, scene.goal, options);
  ASSERT_EQ(a.status, PathResult::Status::kSolved) << a.message;
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
  for (std::size_t i = 0; i < a.waypoints.size(); ++i)
    EXPECT_EQ(a.waypoints[i], b.waypoints[i]) << "waypoint " << i;
}

TEST(PathPlanner, RejectsBadConfigurations) {
  const TallBoxScene scene;
  EXPECT_THROW(planPath(scene.wam, scene.world, Eigen::VectorXd::Zero(3), scene.goal),
               tableclear::InvalidArgument);
  Eigen::VectorXd out = scene.goal;
  out[0] = 100.0;
  EXPECT_THROW(planPath(scene.wam, scene.world, scene.start, out), tableclear::InvalidArgument);
}

}  // namespace
}  // namespace tableclear::motion
