#pragma once
/// \file loop_options.hpp
/// How the closed loop decides (loop.hpp): perception source, strategy, the relaxation ladder,
/// the stall and cycle rules, limits — one struct with documented defaults, the one place
/// LoopOptions come from (the CLI and the experiment harness start from its defaults). The
/// backends' own options (point-cloud perception, IK and motion planning, physics rollouts) are
/// theirs: StandardLoopOptions (standard_backends.hpp) adds them for the standard backends.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/geometry/waypoints.hpp"
#include "tableclear/pipeline/lookahead.hpp"
#include "tableclear/symbolic/backtracking.hpp"

namespace tableclear::pipeline {

enum class PerceptionSource {
  kPointCloud,   ///< segment the observed depth image (Backends::perceiver): the real system
  kGroundTruth,  ///< model the environment's ground truth from above (perfect perception)
};

/// How the loop chooses its action (thesis §7): the optimal planner with backtracking (ours);
/// the same planner with every push removed; or the reactive baseline of pipeline/reactive.hpp
/// (one target at a time, after Dogar & Srinivasa). All three share perception, state
/// generation, the relaxation ladder, the reachability oracle and execution.
enum class Strategy { kPlanner, kGraspOnly, kReactive };
/// "planner", "grasp-only", "reactive".
const char* strategyName(Strategy strategy);
/// The strategy named `name` (as strategyName writes it). 	hrows InvalidArgument
/// otherwise.
Strategy strategyFromName(const std::string& name);

enum class StopReason {
  kCleared,
  kMaxIterations,
  kNoProgress,
  kNothingActionable,
  kPerceptionFailed,
  kCancelled,
  kStepDeadline
};
/// "cleared", "max_iterations", "no_progress", "nothing_actionable", "perception_failed",
/// "cancelled" (the caller's termination condition: Loop::step, runLoop), "step_deadline"
/// (LoopOptions::step_deadline_s).
const char* stopReasonName(StopReason reason);

struct IterationRecord;

/// LoopOptions::max_iterations and no_progress_limit by default (named so that other option
/// structs can start from them without a LoopOptions temporary).
inline constexpr int kDefaultMaxIterations = 40;
inline constexpr int kDefaultNoProgressLimit = 3;

struct LoopOptions {
  PerceptionSource perception_source = PerceptionSource::kPointCloud;
  PerfectPerceptionOptions ground_truth_perception;  ///< with kGroundTruth
  geometry::StateOptions state;  ///< grasp_clearance_m and path_blocks_push come from the ladder
  /// One rung of the relaxation ladder (see the file comment).
  struct Rung {
    double grasp_clearance_m;
    bool path_blocks_push;          ///< StateOptions::path_blocks_push
    bool gripper_path_blocks_push;  ///< StateOptions::gripper_path_blocks_push
  };
  /// Strictest first; each rung more relaxed than the one before. One rung = no relaxation.
  /// The grasp clearances are measured (issue 32, scripts/grasp_clearance_sweep.py,
  /// docs/experiments/grasp-clearance): the WAM's grasp beside a neighbour 2.5 mm from the
  /// open finger left it within 3.2 mm of where it was in every run (5 mm and more: unmoved),
  /// 1 mm moved it up to 10 mm; perception put the neighbour's face up to 2.2 mm farther than
  /// it is. So 7.5 mm between the modelled fingers and the perceived neighbour keeps at least
  /// 5 mm, and the loosest rung's 5 mm at least 2.5 mm. The 2 cm of before blocked grasps the
  /// arm takes cleanly, and the plan pushed first.
  std::vector<Rung> ladder = {{0.0075, true, true},
                              {0.0075, true, false},
                              {0.006, true, false},
                              {0.005, true, false},
                              {0.005, false, false}};
  symbolic::BacktrackingOptions planning;
  /// The gripper poses of an action (geometry::actionWaypoints): what the environment executes
  /// and the action checker checks (ActionCheckRequest::waypoints).
  geometry::WaypointOptions waypoints;
  Strategy strategy = Strategy::kPlanner;
  /// false: no push exists (every push marked infeasible), whatever the strategy; with kPlanner
  /// that is kGraspOnly. Kept for callers that predate `strategy`.
  bool allow_pushes = true;
  /// Seeds the reactive strategy's tie-breaking; iteration k uses a seed derived from (seed, k),
  /// so runs repeat for a seed. The other strategies are deterministic without it.
  std::uint32_t seed = 1;
  /// Pushes must keep the pushed object within this distance of the arm's first joint axis, in
  /// the table plane (StateOptions::workspace_radius_m); 0 = unbounded. 0.75 m keeps pushed
  /// objects — and the neighbours they shove — where the WAM can still grasp them from above
  /// (its wrist reaches about 0.85 m from the shoulder).
  double push_workspace_radius_m = 0.75;
  /// ... and no nearer than this (StateOptions::workspace_min_radius_m): the WAM cannot grasp
  /// from above within about 0.3 m of its first joint axis. 0 = unbounded.
  double push_workspace_min_radius_m = 0.33;
  /// Pushes must leave the pushed object whole in the camera's image, at least this many pixels
  /// inside its border (StateOptions::in_view, checked at every vertex of the object's hull, top
  /// and base): perception drops an object cut by the image border (PerceptionOptions::
  /// image_border_px, 8 px), and one that is not seen is never cleared. The 12 px beyond that
  /// allow for objects sliding past the planned push. Point-cloud perception only; 0 = off.
  int push_view_border_px = 20;
  /// Perception drops objects cut by the image border (PerceptionOptions::image_border_px):
  /// seen in part, they are modelled badly. When they are all that is left, true: perceive
  /// again keeping them and act on their partial models (a grasp from above usually still
  /// works, a push may bring them back into view); false: stop as nothing_actionable.
  bool act_on_clipped_objects = true;
  /// Perceived objects come out 3–8 mm narrower than they are (edge pixels are dropped or
  /// noisy; the true edge lies up to one sample spacing, 2.4–2.9 mm at decimation 2, beyond
  /// the outermost point on each side), so the gripper is taken to fit objects down to
  /// closing − this (StateOptions::width_tolerance_m, the larger of the two is used). 8 mm: in
  /// the 20-scene bench, 3 cm boxes were seen 2.2–2.5 cm wide and never grasped at 5 mm.
  double grasp_width_tolerance_m = 0.008;
  /// Objects that fit the gripper both ways may be grasped turned a quarter when that grasp is
  /// blocked by fewer neighbours (StateOptions::turned_grasps; either being true turns it on).
  bool turned_grasps = true;
  /// ... and, with them, at every this many degrees of yaw (StateOptions::grasp_yaw_step_deg,
  /// unless that is set): the least blocked candidate is taken. 0 = the two principal grasps.
  /// 15°: in clutter a grasp a little turned often passes between neighbours that block both
  /// principal ones (issue 32).
  double grasp_yaw_step_deg = 15.0;
  /// ... and at depths every this much shallower (StateOptions::grasp_raise_step_m, unless that
  /// is set): over a lower neighbour the fingers of a shallower grasp pass above it. 0 (the
  /// default) = the standard depth only. Off because the physics disagreed: at 1 cm, thesis
  /// scene simple5_1's 5 cm wooden cylinder, blocked at the standard depth, was taken 2 cm
  /// higher and slipped from the fingers four times (`no_progress`); a shallow grasp needs the
  /// physics check that tight grasps have before it can be the default.
  double grasp_raise_step_m = 0.0;
  /// Pushes low, tall objects with the gripper leaning back (StateOptions::low_pushes; either
  /// being true turns it on): a 25 cm box pushed 2.25 cm below its top toppled or was missed.
  bool low_pushes = true;
  /// A push after which the next view shows its object moved less than this fraction of the
  /// planned length along the push is a missed push (MissedPush): recorded, and that push is
  /// barred from the next plan. 0 = off.
  double missed_push_fraction = 0.5;
  int max_iterations = kDefaultMaxIterations;
  int no_progress_limit = kDefaultNoProgressLimit;
  /// A grasp the environment reports as slipped (ExecutionReport::fault "grasp_slip": the
  /// fingers closed and lifted nothing, or lost the object after the lift) is not an idle
  /// action: the grasp was sound as far as the plan can tell, and the next try may hold. It
  /// counts towards no_progress only after this many slipped grasps in a row (a gripper that
  /// never holds still stops the run). 6: with the default fault spec (slip 0.2) three slips in
  /// a row ended 3 of 20 seven-object runs as no_progress; six in a row happen with p = 6·10⁻⁵.
  int slipped_grasp_limit = 6;
  /// Stall rule: after this many pushes in a row that removed nothing, planning starts one rung
  /// below the rung of the last push (more relaxed, but never the last rung, which lets pushes
  /// shove others), until something is removed. In simulation
  /// two touching objects pushed at one rung can move together, push after push, and the plan
  /// from each new view is the same push back and forth (0 = never).
  int stall_pushes = 3;
  /// Cycle rule: when the objects seen now are where they were seen at an earlier iteration
  /// (same count, each centroid within this distance of one then), the pushes made from that
  /// view led back to it; pushing the same object the same way (directions within 25°) is
  /// then infeasible (PushStatus::kRepeatsACycle). Two touching objects pushed by turns move
  /// together, back and forth; a push that moved nothing is caught the same way. Grasps are
  /// not barred: a grasp that slipped may hold the next time. When nothing at all is
  /// actionable with them barred, they are allowed again. 0 = off.
  double revisit_tolerance_m = 0.02;
  /// The singulation push (issue 17; geometry/state_generator.hpp): a segment wider than the
  /// gripper opens is taken to be several objects seen as one (ambiguous) and may be
  /// singulated — one end pushed away from the rest — instead of stopping as
  /// nothing_actionable. A really big single object would be singulated for ever: after this
  /// many singulations of a segment at its place it is taken for one object (not ambiguous;
  /// geometry::dropAmbiguity), so the stop can be nothing_actionable. 0 = no singulation
  /// (state generation as docs/design.md). Grasp-only (and allow_pushes false) allows none.
  int max_singulations = 2;
  /// The thesis's auxiliary "look again" (§7: "an auxiliary action that allows to grab
  /// another image"): when a perceived segment is wider than the gripper opens (both box
  /// extents above opening_m + ambiguous_width_margin_m: it may be several objects) and the
  /// environment has a second view (Environment::observeAgain), that view is fused with the
  /// first (perception::fuseViews) and the iteration perceives and plans on both. Once per
  /// iteration, before planning; it costs a frame and a perception, and no motion. A
  /// segment the second view cannot split either is then singulated. Point-cloud perception
  /// only.
  bool look_again = true;
  /// A segment is "at the place" of an earlier singulation when its box extents on the table
  /// are each within this of the singulated segment's and its centroid within the
  /// singulation's push length plus this of where that segment was (a single object pushed
  /// whole moves by the push length; two objects split are no longer one such segment).
  double singulation_match_m = 0.03;
  /// The lookahead that chooses the planner's first action on predicted push outcomes (issue
  /// 18; lookahead.hpp), when the loop has an OutcomePredictor. The planner strategy only; the
  /// predictor's seed is combined with `seed` and the iteration (PredictionRequest::seed).
  LookaheadOptions lookahead;
  /// Tight grasps checked by physics (issue 32): at every rung, a grasp that the rung's
  /// clearance blocks although its open gripper does not touch any perceived neighbour (its
  /// GraspInfo::clearance_m at least `min_clearance_m`) is rolled out by the OutcomePredictor
  /// (PushOutcomes::predictGrasp); when at least `min_p_clean` of the rollouts lift the object
  /// and leave every neighbour in place (PredictionOptions::grasp_neighbour_tolerance_m), its
  /// block_grasp facts are dropped and the plan may grasp it instead of pushing first. The
  /// planner strategy only, as the lookahead; the trace lists every grasp checked.
  struct GraspRollouts {
    bool enabled = true;
    /// Not below 1 mm: closer, the rollout's finger starts in the neighbour's inflated
    /// footprint (PredictionOptions::grasp_footprint_inflation_m), and the clearance sweep's
    /// 1 mm grasps moved the neighbour up to 10 mm.
    double min_clearance_m = 0.001;
    double min_p_clean = 1.0;  ///< every rollout clean: a grasp into a neighbour is not undone
  };
  GraspRollouts grasp_rollouts;
  /// Stop rule 4 (`perception_failed`) waits for this many more observations: when
  /// perception finds no table (a dropped or empty frame, a glitch), the loop observes again,
  /// up to this many times in the iteration, and stops only if every one fails. 0: stop at once.
  int perception_retries = 3;
  /// The most wall time one step (Loop::step) may take, s; 0 (the default): no limit. Its
  /// planner, IK, motion planning, rollouts and (simulated) action stop when it passes, and the
  /// loop stops as `step_deadline` (loop.hpp). For a robot that must answer within a cycle, or
  /// a bench that must not hang on one scene. Perception and observing are not cut short: a
  /// step ends at most one perception after its deadline.
  double step_deadline_s = 0.0;
  /// Table registration: the height of the table top in the scene frame, as the robot knows it
  /// (the slab its motions are checked against: z = 0 in a scene file). When set, the loop
  /// compares the table plane perception found with it: a camera pose that is off (a
  /// calibration error, a bumped mount) tilts and shifts the perceived table, and with it every
  /// object and every grasp height — 7 mm too low put every push's fingers into the real table.
  /// A difference above table_registration_min_m / _min_deg (and within _max_m / _max_deg: more
  /// is not a pose error but a wrong plane) is taken for a pose error: the rigid motion that puts
  /// the perceived plane onto the known one, about the perceived table's middle, is composed
  /// onto the reported camera pose, and the frame is perceived again. The correction is kept
  /// for the following frames (LoopMemory::camera_correction) and refined when they still
  /// differ. A plane fixes height and tilt only: an error along the table stays.
  /// nullopt: off (the default; loopOptionsFor sets 0 for point-cloud perception).
  std::optional<double> table_height_m;
  double table_registration_min_m = 0.002;
  double table_registration_min_deg = 0.2;
  double table_registration_max_m = 0.05;
  double table_registration_max_deg = 5.0;
  /// Injected fault (faults.hpp, FaultOptions::ik_timeout_probability): each reachability query
  /// of the planner times out with this probability, seeded by fault_seed, the iteration, the
  /// rung and the query's number. 0 (the default): off.
  double ik_timeout_probability = 0.0;
  /// A reachability query that timed out is asked again this many times before it counts as
  /// "not reachable: IK timed out" (a timeout is no answer; taking it for "unreachable" made
  /// objects unactionable for an iteration). 0: the first timeout is final.
  int ik_timeout_retries = 1;
  std::uint32_t fault_seed = 1;
  /// Called after every iteration (progress lines, trace files). May be empty.
  std::function<void(const IterationRecord&)> on_iteration;
  /// Throws InvalidArgument naming the bad field (the backends validate their own).
  void validate() const;
};

}  // namespace tableclear::pipeline
