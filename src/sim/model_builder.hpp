#pragma once
/// \file model_builder.hpp
/// (internal) The MJCF text of a World: table, bin, objects, gripper, camera. No MuJoCo types
/// here, so the text can be built and inspected without compiling it.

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

struct BuiltModel {
  std::string xml;
  std::vector<std::string> notes;  ///< e.g. "object 'x' (mesh) is simulated by its convex hull"
};

/// The gripper's home pose: closing point at options.home_xyz from the robot base, approach
/// (+z of the gripper) pointing down, closing direction along scene −y.
Pose homePose(const Scene& scene, const SimOptions& options);

/// \param[in] scene objects with meshes loaded (World resolves empty meshes first)
/// \throws InputError kInvalidContent for a non-positive / non-finite size or mass, or a mesh
///   object without vertices.
BuiltModel buildModel(const Scene& scene, const SimOptions& options);

}  // namespace tableclear::sim::detail
