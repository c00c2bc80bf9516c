// The whole motion of an action (issue 16, items 3–4): free paths around what the straight
// joint interpolation would hit, contact segments along the straight line, the reasons a
// motion fails.

#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tableclear/core/error.hpp"
#include "tableclear/kinematics/ik.hpp"
#include "tableclear/reach/arm_motion.hpp"
#include "tableclear/reach/reachability.hpp"

namespace tableclear::reach {
namespace {

/// The gripper pointing down at `p`, closing along scene y.
Pose down(const Eigen::Vector3d& p) {
  Pose g = Pose::Identity();
  Eigen::Matrix3d r;
  r.col(0) = -Eigen::Vector3d::UnitX();
  r.col(1) = Eigen::Vector3d::UnitY();
  r.col(2) = -Eigen::Vector3d::UnitZ();
  g.linear() = r;
  g.translation() = p;
  return g;
}

Pose at(const Eigen::Vector3d& p) {
  Pose pose = Pose::Identity();
  pose.translation() = p;
  return pose;
}

std::vector<geometry::Waypoint> graspAt(const Eigen::Vector3d& p) {
  return {{"approach", down(p + Eigen::Vector3d(0, 0, 0.10))},
          {"grasp", down(p)},
          {"post-grasp", down(p + Eigen::Vector3d(0, 0, 0.30))}};
}

struct World {
  kinematics::RobotModel robot = kinematics::RobotModel::barrettWam();
  ReachOptions options;
  motion::CollisionWorld objects;
  World() { options.motion = motionOptionsFor(Scene{}); }
  motion::CollisionWorld all() const {
    motion::CollisionWorld w = options.motion.fixed;
    w.add(objects);
    return w;
  }
};

/// Every free segment clear of `all`, every contact segment clear of all but the target.
void expectCollisionFree(const World& w, const ActionReach& r) {
  motion::CollisionWorld without_target = w.all();
  without_target.remove("target");
  for (const MotionSegment& s : r.segments) {
    if (s.path.size() < 2) continue;
    std::string what;
    const bool free = s.kind == MotionSegment::Kind::kFree;
    EXPECT_FALSE(
        motion::pathCollides(w.robot, free ? w.all() : without_target, s.path, 0.01, &what))
        << s.from << " -> " << s.to << ": " << what;
  }
}

// A 45 cm box just in front of the WAM's base, between it and a target at the far right: the
// straight joint interpolation from home to the first IK solution of the post-grasp pose
// sweeps the upper arm through it; the planned motion does not touch it. (With the lift height
// of 0.30 m, a 30 cm object is never in a straight transfer's way: the hand passes above it.)
TEST(ArmMotion, AvoidsATallObjectTheStraightInterpolationWouldSweep) {
  World w;
  w.objects.addBox("tall", at({0.2, 0.0, 0.225}), {0.08, 0.08, 0.45});
  w.objects.addBox("target", at({0.75, -0.3, 0.04}), {0.05, 0.05, 0.08});
  kinematics::IkWorkspace ws(w.robot);
  const auto wp = graspAt({0.75, -0.3, 0.06});
  const auto ik = kinematics::solveIk(w.robot, wp[2].pose, w.robot.home(), w.options.ik, ws);
  ASSERT_EQ(ik.status, kinematics::IkStatus::kSolved);
  std::string what;
  EXPECT_TRUE(motion::segmentCollides(w.robot, w.objects, w.robot.home(), ik.q, 0.01, &what));
  EXPECT_NE(what.find("vs tall"), std::string::npos) << what;

  const ActionReach r = reachWithMotion(w.robot, ws, true, wp, {}, w.objects, "target", {},
                                        w.robot.home(), w.options);
  ASSERT_TRUE(r.reachable) << r.why;
  EXPECT_EQ(r.failure, MotionFailure::kNone);
  ASSERT_EQ(r.joints.size(), 3u);
  // home → post-grasp, open, descend, close, lift, → drop, open, up, → home, close.
  std::vector<std::string> kinds;
  for (const auto& s : r.segments) kinds.push_back(segmentKindName(s.kind));
  EXPECT_EQ(kinds,
            (std::vector<std::string>{"free", "open_fingers", "contact", "close_fingers", "contact",
                                      "free", "open_fingers", "free", "free", "close_fingers"}));
  expectCollisionFree(w, r);
  // It ends at home, and the lift retraces the descent.
  EXPECT_TRUE(r.segments[8].path.back().isApprox(w.robot.home(), 1e-12));
  // Up from the drop before going home: the open gripper rises 10 cm over the bin.
  kinematics::IkWorkspace fk(w.robot);
  const Pose drop = kinematics::forwardKinematics(w.robot, r.segments[7].path.front(), fk);
  const Pose above = kinematics::forwardKinematics(w.robot, r.segments[7].path.back(), fk);
  EXPECT_NEAR((above.translation() - drop.translation()).z(), 0.10, 1e-3);
  EXPECT_NEAR((above.translation() - drop.translation()).head<2>().norm(), 0.0, 1e-3);
  EXPECT_TRUE(r.segments[4].path.front().isApprox(r.segments[2].path.back(), 1e-12));
  // The contact segments step at most 1 cm along the straight line.
  const auto& descent = r.segments[2].path;
  EXPECT_GE(descent.size(), 31u);  // 0.30 m in 1 cm steps
}

TEST(ArmMotion, AGoalInsideAnObstacleIsPathBlocked) {
  World w;
  w.objects.addBox("tall", at({0.6, 0.2, 0.225}), {0.08, 0.08, 0.45});
  w.objects.addBox("target", at({0.6, 0.3, 0.04}), {0.05, 0.05, 0.08});
  kinematics::IkWorkspace ws(w.robot);
  const ActionReach r = reachWithMotion(w.robot, ws, true, graspAt({0.6, 0.3, 0.06}), {}, w.objects,
                                        "target", {}, w.robot.home(), w.options);
  EXPECT_FALSE(r.reachable);
  EXPECT_EQ(r.failure, MotionFailure::kPathBlocked);
  EXPECT_EQ(r.why.rfind("path_blocked: home -> post-grasp", 0), 0u) << r.why;
  EXPECT_GT(r.goals_in_collision, 0);
}

TEST(ArmMotion, AShelfOverTheTargetMakesTheDescentCollide) {
  World w;
  w.objects.addBox("shelf", at({0.6, 0.0, 0.25}), {0.2, 0.2, 0.01});
  w.objects.addBox("target", at({0.6, 0.0, 0.04}), {0.05, 0.05, 0.08});
  kinematics::IkWorkspace ws(w.robot);
  const ActionReach r = reachWithMotion(w.robot, ws, true, graspAt({0.6, 0.0, 0.06}), {}, w.objects,
                                        "target", {}, w.robot.home(), w.options);
  EXPECT_FALSE(r.reachable);
  EXPECT_EQ(r.failure, MotionFailure::kContactSegmentCollides) << r.why;
  EXPECT_NE(r.why.find("post-grasp -> approach"), std::string::npos) << r.why;
  EXPECT_NE(r.why.find("vs shelf"), std::string::npos) << r.why;
}

TEST(ArmMotion, OnlyTheGripperMayTouchTheTarget) {
  // 7.6 cm across the closing direction: wider than the open fingers' 7 cm gap, so the
  // fingers overlap it on the way down (and only 4 cm deep, so the palm stays above it).
  World w;
  w.objects.addBox("target", at({0.6, 0.0, 0.04}), {0.04, 0.076, 0.08});
  kinematics::IkWorkspace ws(w.robot);
  const auto wp = graspAt({0.6, 0.0, 0.06});
  ActionReach r = reachWithMotion(w.robot, ws, true, wp, {}, w.objects, "target", {},
                                  w.robot.home(), w.options);
  EXPECT_TRUE(r.reachable) << r.why;
  w.options.motion.contact_links.clear();
  r = reachWithMotion(w.robot, ws, true, wp, {}, w.objects, "target", {}, w.robot.home(),
                      w.options);
  EXPECT_FALSE(r.reachable);
  EXPECT_EQ(r.failure, MotionFailure::kContactSegmentCollides) << r.why;
  EXPECT_NE(r.why.find("gripper_finger"), std::string::npos) << r.why;
}

TEST(ArmMotion, OutOfReachIsNoIk) {
  World w;
  kinematics::IkWorkspace ws(w.robot);
  const ActionReach r = reachWithMotion(w.robot, ws, true, graspAt({1.3, 0.0, 0.06}), {}, w.objects,
                                        "target", {}, w.robot.home(), w.options);
  EXPECT_FALSE(r.reachable);
  EXPECT_EQ(r.failure, MotionFailure::kNoIk);
  EXPECT_EQ(r.why.rfind("no_ik: ", 0), 0u) << r.why;
}

TEST(ArmMotion, APushIsPlannedAndEndsAtHome) {
  World w;
  // Off the camera's axis: straight under the camera (0.7 m above (0.6, 0)) the forearm of a
  // top-down push meets the camera mount in most postures.
  const double y = 0.15;
  w.objects.addBox("target", at({0.6, y, 0.04}), {0.05, 0.05, 0.08});
  // The gripper 6 cm deep, 1 cm behind the box (−x side), pushing it 10 cm along +x.
  std::vector<geometry::Waypoint> wp = {{"pre-push", down({0.535, y, 0.33})},
                                        {"pushing", down({0.535, y, 0.03})},
                                        {"midway", down({0.585, y, 0.03})},
                                        {"final", down({0.635, y, 0.03})},
                                        {"post-push", down({0.635, y, 0.33})}};
  kinematics::IkWorkspace ws(w.robot);
  const ActionReach r = reachWithMotion(w.robot, ws, false, wp, {}, w.objects, "target", {},
                                        w.robot.home(), w.options);
  ASSERT_TRUE(r.reachable) << r.why;
  std::vector<std::string> kinds;
  for (const auto& s : r.segments) kinds.push_back(segmentKindName(s.kind));
  EXPECT_EQ(kinds, (std::vector<std::string>{"close_fingers", "free", "contact", "free"}));
  EXPECT_EQ(r.joints.size(), 5u);
  EXPECT_TRUE(r.segments.back().path.back().isApprox(w.robot.home(), 1e-12));
  expectCollisionFree(w, r);
}

TEST(ArmMotion, TheSameInputsGiveTheSameMotion) {
  World w;
  w.objects.addBox("tall", at({0.2, 0.0, 0.225}), {0.08, 0.08, 0.45});
  w.objects.addBox("target", at({0.75, -0.3, 0.04}), {0.05, 0.05, 0.08});
  kinematics::IkWorkspace ws(w.robot);
  const auto wp = graspAt({0.75, -0.3, 0.06});
  const ActionReach a = reachWithMotion(w.robot, ws, true, wp, {}, w.objects, "target", {},
                                        w.robot.home(), w.options);
  const ActionReach b = reachWithMotion(w.robot, ws, true, wp, {}, w.objects, "target", {},
                                        w.robot.home(), w.options);
  ASSERT_EQ(a.segments.size(), b.segments.size());
  for (std::size_t i = 0; i < a.segments.size(); ++i) {
    ASSERT_EQ(a.segments[i].path.size(), b.segments[i].path.size()) << i;
    for (std::size_t k = 0; k < a.segments[i].path.size(); ++k)
      EXPECT_EQ(a.segments[i].path[k], b.segments[i].path[k]) << i << " " << k;
  }
}

TEST(ArmMotion, TheSceneObstaclesAreTheTableTheBinAndTheCamera) {
  const MotionOptions m = motionOptionsFor(Scene{});
  EXPECT_TRUE(m.plan_paths);
  std::vector<std::string> names;
  for (int i = 0; i < m.fixed.size(); ++i) names.push_back(m.fixed.name(i));
  EXPECT_EQ(names, (std::vector<std::string>{"table", "bin", "bin", "bin", "bin", "bin", "camera",
                                             "camera"}));
  EXPECT_NEAR(m.drop_xyz.z(), Scene{}.bin.size.z() + 0.08, 1e-12);
  MotionOptions bad = m;
  bad.goal_ik_attempts = 0;
  EXPECT_THROW(bad.validate(), tableclear::InvalidArgument);
}

}  // namespace
}  // namespace tableclear::reach
