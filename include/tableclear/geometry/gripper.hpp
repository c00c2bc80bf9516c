#pragma once
/// \file gripper.hpp
/// The parameterised two-finger gripper (docs/design.md "Gripper").
///
/// Gripper frame: origin at the closing point (midway between the fingers, at half the finger
/// height); +z is the approach direction (from the palm towards the fingertips); +y is the closing
/// direction (the fingers move along ±y); x = y × z. The model is three boxes: two fingers and
/// the palm above them, the palm as wide as the fully open fingers.

#include <vector>

#include <Eigen/Core>

#include "tableclear/core/mesh.hpp"

namespace tableclear::geometry {

struct GripperParams {
  double opening_m = 0.07;         ///< gap between the fingers when open
  double closing_m = 0.03;         ///< gap between the fingers when closed
  double finger_width_m = 0.03;    ///< finger thickness along the closing direction (y)
  double finger_height_m = 0.045;  ///< finger length along the approach (z): the closing region
  double depth_m = 0.06;           ///< extent along x, fingers and palm
  double height_m = 0.10;          ///< total extent along z, fingers + palm
  /// Throws InvalidArgument naming the first bad field (non-positive, closing > opening,
  /// height ≤ finger height).
  void validate() const;
};

/// An axis-aligned box in the gripper frame.
struct GripperPart {
  Eigen::Vector3d center;
  Eigen::Vector3d size;  ///< full lengths
};

/// Fingers (two) then the palm, open (gap = opening) or closed (gap = closing).
std::vector<GripperPart> gripperParts(const GripperParams& params, bool open);

/// The same as one closed triangle mesh (three boxes), gripper frame.
TriangleMesh gripperMesh(const GripperParams& params, bool open);

}  // namespace tableclear::geometry
