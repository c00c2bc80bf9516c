#pragma once
/// \file robot_model.hpp
/// An immutable serial arm: the revolute chain between two links of a URDF, where it is mounted
/// in the scene, and the tool centre point (TCP) it carries.
///
/// Frames. The *scene frame* is docs/design.md's (table top z = 0, z up, x away from the robot).
/// The *mount* is the pose of the URDF base link in the scene frame. The *tip* is the URDF tip
/// link; the *tool* is the pose of the TCP in the tip link's frame. Forward kinematics gives the
/// TCP in the scene frame:
///
///     T_scene_tcp(q) = mount · J_1(q_1) · … · J_n(q_n) · tip_offset · tool,
///     J_i(q_i)      = origin_i · Rot(axis_i, q_i)       (URDF joint convention)
///
/// where fixed joints of the URDF between base and tip are folded into the next origin (or into
/// tip_offset). Units: m and rad throughout.
///
/// Building a model parses XML (urdfdom, hidden inside the .cpp); copying one is cheap-ish
/// (a few vectors); all kinematics run on `const RobotModel&` with an IkWorkspace for scratch
/// (see ik.hpp), so one model can be shared read-only by any number of threads.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tableclear/core/pose.hpp"

namespace tableclear::kinematics {

/// The longest chain a model may have. Workspaces use fixed-capacity storage of this size so
/// that kinematics never touch the heap.
inline constexpr int kMaxDof = 16;

/// Position limits of one revolute joint, rad; lower < upper.
struct JointLimits {
  double lower;
  double upper;
};

/// One movable joint of the chain, after fixed joints have been folded away.
struct ChainJoint {
  std::string name;      ///< URDF joint name
  Pose origin;           ///< joint frame in the previous joint's (rotated) frame, or in the
                         ///< base link's frame for the first joint
  Eigen::Vector3d axis;  ///< unit rotation axis in the joint frame
  JointLimits limits;
  double effort_nm = 0.0;       ///< <limit effort>: torque limit, N m (0: not given)
  double velocity_rad_s = 0.0;  ///< <limit velocity>: speed limit, rad/s (0: not given)
};

/// A collision primitive of a link (a URDF <collision> element): what motion planning checks
/// the arm with. Box, cylinder and sphere only; a mesh collision is reported, not read
/// (RobotModel::linksWithoutCollision).
struct CollisionShape {
  enum class Type { kSphere, kBox, kCylinder };
  Type type = Type::kSphere;
  /// kSphere: radius in x; kBox: full lengths x, y, z; kCylinder: radius in x, length (along
  /// the shape's z) in z. Metres.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  /// In the frame the link moves with (LinkGeometry::frame), fixed joints folded in.
  Pose origin = Pose::Identity();
};

/// A link's mass properties (a URDF <inertial> element), for simulating the arm.
struct LinkInertial {
  double mass_kg = 0.0;
  /// Centre of mass and principal-or-not axes of `inertia`, in the frame the link moves with.
  Pose origin = Pose::Identity();
  /// Inertia tensor about the centre of mass in `origin`'s axes, kg m².
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

/// The collision shapes of one link: the chain's links base to tip, then the *tool* links — the
/// links fixed (through fixed joints only) below the tip link, e.g. a gripper's palm and
/// fingers. Tool links move with the tip; motion planning checks them like any link, and a
/// simulator that models its own actuated gripper replaces them (sim/world.hpp).
struct LinkGeometry {
  std::string link;  ///< URDF link name
  /// The frame it moves with: −1 the base link (the mount), k the frame of joint k (0-based)
  /// rotated by q_k — the link that joint moves.
  int frame = -1;
  bool tool = false;  ///< a link fixed below the tip link
  std::vector<CollisionShape> shapes;
  /// From the URDF's <inertial>, when the link has one (and a positive mass).
  bool has_inertial = false;
  LinkInertial inertial;
};

/// The gripper's tool centre point on the WAM: 0.12 m past the tool plate along the plate's +z,
/// i.e. between the finger pads of the thesis's two-finger gripper. The TCP frame has the tool
/// plate's axes, which makes it tableclear's gripper frame (geometry/gripper.hpp): +z is the
/// approach direction (out of the plate), +y the closing direction, origin the closing point.
inline constexpr double kWamTcpOffsetM = 0.12;

class RobotModel {
 public:
  /// Loads the chain `base_link` → `tip_link` of a URDF file. Nothing is kept open.
  /// \param[in] tool  TCP pose in the tip link's frame
  /// \param[in] mount base link pose in the scene frame
  /// \throws InputError kFileNotFound (cannot read the file), kMalformedFile (not well-formed
  ///   XML, with line and column) or kInvalidContent (not a URDF; unknown link; no chain from base
  ///   to tip; a prismatic, continuous, floating, planar or mimic joint in the chain; a revolute
  ///   joint without finite limits lower < upper; a zero axis; more than kMaxDof joints; no
  ///   movable joint). Every message starts with the file name and names the link or joint.
  /// \throws InvalidArgument when `tool` or `mount` is not a rigid transform.
  static RobotModel fromUrdfFile(const std::string& path, const std::string& base_link,
                                 const std::string& tip_link, const Pose& tool = Pose::Identity(),
                                 const Pose& mount = Pose::Identity());

  /// As fromUrdfFile, from URDF text; `source` names it in error messages (a file name, or
  /// "<embedded wam7.urdf>").
  static RobotModel fromUrdfString(const std::string& xml, const std::string& source,
                                   const std::string& base_link, const std::string& tip_link,
                                   const Pose& tool = Pose::Identity(),
                                   const Pose& mount = Pose::Identity());

  /// The 7-DoF Barrett WAM of the thesis (data/robots/wam7.urdf, compiled in: no file is read),
  /// chain wam_base → wam_tool_plate, with the gripper TCP (kWamTcpOffsetM) as tool and
  /// wamHome() as home. With the default mount the WAM's base sits at the scene origin, so J1's
  /// axis is the scene z axis and the shoulder is at z = 0.346 m (docs/design.md "Frames").
  static RobotModel barrettWam(const Pose& mount = Pose::Identity());

  /// The WAM's URDF text as compiled into the library.
  static const char* wamUrdfText();

  /// The WAM's home configuration, rad: q = [0, −1.9, 0, 2.9, 0, 0, 0]. The upper arm leans
  /// back and down behind the base (J2 = −1.9) and the forearm folds forward over it
  /// (J4 = 2.9), which parks the TCP at (−0.155, 0, 0.508) m in the mount frame with the
  /// gripper pointing forward and up: every link stays behind x = 0.15 m and above z = 0.2 m,
  /// i.e. off the table (which starts at x = 0.15 m in the default scene) and out of the
  /// overhead camera's view.
  static Eigen::VectorXd wamHome();

  /// The same robot mounted elsewhere (scene-frame pose of the base link).
  RobotModel withMount(const Pose& mount) const;
  /// The same robot with another home configuration. \throws InvalidArgument when `home`
  /// has the wrong size or lies outside the limits.
  RobotModel withHome(const Eigen::VectorXd& home) const;

  int dof() const { return static_cast<int>(joints_.size()); }
  const std::vector<ChainJoint>& joints() const { return joints_; }
  /// Joint limits, in chain order (base to tip).
  const std::vector<JointLimits>& limits() const { return limits_; }
  /// Home configuration, rad; within limits. For a URDF model: 0 per joint where 0 is within the
  /// limits, else the middle of the range.
  const Eigen::VectorXd& home() const { return home_; }
  /// Base link pose in the scene frame.
  const Pose& mount() const { return mount_; }
  /// TCP pose in the tip link frame.
  const Pose& tool() const { return tool_; }
  /// Tip link pose in the last joint's (rotated) frame: the fixed joints after the last
  /// movable one.
  const Pose& tipOffset() const { return tip_offset_; }
  /// tipOffset() · tool(): what forward kinematics appends after the last joint.
  const Pose& tipToTcp() const { return tip_to_tcp_; }
  const std::string& baseLink() const { return base_link_; }
  const std::string& tipLink() const { return tip_link_; }
  /// Where the model came from (file name or "<embedded wam7.urdf>").
  const std::string& source() const { return source_; }

  /// The first joint's origin in the scene frame (the WAM's shoulder). No joint moves it, so
  /// every TCP position lies within reachRadius() of it.
  Eigen::Vector3d shoulder() const { return mount_ * joints_.front().origin.translation(); }
  /// An upper bound on |TCP − shoulder()| over all q (limits ignored), m: the sum of the chain's
  /// link lengths, where links that no joint between them can bend are measured as one. For the
  /// WAM with the gripper TCP: 0.5518 + 0.3034 + 0.1809 = 1.0361 m.
  double reachRadius() const { return reach_radius_m_; }

  /// True when q has dof() entries, all finite and within the limits (inclusive).
  bool withinLimits(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  /// The chain's links (base link, then the link each joint moves, fixed children folded into
  /// them) with their collision shapes, from the URDF's <collision> elements.
  const std::vector<LinkGeometry>& linkGeometry() const { return link_geometry_; }
  /// Links of the chain with no usable collision shape, each with why ("no <collision>
  /// element", "mesh collision (use box, cylinder or sphere)"); empty for the WAM.
  const std::vector<std::string>& linksWithoutCollision() const { return links_without_collision_; }
  /// \throws InputError (kInvalidContent) naming the source and every link of
  ///   linksWithoutCollision(): what a caller that checks the arm for collisions calls first.
  void requireCollisionGeometry() const;
  /// Scene-frame pose of every collision shape at q, in linkGeometry() order (link by link,
  /// shape by shape); `out` is resized. \pre q.size() == dof()
  void collisionPoses(const Eigen::Ref<const Eigen::VectorXd>& q, std::vector<Pose>* out) const;
  /// Scene-frame poses of the joint frames at q: out[0] the mount, out[k + 1] joint k's frame
  /// rotated by q_k (what LinkGeometry::frame k moves with); `out` is resized to dof() + 1.
  /// The TCP is out->back() · tipToTcp(). \pre q.size() == dof()
  void jointFrames(const Eigen::Ref<const Eigen::VectorXd>& q, std::vector<Pose>* out) const;

 private:
  RobotModel() = default;
  void finish();  // derives limits_, tip_to_tcp_, reach radius from the chain

  std::vector<ChainJoint> joints_;
  std::vector<JointLimits> limits_;
  Eigen::VectorXd home_;
  Pose mount_ = Pose::Identity();
  Pose tool_ = Pose::Identity();
  Pose tip_offset_ = Pose::Identity();
  Pose tip_to_tcp_ = Pose::Identity();
  std::string base_link_;
  std::string tip_link_;
  std::string source_;
  double reach_radius_m_ = 0.0;
  std::vector<LinkGeometry> link_geometry_;
  std::vector<std::string> links_without_collision_;
};

}  // namespace tableclear::kinematics
