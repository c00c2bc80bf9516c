// Time parametrisation (motion/trajectory.hpp): the analytic durations of rest-to-rest
// trapezoids, every joint within its velocity and acceleration limits (finite differences of
// the samples), the path's shape kept, waypoints reached at rest.

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "tableclear/core/error.hpp"
#include "tableclear/motion/trajectory.hpp"

namespace tableclear::motion {
namespace {

TimingOptions unitLimits(int dof, double v, double a) {
  TimingOptions o;
  o.max_velocity_rad_s.assign(static_cast<std::size_t>(dof), v);
  o.max_acceleration_rad_s2.assign(static_cast<std::size_t>(dof), a);
  o.sample_period_s = 0.001;
  return o;
}

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(v.size()));
  int i = 0;
  for (double x : v) q[i++] = x;
  return q;
}

TEST(TimeParametrize, DurationsOfTrapezoidsAndTriangles) {
  // 1 rad at 1 rad/s and 2 rad/s²: 0.5 s up to speed (0.25 rad), 0.5 s cruising, 0.5 s down.
  const TimedTrajectory trapezoid =
      timeParametrize({vec({0.0}), vec({1.0})}, unitLimits(1, 1.0, 2.0));
  EXPECT_NEAR(trapezoid.durationS(), 1.5, 1e-12);
  // 0.1 rad never reaches 1 rad/s at 2 rad/s²: a triangle, 2·sqrt(0.1 / 2) s.
  const TimedTrajectory triangle =
      timeParametrize({vec({0.0}), vec({0.1})}, unitLimits(1, 1.0, 2.0));
  EXPECT_NEAR(triangle.durationS(), 2.0 * std::sqrt(0.05), 1e-12);
  // The slowest joint sets the time: joint 1 moves 2 rad, joint 0 only 0.5.
  const TimedTrajectory two =
      timeParametrize({vec({0.0, 0.0}), vec({0.5, 2.0})}, unitLimits(2, 1.0, 2.0));
  EXPECT_NEAR(two.durationS(), 2.0 / 1.0 + 1.0 / 2.0, 1e-12);
}

TEST(TimeParametrize, LimitsHoldAndTheShapeIsKeptOnRandomPaths) {
  const TimingOptions limits = wamTimingOptions();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-1.5, 1.5);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Eigen::VectorXd> path;
    for (int k = 0; k < 4; ++k) {
      Eigen::VectorXd q(7);
      for (int j = 0; j < 7; ++j) q[j] = angle(rng);
      path.push_back(q);
    }
    TimingOptions o = limits;
    o.sample_period_s = 0.002;
    const TimedTrajectory traj = timeParametrize(path, o);
    ASSERT_EQ(traj.t_s.size(), traj.q.size());
    ASSERT_EQ(traj.waypoint_t_s.size(), path.size());
    EXPECT_TRUE(traj.q.back().isApprox(path.back(), 0.0));
    for (std::size_t i = 1; i < traj.t_s.size(); ++i) {
      const double dt = traj.t_s[i] - traj.t_s[i - 1];
      ASSERT_GT(dt, 0.0);
      const Eigen::VectorXd vel = (traj.q[i] - traj.q[i - 1]) / dt;
      for (int j = 0; j < 7; ++j) {
        EXPECT_LE(std::abs(vel[j]), o.max_velocity_rad_s[static_cast<std::size_t>(j)] * (1 + 1e-9))
            << "trial " << trial << " sample " << i << " joint " << j;
      }
      if (i >= 2) {
        const double dt0 = traj.t_s[i - 1] - traj.t_s[i - 2];
        const Eigen::VectorXd vel0 = (traj.q[i - 1] - traj.q[i - 2]) / dt0;
        const Eigen::VectorXd acc = (vel - vel0) / (0.5 * (dt + dt0));
        for (int j = 0; j < 7; ++j) {
          EXPECT_LE(std::abs(acc[j]),
                    o.max_acceleration_rad_s2[static_cast<std::size_t>(j)] * (1 + 1e-6))
              << "trial " << trial << " sample " << i << " joint " << j;
        }
      }
    }
    // Each waypoint is a sample, reached at its time, and samples between two waypoints lie on
    // the straight segment joining them.
    for (std::size_t k = 1; k < path.size(); ++k) {
      const Eigen::VectorXd d = path[k] - path[k - 1];
      for (std::size_t i = 0; i < traj.t_s.size(); ++i) {
        if (traj.t_s[i] < traj.waypoint_t_s[k - 1] || traj.t_s[i] > traj.waypoint_t_s[k]) continue;
        const Eigen::VectorXd off = traj.q[i] - path[k - 1];
        const double s = off.dot(d) / d.squaredNorm();
        EXPECT_NEAR((off - s * d).norm(), 0.0, 1e-9);
        EXPECT_GE(s, -1e-12);
        EXPECT_LE(s, 1.0 + 1e-12);
      }
    }
  }
}

TEST(TimeParametrize, ARepeatedWaypointTakesNoTimeAndBadInputThrows) {
  const TimingOptions o = unitLimits(2, 1.0, 1.0);
  const TimedTrajectory still = timeParametrize({vec({0.3, 0.3}), vec({0.3, 0.3})}, o);
  EXPECT_EQ(still.durationS(), 0.0);
  EXPECT_EQ(still.waypoint_t_s, (std::vector<double>{0.0, 0.0}));
  EXPECT_THROW(timeParametrize({}, o), tableclear::InvalidArgument);
  EXPECT_THROW(timeParametrize({vec({0.0})}, o), tableclear::InvalidArgument);  // wrong size
  EXPECT_THROW(timeParametrize({vec({0.0, NAN})}, o), tableclear::InvalidArgument);
  TimingOptions bad = o;
  bad.max_acceleration_rad_s2[1] = 0.0;
  EXPECT_THROW(timeParametrize({vec({0.0, 0.0})}, bad), tableclear::InvalidArgument);
  bad = o;
  bad.sample_period_s = -1.0;
  EXPECT_THROW(bad.validate(2), tableclear::InvalidArgument);
}

// A dense path (a contact segment's steps) is traversed in one motion, with no stop between
// samples: far quicker than stopping at each, every joint within its limits, and the TCP's
// speed bound (given as the path's length) kept.
TEST(TimeAlongPath, OneMotionWithinTheLimitsAndTheCartesianSpeed) {
  std::vector<Eigen::VectorXd> path;
  for (int i = 0; i <= 30; ++i) path.push_back(vec({0.01 * i, -0.005 * i}));  // 31 samples
  const TimingOptions o = unitLimits(2, 1.0, 2.0);
  const TimedTrajectory stop_and_go = timeParametrize(path, o);
  const TimedTrajectory one = timeAlongPath(path, o);
  EXPECT_LT(one.durationS(), 0.5 * stop_and_go.durationS());
  // Joint 0 moves 0.3 rad: a triangle at a = 2 (0.3 < v²/a = 0.5): T = 2·sqrt(0.3 / 2).
  EXPECT_NEAR(one.durationS(), 2.0 * std::sqrt(0.3 / 2.0), 1e-3);
  EXPECT_EQ(one.q.front(), path.front());
  EXPECT_EQ(one.q.back(), path.back());
  ASSERT_EQ(one.waypoint_t_s.size(), 2u);
  for (std::size_t k = 1; k < one.q.size(); ++k) {
    const double dt = one.t_s[k] - one.t_s[k - 1];
    ASSERT_GT(dt, 0.0);
    EXPECT_LE(std::abs(one.q[k][0] - one.q[k - 1][0]) / dt, 1.0 + 1e-6) << k;
  }
  // A TCP speed of 0.05 m/s over a 0.3 m path (30 pieces of 1 cm): at least 6 s.
  const std::vector<double> cm(30, 0.01);
  const TimedTrajectory slow = timeAlongPath(path, o, cm, 0.05, 1.0);
  EXPECT_GT(slow.durationS(), 6.0);
  EXPECT_LT(slow.durationS(), 6.2);
  // The longest piece sets the bound: one 2 cm piece halves the speed everywhere.
  std::vector<double> uneven = cm;
  uneven[7] = 0.02;
  EXPECT_GT(timeAlongPath(path, o, uneven, 0.05, 1.0).durationS(), 11.9);
  EXPECT_THROW(timeAlongPath({}, o), tableclear::InvalidArgument);
  EXPECT_THROW(timeAlongPath(path, o, {0.1}), tableclear::InvalidArgument);
  EXPECT_THROW(timeAlongPath(path, o, cm, -1.0), tableclear::InvalidArgument);
  // A single sample takes no time.
  EXPECT_EQ(timeAlongPath({path.front()}, o).durationS(), 0.0);
}

TEST(TimingOptionsFor, TheWamsUrdfVelocitiesAndTwiceThemAsAccelerations) {
  const TimingOptions o = timingOptionsFor(kinematics::RobotModel::barrettWam());
  ASSERT_EQ(o.max_velocity_rad_s.size(), 7u);
  EXPECT_DOUBLE_EQ(o.max_velocity_rad_s[0], 2.0);
  EXPECT_DOUBLE_EQ(o.max_velocity_rad_s[6], 3.0);
  EXPECT_DOUBLE_EQ(o.max_acceleration_rad_s2[6], 6.0);
  EXPECT_NO_THROW(o.validate(7));
}

}  // namespace
}  // namespace tableclear::motion
