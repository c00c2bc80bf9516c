// One termination condition (core/termination.hpp) reaches the planner, IK and OMPL: each ends
// with its documented status when the caller says stop — before it starts, and in the middle of
// its search. "In the middle" is shown without wall time: a predicate that says stop on its Nth
// call proves the work checks it while searching (N − 1 checks came first).

#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>

#include <Eigen/Geometry>

#include "tableclear/core/termination.hpp"
#include "tableclear/kinematics/ik.hpp"
#include "tableclear/kinematics/robot_model.hpp"
#include "tableclear/motion/motion.hpp"
#include "tableclear/symbolic/planner.hpp"

namespace tableclear {
namespace {

/// Says stop on its `n`th call and after; counts its calls.
struct StopOnCall {
  explicit StopOnCall(int stop_at) : n(stop_at) {}
  Termination termination() {
    return Termination::when([this] { return ++calls >= n; });
  }
  int n;
  int calls = 0;
};

TEST(Termination, NeverByDefault) {
  const Termination never;
  EXPECT_FALSE(never());
  EXPECT_FALSE(never.active());
  EXPECT_EQ(never.deadline(), Termination::Clock::time_point::max());
}

TEST(Termination, DeadlineFlagAndPredicate) {
  EXPECT_TRUE(Termination::afterSeconds(0)());
  EXPECT_TRUE(Termination::afterSeconds(-1).expired());
  EXPECT_FALSE(Termination::afterSeconds(3600)());
  EXPECT_TRUE(Termination::afterSeconds(3600).active());

  std::atomic<bool> flag{false};
  const Termination on_flag = Termination::onFlag(flag);
  EXPECT_FALSE(on_flag());
  flag = true;
  EXPECT_TRUE(on_flag());
  EXPECT_TRUE(on_flag.cancelled());
  EXPECT_FALSE(on_flag.expired());

  bool said = false;
  const Termination predicate = Termination::when([&said] { return said; });
  EXPECT_FALSE(predicate());
  said = true;
  EXPECT_TRUE(predicate.cancelled());
}

TEST(Termination, WithinKeepsTheEarlierDeadline) {
  const Termination soon = Termination::afterSeconds(0);
  EXPECT_TRUE(soon.within(3600)());  // 0 s stays
  EXPECT_TRUE(Termination().within(0)());
  EXPECT_LT(Termination::afterSeconds(3600).within(10).deadline(),
            Termination::afterSeconds(20).deadline());
}

TEST(Termination, EitherStopsTheCombination) {
  std::atomic<bool> a{false}, b{false};
  const Termination both = Termination::onFlag(a) | Termination::onFlag(b);
  EXPECT_FALSE(both());
  b = true;
  EXPECT_TRUE(both());
  b = false;
  a = true;
  EXPECT_TRUE(both());
  a = false;
  bool said = false;
  const Termination all =
      both | Termination::when([&said] { return said; }) | Termination::afterSeconds(3600);
  EXPECT_FALSE(all());
  said = true;
  EXPECT_TRUE(all());
  EXPECT_TRUE((Termination() | Termination::afterSeconds(0))());
}

TEST(Termination, AFlagSetByAnotherThreadIsSeen) {
  std::atomic<bool> flag{false};
  const Termination t = Termination::onFlag(flag);
  std::thread setter([&flag] { flag = true; });
  setter.join();
  EXPECT_TRUE(t());
}

// ------------------------------------------------------------------------------------ planner

/// `n` objects, each blocking every other's grasp, with pushes of several costs: no object can
/// be grasped before one is pushed, and uniform-cost search (kBlind) expands thousands of
/// states.
symbolic::State clique(int n) {
  symbolic::State s;
  for (int i = 0; i < n; ++i) {
    symbolic::ObjectInfo o;
    o.name = "o" + std::to_string(i);
    o.push_cost = {2 + i % 3, 3 + i % 2, 5, 7};
    s.objects.push_back(o);
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j) s.block_grasp.push_back({j, i});
  s.canonicalize();
  return s;
}

TEST(Termination, ThePlannerStopsBeforeItStarts) {
  symbolic::PlannerOptions options;
  options.stop = Termination::afterSeconds(0);
  const symbolic::PlanResult r = symbolic::plan(clique(4), options);
  EXPECT_EQ(r.status, symbolic::PlanStatus::kTimeout);
  EXPECT_EQ(r.message, "stopped by the caller");
  EXPECT_TRUE(r.plan.empty());
}

TEST(Termination, ThePlannerStopsInTheMiddleOfItsSearch) {
  symbolic::PlannerOptions options;
  options.heuristic = symbolic::PlannerOptions::Heuristic::kBlind;
  const symbolic::PlanResult full = symbolic::plan(clique(12), options);
  ASSERT_EQ(full.status, symbolic::PlanStatus::kSolved) << full.message;
  ASSERT_GT(full.expanded, 3 * 256) << "the task must be large enough to be checked 3 times";

  StopOnCall stop(3);  // the check before the search, then the checks every 256 expansions
  options.stop = stop.termination();
  const symbolic::PlanResult r = symbolic::plan(clique(12), options);
  EXPECT_EQ(r.status, symbolic::PlanStatus::kTimeout);
  EXPECT_EQ(r.message, "stopped by the caller");
  EXPECT_EQ(stop.calls, 3);
  EXPECT_GE(r.expanded, 2 * 256);
  EXPECT_LT(r.expanded, full.expanded);
}

// ------------------------------------------------------------------------------------ IK

/// Inside the WAM's reach sphere with the gripper pointing back at the shoulder: no solution,
/// so every restart runs (tests/kinematics: UnreachableInsideTheSphereUsesEveryRestart).
Pose inwardTarget(const kinematics::RobotModel& wam) {
  Pose target = Pose::Identity();
  target.translation() = wam.shoulder() + Eigen::Vector3d(0.99, 0, 0);
  target.linear() = Eigen::AngleAxisd(-EIGEN_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return target;
}

TEST(Termination, IkStopsBeforeItStartsAndInTheMiddle) {
  const kinematics::RobotModel wam = kinematics::RobotModel::barrettWam();
  kinematics::IkWorkspace ws(wam);
  kinematics::IkOptions options;
  options.max_restarts = 1000;
  options.deadline = std::chrono::seconds(100);  // only the caller may end it early

  options.stop = Termination::afterSeconds(0);
  kinematics::IkResult r = kinematics::solveIk(wam, inwardTarget(wam), wam.home(), options, ws);
  EXPECT_EQ(r.status, kinematics::IkStatus::kTimeout);
  EXPECT_STREQ(r.message, "stopped by the caller");
  EXPECT_EQ(r.iterations, 0);

  StopOnCall stop(4);  // before attempt 0, then every 8 iterations
  options.stop = stop.termination();
  r = kinematics::solveIk(wam, inwardTarget(wam), wam.home(), options, ws);
  EXPECT_EQ(r.status, kinematics::IkStatus::kTimeout);
  EXPECT_STREQ(r.message, "stopped by the caller");
  EXPECT_EQ(stop.calls, 4);
  EXPECT_GT(r.iterations, 0);
  EXPECT_LT(r.restarts, options.max_restarts);
  EXPECT_TRUE(wam.withinLimits(r.q));
}

// ------------------------------------------------------------------------------------ OMPL

TEST(Termination, OmplStopsBeforeAndDuringTheSearch) {
  const kinematics::RobotModel wam = kinematics::RobotModel::barrettWam();
  motion::CollisionWorld world;
  world.addTableSlab(0.15, 1.35, -0.5, 0.5);
  std::vector<Eigen::Vector3d> tall;  // 8 × 8 cm, 30 cm tall at (0.6, 0): in the straight sweep
  for (double dx : {-0.04, 0.04})
    for (double dy : {-0.04, 0.04})
      for (double z : {0.0, 0.30}) tall.emplace_back(0.6 + dx, dy, z);
  world.addConvex("tall_box", tall);
  Eigen::VectorXd start(7), goal(7);
  start << 0.5, 1.2, 0, 1.6, 0, 0.3, 0;
  goal << -0.5, 1.2, 0, 1.6, 0, 0.3, 0;
  motion::PathPlannerOptions options;
  options.time_limit_s = 100;  // only the caller may end it early
  ASSERT_EQ(motion::planPath(wam, world, start, goal, options).status,
            motion::PathResult::Status::kSolved);

  options.stop = Termination::afterSeconds(0);
  motion::PathResult r = motion::planPath(wam, world, start, goal, options);
  EXPECT_EQ(r.status, motion::PathResult::Status::kStopped);
  EXPECT_STREQ(motion::pathStatusName(r.status), "stopped");
  EXPECT_EQ(r.message, "stopped by the caller");
  EXPECT_TRUE(r.waypoints.empty());

  // The check before RRT-Connect passes; RRT-Connect's first check of its termination
  // condition stops it.
  StopOnCall stop(2);
  options.stop = stop.termination();
  r = motion::planPath(wam, world, start, goal, options);
  EXPECT_EQ(r.status, motion::PathResult::Status::kStopped) << r.message;
  EXPECT_GE(stop.calls, 2);
  EXPECT_TRUE(r.waypoints.empty());
}

}  // namespace
}  // namespace tableclear
