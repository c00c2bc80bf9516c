#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tableclear/core/pose.hpp"

namespace tableclear {
namespace {

TEST(Pose, RpyFollowsTheUrdfConvention) {
  // Yaw π/2 turns x into y; roll π/2 turns y into z; pitch π/2 turns z into x.
  EXPECT_TRUE((rotationFromRpy({0, 0, M_PI / 2}) * Eigen::Vector3d::UnitX())
                  .isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE((rotationFromRpy({M_PI / 2, 0, 0}) * Eigen::Vector3d::UnitY())
                  .isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_TRUE((rotationFromRpy({0, M_PI / 2, 0}) * Eigen::Vector3d::UnitZ())
                  .isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  // R = Rz(y)·Ry(p)·Rx(r): roll is applied first.
  const Eigen::Vector3d rpy(0.3, -0.2, 1.1);
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  EXPECT_TRUE(rotationFromRpy(rpy).isApprox(expected, 1e-12));
}

TEST(Pose, RpyRoundTripOverRandomAngles) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI),
      pitch(-M_PI / 2 + 1e-3, M_PI / 2 - 1e-3);
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3d rpy(angle(rng), pitch(rng), angle(rng));
    const Eigen::Vector3d back = rpyFromRotation(rotationFromRpy(rpy));
    ASSERT_TRUE(rotationFromRpy(back).isApprox(rotationFromRpy(rpy), 1e-9)) << rpy.transpose();
    ASSERT_NEAR(back.y(), rpy.y(), 1e-9);
  }
}

TEST(Pose, GimbalLockStillReproducesTheRotation) {
  const Eigen::Vector3d rpy(0.4, M_PI / 2, 0.9);
  const Eigen::Vector3d back = rpyFromRotation(rotationFromRpy(rpy));
  EXPECT_TRUE(rotationFromRpy(back).isApprox(rotationFromRpy(rpy), 1e-9));
  EXPECT_NEAR(back.x(), 0.0, 1e-9);  // only yaw − roll is defined: roll is taken as 0
}

TEST(Pose, PoseFromXyzRpyPlacesPoints) {
  const Pose p = poseFromXyzRpy({1, 2, 3}, {0, 0, M_PI / 2});
  EXPECT_TRUE((p * Eigen::Vector3d(1, 0, 0)).isApprox(Eigen::Vector3d(1, 3, 3), 1e-12));
}

}  // namespace
}  // namespace tableclear
