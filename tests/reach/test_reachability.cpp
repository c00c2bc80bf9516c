// Reachability of actions on the real arm model, and backtracking on it.

#include <gtest/gtest.h>

#include "scene_builder.hpp"
#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/geometry/waypoints.hpp"
#include "tableclear/kinematics/ik.hpp"
#include "tableclear/kinematics/robot_model.hpp"
#include "tableclear/reach/reachability.hpp"

namespace tableclear::reach {
namespace {

using test::box;
using test::sceneOf;

struct World {
  Scene scene;
  PerfectPerceptionResult seen;
  geometry::StateResult result;
};

World worldOf(const Scene& scene) {
  World w{scene, perceiveGroundTruth(scene), {}};
  w.result = geometry::generateState(w.seen.models, w.seen.table);
  return w;
}

double rotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

TEST(Reachability, GraspOfAnObjectInFrontOfTheArmHasJointWaypoints) {
  const World w = worldOf(sceneOf({box("a", 0.55, 0.05, {0.05, 0.12, 0.05}, 0.4)}));
  const auto robot = kinematics::RobotModel::barrettWam();
  kinematics::IkWorkspace ws(robot);
  const auto waypoints =
      geometry::actionWaypoints(w.result, symbolic::Action::grasp(0), w.seen.table);
  ASSERT_EQ(waypoints.size(), 3u);
  const ActionReach r = reachWaypoints(robot, ws, waypoints, robot.home());
  ASSERT_TRUE(r.reachable) << r.why;
  ASSERT_EQ(r.joints.size(), waypoints.size());
  for (size_t i = 0; i < waypoints.size(); ++i) {
    const Eigen::VectorXd& q = r.joints[i];
    for (int j = 0; j < robot.dof(); ++j) {
      EXPECT_GE(q[j], robot.limits()[static_cast<size_t>(j)].lower);
      EXPECT_LE(q[j], robot.limits()[static_cast<size_t>(j)].upper);
    }
    const Pose tcp = kinematics::forwardKinematics(robot, q, ws);
    EXPECT_LT((tcp.translation() - waypoints[i].pose.translation()).norm(), 1e-5);
    // Either the pose itself or the same grasp turned by π about the approach axis.
    const double angle = rotationAngle(tcp.linear(), waypoints[i].pose.linear());
    EXPECT_TRUE(angle < 1e-4 || std::abs(angle - M_PI) < 1e-4) << angle;
    EXPECT_NEAR(tcp.linear().col(2).dot(waypoints[i].pose.linear().col(2)), 1.0, 1e-6);  // approach
  }
}

TEST(Reachability, PushIncludesTheGraspAtThePushedPose) {
  const World w = worldOf(
      sceneOf({box("a", 0.55, 0.0, {0.12, 0.05, 0.05}), box("b", 0.55, 0.06, {0.12, 0.05, 0.05})}));
  const auto waypoints =
      geometry::actionWaypoints(w.result, symbolic::Action::push(0, 3), w.seen.table);
  ASSERT_EQ(waypoints.size(), 5u + 3u);
  EXPECT_EQ(waypoints[0].name, "pre-push");
  EXPECT_EQ(waypoints[7].name, "pushed post-grasp");
  const auto& push = w.result.objects[0].pushes[3];
  EXPECT_TRUE(waypoints[6].pose.translation().isApprox(
      w.result.objects[0].grasp.pose.translation() + push.length_m * push.direction, 1e-12));
}

TEST(Reachability, EveryGraspOfTheThesisScenesIsReachable) {
  const auto robot = kinematics::RobotModel::barrettWam();
  kinematics::IkWorkspace ws(robot);
  for (const char* name : {"simple3_1", "simple4_1", "simple5_1", "comparison1"}) {
    const World w =
        worldOf(readScene(std::string(TABLECLEAR_DATA_DIR) + "/scenes/thesis/" + name + ".json"));
    for (int i = 0; i < w.result.state.numObjects(); ++i) {
      const auto waypoints =
          geometry::actionWaypoints(w.result, symbolic::Action::grasp(i), w.seen.table);
      const ActionReach r = reachWaypoints(robot, ws, waypoints, robot.home());
      EXPECT_TRUE(r.reachable) << name << " " << w.result.state.objects[static_cast<size_t>(i)].name
                               << ": " << r.why;
    }
  }
}

TEST(Reachability, ObjectBeyondReachLeavesTheGoalAndTheRestIsCleared) {
  // "far" at the far corner of the table, about 1.35 m from J1: out of the WAM's reach.
  const World w = worldOf(
      sceneOf({box("near", 0.5, 0.1, {0.05, 0.12, 0.05}), box("far", 1.3, 0.42, {0.05, 0.12, 0.05}),
               box("mid", 0.6, -0.15, {0.05, 0.10, 0.05}, 0.5)}));
  const auto robot = kinematics::RobotModel::barrettWam();
  ArmOracle oracle(robot, w.result, w.seen.table);
  symbolic::State state = w.result.state;
  std::vector<std::string> executed;
  std::vector<std::string> dropped;
  size_t backtracks = 0;
  for (int iteration = 0; iteration < 10; ++iteration) {
    const symbolic::BacktrackingResult r = symbolic::planWithBacktracking(state, oracle);
    ASSERT_EQ(r.result.status, symbolic::PlanStatus::kSolved) << r.result.message;
    backtracks += r.backtracks.size();
    for (auto o : r.unactionable) dropped.push_back(r.state.objects[static_cast<size_t>(o)].name);
    state = r.state;
    if (r.result.plan.empty()) break;
    executed.push_back(symbolic::toString(r.result.plan.front(), state));
    ASSERT_TRUE(symbolic::applyAction(state, r.result.plan.front()));
  }
  EXPECT_EQ(dropped, (std::vector<std::string>{"far"}));
  EXPECT_EQ(executed, (std::vector<std::string>{"(grasp near)", "(grasp mid)"}));
  EXPECT_GE(backtracks, 1u);
  EXPECT_LE(backtracks, 5u);  // the grasp, then each feasible push direction
}

// The singulation push (issue 17) is checked as a push: its five waypoints, the close, the free
// paths and the contact segment along them, the target allowed to be touched.
TEST(Reachability, ASingulationIsCheckedAsAPush) {
  // Two touching 5 × 9 cm boxes seen as one 10 × 9 cm segment, off the camera's axis.
  const Scene scene = sceneOf({box("pair", 0.6, 0.15, {0.10, 0.09, 0.06})});
  World w{scene, perceiveGroundTruth(scene), {}};
  geometry::StateOptions state;
  state.singulation = true;
  w.result = geometry::generateState(w.seen.models, w.seen.table, state);
  ASSERT_TRUE(w.result.state.objects[0].singulate_feasible);
  const auto robot = kinematics::RobotModel::barrettWam();
  const symbolic::Action singulate = symbolic::Action::singulate(0);
  // IK only: the five waypoints.
  ArmOracle ik(robot, w.result, w.seen.table);
  std::string why;
  ASSERT_TRUE(ik.reachable(w.result.state, singulate, &why)) << why;
  EXPECT_EQ(ik.last().joints.size(), 5u);
  // The whole motion.
  ReachOptions options;
  options.motion = motionOptionsFor(scene);
  ArmOracle oracle(robot, w.result, w.seen.table, options, w.seen.models);
  ASSERT_TRUE(oracle.reachable(w.result.state, singulate, &why)) << why;
  const ActionReach& r = oracle.last();
  EXPECT_EQ(r.joints.size(), 5u);
  std::vector<std::string> kinds;
  for (const auto& seg : r.segments) kinds.push_back(segmentKindName(seg.kind));
  EXPECT_EQ(kinds, (std::vector<std::string>{"close_fingers", "free", "contact", "free"}));
  // The planner's backtracking flags an unreachable singulation as ik_unfeasible_singulate.
  symbolic::State far = w.result.state;
  symbolic::addIkFlag(far, singulate);
  EXPECT_EQ(far.ik_unfeasible_singulate, std::vector<symbolic::ObjectId>{0});
}

}  // namespace
}  // namespace tableclear::reach
