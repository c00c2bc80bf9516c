// The arm's collision shapes (issue 16, item 1): every link of the WAM's chain has some, read
// from data/robots/wam7.urdf's <collision> elements; their poses follow forward kinematics;
// a URDF without them says which links lack them.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tableclear/core/error.hpp"
#include "tableclear/kinematics/ik.hpp"
#include "tableclear/kinematics/robot_model.hpp"

namespace tableclear::kinematics {
namespace {

TEST(CollisionGeometry, EveryLinkOfTheWamHasShapes) {
  const RobotModel wam = RobotModel::barrettWam();
  EXPECT_TRUE(wam.linksWithoutCollision().empty());
  EXPECT_NO_THROW(wam.requireCollisionGeometry());
  const std::vector<std::string> expected = {
      "wam_base",       "wam_link1",    "wam_link2",           "wam_link3",
      "wam_link4",      "wam_link5",    "wam_link6",           "wam_link7",
      "wam_tool_plate", "gripper_palm", "gripper_finger_left", "gripper_finger_right"};
  ASSERT_EQ(wam.linkGeometry().size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const LinkGeometry& g = wam.linkGeometry()[i];
    EXPECT_EQ(g.link, expected[i]);
    EXPECT_FALSE(g.shapes.empty()) << expected[i];
    // The base moves with the mount, link k with joint k, the tool plate and the gripper (the
    // tool links, fixed below it) with the last joint.
    EXPECT_EQ(g.frame, i >= 8 ? 6 : static_cast<int>(i) - 1) << expected[i];
    EXPECT_EQ(g.tool, i >= 9) << expected[i];
    // Every link a joint moves has a mass for the simulator (the plate's is in link 7's).
    if (i >= 1 && i <= 7) {
      EXPECT_TRUE(g.has_inertial) << expected[i];
    }
  }
  EXPECT_NEAR(wam.linkGeometry()[1].inertial.mass_kg, 10.77, 1e-9);
  // Torque and speed limits come with the joints.
  EXPECT_DOUBLE_EQ(wam.joints()[0].effort_nm, 60.0);
  EXPECT_DOUBLE_EQ(wam.joints()[6].velocity_rad_s, 3.0);
}

TEST(CollisionGeometry, StraightUpTheUpperArmStandsAboveTheShoulder) {
  const RobotModel wam = RobotModel::barrettWam();
  std::vector<Pose> poses;
  wam.collisionPoses(Eigen::VectorXd::Zero(7), &poses);
  std::size_t index = 0;  // the upper arm: wam_link3's first shape
  for (std::size_t l = 0; l < 3; ++l) index += wam.linkGeometry()[l].shapes.size();
  const Eigen::Vector3d upper_arm = poses[index].translation();
  EXPECT_NEAR(upper_arm.x(), 0.0, 1e-9);
  EXPECT_NEAR(upper_arm.y(), 0.0, 1e-9);
  EXPECT_NEAR(upper_arm.z(), 0.346 + 0.30, 1e-9);
  // Its axis is vertical.
  EXPECT_NEAR(std::abs((poses[index].linear() * Eigen::Vector3d::UnitZ()).z()), 1.0, 1e-9);
}

TEST(CollisionGeometry, TheToolPlateShapesFollowForwardKinematics) {
  const Pose mount = poseFromXyzRpy({0.1, -0.2, 0.05}, {0.0, 0.0, 0.3});
  const RobotModel wam = RobotModel::barrettWam(mount);
  IkWorkspace workspace(wam);
  std::vector<Pose> poses;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) {
      const JointLimits& l = wam.limits()[static_cast<std::size_t>(i)];
      q[i] = l.lower + (l.upper - l.lower) * ((trial * 7 + i) % 11) / 10.0;
    }
    wam.collisionPoses(q, &poses);
    // Shapes are given in the frame of the joint that moves them (fixed joints folded in): the
    // plate's shapes in joint 7's, which is the TCP moved back by the tool and the plate offset.
    const Pose joint7 = forwardKinematics(wam, q, workspace) * wam.tipToTcp().inverse();
    const CollisionShape& finger = wam.linkGeometry().back().shapes.back();
    EXPECT_TRUE(poses.back().isApprox(joint7 * finger.origin, 1e-9)) << "trial " << trial;
    // In the plate's own frame the finger is where the URDF puts it.
    EXPECT_TRUE((wam.tipOffset().inverse() * finger.origin)
                    .translation()
                    .isApprox(Eigen::Vector3d(0.0, -0.05, 0.12), 1e-12));
    // The base column does not move with the joints.
    EXPECT_TRUE(
        poses.front().isApprox(mount * wam.linkGeometry().front().shapes.front().origin, 1e-12));
  }
}

TEST(CollisionGeometry, AUrdfWithoutCollisionNamesTheLinks) {
  const std::string urdf = R"(<robot name="r">
    <link name="base"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
    <link name="arm"/>
    <link name="tip"><collision><geometry><mesh filename="tip.stl"/></geometry></collision></link>
    <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
      <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <joint name="j2" type="fixed"><parent link="arm"/><child link="tip"/>
      <origin xyz="0 0 0.3"/></joint>
  </robot>)";
  const RobotModel model = RobotModel::fromUrdfString(urdf, "bare.urdf", "base", "tip");
  ASSERT_EQ(model.linksWithoutCollision().size(), 2u);  // IK works without them
  try {
    model.requireCollisionGeometry();
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::kInvalidContent);
    const std::string what = e.what();
    EXPECT_NE(what.find("bare.urdf"), std::string::npos) << what;
    EXPECT_NE(what.find("'arm' (no <collision> element)"), std::string::npos) << what;
    EXPECT_NE(what.find("'tip' (mesh collision"), std::string::npos) << what;
    EXPECT_EQ(what.find("'base' ("), std::string::npos) << what;  // it has a box
  }
}

}  // namespace
}  // namespace tableclear::kinematics
