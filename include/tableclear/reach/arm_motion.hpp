#pragma once
/// \file arm_motion.hpp
/// The whole motion of one action by the arm (issue 16, items 3–4): not only an IK solution per
/// waypoint (the thesis's check, reachability.hpp) but a motion the arm can follow without
/// hitting anything.
///
///  - Free segments (home → pre-push or post-grasp, post-grasp → over the bin, → home) are
///    collision-free joint paths (motion::planPath: straight, else OMPL RRT-Connect and
///    shortcutting) for every link and the gripper against the table, the bin, the camera mount
///    (MotionOptions::fixed) and the *perceived* objects' hulls — what the planner knows, not
///    the simulator's ground truth. A free segment's goal is an IK solution of its waypoint;
///    when that one is in collision, IK is tried from other seeds (goal_ik_attempts).
///  - Contact segments (pre-push → pushing → midway → final → post-push; post-grasp → approach
///    → grasp, and grasp → post-grasp) follow the Cartesian straight line
///    (motion::cartesianSegment: IK every 1 cm, joint continuity checked) and are checked
///    against the same obstacles, except for the contact the action makes on purpose:
///    MotionOptions::contact_links (the fingers and the palm) may touch the target object.
///  - Once a grasp has lifted its object and after a push (whose object has moved), the
///    target is no longer an obstacle (it is carried, or no longer where it was seen). A
///    carried object is not added to the arm's shapes: it is not checked against the bin rim
///    or the other objects on the way to the bin (a known limit; the lift height keeps it
///    above them).
///
/// A failure has one of three reasons, reported in the trace: `no_ik` (a waypoint, or a step
/// of a contact segment, has no IK solution or needs a joint jump), `path_blocked` (no
/// collision-free path for a free segment), `contact_segment_collides` (the straight line of
/// a contact segment hits something other than the target).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/pose.hpp"
#include "tableclear/core/scene.hpp"
#include "tableclear/motion/cartesian.hpp"
#include "tableclear/motion/motion.hpp"
#include "tableclear/pipeline/action_check.hpp"

namespace tableclear::reach {

/// Motion planning for the arm (off by default: the thesis checks IK only).
struct MotionOptions {
  bool plan_paths = false;
  /// Obstacles other than the objects, scene frame (motionOptionsFor gives the table slab, the
  /// bin and the camera mount).
  motion::CollisionWorld fixed;
  /// The closing point over the bin where a grasp opens; z is a minimum (the post-grasp height
  /// when higher, as the simulator does).
  Eigen::Vector3d drop_xyz{0.4, -0.75, 0.35};
  motion::PathPlannerOptions path;
  motion::CartesianOptions cartesian;
  /// IK solutions tried for a free segment's goal: the first seeded from where the arm is,
  /// the others from configurations drawn (seeded by path.seed) within the joint limits.
  int goal_ik_attempts = 150;
  /// The arm links allowed to touch the target during a contact segment: the fingers, and the
  /// palm, whose lower face is where the closing region ends: a grasp's closing point is
  /// StateOptions::grasp_depth_m (half the finger length) below the object's top, which puts
  /// the palm on the top, and a push puts the whole closed gripper against the object's side.
  std::vector<std::string> contact_links{"gripper_finger_left", "gripper_finger_right",
                                         "gripper_palm"};
  /// A push's contact segments may also shove other objects with the gripper (not the arm):
  /// set per rung of the relaxation ladder from its gripper_path_blocks_push (a rung that lets
  /// the gripper's swept path meet neighbours accepts moving them along).
  bool push_may_shove = false;
  /// A grasp's contact segments may let the fingers brush other objects: set per rung from its
  /// grasp clearance (a rung whose clearance is below the ladder's first accepts a grasp that
  /// tight, and the perceived hulls of touching objects overlap by the sensor's noise).
  bool grasp_may_touch = false;
  /// Joint-space resolution of the contact segments' collision checks, rad.
  double contact_resolution_rad = 0.02;
  /// \throws InvalidArgument naming the first bad field.
  void validate() const;
};

/// Where the camera mount is modelled: a 0.12 m cube centred on the camera, and a 0.05 m
/// square post from it up to 0.3 m above it (the sensor's bracket, its arm unknown).
inline constexpr double kCameraMountSizeM = 0.12;

/// MotionOptions with plan_paths on and the fixed obstacles of `scene`: the table as a slab
/// (its rectangle, 0.1 m thick under z = 0), the bin as its floor and four walls (Scene::bin,
/// walls `bin_wall_m` thick, as the simulator builds it), the camera mount, and the drop point
/// 0.15 m above the bin's rim.
MotionOptions motionOptionsFor(const Scene& scene, double bin_wall_m = 0.03);

// MotionSegment and MotionFailure, the parts of an answer, are the loop's contract
// (pipeline/action_check.hpp): the loop core records them without linking this module.
using pipeline::MotionFailure;
using pipeline::motionFailureName;
using pipeline::MotionSegment;
using pipeline::segmentKindName;

}  // namespace tableclear::reach
