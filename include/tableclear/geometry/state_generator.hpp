#pragma once
/// \file state_generator.hpp
/// State generation (thesis §4.4, docs/design.md "Fixed definitions"): from object models and the
/// table, the symbolic facts on / block_grasp / block_push, grasp and push poses, push lengths
/// and push costs. Collision and distance queries use FCL on the objects' convex hulls and the
/// gripper boxes, each culled first by axis-aligned bounds.
///
/// Rules where the thesis is silent or ambiguous (all thresholds live in StateOptions):
///  - on(A, B): with P_X the table projection of X's surface points and C_X its convex hull,
///    on(A, B) ⇔ |P_A ∩ C_B| ≥ th(A) and |P_B ∩ C_A| < th(B), th(X) = max(on_min_points,
///    on_min_fraction·|P_X|). A fraction instead of the thesis's 100 points keeps the rule
///    independent of the sensor's point density. Where that says nothing because both
///    projections fall inside the other's hull (a box leaning on a lower one: it covers part of
///    the support's footprint and reaches down to the table beside it), the object whose surface
///    points over the other's footprint are higher (medians, by more than on_height_margin_m)
///    is on the other. Where neither projection falls inside the other's footprint (seen from
///    above, the part of the support under a leaning object is hidden), an object whose surface
///    is tilted (≥ on_lean_min_tilt_deg) and rises to within on_lean_gap_m of another's
///    footprint, not below that one's top there, is on it.
///  - block_grasp(B, A): the open gripper at A's grasp pose is closer than grasp_clearance_m to
///    B's hull (or collides). The support of A (on(A, B)) is exempt: the fingers closing around
///    A from above may touch what A stands on, and counting it would make every stack unsolvable.
///  - block_push(B, A, d): per direction, a fresh set BO of known blockers (thesis Algorithm 4
///    resets it per object, which would hide B blocking a second direction, contradicting its own
///    Fig. 4.32 example). A is translated by push_step_m along d until graspable ignoring BO
///    (and, for an A outside the workspace bounds below, until back inside them); each
///    step's hull hitting B adds B to BO. Then the closed gripper at the pushing pose hitting B
///    adds B. The push is infeasible when A's gripper width does not fit, when no graspable
///    pose comes within push_max_length_m, or when a step leaves the table outline.
///  - push cost = ceil(exp(k·(n − d_min))), d_min = clearance of the closed gripper at the pushing
///    pose to the objects not in BO (those must move first, and the state is perceived again
///    before the push is executed), clamped to [0, ∞): 1 when d_min ≥ n, 149 at contact.
///  - pushing pose: fingers closed, closing direction across d (thesis Fig. 5.4a), its front face
///    pushing_offset_m behind A's hull along d, the closing point at A's top minus grasp_depth_m
///    but at least finger_height/2 + push_table_clearance_m above the table. (Reading the 5 cm
///    as the distance of the closing point instead, the fingers come 2 cm from A: on the thesis
///    scenes that made comparison1 unsolvable as well as simple5_1, and raised push costs.)
///  - ambiguous (issue 17; with StateOptions::singulation): a model whose grasp does not fit
///    because it is wider than the gripper opens (both box extents above opening_m +
///    ambiguous_width_margin_m) — a size beyond any single object the gripper could take, so
///    most likely several objects seen as one segment (two touching boxes of one colour and
///    height). Such an object has no push (none makes it graspable); its grasp becomes one of
///    its parts' once it is singulated (symbolic::ObjectInfo::ambiguous, grasp_feasible true).
///  - singulation push: separates one end of an ambiguous segment from the rest. The part
///    model is the segment's top points within singulation_end_fraction of its length from one
///    end of axis1. The closed gripper, fingers in line with the push (closing direction along
///    it, so that only depth_m = 6 cm of it is across the push), stands beside the segment,
///    pushing_offset_m short of that part, covering the segment's axis1 from the end part's
///    inner boundary outwards, and pushes across (±axis2) by the segment's width across +
///    singulation_margin_m: two objects side by side along axis1 are then apart. Of the four
///    candidates (two ends × two senses, in the order +axis1 end then −axis1 end, dir3 = +axis2
///    then dir4 = −axis2) those are infeasible whose gripper (at the pushing pose or swept in
///    push_step_m steps to the final pose) or moved part (in push_step_m steps, and at its final
///    place closer than grasp_clearance_m) hits another object (kBlocked), or whose moved part
///    leaves the table, the workspace or the view (as a push's, same rules). The feasible one
///    with the largest clearance (the closed gripper at the pushing pose to every other object,
///    capped at push_cost_safe_distance_m; the first in that order on a tie) is the singulation;
///    its cost is the push cost rule on that clearance. The fingers' top stays
///    push_table_clearance_m above the segment's top, so that the palm, ahead of the front
///    finger, passes over the part.

#include <array>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/object_model.hpp"
#include "tableclear/core/pose.hpp"
#include "tableclear/geometry/gripper.hpp"
#include "tableclear/symbolic/state.hpp"

namespace tableclear::geometry {

struct StateOptions {
  GripperParams gripper;
  double grasp_depth_m = 0.0225;  ///< closing point below the top centroid (half finger height)
  /// An object is grasped higher where needed, so that the fingertips stay this far above the
  /// top of its support (else the fingers pinch both) or the table (else they are aimed into it:
  /// a departure from docs/design.md's fixed 2.25 cm below the top, for objects under 4.5 cm tall).
  double support_clearance_m = 0.005;
  double grasp_clearance_m = 0.02;  ///< block_grasp when the open gripper is closer than this
  /// An object is taken to fit the gripper down to closing_m − width_tolerance_m wide. 0 here
  /// (docs/design.md); the loop allows for perception measuring objects a few mm narrower than they
  /// are (pipeline/loop.hpp).
  double width_tolerance_m = 0.0;
  double push_step_m = 0.03;       ///< ρ: translation step when simulating a push
  double push_max_length_m = 0.6;  ///< longer pushes are infeasible
  double pushing_offset_m = 0.05;  ///< gap between the gripper and the object at the pushing pose
  double push_table_clearance_m = 0.005;  ///< fingertips at least this far above the table
  /// Pushes low (issue 32): the fingers' closing point no higher than half the object's height
  /// (docs/design.md: grasp_depth_m below its top), and for an object so tall that the palm's
  /// top would then be below the object's top + push_palm_clearance_m, the gripper leans back
  /// by push_tilt_deg, its fingers' lower front edge against the object just above the table.
  /// Off by default (docs/design.md); the loop turns it on.
  bool low_pushes = false;
  double push_tilt_deg = 30.0;
  double push_palm_clearance_m = 0.01;
  double push_cost_gain = 100.0;            ///< k in ceil(exp(k·(n − d_min)))
  double push_cost_safe_distance_m = 0.05;  ///< n in ceil(exp(k·(n − d_min)))
  double on_min_fraction = 0.1;             ///< see the on rule above
  int on_min_points = 5;                    ///< see the on rule above
  /// When each projection falls inside the other's footprint (a leaning object), the one whose
  /// surface over the overlap is higher by more than this is on the other (see the on rule).
  double on_height_margin_m = 0.01;
  /// Seen from above, what a leaning object hides of its support is not seen, so their
  /// footprints meet without overlapping: an object whose surface is tilted by at least
  /// on_lean_min_tilt_deg and rises to within on_lean_gap_m of another's footprint, not below
  /// that one's top there, rests on it (see the on rule). 0 = off.
  double on_lean_gap_m = 0.02;
  double on_lean_min_tilt_deg = 15.0;
  double table_margin_m = 0.0;  ///< a pushed object must stay this far inside the table
  /// The arm's workspace for pushes (docs/design.md: "a push that would leave the table or the
  /// workspace is infeasible"): no footprint point of a pushed object may end farther than
  /// workspace_radius_m from workspace_center, measured in the table plane. Default: unbounded.
  /// The loop sets it from the arm (pipeline/loop.hpp), because an object pushed to the edge of
  /// the reach takes its neighbours beyond it.
  Eigen::Vector3d workspace_center = Eigen::Vector3d::Zero();
  double workspace_radius_m = std::numeric_limits<double>::infinity();
  /// ... nor its centroid nearer than this (an arm cannot reach down beside its own base).
  /// Default 0. An
  /// object already outside [min, max] (shoved by a neighbour) may be pushed back towards it:
  /// only a push that takes it further out is infeasible.
  double workspace_min_radius_m = 0.0;
  /// Where the sensor sees: a push is infeasible when a vertex of the pushed object's 3D hull
  /// (its top as well as its base) would end where this returns false. An object pushed out of
  /// the view, or to its edge where perception drops it as seen in part, would be lost to every
  /// later observation. Empty (the default): no constraint. The loop sets it from the camera.
  /// An object already partly outside (shoved there) may be pushed so that no more of its
  /// vertices are outside than now.
  std::function<bool(const Eigen::Vector3d&)> in_view;
  /// An object in the path of a pushed object blocks the push (docs/design.md block_push). false:
  /// only the gripper at the pushing pose can block a push; the pushed object may then shove
  /// others along (the loop's last relaxation rung, for deadlocked clutter).
  bool path_blocks_push = true;
  /// Also the closed gripper swept along its travel blocks a push. The thesis (and docs/design.md)
  /// check the gripper at the pushing pose only, to stay permissive; in simulation the gripper's
  /// path then often shoves neighbours along. Off by default (docs/design.md); the loop turns it on
  /// for its strictest rungs.
  bool gripper_path_blocks_push = false;
  /// An object that fits the gripper along its principal axis too (a standing cylinder, a short
  /// box) may also be grasped turned a quarter, fingers closing along axis1; that grasp is used
  /// when fewer neighbours block it (block_grasp) than the grasp across axis2 docs/design.md fixes,
  /// and when the object is too narrow across axis2 to be grasped that way at all.
  /// Two touching objects, each blocking the other's grasp across, are often free the other way.
  /// Off by default (docs/design.md); the loop turns it on.
  bool turned_grasps = false;
  /// Grasp candidates (issue 32): > 0 and with turned_grasps, an object's grasp is chosen among
  /// top-down grasps every this many degrees of yaw over half a turn (0° across axis2, 90°
  /// across axis1), each checked with the open gripper's finger and palm boxes against the
  /// neighbours: the one blocked by the fewest neighbours is taken (then one across a principal
  /// axis, then the one farthest from its neighbours, then the least turned). block_grasp(B, A)
  /// names the blockers of that candidate only, so a grasp that one candidate leaves free is
  /// free. 0 (the default, docs/design.md): the grasp across axis2 and, with turned_grasps, the
  /// quarter turn. The loop sets 15.
  double grasp_yaw_step_deg = 0.0;
  /// A candidate between the principal axes fits only when the object is at least this much
  /// narrower than the opening across it: its fingers meet corners, not faces, and perception
  /// sees objects a few mm narrower than they are.
  double grasp_yaw_width_margin_m = 0.01;
  /// Depth candidates (issue 32, "at depths the fingers allow"): > 0 and with turned_grasps,
  /// each yaw candidate is also tried with its closing point this much higher, twice as much,
  /// and so on, as long as the fingers still cover grasp_min_finger_overlap_m of the object's
  /// height: over a neighbour lower than the object, the fingers of a shallower grasp pass above
  /// it. A deeper candidate is preferred on a tie (after the number of blockers and the principal
  /// axes). 0 (the default, docs/design.md): grasp_depth_m only (and the loop's:
  /// LoopOptions::grasp_raise_step_m says why).
  double grasp_raise_step_m = 0.0;
  /// The least height of the object the fingers must cover for a raised candidate: 2.5 cm, more
  /// than half the finger's 4.5 cm closing region.
  double grasp_min_finger_overlap_m = 0.025;
  /// Objects whose bounding circles on the table come within this of the grasped object's are
  /// its neighbours for the lift (GraspInfo::rise_to_clear_m).
  double lift_neighbour_m = 0.10;
  /// Ambiguous segments and their singulation push (see above). Off by default: docs/design.md's
  /// state has neither; the loop turns it on (LoopOptions::max_singulations).
  bool singulation = false;
  /// A segment is ambiguous when both its box extents exceed the gripper opening by more.
  double ambiguous_width_margin_m = 0.0;
  /// The singulation pushes the end part this much beyond the segment's width across.
  double singulation_margin_m = 0.04;
  /// The end part: this fraction of the segment's length along axis1, in (0, 0.5].
  double singulation_end_fraction = 1.0 / 3.0;
  /// Throws InvalidArgument naming the first bad field.
  void validate() const;
};

/// Why a push (or a singulation push) is infeasible.
/// kRepeatsACycle and kNotAllowed are never set by generateState: the loop sets them through
/// markPushInfeasible — kRepeatsACycle on a push that, from the same view, led back to that view
/// before (LoopOptions::revisit_tolerance_m), kNotAllowed on every push when the strategy
/// allows none (grasp-only). kBlocked (the gripper or the moved part hits another object) is a
/// singulation's only; kTooManySingulations is set by the loop through dropAmbiguity.
/// kNoDisplacement: the object is graspable where it is (nothing blocks its grasp, it is in the
/// workspace), so the push "until graspable" would be 0 m long — a push that moves nothing is not
/// an action (issue 32: zero-length pushes were planned for their symbolic effect alone, deleting
/// the object's ik_unfeasible flags while the object stayed where the arm could not take it).
/// kMissedBefore: set by the loop on the push that was just made and missed (MissedPush).
enum class PushStatus {
  kFeasible,
  kGripperDoesNotFit,
  kTooLong,
  kLeavesTable,
  kLeavesWorkspace,
  kLeavesView,
  kRepeatsACycle,
  kNotAllowed,
  kBlocked,
  kTooManySingulations,
  kNoDisplacement,
  kMissedBefore
};
const char* pushStatusName(PushStatus status);

struct GraspInfo {
  Pose pose = Pose::Identity();  ///< gripper frame (gripper.hpp) at the grasp, scene frame
  double width_m = 0.0;          ///< object width across the fingers (box extent along axis2)
  bool turned = false;  ///< fingers close along axis1 instead (StateOptions::turned_grasps)
  bool fits = false;    ///< width in [closing, opening]
  /// The candidate's yaw about the approach, from the grasp across axis2, in (−90°, 90°]
  /// (StateOptions::grasp_yaw_step_deg; 90 = turned).
  double yaw_deg = 0.0;
  int candidates = 1;  ///< how many fitting candidates were weighed (1: the first was free)
  /// How much higher than grasp_depth_m the closing point is (a depth candidate,
  /// StateOptions::grasp_raise_step_m; 0 for the standard depth).
  double raise_m = 0.0;
  /// The open gripper's distance to the nearest object other than its supports, capped at
  /// push_cost_safe_distance_m (0 when one is in the way).
  double clearance_m = 0.0;
  /// How far the object must rise for its lowest point to clear the highest point of every
  /// other object within StateOptions::lift_neighbour_m of it (0 when none is higher): the
  /// grasp's lift (WaypointOptions::graspLift) is planned from it. Farther objects are the
  /// carry's to avoid, which is planned with the object attached.
  double rise_to_clear_m = 0.0;
};

struct PushInfo {
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< unit, on the table
  PushStatus status = PushStatus::kFeasible;
  double length_m =
      0.0;       ///< translation until graspable and in the workspace (a multiple of push_step_m)
  int cost = 1;  ///< see the cost rule above
  double clearance_m = 0.0;              ///< d_min used for the cost
  Pose pushing_pose = Pose::Identity();  ///< closed gripper where the push starts
  /// Where the push ends: pushing_pose moved by length_m + pushing_offset_m along direction
  /// (the gripper starts pushing_offset_m short of the object, which then travels length_m).
  Pose final_pose = Pose::Identity();
  bool feasible() const { return status == PushStatus::kFeasible; }
};

/// The singulation push of an ambiguous object (see above).
struct SingulationInfo {
  /// Direction (±axis2), length (the part's travel), poses (fingers in line with the push),
  /// clearance, cost and status; pushWaypoints gives its five waypoints.
  PushInfo push;
  /// The end of axis1 whose part is pushed: +1 or −1 (0 when no candidate could be modelled).
  int end = 0;
  /// The end part's centroid before the push (scene frame): where the object pushed is.
  Eigen::Vector3d part_centroid = Eigen::Vector3d::Zero();
  bool feasible() const { return push.feasible(); }
};

struct ObjectState {
  GraspInfo grasp;
  std::array<PushInfo, symbolic::kNumDirections> pushes;
  bool ambiguous = false;  ///< see above; then `singulation` is set
  SingulationInfo singulation;
};

struct StateTimings {
  double on_ms = 0.0;
  double block_grasp_ms = 0.0;
  double block_push_ms = 0.0;
  double total_ms = 0.0;  ///< the three above plus setup (hull shapes, poses)
};

struct StateResult {
  symbolic::State state;             ///< objects named and ordered as the models
  std::vector<ObjectState> objects;  ///< per model: poses, lengths, costs
  StateTimings timings;
};

/// Both box extents of `model` above the gripper's opening + ambiguous_width_margin_m: no single
/// object the gripper could take (the size part of the ambiguous rule above; the loop's
/// look-again asks it too).
bool widerThanTheGripper(const ObjectModel& model, const StateOptions& options);

/// Unit push direction d (0..3) of a model: dir1 = +axis1, dir2 = −axis1, dir3 = +axis2,
/// dir4 = −axis2.
Eigen::Vector3d pushDirection(const ObjectModel& model, symbolic::DirectionId d);

/// The grasp of a model (docs/design.md): approach down the table normal, closing across axis2
/// (across the principal axis), closing point grasp_depth_m below the top centroid. With
/// StateOptions::turned_grasps, an object too narrow that way that fits the gripper across axis1
/// is grasped turned a quarter instead (GraspInfo::turned).
GraspInfo graspFor(const ObjectModel& model, const TablePlane& table, const StateOptions& options);

/// Marks push `dir` of object `object` infeasible with `status` (not kFeasible): the one place
/// that does so after generateState, so that the geometric view (PushInfo::status, length 0)
/// and the symbolic one (State::push_feasible, the push's block_push facts dropped) agree.
/// \throws InvalidArgument for an index out of range or status kFeasible.
void markPushInfeasible(StateResult& result, std::size_t object, std::size_t dir,
                        PushStatus status);

/// Marks the singulation of object `object` infeasible with `status` (not kFeasible), in the
/// geometric view and the symbolic one (singulate_feasible false, cost 1); the object stays
/// ambiguous. \throws InvalidArgument for an index out of range, an object that is not
/// ambiguous, or status kFeasible.
void markSingulationInfeasible(StateResult& result, std::size_t object, PushStatus status);

/// Takes ambiguous object `object` for one object after all (the loop, after
/// LoopOptions::max_singulations singulations at its place): not ambiguous, no singulation
/// (status kTooManySingulations), its grasp as GraspInfo::fits says (so it does not fit).
/// \throws InvalidArgument for an index out of range or an object that is not ambiguous.
void dropAmbiguity(StateResult& result, std::size_t object);

/// Computes the full state. Deterministic; no allocation-heavy work beyond the hull shapes.
/// \throws InvalidArgument if options are invalid or two models share a name.
StateResult generateState(const std::vector<ObjectModel>& models, const TablePlane& table,
                          const StateOptions& options = {});

}  // namespace tableclear::geometry
