#pragma once
/// \file records.hpp
/// What the loop writes down: per-stage times, one record per iteration (a line of
/// trace.jsonl) and the run's result.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/object_model.hpp"
#include "tableclear/core/perception_status.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/geometry/waypoints.hpp"
#include "tableclear/pipeline/action_check.hpp"
#include "tableclear/pipeline/environment.hpp"
#include "tableclear/pipeline/lookahead.hpp"
#include "tableclear/pipeline/loop_options.hpp"
#include "tableclear/symbolic/backtracking.hpp"
#include "tableclear/symbolic/planner.hpp"

namespace tableclear::pipeline {

/// Free-space path planning of the reachability checks (reach::MotionOptions::plan_paths).
struct MotionStats {
  int paths_planned = 0;
  int path_failures = 0;
  std::vector<double> path_ms;  ///< each planner call's time
  /// The time of those calls (a part of StageTimes::reachability_ms).
  double totalMs() const;
  MotionStats& operator+=(const MotionStats& o);
};

struct StageTimes {
  double observe_ms = 0.0;       ///< rendering / capturing the depth image
  double perception_ms = 0.0;    ///< depth image → object models
  double state_ms = 0.0;         ///< facts, push lengths and costs (all rungs tried)
  double planning_ms = 0.0;      ///< planner calls, without IK
  double reachability_ms = 0.0;  ///< IK (and motion planning) of the actions the planner proposed
  /// The lookahead (LoopOptions::lookahead): push rollouts, predicted states and their plans;
  /// and the tight grasps' rollouts (LoopOptions::grasp_rollouts).
  double prediction_ms = 0.0;
  /// Of reachability_ms: the free-segment path planner's calls (reach::MotionOptions::plan_paths).
  double motion_planning_ms = 0.0;
  double execution_ms = 0.0;     ///< wall time of executing the action (simulation)
  double execution_sim_s = 0.0;  ///< simulated time of the action
  /// perception + state + planning + reachability: the time to decide on an action.
  double decisionMs() const {
    return perception_ms + state_ms + planning_ms + reachability_ms + prediction_ms;
  }
  StageTimes& operator+=(const StageTimes& o);
};

/// Everything one iteration saw, decided and did (one line of trace.jsonl).
/// The auxiliary "look again" of an iteration (LoopOptions::look_again): a second view fused
/// with the first before segmenting, because the first showed a segment that may be several
/// objects.
struct LookAgain {
  bool taken = false;
  std::size_t objects_before = 0;    ///< in the first view alone
  std::size_t ambiguous_before = 0;  ///< of them, wider than the gripper opens
  std::size_t objects_after = 0;     ///< in the fused views (the ones planned on)
  std::size_t ambiguous_after = 0;
  std::size_t points = 0;  ///< finite depth pixels of the second view
  double ms = 0.0;         ///< observing and perceiving again
};

/// A push that moved its object less than LoopOptions::missed_push_fraction of its planned
/// length, as the next view shows (issue 32). Its push (that object, directions within 25°) is
/// barred from that view's plan: a missed push is never repeated unchanged.
struct MissedPush {
  int iteration = 0;        ///< the push's iteration
  std::string action;       ///< as planned then, e.g. "(push o1 dir2)"
  double planned_m = 0.0;   ///< its planned length
  double moved_m = 0.0;     ///< the object's centroid displacement along the push direction
  double sideways_m = 0.0;  ///< ... and across it
  /// "toppled" (its centroid dropped), "slipped" (it went more sideways than along), "blocked"
  /// (it, or another object, moved but not along the push), "no_contact" (nothing moved); or
  /// "shoved_along": it moved its length, but a neighbour moved with it, so it did not move
  /// away from that one (barred like a cycle's push: released when nothing else is actionable).
  std::string why;
};

/// A tight grasp rolled out (LoopOptions::grasp_rollouts, issue 32): the object, its
/// blockers at the rung's clearance, what the rollouts said and whether the grasp was taken.
struct GraspCheck {
  std::string object;                 ///< perceived name
  std::vector<std::string> blockers;  ///< block_grasp(B, object) at the rung
  double clearance_m = 0.0;           ///< the open gripper's, to the nearest neighbour
  GraspPrediction prediction;
  bool unblocked = false;  ///< clean enough: its block_grasp facts dropped
};

struct IterationRecord {
  int iteration = 0;                ///< from 1
  std::size_t observed_points = 0;  ///< finite depth pixels
  LookAgain look_again;
  /// How the first action was chosen on predicted push outcomes (LoopOptions::lookahead).
  Lookahead lookahead;
  /// The tight grasps rolled out at the rung used (LoopOptions::grasp_rollouts), and whether
  /// each was taken: its block_grasp facts dropped.
  std::vector<GraspCheck> grasp_checks;
  PerceptionStatus perception_status = PerceptionStatus::kOk;
  std::vector<ObjectModel> objects;  ///< perceived, named o0, o1, … (or ground-truth names)
  symbolic::State
      state;  ///< facts at the rung used, with the ik flags learned and the goal reduced
  /// Per object (as `objects`), at the rung used: grasp width and fit, push statuses and lengths.
  std::vector<geometry::ObjectState> geometry;
  double grasp_clearance_m = 0.0;         ///< the rung used: its grasp clearance
  bool path_blocks_push = true;           ///< and whether objects in a push's path block it
  bool gripper_path_blocks_push = false;  ///< and whether the gripper's swept path does
  int rung = 0;                           ///< its index in the ladder
  symbolic::PlanResult plan;              ///< the accepted plan (empty when nothing to do)
  std::vector<symbolic::Backtrack> backtracks;
  std::vector<std::string> dropped_from_goal;  ///< perceived names
  /// Earlier iterations whose view this one repeats (LoopOptions::revisit_tolerance_m), and the
  /// pushes barred for it, e.g. "(push o1 dir2)".
  std::vector<int> revisits;
  std::vector<std::string> barred_pushes;
  /// Nothing was actionable with those pushes barred, so they were allowed again.
  bool barred_pushes_released = false;
  std::optional<MissedPush> missed_push;      ///< the last iteration's push, when it was missed
  std::optional<symbolic::Action> action;     ///< what was executed
  std::string action_text;                    ///< e.g. "(push o1 dir2)"
  std::vector<geometry::Waypoint> waypoints;  ///< of the executed action
  std::vector<Eigen::VectorXd> joints;        ///< IK solutions of those waypoints
  /// The executed motion (when planned): free paths and contact segments, in order.
  std::vector<MotionSegment> segments;
  MotionStats motion;  ///< path planning of every action checked in this iteration
  ExecutionReport outcome;
  /// Observations that perception failed on (no table) before the one planned on
  /// (LoopOptions::perception_retries): the loop looked again.
  int perception_retries = 0;
  /// Table registration (LoopOptions::table_height_m): the correction of the reported camera
  /// pose that put the perceived table onto the known one, when this iteration changed it.
  struct TableRegistration {
    bool applied = false;
    double tilt_deg = 0.0;  ///< between the perceived and the known table normal
    double offset_m = 0.0;  ///< the perceived table's height above the known one, at the pivot
  };
  TableRegistration table_registration;
  /// The faults injected during this iteration, in order (faults.hpp: "dropped_frame" per
  /// dropped observation, "ik_timeout" per timed-out reachability query, and the action's own
  /// "grasp_slip" / "push_stall"). Empty without fault injection.
  std::vector<std::string> faults;
  StageTimes times;
};

struct RunResult {
  StopReason stop = StopReason::kCleared;
  /// The table holds no object (stop kCleared): objects that fell to the floor count as gone.
  bool cleared = false;
  /// The strict outcome (issue 18): cleared, and every object that left the table reached
  /// the bin — none is on the floor (on_floor empty). What a user calls a cleared table.
  bool success = false;
  int iterations = 0;
  int actions = 0;
  int pushes = 0;
  int singulations = 0;           ///< singulation pushes (issue 17), not counted in `pushes`
  int missed_pushes = 0;          ///< pushes the next view found missed (MissedPush)
  int looks_again = 0;            ///< iterations that looked again (LoopOptions::look_again)
  int pushes_predicted = 0;       ///< pushes rolled out by the lookahead, all iterations
  int rollouts = 0;               ///< simulated pushes of those, and of the grasps checked
  int grasps_checked = 0;         ///< tight grasps rolled out (LoopOptions::grasp_rollouts)
  int grasps_unblocked = 0;       ///< of those, taken as clean: their blockers dropped
  int first_actions_changed = 0;  ///< iterations whose first action the lookahead changed
  int grasps = 0;
  int failed_grasps = 0;  ///< grasps after which the object was not in the bin
  int backtracks = 0;
  std::vector<std::string> removed;         ///< environment names, in order
  std::vector<std::string> fell_off_table;  ///< environment names: every object that fell
  /// Of those, the ones that did not reach the bin afterwards (set when the loop stops).
  std::vector<std::string> on_floor;
  std::vector<std::string>
      dropped_from_goal;  ///< at the last iteration that planned (perceived names)
  std::vector<IterationRecord> records;
  /// Perception's one-line summary of the observation that stopped the loop (what it kept and
  /// what it dropped, and why): the first thing to read when objects remain that it did not see.
  std::string final_perception;
  StageTimes times;                ///< sums over all iterations
  MotionStats motion;              ///< sums over all iterations
  int unplanned_arm_contacts = 0;  ///< ExecutionReport::Arm::contacts, all actions
  double arm_motion_s = 0.0;       ///< ExecutionReport::Arm::motion_s, all actions
  bool arm = false;                ///< some action was executed by an arm
  /// How often each injected fault fired (faults.hpp names), all iterations, including the
  /// dropped frames of an iteration that stopped.
  std::map<std::string, int> faults;
};

}  // namespace tableclear::pipeline
