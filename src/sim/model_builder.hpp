#pragma once
/// \file model_builder.hpp
/// (internal) The MJCF text of a World: table, bin, objects, gripper (or arm), camera. No MuJoCo
/// types here, so the text can be built and inspected without compiling it.

#include <string>
#include <vector>

#include "tableclear/core/scene.hpp"
#include "tableclear/sim/world.hpp"

namespace tableclear::sim::detail {

/// Names the World looks up after compiling (objects are "obj<i>" in Scene order: scene names
/// may hold characters XML attributes do not allow, and need not be unique to MuJoCo's taste).
inline constexpr const char* kGripperBody = "gripper";
inline constexpr const char* kGripperTarget = "gripper_target";
inline constexpr const char* kFingerLeft = "finger_l";   ///< on the gripper's +y side
inline constexpr const char* kFingerRight = "finger_r";  ///< on the gripper's −y side
inline constexpr const char* kActuatorLeft = "act_l";
inline constexpr const char* kActuatorRight = "act_r";
inline constexpr const char* kCamera = "scene_camera";
inline constexpr const char* kChessboardBody =
    "chessboard";                                          ///< mocap body (SimOptions::chessboard)
inline constexpr const char* kTableTexture = "tex_table";  ///< SimOptions::textured
/// Texture of object i (SimOptions::textured): "tex_obj<i>".
std::string objectTextureName(int index);
/// Where the chessboard waits when not shown: far below the floor, beyond the far clip plane.
inline constexpr double kChessboardParkedZ = -100.0;
/// Geom groups: 0 scene (rendered), 1 gripper (hidden from the camera), 3 floor (hidden).
inline constexpr int kGroupGripper = 1;
inline constexpr int kGroupFloor = 3;
/// Contact spheres of cylinders and meshes (hidden from the camera).
inline constexpr int kGroupContact = 4;
inline constexpr double kContactSphereRadius = 0.001;  ///< m
inline constexpr int kCylinderRimSpheres = 16;         ///< per rim
inline constexpr int kMaxMeshSpheres = 256;

std::string objectBodyName(int index);

/// Arm mode (SimOptions::arm.robot) replaces the mocap target, the free gripper body and the
/// weld by a body chain: "arm_base" (static, at RobotModel::mount(), the base link's shapes),
/// then per chain joint k a body "arm_link<k>" at ChainJoint::origin with the hinge
/// armJointName(k) (URDF axis and limits, ArmSimOptions::joint_damping, kArmArmature) and the
/// collision shapes of the links of frame k as geoms (tool links skipped: the simulator's
/// gripper replaces them). Each body's <inertial> (pos, mass, fullinertia in body axes) is the
/// parallel-axis sum over its frame's links: a link's URDF <inertial> when it has one, else its
/// shapes as solids of kArmLinkDensity (the WAM's tool plate, 64 g, joins link 7). The gripper
/// body (kGripperBody: palm and fingers as in the floating gripper) is a child of the last link
/// at RobotModel::tipToTcp(). Arm geoms, palm and fingers have contype 2 / conaffinity 1: they
/// collide with the scene, never with one another; all are in group 0 (rendered) or, with
/// ArmSimOptions::visible_to_camera false, kGroupGripper (hidden). The compiler's
/// inertiafromgeom is "auto" (else the explicit inertials would be ignored); the floating
/// gripper's model text is byte for byte what it was before the arm existed.
std::string armJointName(int index);
inline constexpr const char* kPalmGeom = "palm";
/// The URDF link name reported for contacts of the simulator's palm (ArmContact::link).
inline constexpr const char* kPalmLinkName = "gripper_palm";
/// Armature of every arm joint, kg m²: a little rotor inertia on each dof keeps the wrist's
/// tiny link inertias from making the mass matrix stiff.
inline constexpr double kArmArmature = 0.01;
/// Density of arm links without a URDF <inertial>, kg/m³ (their collision shapes' volume).
inline constexpr double kArmLinkDensity = 1000.0;

/// A geom of the arm that contacts are reported for (ArmContact): link geoms and the palm.
struct ArmGeom {
  std::string geom;  ///< MJCF geom name
  std::string link;  ///< URDF link name (kPalmLinkName for the palm)
};

struct BuiltModel {
  std::string xml;
  std::vector<std::string> notes;  ///< e.g. "object 'x' (mesh) is simulated by its convex hull"
  std::vector<ArmGeom> arm_geoms;  ///< arm mode only
};

/// The gripper's home pose: closing point at options.home_xyz from the robot base, approach
/// (+z of the gripper) pointing down, closing direction along scene −y.
Pose homePose(const Scene& scene, const SimOptions& options);

/// \param[in] scene objects with meshes loaded (World resolves empty meshes first)
/// \throws InputError kInvalidContent for a non-positive / non-finite size or mass, or a mesh
///   object without vertices.
BuiltModel buildModel(const Scene& scene, const SimOptions& options);

}  // namespace tableclear::sim::detail
