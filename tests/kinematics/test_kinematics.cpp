// Kinematics of the Barrett WAM and the URDF loader: FK against hand-worked poses and an
// independent standard-DH implementation, the Jacobian against finite differences, and the IK
// as a fixed-seed property test (FK ∘ IK round trips over 10,000 random configurations).

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tableclear/core/error.hpp"
#include "tableclear/kinematics/ik.hpp"
#include "tableclear/kinematics/robot_model.hpp"
#include "temp_dir.hpp"

namespace tableclear::kinematics {
namespace {

constexpr double kPi = 3.14159265358979323846;

// libbarrett wam7w, standard DH: T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i).
constexpr double kDhA[7] = {0, 0, 0.045, -0.045, 0, 0, 0};
constexpr double kDhAlpha[7] = {-kPi / 2, kPi / 2, -kPi / 2, kPi / 2, -kPi / 2, kPi / 2, 0};
constexpr double kDhD[7] = {0, 0, 0.55, 0, 0.30, 0, 0.0609};

/// TCP pose by the DH table, written independently of the URDF and of the library's FK.
Pose dhForward(const Eigen::VectorXd& q, const Pose& mount = Pose::Identity()) {
  Pose t = mount * Eigen::Translation3d(0, 0, 0.346);
  for (int i = 0; i < 7; ++i) {
    t = t * Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ()) *
        Eigen::Translation3d(0, 0, kDhD[i]) * Eigen::Translation3d(kDhA[i], 0, 0) *
        Eigen::AngleAxisd(kDhAlpha[i], Eigen::Vector3d::UnitX());
  }
  return t * Eigen::Translation3d(0, 0, kWamTcpOffsetM);
}

Eigen::VectorXd randomWithinLimits(const RobotModel& model, std::mt19937& rng) {
  Eigen::VectorXd q(model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    const JointLimits& l = model.limits()[static_cast<std::size_t>(i)];
    q[i] = std::uniform_real_distribution<double>(l.lower, l.upper)(rng);
  }
  return q;
}

double rotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a * b.transpose()).angle();
}

Eigen::VectorXd single(int joint, double angle) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[joint] = angle;
  return q;
}

Eigen::Matrix3d rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix(); }
Eigen::Matrix3d ry(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).matrix(); }

void expectPose(const Pose& actual, const Eigen::Vector3d& position,
                const Eigen::Matrix3d& rotation, const std::string& what) {
  EXPECT_LT((actual.translation() - position).norm(), 1e-12)
      << what << ": got " << actual.translation().transpose() << ", want " << position.transpose();
  EXPECT_LT((actual.linear() - rotation).cwiseAbs().maxCoeff(), 1e-12)
      << what << ": got\n"
      << actual.linear() << "\nwant\n"
      << rotation;
}

class WamTest : public ::testing::Test {
 protected:
  const RobotModel wam = RobotModel::barrettWam();
  IkWorkspace ws{wam};
};

// ---------------------------------------------------------------------------------------------
// Model

TEST_F(WamTest, ModelFacts) {
  EXPECT_EQ(wam.dof(), 7);
  const double lower[7] = {-2.6, -1.985, -2.8, -0.9, -4.55, -1.5707, -3.0};
  const double upper[7] = {2.6, 1.985, 2.8, 3.14159, 1.25, 1.5707, 3.0};
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(wam.limits()[static_cast<std::size_t>(i)].lower, lower[i]) << "joint " << i;
    EXPECT_EQ(wam.limits()[static_cast<std::size_t>(i)].upper, upper[i]) << "joint " << i;
  }
  EXPECT_EQ(wam.baseLink(), "wam_base");
  EXPECT_EQ(wam.tipLink(), "wam_tool_plate");
  EXPECT_EQ(wam.joints().front().name, "wam_j1");
  EXPECT_TRUE(wam.tool().isApprox(Pose(Eigen::Translation3d(0, 0, 0.12))));
  EXPECT_TRUE(wam.tipOffset().isApprox(Pose(Eigen::Translation3d(0, 0, 0.0609))));
  // J1's axis is the scene z axis; the shoulder is 0.346 m up it (docs/design.md "Frames").
  EXPECT_LT((wam.shoulder() - Eigen::Vector3d(0, 0, 0.346)).norm(), 1e-15);
  // Rigid links: shoulder→elbow |(0.045, 0.55)|, elbow→wrist |(−0.045, 0.30)|, wrist→TCP
  // 0.0609 + 0.12.
  const double reach = std::hypot(0.045, 0.55) + std::hypot(0.045, 0.30) + 0.1809;
  EXPECT_NEAR(wam.reachRadius(), reach, 1e-12);
}

TEST_F(WamTest, HomeIsWithinLimitsAndParksTheGripperOffTheTable) {
  ASSERT_TRUE(wam.withinLimits(wam.home()));
  EXPECT_TRUE(wam.home().isApprox(RobotModel::wamHome()));
  const Pose tcp = forwardKinematics(wam, wam.home(), ws);
  // Behind the table's near edge (the table starts at x > 0), above its surface.
  EXPECT_LT(tcp.translation().x(), 0.0) << tcp.translation().transpose();
  EXPECT_GT(tcp.translation().z(), 0.2) << tcp.translation().transpose();
  // Every joint origin (by the DH table) stays above the table top and off the table area
  // (x > 0.15 m in the default scene): the folded arm is out of the way.
  Pose t = Pose(Eigen::Translation3d(0, 0, 0.346));
  for (int i = 0; i < 7; ++i) {
    t = t * Eigen::AngleAxisd(wam.home()[i], Eigen::Vector3d::UnitZ()) *
        Eigen::Translation3d(0, 0, kDhD[i]) * Eigen::Translation3d(kDhA[i], 0, 0) *
        Eigen::AngleAxisd(kDhAlpha[i], Eigen::Vector3d::UnitX());
    EXPECT_GT(t.translation().z(), 0.2) << "frame " << i + 1 << ": " << t.translation().transpose();
    EXPECT_LT(t.translation().x(), 0.15)
        << "frame " << i + 1 << ": " << t.translation().transpose();
  }
  std::printf("home TCP at %s\n",
              [&] {
                std::ostringstream text;
                text << tcp.translation().transpose() << ", approach "
                     << tcp.linear().col(2).transpose();
                return text.str();
              }()
                  .c_str());
}

TEST_F(WamTest, EmbeddedUrdfEqualsTheShippedFile) {
  const RobotModel from_file =
      RobotModel::fromUrdfFile(std::string(TABLECLEAR_SOURCE_DIR) + "/data/robots/wam7.urdf",
                               "wam_base", "wam_tool_plate", wam.tool());
  std::mt19937 rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = randomWithinLimits(wam, rng);
    EXPECT_TRUE(forwardKinematics(wam, q, ws).isApprox(forwardKinematics(from_file, q, ws), 1e-14));
  }
}

// ---------------------------------------------------------------------------------------------
// Forward kinematics

// Zero pose: every DH rotation cancels in pairs (Rx(−π/2)·Rx(π/2)), so the arm stands straight
// up: tool plate at 0.346 + 0.55 + 0.30 + 0.0609 = 1.2569 m (the ±0.045 elbow offsets cancel),
// TCP 0.12 m higher at 1.3769 m, gripper frame = scene frame.
TEST_F(WamTest, ZeroPose) {
  expectPose(forwardKinematics(wam, Eigen::VectorXd::Zero(7), ws), {0, 0, 1.3769},
             Eigen::Matrix3d::Identity(), "q = 0");
}

// One joint at +π/2, the rest at 0. At q = 0 the joint axes in the scene frame are
// z (J1), +y (J2: Rx(−π/2) turns z to +y), z (J3), +y (J4), z (J5), +y (J6), z (J7), through
// the shoulder (0, 0, 0.346) for J1–J3, the elbow (0.045, 0, 0.896) for J4, (0, 0, 0.896) for
// J5, the wrist (0, 0, 1.196) for J6–J7. Turning joint i swings everything past it about that
// line, so the TCP pose is the zero pose rotated about it:
TEST_F(WamTest, SingleJointRotations) {
  const double h = kPi / 2;
  // J1, J3, J5, J7 turn about vertical lines through the TCP: only its orientation turns.
  expectPose(forwardKinematics(wam, single(0, h), ws), {0, 0, 1.3769}, rz(h), "J1 = π/2");
  expectPose(forwardKinematics(wam, single(2, h), ws), {0, 0, 1.3769}, rz(h), "J3 = π/2");
  expectPose(forwardKinematics(wam, single(4, h), ws), {0, 0, 1.3769}, rz(h), "J5 = π/2");
  expectPose(forwardKinematics(wam, single(6, h), ws), {0, 0, 1.3769}, rz(h), "J7 = π/2");
  // J2 about +y through the shoulder: the TCP, 1.0309 m above it, swings forward to
  // (1.0309, 0, 0.346).
  expectPose(forwardKinematics(wam, single(1, h), ws), {1.0309, 0, 0.346}, ry(h), "J2 = π/2");
  // J4 about +y through the elbow (0.045, 0, 0.896): the TCP offset from it, (−0.045, 0, 0.4809),
  // becomes (0.4809, 0, 0.045), so the TCP is at (0.5259, 0, 0.941).
  expectPose(forwardKinematics(wam, single(3, h), ws), {0.5259, 0, 0.941}, ry(h), "J4 = π/2");
  // J6 about +y through the wrist (0, 0, 1.196): the TCP, 0.1809 above, moves to
  // (0.1809, 0, 1.196).
  expectPose(forwardKinematics(wam, single(5, h), ws), {0.1809, 0, 1.196}, ry(h), "J6 = π/2");
}

TEST_F(WamTest, UrdfForwardKinematicsEqualsStandardDh) {
  std::mt19937 rng(1);
  double worst_position = 0.0;
  double worst_rotation = 0.0;
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::VectorXd q = randomWithinLimits(wam, rng);
    const Pose ours = forwardKinematics(wam, q, ws);
    const Pose dh = dhForward(q);
    worst_position = std::max(worst_position, (ours.translation() - dh.translation()).norm());
    worst_rotation = std::max(worst_rotation, (ours.linear() - dh.linear()).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_position, 1e-12);
  EXPECT_LT(worst_rotation, 1e-12);
}

TEST_F(WamTest, MountMovesTheWholeArm) {
  const Pose mount = poseFromXyzRpy({0.2, -0.3, 0.05}, {0.1, -0.2, 0.7});
  const RobotModel moved = RobotModel::barrettWam(mount);
  EXPECT_LT((moved.shoulder() - mount * Eigen::Vector3d(0, 0, 0.346)).norm(), 1e-12);
  std::mt19937 rng(2);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = randomWithinLimits(wam, rng);
    const Pose a = forwardKinematics(moved, q, ws);
    const Pose b = dhForward(q, mount);
    EXPECT_LT((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST_F(WamTest, ReachRadiusBoundsEveryPose) {
  std::mt19937 rng(3);
  double farthest = 0.0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Eigen::VectorXd q = randomWithinLimits(wam, rng);
    farthest =
        std::max(farthest, (forwardKinematics(wam, q, ws).translation() - wam.shoulder()).norm());
  }
  EXPECT_LE(farthest, wam.reachRadius());
  EXPECT_GT(farthest, 0.97 * wam.reachRadius()) << "the bound should not be loose";
}

TEST_F(WamTest, JacobianMatchesFiniteDifferences) {
  std::mt19937 rng(4);
  Eigen::Matrix<double, 6, Eigen::Dynamic> j;
  const double h = 1e-6;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd q = randomWithinLimits(wam, rng);
    jacobian(wam, q, ws, j);
    ASSERT_EQ(j.cols(), 7);
    for (int i = 0; i < 7; ++i) {
      Eigen::VectorXd plus = q, minus = q;
      plus[i] += h;
      minus[i] -= h;
      const Pose a = forwardKinematics(wam, plus, ws);
      const Pose b = forwardKinematics(wam, minus, ws);
      const Eigen::Vector3d v = (a.translation() - b.translation()) / (2 * h);
      const Eigen::AngleAxisd turn(a.linear() * b.linear().transpose());
      const Eigen::Vector3d w = turn.axis() * turn.angle() / (2 * h);
      EXPECT_LT((j.col(i).head<3>() - v).norm(), 1e-7) << "trial " << trial << " joint " << i;
      EXPECT_LT((j.col(i).tail<3>() - w).norm(), 1e-7) << "trial " << trial << " joint " << i;
    }
  }
}

TEST_F(WamTest, BadJointVectorThrows) {
  EXPECT_THROW(forwardKinematics(wam, Eigen::VectorXd::Zero(6), ws), tableclear::InvalidArgument);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[3] = std::nan("");
  EXPECT_THROW(forwardKinematics(wam, q, ws), tableclear::InvalidArgument);
  const RobotModel six =
      RobotModel::fromUrdfString(RobotModel::wamUrdfText(), "wam", "wam_base", "wam_link6");
  IkWorkspace ws6(six);
  EXPECT_THROW(forwardKinematics(wam, Eigen::VectorXd::Zero(7), ws6), tableclear::InvalidArgument);
}

// ---------------------------------------------------------------------------------------------
// Inverse kinematics

TEST_F(WamTest, RoundTripFromRandomStarts) {
  // The property the planner relies on: any pose the arm can take within its limits is found,
  // from wherever the search starts.
  constexpr int kTrials = 10000;
  std::mt19937 rng(2024);
  IkOptions options;
  int failures = 0;
  int limit_violations = 0;
  double worst_position = 0.0;
  double worst_orientation = 0.0;
  long total_iterations = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::VectorXd answer = randomWithinLimits(wam, rng);
    const Eigen::VectorXd start = randomWithinLimits(wam, rng);
    const Pose target = forwardKinematics(wam, answer, ws);
    options.seed = static_cast<std::uint32_t>(trial);
    const IkResult result = solveIk(wam, target, start, options, ws);
    total_iterations += result.iterations;
    if (!wam.withinLimits(result.q)) ++limit_violations;
    if (result.status != IkStatus::kSolved) {
      ++failures;
      continue;
    }
    const Pose reached = forwardKinematics(wam, result.q, ws);
    const double position = (reached.translation() - target.translation()).norm();
    const double orientation = rotationAngle(reached.linear(), target.linear());
    worst_position = std::max(worst_position, position);
    worst_orientation = std::max(worst_orientation, orientation);
    EXPECT_NEAR(result.position_error_m, position, 1e-9);
  }
  const double success = 1.0 - static_cast<double>(failures) / kTrials;
  std::printf(
      "IK round trip: %.2f %% solved (%d failures), worst %.2e m, %.2e rad, "
      "%.1f iterations per pose\n",
      100.0 * success, failures, worst_position, worst_orientation,
      static_cast<double>(total_iterations) / kTrials);
  EXPECT_GE(success, 0.995);
  EXPECT_EQ(limit_violations, 0);
  EXPECT_LT(worst_position, 1e-5);
  EXPECT_LT(worst_orientation, 1e-4);
}

TEST_F(WamTest, SeededAtTheAnswerConvergesAtOnce) {
  std::mt19937 rng(5);
  IkOptions options;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd answer = randomWithinLimits(wam, rng);
    const Pose target = forwardKinematics(wam, answer, ws);
    const IkResult exact = solveIk(wam, target, answer, options, ws);
    ASSERT_EQ(exact.status, IkStatus::kSolved);
    EXPECT_LE(exact.iterations, 2);
    EXPECT_EQ(exact.restarts, 0);
    // The previous waypoint a few mm away: Gauss–Newton from there takes a handful of steps and
    // stays on the same branch.
    Eigen::VectorXd near(7);
    for (int i = 0; i < 7; ++i) {
      const JointLimits& l = wam.limits()[static_cast<std::size_t>(i)];
      near[i] = std::min(std::max(answer[i] + ((i % 2) ? 0.002 : -0.002), l.lower), l.upper);
    }
    const IkResult close = solveIk(wam, target, near, options, ws);
    ASSERT_EQ(close.status, IkStatus::kSolved);
    EXPECT_EQ(close.restarts, 0);
    EXPECT_LE(close.iterations, 6);
    EXPECT_LT((close.q - answer).norm(), 0.05);
  }
}

TEST_F(WamTest, FarTargetIsRefusedWithoutIterating) {
  Pose target = Pose::Identity();
  target.translation() = Eigen::Vector3d(2.0, 0.0, 0.3);
  const IkResult result = solveIk(wam, target, wam.home(), IkOptions(), ws);
  EXPECT_EQ(result.status, IkStatus::kNotReachable);
  EXPECT_EQ(result.iterations, 0);
  EXPECT_EQ(result.restarts, 0);
  EXPECT_TRUE(wam.withinLimits(result.q));
  EXPECT_STREQ(ikStatusName(result.status), "not_reachable");
}

// Just inside the reach sphere but with the gripper pointing back at the shoulder: reaching
// that far needs the arm stretched and the gripper pointing outwards, so no solution exists and
// the reach test cannot tell. Every attempt must fail and end in kNotReachable.
Pose inwardTarget(const RobotModel& wam) {
  Pose target = Pose::Identity();
  target.translation() = wam.shoulder() + Eigen::Vector3d(0.99, 0, 0);
  target.linear() = ry(-kPi / 2);  // +z (approach) along −x: towards the shoulder
  return target;
}

TEST_F(WamTest, UnreachableInsideTheSphereUsesEveryRestart) {
  IkOptions options;
  options.max_restarts = 10;
  options.deadline = std::chrono::seconds(10);  // only the restarts may end it
  const IkResult result = solveIk(wam, inwardTarget(wam), wam.home(), options, ws);
  EXPECT_EQ(result.status, IkStatus::kNotReachable);
  EXPECT_EQ(result.restarts, 10);
  EXPECT_GT(result.iterations, 0);
  EXPECT_TRUE(wam.withinLimits(result.q));
  EXPECT_GT(result.position_error_m + result.orientation_error_rad, 1e-3);
}

TEST_F(WamTest, DeadlineEndsTheSearch) {
  IkOptions options;
  options.max_restarts = 100000000;  // only the deadline may end it
  options.deadline = std::chrono::microseconds(2000);
  const IkResult result = solveIk(wam, inwardTarget(wam), wam.home(), options, ws);
  EXPECT_EQ(result.status, IkStatus::kTimeout);
  EXPECT_STREQ(ikStatusName(result.status), "timeout");
  EXPECT_TRUE(wam.withinLimits(result.q));
}

TEST_F(WamTest, SameSeedSameAnswer) {
  std::mt19937 rng(6);
  for (int trial = 0; trial < 50; ++trial) {
    const Pose target = forwardKinematics(wam, randomWithinLimits(wam, rng), ws);
    const Eigen::VectorXd start = randomWithinLimits(wam, rng);
    IkOptions options;
    options.seed = 99;
    const IkResult a = solveIk(wam, target, start, options, ws);
    IkWorkspace other(wam);
    const IkResult b = solveIk(wam, target, start, options, other);
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_EQ(a.restarts, b.restarts);
    EXPECT_TRUE(a.q == b.q) << "trial " << trial;  // bit for bit
  }
}

TEST_F(WamTest, SymmetricGraspTriesBothTurns) {
  std::mt19937 rng(8);
  const Eigen::Matrix3d flip = rz(kPi);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd answer = randomWithinLimits(wam, rng);
    const Pose pose = forwardKinematics(wam, answer, ws);
    Pose turned = pose;
    turned.linear() = pose.linear() * flip;
    // Ask for the turned pose, seeded at the configuration that reaches the unturned one: the
    // unturned target is the nearer and is solved at once.
    const IkResult result = solveIkSymmetricGrasp(wam, turned, answer, IkOptions(), ws);
    ASSERT_EQ(result.status, IkStatus::kSolved);
    EXPECT_TRUE(result.flipped);
    EXPECT_EQ(result.restarts, 0);
    EXPECT_LE(result.iterations, 2);
    // From a random start: either turn, and the reported one is the one reached.
    const IkResult any =
        solveIkSymmetricGrasp(wam, turned, randomWithinLimits(wam, rng), IkOptions(), ws);
    ASSERT_EQ(any.status, IkStatus::kSolved);
    const Pose reached = forwardKinematics(wam, any.q, ws);
    const Eigen::Matrix3d expected =
        any.flipped ? Eigen::Matrix3d(pose.linear()) : Eigen::Matrix3d(turned.linear());
    EXPECT_LT(rotationAngle(reached.linear(), expected), 1e-4);
    EXPECT_LT((reached.translation() - pose.translation()).norm(), 1e-5);
  }
}

TEST_F(WamTest, SeedOutsideTheLimitsIsClamped) {
  Eigen::VectorXd seed = wam.home();
  seed[5] = 3.0;  // J6 beyond its ±1.5707
  const Pose target = forwardKinematics(wam, wam.home(), ws);
  const IkResult result = solveIk(wam, target, seed, IkOptions(), ws);
  ASSERT_EQ(result.status, IkStatus::kSolved);
  EXPECT_TRUE(wam.withinLimits(result.q));
}

TEST_F(WamTest, BadArgumentsThrow) {
  IkOptions options;
  options.position_tolerance_m = 0.0;
  EXPECT_THROW(options.validate(), tableclear::InvalidArgument);
  const Pose target = forwardKinematics(wam, wam.home(), ws);
  EXPECT_THROW(solveIk(wam, target, wam.home(), options, ws), tableclear::InvalidArgument);
  options = IkOptions();
  options.max_restarts = -1;
  EXPECT_THROW(options.validate(), tableclear::InvalidArgument);
  options = IkOptions();
  options.deadline = std::chrono::microseconds(0);
  EXPECT_THROW(options.validate(), tableclear::InvalidArgument);
  EXPECT_THROW(solveIk(wam, target, Eigen::VectorXd::Zero(3), IkOptions(), ws),
               tableclear::InvalidArgument);
  Pose sheared = target;
  sheared.linear()(0, 1) += 0.1;
  EXPECT_THROW(solveIk(wam, sheared, wam.home(), IkOptions(), ws), tableclear::InvalidArgument);
}

// ---------------------------------------------------------------------------------------------
// URDF loading

const char* kTwoLink = R"(<?xml version="1.0"?>
<robot name="two">
  <link name="base"/><link name="a"/><link name="b"/><link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 2"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="j2" type="@TYPE@"><parent link="a"/><child link="b"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 1 0"/>@LIMIT@
  </joint>
  <joint name="fix" type="fixed"><parent link="b"/><child link="tip"/><origin xyz="0.25 0 0"/></joint>
</robot>)";

std::string twoLink(const std::string& type, const std::string& limit) {
  std::string text = kTwoLink;
  text.replace(text.find("@TYPE@"), 6, type);
  text.replace(text.find("@LIMIT@"), 7, limit);
  return text;
}
const std::string kLimit = R"(<limit lower="-2" upper="0.5" effort="1" velocity="1"/>)";

template <typename F>
InputError expectInputError(F&& load, ExitCode code) {
  try {
    load();
  } catch (const InputError& e) {
    EXPECT_EQ(static_cast<int>(e.code()), static_cast<int>(code)) << e.what();
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError(ExitCode::kInternal, "");
}

TEST(UrdfLoader, GeneralChainWithFixedJoints) {
  const RobotModel model =
      RobotModel::fromUrdfString(twoLink("revolute", kLimit), "two.urdf", "base", "tip");
  ASSERT_EQ(model.dof(), 2);
  EXPECT_EQ(model.joints()[1].name, "j2");
  EXPECT_TRUE(model.joints()[0].axis.isApprox(Eigen::Vector3d::UnitZ()));  // normalised
  EXPECT_EQ(model.limits()[1].lower, -2.0);
  EXPECT_EQ(model.home()[1], 0.0);
  EXPECT_NEAR(model.reachRadius(), 0.75, 1e-12);  // 0.5 + 0.25, both along x after j2
  IkWorkspace ws(model);
  Eigen::VectorXd q(2);
  q << kPi / 2, -kPi / 2;
  const Pose tcp = forwardKinematics(model, q, ws);
  // j1 at (0, 0, 0.1) turns j2's origin to (0, 0.5, 0.1); j2 then tilts the 0.25 m tip up.
  EXPECT_LT((tcp.translation() - Eigen::Vector3d(0, 0.5, 0.35)).norm(), 1e-12)
      << tcp.translation().transpose();
  // Home is the middle of the range where 0 is outside it.
  std::string shifted =
      twoLink("revolute", R"(<limit lower="0.5" upper="1.5" effort="1" velocity="1"/>)");
  EXPECT_EQ(RobotModel::fromUrdfString(shifted, "s", "base", "tip").home()[1], 1.0);
}

TEST(UrdfLoader, MissingFile) {
  const InputError e =
      expectInputError([] { RobotModel::fromUrdfFile("/nonexistent/robot.urdf", "base", "tip"); },
                       ExitCode::kFileNotFound);
  EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf"), std::string::npos) << e.what();
}

TEST(UrdfLoader, NotXml) {
  test::TempDir dir;
  const std::string path = dir.file("broken.urdf");
  std::ofstream(path) << "<robot name=\"x\">\n  <link name=\"a\">\n</robot>\n";
  const InputError e =
      expectInputError([&] { RobotModel::fromUrdfFile(path, "a", "a"); }, ExitCode::kMalformedFile);
  EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("line"), std::string::npos) << e.what();
}

TEST(UrdfLoader, TextThatIsNotUtf8XmlIsRefusedBeforeTinyXml) {
  // UTF-8 is welcome (in a comment and a name), as are tabs and CRLF line ends.
  std::string text = twoLink("revolute", kLimit);
  text.insert(
      text.find("<link"),
      "<!-- \xC5\x81ukasz \xE2\x80\x94 \xE6\x97\xA5\xE6\x9C\xAC \xF0\x9F\x98\x80 -->\r\n\t");
  text.replace(text.find("name=\"a\""), 8, "name=\"\xC3\xA4\"");
  text.replace(text.find("link=\"a\""), 8, "link=\"\xC3\xA4\"");
  text.replace(text.find("link=\"a\""), 8, "link=\"\xC3\xA4\"");
  EXPECT_EQ(RobotModel::fromUrdfString(text, "utf8.urdf", "base", "tip").dof(), 2);

  struct Case {
    std::string tail;  // appended to a valid start
    std::string byte;  // what the message names
  };
  const std::string start = "<robot name=\"r\">\n  <link name=\"a";
  const Case cases[] = {
      {"\xCE", "(0xce)"},                          // the fuzz finding: a lead byte at the very end
      {"\xE6\x97", "(0xe6)"},                      // a three-byte sequence cut short
      {"\x80\"/></robot>", "(0x80)"},              // a continuation byte alone
      {"\xC0\xAF\"/></robot>", "(0xc0)"},          // an overlong '/'
      {"\xED\xA0\x80\"/></robot>", "(0xed)"},      // a surrogate
      {"\xF4\x90\x80\x80\"/></robot>", "(0xf4)"},  // above U+10FFFF
      {"\xFF\"/></robot>", "(0xff)"},
      {std::string(1, '\0') + "\"/></robot>", "(0x00)"},  // TinyXML would stop reading here
      {"\x1B[31m\"/></robot>", "(0x1b)"},
  };
  for (const Case& c : cases) {
    const InputError e = expectInputError(
        [&] { RobotModel::fromUrdfString(start + c.tail, "bad.urdf", "base", "tip"); },
        ExitCode::kMalformedFile);
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.urdf:2: byte " + std::to_string(start.size()) + " " + c.byte),
              std::string::npos)
        << what;
    EXPECT_NE(what.find(c.byte == "(0x00)" || c.byte == "(0x1b)" ? "control character" : "UTF-8"),
              std::string::npos)
        << what;
  }
}

TEST(UrdfLoader, PercentSignsOutsideCommentsAreRefusedBeforeUrdfdom) {
  // In a comment '%' is fine: urdfdom never sees comments.
  std::string text = twoLink("revolute", kLimit);
  text.insert(text.find("<link"), "<!-- 50% lighter, %n %s -->\n");
  EXPECT_EQ(RobotModel::fromUrdfString(text, "pct.urdf", "base", "tip").dof(), 2);
  // Anywhere else it is refused before urdfdom, which would use it as a printf format (the
  // fuzz finding: "%n" in an origin's xyz; in Release glibc aborts, under ASan a SEGV).
  const std::string good = twoLink("revolute", kLimit);
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"xyz=\"0.5 0 0\"", "xyz=\"0.5 %n 0\""},
        {"name=\"j2\"", "name=\"j%s%s%s\""},
        {"<link name=\"tip\"/>", "<link name=\"tip\"/>100%"}}) {
    std::string bad = good;
    const std::size_t at = bad.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    bad.replace(at, from.size(), to);
    const std::size_t percent = bad.find('%');
    const InputError e =
        expectInputError([&] { RobotModel::fromUrdfString(bad, "pct.urdf", "base", "tip"); },
                         ExitCode::kMalformedFile);
    const std::string what = e.what();
    const auto line = 1 + std::count(bad.begin(), bad.begin() + static_cast<long>(percent), '\n');
    EXPECT_NE(what.find("pct.urdf:" + std::to_string(line) + ": byte " + std::to_string(percent) +
                        " is '%'"),
              std::string::npos)
        << what;
  }
}

TEST(UrdfLoader, XmlButNotUrdf) {
  const InputError e =
      expectInputError([] { RobotModel::fromUrdfString("<scene/>", "scene.xml", "a", "b"); },
                       ExitCode::kInvalidContent);
  EXPECT_NE(std::string(e.what()).find("scene.xml"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("robot"), std::string::npos) << e.what();
}

TEST(UrdfLoader, UnknownLinks) {
  const std::string text = twoLink("revolute", kLimit);
  InputError e =
      expectInputError([&] { RobotModel::fromUrdfString(text, "two.urdf", "base", "hand"); },
                       ExitCode::kInvalidContent);
  EXPECT_NE(std::string(e.what()).find("'hand' (tip link)"), std::string::npos) << e.what();
  e = expectInputError([&] { RobotModel::fromUrdfString(text, "two.urdf", "world", "tip"); },
                       ExitCode::kInvalidContent);
  EXPECT_NE(std::string(e.what()).find("'world' (base link)"), std::string::npos) << e.what();
}

TEST(UrdfLoader, NoChainBetweenBaseAndTip) {
  const InputError e = expectInputError(
      [] {
        RobotModel::fromUrdfString(RobotModel::wamUrdfText(), "wam", "wam_link5", "wam_link2");
      },
      ExitCode::kInvalidContent);
  EXPECT_NE(std::string(e.what()).find("no chain"), std::string::npos) << e.what();
  // A chain of fixed joints only.
  const InputError fixed = expectInputError(
      [] {
        RobotModel::fromUrdfString(RobotModel::wamUrdfText(), "wam", "wam_link7", "wam_tool_plate");
      },
      ExitCode::kInvalidContent);
  EXPECT_NE(std::string(fixed.what()).find("no revolute joint"), std::string::npos) << fixed.what();
}

TEST(UrdfLoader, UnsupportedJointTypes) {
  for (const char* type : {"prismatic", "continuous", "floating", "planar"}) {
    const std::string text = twoLink(type, kLimit);
    const InputError e =
        expectInputError([&] { RobotModel::fromUrdfString(text, "two.urdf", "base", "tip"); },
                         ExitCode::kInvalidContent);
    EXPECT_NE(std::string(e.what()).find("joint 'j2' is " + std::string(type)), std::string::npos)
        << e.what();
  }
}

TEST(UrdfLoader, MissingOrEmptyLimits) {
  // No <limit> at all: urdfdom refuses the revolute joint, naming it.
  InputError e = expectInputError(
      [] { RobotModel::fromUrdfString(twoLink("revolute", ""), "two.urdf", "base", "tip"); },
      ExitCode::kInvalidContent);
  EXPECT_NE(std::string(e.what()).find("j2"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("limit"), std::string::npos) << e.what();
  // <limit> without lower/upper: urdfdom reads [0, 0], which would lock the joint.
  e = expectInputError(
      [] {
        RobotModel::fromUrdfString(twoLink("revolute", R"(<limit effort="1" velocity="1"/>)"),
                                   "two.urdf", "base", "tip");
      },
      ExitCode::kInvalidContent);
  EXPECT_NE(std::string(e.what()).find("joint 'j2' has limits [0.000000, 0.000000]"),
            std::string::npos)
      << e.what();
}

TEST(UrdfLoader, BadToolOrMountThrows) {
  Pose bad = Pose::Identity();
  bad.linear() *= 2.0;
  EXPECT_THROW(RobotModel::fromUrdfString(twoLink("revolute", kLimit), "t", "base", "tip", bad),
               tableclear::InvalidArgument);
  EXPECT_THROW(RobotModel::barrettWam(bad), tableclear::InvalidArgument);
  Eigen::VectorXd home = Eigen::VectorXd::Zero(7);
  home[3] = -1.0;  // J4 below −0.9
  EXPECT_THROW(RobotModel::barrettWam().withHome(home), tableclear::InvalidArgument);
}

}  // namespace
}  // namespace tableclear::kinematics

namespace tableclear::kinematics {

// TinyXML recurses once per element level: a URDF nested 100k deep would overflow the stack, so
// the nesting is bounded by a scan of the text before any parser sees it.
TEST(RobotModelUrdf, DeeplyNestedOrHugeUrdfIsMalformedBeforeParsing) {
  std::string xml = "<robot name='deep'>";
  for (int i = 0; i < 100000; ++i) xml += "<a x='>'>";
  for (int i = 0; i < 100000; ++i) xml += "</a>";
  xml += "</robot>";
  try {
    (void)RobotModel::fromUrdfString(xml, "deep.urdf", "a", "b");
    ADD_FAILURE() << "a 100k-deep URDF was parsed";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::kMalformedFile);
    EXPECT_NE(std::string(e.what()).find("nested more than 64 deep"), std::string::npos)
        << e.what();
  }
  // 60 levels, comments and self-closing tags in between: not refused for depth.
  std::string ok = "<robot name='r'><!-- <a><a><a> -->";
  for (int i = 0; i < 60; ++i) ok += "<a/><b>";
  for (int i = 0; i < 60; ++i) ok += "</b>";
  ok += "</robot>";
  try {
    (void)RobotModel::fromUrdfString(ok, "ok.urdf", "a", "b");
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find("nested"), std::string::npos) << e.what();
  }
  try {
    (void)RobotModel::fromUrdfString(std::string(17u << 20, ' '), "big.urdf", "a", "b");
    ADD_FAILURE() << "a 17 MiB URDF was parsed";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::kMalformedFile) << e.what();
  }
}

}  // namespace tableclear::kinematics
