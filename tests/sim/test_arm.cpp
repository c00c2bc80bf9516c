// Tests of the simulated arm (SimOptions::arm): the Barrett WAM in real MuJoCo physics under
// computed-torque control, driven by joint scripts (World::executeArm). No mocks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/kinematics/ik.hpp"
#include "tableclear/kinematics/robot_model.hpp"
#include "tableclear/sim/world.hpp"

namespace tableclear::sim {
namespace {

using kinematics::RobotModel;

std::shared_ptr<const RobotModel> wam() {
  static const auto robot = std::make_shared<const RobotModel>(RobotModel::barrettWam());
  return robot;
}

SimOptions armOptions() {
  SimOptions o;
  o.arm.robot = wam();
  return o;
}

SceneObject box(const std::string& name, const Eigen::Vector3d& size, const Eigen::Vector3d& xyz,
                double mass = 0.15) {
  SceneObject o;
  o.name = name;
  o.shape = ShapeType::kBox;
  o.size = size;
  o.pose = poseFromXyzRpy(xyz, Eigen::Vector3d::Zero());
  o.rgba = Eigen::Vector4d(0.9, 0.2, 0.1, 1.0);
  o.mass = mass;
  return o;
}

Scene sceneWith(const std::vector<SceneObject>& objects) {
  Scene s;
  s.name = "arm_test";
  s.objects = objects;
  return s;
}

/// TCP pose with the approach (+z) straight down and the closing direction (+y) along scene y.
Pose downAt(const Eigen::Vector3d& xyz) {
  Pose p = Pose::Identity();
  p.linear().col(0) = Eigen::Vector3d(-1, 0, 0);
  p.linear().col(1) = Eigen::Vector3d(0, 1, 0);
  p.linear().col(2) = Eigen::Vector3d(0, 0, -1);
  p.translation() = xyz;
  return p;
}

Eigen::VectorXd ik(const Pose& target, const Eigen::VectorXd& seed) {
  kinematics::IkWorkspace ws(*wam());
  const kinematics::IkResult r = kinematics::solveIk(*wam(), target, seed, {}, ws);
  EXPECT_EQ(r.status, kinematics::IkStatus::kSolved) << r.message;
  return r.q;
}

Eigen::Vector3d tcp(const Eigen::VectorXd& q) {
  kinematics::IkWorkspace ws(*wam());
  return kinematics::forwardKinematics(*wam(), q, ws).translation();
}

/// Quintic rest-to-rest profile: s(0) = 0, s(1) = 1, zero velocity and acceleration at both ends.
double quintic(double u) { return u * u * u * (10.0 + u * (-15.0 + 6.0 * u)); }

constexpr double kSampleS = 0.01;  // trajectory samples every 10 ms

/// A smooth joint-space move a → b over `seconds`, sampled every 10 ms.
ArmMotion jointMove(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double seconds,
                    const std::string& label) {
  ArmMotion m;
  m.kind = ArmMotion::Kind::kTrajectory;
  m.label = label;
  const int n = static_cast<int>(std::lround(seconds / kSampleS));
  for (int k = 0; k <= n; ++k) {
    m.t_s.push_back(k * kSampleS);
    m.q.push_back(a + quintic(static_cast<double>(k) / n) * (b - a));
  }
  return m;
}

/// A straight Cartesian line of the TCP (orientation kept) from q_from's TCP to `to`, smooth
/// over `seconds`: IK at every 10 ms sample (≤ 1 cm apart), seeded from the previous sample.
/// The last configuration is left in *q_end.
ArmMotion cartesianLine(const Eigen::VectorXd& q_from, const Eigen::Vector3d& to, double seconds,
                        const std::string& label, Eigen::VectorXd* q_end) {
  kinematics::IkWorkspace ws(*wam());
  const Pose start = kinematics::forwardKinematics(*wam(), q_from, ws);
  ArmMotion m;
  m.kind = ArmMotion::Kind::kTrajectory;
  m.label = label;
  const int n = static_cast<int>(std::lround(seconds / kSampleS));
  Eigen::VectorXd q = q_from;
  kinematics::IkOptions opt;
  opt.max_restarts = 0;  // stay on the seed's branch
  for (int k = 0; k <= n; ++k) {
    Pose p = start;
    const double s = quintic(static_cast<double>(k) / n);
    p.translation() = (1.0 - s) * start.translation() + s * to;
    if (k > 0) {
      const kinematics::IkResult r = kinematics::solveIk(*wam(), p, q, opt, ws);
      EXPECT_EQ(r.status, kinematics::IkStatus::kSolved) << label << " sample " << k;
      q = r.q;
    }
    m.t_s.push_back(k * kSampleS);
    m.q.push_back(q);
  }
  *q_end = q;
  return m;
}

ArmMotion fingers(bool close, double seconds) {
  ArmMotion m;
  m.kind = close ? ArmMotion::Kind::kCloseFingers : ArmMotion::Kind::kOpenFingers;
  m.label = close ? "close" : "open";
  m.seconds = seconds;
  return m;
}

ArmMotion hold(double seconds) {
  ArmMotion m;
  m.kind = ArmMotion::Kind::kHold;
  m.label = "hold";
  m.seconds = seconds;
  return m;
}

const Eigen::Vector3d kAbove(0.6, 0.0, 0.25);  // TCP 0.25 m above the table

TEST(ArmSim, HoldsHomeUnderGravity) {
  World world(sceneWith({}), armOptions());
  ASSERT_TRUE(world.hasArm());
  EXPECT_LT((world.armConfiguration() - wam()->home()).cwiseAbs().maxCoeff(), 1e-3);
  const ActionOutcome out = world.executeArm({hold(2.0)}, false, Eigen::Vector3d(0.6, 0, 0));
  EXPECT_EQ(out.status, ActionStatus::kDone) << out.message;
  std::printf("hold home 2 s: max joint error %.3g rad, max TCP error %.3g m\n",
              out.arm.max_joint_error_rad, out.arm.max_tcp_error_m);
  EXPECT_LT(out.arm.max_joint_error_rad, 1e-3);
  EXPECT_TRUE(out.arm.contacts.empty())
      << out.arm.contacts.front().link << " touched " << out.arm.contacts.front().other;
  EXPECT_LT((world.armConfiguration() - wam()->home()).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_EQ(out.target, -1);  // no object on the table
  EXPECT_DOUBLE_EQ(out.arm.motion_s, 0.0);
}

/// Home → 0.25 m above (0.6, 0) in 3 s, then 0.5 s at rest.
ActionOutcome homeToAbove(World& world) {
  const Eigen::VectorXd q_goal = ik(downAt(kAbove), wam()->home());
  return world.executeArm({jointMove(wam()->home(), q_goal, 3.0, "home -> above"), hold(0.5)},
                          false, kAbove);
}

TEST(ArmSim, FollowsAJointTrajectory) {
  World world(sceneWith({}), armOptions());
  const ActionOutcome out = homeToAbove(world);
  ASSERT_EQ(out.status, ActionStatus::kDone) << out.message;
  const double final_error = (tcp(world.armConfiguration()) - kAbove).norm();
  std::printf(
      "home -> above in 3 s: max joint error %.3g rad, max TCP error %.3g m, final TCP "
      "error %.3g m\n",
      out.arm.max_joint_error_rad, out.arm.max_tcp_error_m, final_error);
  EXPECT_LT(final_error, 0.005);
  // Measured with the default servo (5 Hz) and joint damping (1 N m s/rad), the damping
  // compensated: 5.1e-5 rad, TCP 2.3 µm; final TCP error 0.1 µm. (Without the compensation the
  // light wrist, J6, lagged by 0.024 rad.)
  EXPECT_LT(out.arm.max_joint_error_rad, 1e-3);
  EXPECT_LT(out.arm.max_tcp_error_m, 1e-4);
  EXPECT_NEAR(out.arm.motion_s, 3.0, 1e-9);
  EXPECT_TRUE(out.arm.contacts.empty())
      << out.arm.contacts.front().link << " touched " << out.arm.contacts.front().other;
}

TEST(ArmSim, WithoutJointDampingTheComputedTorqueTracksExactly) {
  // The servo's model is MuJoCo's own (M and qfrc_bias), and the feed-forward is timed for its
  // semi-implicit Euler step: without the unmodelled damping only the fingers' coupling is left.
  SimOptions o = armOptions();
  o.arm.joint_damping = 0.0;
  World world(sceneWith({}), o);
  const ActionOutcome out = homeToAbove(world);
  std::printf("no damping: max joint error %.3g rad, max TCP error %.3g m\n",
              out.arm.max_joint_error_rad, out.arm.max_tcp_error_m);
  EXPECT_LT(out.arm.max_joint_error_rad, 1e-4);  // measured 1.0e-6 rad
  EXPECT_LT(out.arm.max_tcp_error_m, 1e-4);      // measured 0.6 µm
}

/// Home → low over the table at y = −0.3, then a joint-space sweep to y = +0.3 at the same
/// height: J1 turns, and the gripper and the wrist sweep through whatever stands at y = 0.
std::vector<ArmMotion> sweepScript() {
  const Eigen::VectorXd q_right = ik(downAt(Eigen::Vector3d(0.55, -0.3, 0.1)), wam()->home());
  const Eigen::VectorXd q_left = ik(downAt(Eigen::Vector3d(0.55, 0.3, 0.1)), q_right);
  return {jointMove(wam()->home(), q_right, 3.0, "home -> right"),
          jointMove(q_right, q_left, 2.0, "sweep"), hold(0.3)};
}

const SceneObject kTallBox =
    box("tall", Eigen::Vector3d(0.1, 0.1, 0.3), Eigen::Vector3d(0.55, 0.0, 0.15), 0.5);

TEST(ArmSim, DrivingThroughATallBoxReportsTheContactAndMovesIt) {
  World world(sceneWith({kTallBox}), armOptions());
  const ActionOutcome out = world.executeArm(sweepScript(), false, kTallBox.pose.translation());
  EXPECT_EQ(out.target, 0);
  ASSERT_FALSE(out.arm.contacts.empty());
  bool named = false;
  for (const ArmContact& c : out.arm.contacts) {
    std::printf("contact: %s with %s during '%s' at %.3f s\n", c.link.c_str(), c.other.c_str(),
                c.step.c_str(), c.time_s);
    if (c.other == "tall" && c.link.rfind("wam_", 0) == 0) named = true;
    EXPECT_TRUE(c.link.rfind("wam_", 0) == 0 || c.link == "gripper_palm") << c.link;
    EXPECT_EQ(c.other, "tall");
  }
  EXPECT_TRUE(named);  // a link of the arm itself, not only the palm
  EXPECT_EQ(out.arm.contacts.front().step, "sweep");
  EXPECT_GT(out.arm.contacts.front().time_s, 3.0);
  ASSERT_EQ(out.moved.size(), 1u);
  std::printf("the tall box moved %.3f m (ended %s); max joint error %.3g rad\n",
              out.objects[0].moved_m, placementName(out.objects[0].placement_after),
              out.arm.max_joint_error_rad);
  EXPECT_GT(out.objects[0].moved_m, 0.05);
}

TEST(ArmSim, FingersOnTheTableAreNotReportedTheWristIs) {
  // Approach down, commanded 5 cm into the table top: the fingers land on it (finger contacts
  // are not reported) and the arm stops there, pressing with at most its torque limits.
  World world(sceneWith({}), armOptions());
  const Eigen::VectorXd q_above = ik(downAt(kAbove), wam()->home());
  const Eigen::VectorXd q_below = ik(downAt(Eigen::Vector3d(0.6, 0.0, -0.05)), q_above);
  const ActionOutcome down =
      world.executeArm({jointMove(wam()->home(), q_above, 3.0, "above"),
                        jointMove(q_above, q_below, 1.0, "into the table"), hold(0.3)},
                       false, kAbove);
  EXPECT_TRUE(down.arm.contacts.empty()) << down.arm.contacts.front().link;
  const double z = tcp(world.armConfiguration()).z();
  std::printf("fingers on the table: TCP at z = %.4f m, max TCP error %.3g m\n", z,
              down.arm.max_tcp_error_m);
  // The fingers' bottom is 2.25 cm below the TCP: on the top, pressed a few mm into MuJoCo's
  // soft contact (measured z = 17.2 mm).
  EXPECT_GT(z, 0.01);
  EXPECT_LT(z, 0.03);
  EXPECT_GT(down.arm.max_tcp_error_m, 0.05);

  // Approach along +x instead, 1 cm above the table: the wrist (a 6 cm sphere 0.18 m behind
  // the TCP) reaches the table first.
  Pose side = Pose::Identity();
  side.linear().col(0) = Eigen::Vector3d(0, 0, -1);
  side.linear().col(1) = Eigen::Vector3d(0, 1, 0);
  side.linear().col(2) = Eigen::Vector3d(1, 0, 0);
  side.translation() = Eigen::Vector3d(0.75, 0.0, 0.01);
  const Eigen::VectorXd q_side = ik(side, q_above);
  const ActionOutcome sideways =
      world.executeArm({jointMove(world.armConfiguration(), q_above, 1.0, "up"),
                        jointMove(q_above, q_side, 2.0, "sideways"), hold(0.3)},
                       false, kAbove);
  bool wrist_on_table = false;
  for (const ArmContact& c : sideways.arm.contacts) {
    std::printf("contact: %s with %s during '%s'\n", c.link.c_str(), c.other.c_str(),
                c.step.c_str());
    EXPECT_EQ(c.other, "table");
    wrist_on_table = wrist_on_table || (c.link == "wam_link6" && c.step == "sideways");
  }
  EXPECT_TRUE(wrist_on_table);
}

/// The grasp script of the 5 × 5 × 8 cm box at (0.6, 0, 0.04): above it, open, down a straight
/// line to the closing point 6.5 cm up (the fingers hold the box's top 3.75 cm, the palm, from
/// 2.25 cm above the closing point, clears the box by 7.5 mm), close, lift, over the bin, open.
std::vector<ArmMotion> graspScript() {
  const Eigen::Vector3d centre(0.6, 0.0, 0.065);
  const Eigen::VectorXd q_above = ik(downAt(kAbove), wam()->home());
  Eigen::VectorXd q_grasp, q_lifted;
  std::vector<ArmMotion> s;
  s.push_back(jointMove(wam()->home(), q_above, 3.0, "home -> above"));
  s.push_back(fingers(false, 0.5));
  s.push_back(cartesianLine(q_above, centre, 1.5, "descend", &q_grasp));
  s.push_back(hold(0.2));
  s.push_back(fingers(true, 0.5));
  s.push_back(cartesianLine(q_grasp, kAbove, 1.5, "lift", &q_lifted));
  const Eigen::VectorXd q_drop = ik(downAt(Eigen::Vector3d(0.42, -0.68, 0.32)), q_lifted);
  s.push_back(jointMove(q_lifted, q_drop, 3.0, "above -> bin"));
  s.push_back(hold(0.2));
  s.push_back(fingers(false, 0.5));
  return s;
}

TEST(ArmSim, GraspsABoxIntoTheBin) {
  const SceneObject small =
      box("small", Eigen::Vector3d(0.05, 0.05, 0.08), Eigen::Vector3d(0.6, 0.0, 0.04));
  World world(sceneWith({small}), armOptions());
  const ActionOutcome out = world.executeArm(graspScript(), true, Eigen::Vector3d(0.6, 0, 0.04));
  std::printf("grasp: %s (%s), max joint error %.3g rad, max TCP error %.3g m, %zu contacts\n",
              actionStatusName(out.status), out.message.c_str(), out.arm.max_joint_error_rad,
              out.arm.max_tcp_error_m, out.arm.contacts.size());
  for (const ArmContact& c : out.arm.contacts) {
    std::printf("  contact: %s with %s during '%s'\n", c.link.c_str(), c.other.c_str(),
                c.step.c_str());
  }
  EXPECT_EQ(out.target, 0);
  EXPECT_EQ(out.status, ActionStatus::kDone) << out.message;
  EXPECT_EQ(world.objects()[0].placement, Placement::kInBin);
  EXPECT_TRUE(out.arm.contacts.empty());  // only the fingers touched the box
  // Measured: 0.051 rad, 3.5 mm (the joint damping and the box's weight are not in the model).
  EXPECT_LT(out.arm.max_tcp_error_m, 0.01);
}

TEST(ArmSim, DeterministicBitForBit) {
  const std::vector<SceneObject> objects = {
      kTallBox, box("small", Eigen::Vector3d(0.05, 0.05, 0.08), Eigen::Vector3d(0.7, 0.2, 0.04))};
  const std::vector<ArmMotion> script = sweepScript();
  std::vector<Eigen::VectorXd> q;
  std::vector<std::vector<ObjectPose>> poses;
  for (int run = 0; run < 2; ++run) {
    World world(sceneWith(objects), armOptions());
    const ActionOutcome out = world.executeArm(script, false, kTallBox.pose.translation());
    EXPECT_FALSE(out.arm.contacts.empty());
    q.push_back(world.armConfiguration());
    poses.push_back(world.objects());
  }
  ASSERT_EQ(q[0].size(), 7);
  EXPECT_EQ(std::memcmp(q[0].data(), q[1].data(), sizeof(double) * 7), 0);
  for (size_t i = 0; i < objects.size(); ++i) {
    EXPECT_EQ(std::memcmp(poses[0][i].pose.data(), poses[1][i].pose.data(), sizeof(double) * 16), 0)
        << objects[i].name;
  }
}

TEST(ArmSim, TheCameraSeesTheArmUnlessHidden) {
  // The arm over (0.6, 0), right below a camera 0.7 m above that point: the centre pixel sees
  // the arm (the gripper's top is 0.33 m above the table, the wrist above it; measured depth
  // 0.16 m) when it is visible, the table (0.7 m) when it is hidden.
  for (bool visible : {true, false}) {
    SimOptions o = armOptions();
    o.arm.visible_to_camera = visible;
    o.camera.noise.enabled = false;
    Scene scene = sceneWith({});
    scene.camera.xyz = {0.6, 0.0, 0.7};
    scene.camera.look_at = {0.6, 0.0, 0.0};
    World world(scene, o);
    homeToAbove(world);
    const DepthFrame depth = world.renderDepth();
    const int u = depth.intrinsics.width / 2;
    const int v = depth.intrinsics.height / 2;
    const float z = depth.depth_m[static_cast<size_t>(v * depth.intrinsics.width + u)];
    std::printf("visible %d: centre depth %.3f m\n", visible ? 1 : 0, z);
    if (visible) {
      EXPECT_LT(z, 0.45);
    } else {
      EXPECT_NEAR(z, 0.7, 0.005);
    }
  }
}

TEST(ArmSim, FloatingGripperWorldIsUnchangedByDefaultArmOptions) {
  // The model text is identical (checked against the pre-arm builder when the arm was added);
  // here: a default ArmSimOptions is the floating gripper, which push/grasp drive as before.
  SimOptions o;
  o.arm = ArmSimOptions{};
  World world(sceneWith({}), o);
  EXPECT_FALSE(world.hasArm());
  EXPECT_EQ(world.armConfiguration().size(), 0);
  EXPECT_THROW(world.executeArm({hold(0.1)}, false, Eigen::Vector3d::Zero()), std::logic_error);
}

TEST(ArmSim, BadInputThrows) {
  World world(sceneWith({}), armOptions());
  EXPECT_THROW(world.push({}), std::logic_error);
  EXPECT_THROW(world.grasp({}), std::logic_error);
  const Eigen::Vector3d at(0.6, 0, 0);
  ArmMotion wrong_dof = jointMove(wam()->home(), wam()->home(), 0.1, "wrong dof");
  wrong_dof.q[1] = Eigen::VectorXd::Zero(6);
  EXPECT_THROW(world.executeArm({wrong_dof}, false, at), tableclear::InvalidArgument);
  ArmMotion empty;
  empty.kind = ArmMotion::Kind::kTrajectory;
  EXPECT_THROW(world.executeArm({empty}, false, at), tableclear::InvalidArgument);
  ArmMotion backwards = jointMove(wam()->home(), wam()->home(), 0.1, "backwards");
  backwards.t_s[3] = 0.0;
  EXPECT_THROW(world.executeArm({backwards}, false, at), tableclear::InvalidArgument);
  ArmMotion nan = jointMove(wam()->home(), wam()->home(), 0.1, "nan");
  nan.q[2][4] = std::nan("");
  EXPECT_THROW(world.executeArm({nan}, false, at), tableclear::InvalidArgument);
  ArmMotion negative = hold(-1.0);
  EXPECT_THROW(world.executeArm({negative}, false, at), tableclear::InvalidArgument);
  EXPECT_THROW(world.executeArm({hold(0.1)}, false, Eigen::Vector3d(NAN, 0, 0)),
               tableclear::InvalidArgument);
  // Nothing ran: still at the construction time.
  const double t = world.simTime();
  SimOptions limited = armOptions();
  limited.max_action_sim_s = 1.0;
  World short_world(sceneWith({}), limited);
  const double t0 = short_world.simTime();
  const ActionOutcome out = short_world.executeArm({hold(0.6), hold(0.6)}, false, at);
  EXPECT_EQ(out.status, ActionStatus::kTimeLimit);
  EXPECT_EQ(short_world.simTime(), t0);
  EXPECT_EQ(world.simTime(), t);

  SimOptions bad = armOptions();
  bad.arm.servo_frequency_hz = 0.0;
  EXPECT_THROW(World(sceneWith({}), bad), tableclear::InvalidArgument);
  bad = armOptions();
  bad.arm.joint_damping = -1.0;
  EXPECT_THROW(World(sceneWith({}), bad), tableclear::InvalidArgument);
}

}  // namespace
}  // namespace tableclear::sim
