// Contact segments (motion/cartesian.hpp): a 20 cm push along the table is followed in 1 cm
// steps with the TCP on the line and no joint jump; a line out of reach stops at the step where
// IK fails and says which.

#include <cmath>

#include <gtest/gtest.h>

#include "tableclear/core/error.hpp"
#include "tableclear/kinematics/ik.hpp"
#include "tableclear/motion/cartesian.hpp"

namespace tableclear::motion {
namespace {

using kinematics::IkStatus;
using kinematics::RobotModel;

/// The gripper pointing down (approach −z), closing along −y, at `xyz`.
Pose downAt(const Eigen::Vector3d& xyz) {
  Pose p = Pose::Identity();
  p.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  p.translation() = xyz;
  return p;
}

/// A configuration with the TCP at `pose`, found from home with restarts.
Eigen::VectorXd configurationAt(const RobotModel& wam, kinematics::IkWorkspace& ws,
                                const Pose& pose) {
  const kinematics::IkResult r =
      kinematics::solveIk(wam, pose, wam.home(), kinematics::IkOptions{}, ws);
  EXPECT_EQ(r.status, IkStatus::kSolved);
  return r.q;
}

TEST(CartesianSegment, APushAlongTheTableStaysOnTheLine) {
  const RobotModel wam = RobotModel::barrettWam();
  kinematics::IkWorkspace ws(wam);
  const Pose from = downAt({0.55, 0.10, 0.05});
  const Pose to = downAt({0.55, -0.10, 0.05});
  const Eigen::VectorXd q0 = configurationAt(wam, ws, from);
  const CartesianResult r = cartesianSegment(wam, ws, q0, to);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.joints.size(), 21u);  // 0.2 m in 1 cm steps, and the start
  const CartesianOptions options;
  for (std::size_t i = 0; i < r.joints.size(); ++i) {
    EXPECT_TRUE(wam.withinLimits(r.joints[i]));
    const Pose tcp = kinematics::forwardKinematics(wam, r.joints[i], ws);
    const Eigen::Vector3d p = tcp.translation();
    EXPECT_NEAR(p.x(), 0.55, 1e-5) << "step " << i;
    EXPECT_NEAR(p.z(), 0.05, 1e-5) << "step " << i;
    EXPECT_NEAR(p.y(), 0.10 - 0.01 * static_cast<double>(i), 1e-5) << "step " << i;
    EXPECT_LT(Eigen::AngleAxisd(tcp.linear().transpose() * from.linear()).angle(), 1e-4);
    if (i > 0) {
      EXPECT_LE((r.joints[i] - r.joints[i - 1]).cwiseAbs().maxCoeff(), options.max_joint_step_rad);
    }
  }
}

TEST(CartesianSegment, ALineOutOfReachStopsWhereIkFails) {
  const RobotModel wam = RobotModel::barrettWam();
  kinematics::IkWorkspace ws(wam);
  const Eigen::VectorXd q0 = configurationAt(wam, ws, downAt({0.6, 0.0, 0.10}));
  const CartesianResult r = cartesianSegment(wam, ws, q0, downAt({1.6, 0.0, 0.10}));
  EXPECT_EQ(r.status, CartesianResult::Status::kNoIk);
  EXPECT_GT(r.failed_step, 1);  // the first centimetres are reachable
  EXPECT_EQ(r.joints.size(), static_cast<std::size_t>(r.failed_step));
  EXPECT_NE(r.message.find("no IK"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("step " + std::to_string(r.failed_step) + " of 100"), std::string::npos)
      << r.message;
}

TEST(CartesianSegment, BadOptionsThrow) {
  const RobotModel wam = RobotModel::barrettWam();
  kinematics::IkWorkspace ws(wam);
  CartesianOptions bad;
  bad.step_m = 0.0;
  EXPECT_THROW(cartesianSegment(wam, ws, wam.home(), downAt({0.6, 0.0, 0.1}), bad),
               tableclear::InvalidArgument);
  EXPECT_THROW(cartesianSegment(wam, ws, Eigen::VectorXd::Zero(3), downAt({0.6, 0.0, 0.1})),
               tableclear::InvalidArgument);
}

}  // namespace
}  // namespace tableclear::motion
