#pragma once
/// \file decision.hpp
/// The loop's decision, apart from any environment: from what perception saw and what the loop
/// remembers of earlier iterations, which action to take (or why there is none) — the stop rule,
/// the relaxation ladder, the stall and cycle rules and the strategy switch of loop.hpp, as pure
/// functions. Loop::step() calls them; tests call them on hand-made views and memories.
///
///   stopBeforePlanning(view, table_clear, memory)   → a stop reason, or go on
///   decide(view, memory, robot, options)            → the action (state, plan, IK), or none
///   remember(memory, record, options)                → the memory after the action's outcome

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/object_model.hpp"
#include "tableclear/core/perception_status.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/geometry/waypoints.hpp"
#include "tableclear/kinematics/robot_model.hpp"
#include "tableclear/pipeline/backends.hpp"
#include "tableclear/pipeline/loop_options.hpp"
#include "tableclear/pipeline/records.hpp"
#include "tableclear/symbolic/backtracking.hpp"

namespace tableclear::pipeline {

/// What perception made of one observation: the decision's input.
struct PerceivedView {
  PerceptionStatus status = PerceptionStatus::kOk;
  std::string message;  ///< perception's one-line summary
  TablePlane table;
  std::vector<ObjectModel> objects;  ///< named o0, o1, … (or ground-truth names)
  std::size_t points = 0;            ///< finite depth pixels of the observation
  /// The camera that saw it (pushes must keep objects in its image: LoopOptions::
  /// push_view_border_px). Absent: no view constraint.
  std::optional<CameraIntrinsics> intrinsics;
  Pose camera_to_scene = Pose::Identity();
  /// Where the arm was (Environment::armConfiguration; empty: at home): the motion of the
  /// next action starts there.
  Eigen::VectorXd arm_q;
};

/// What the loop remembers between iterations — all the state its rules read. Starts empty.
struct LoopMemory {
  /// The number of the iteration being decided (from 1): Loop::step sets it before deciding.
  int iteration = 0;
  int idle_actions = 0;        ///< consecutive executed actions that changed nothing
  int slipped_grasps = 0;      ///< consecutive grasps reported slipped (not idle actions)
  int stalled_pushes = 0;      ///< consecutive pushes that removed nothing (stall rule)
  std::size_t first_rung = 0;  ///< raised by the stall rule, reset when something is removed
  /// A view from which a push was made (cycle rule): the object centroids seen then, the
  /// pushed object (index into them) and its push direction.
  struct PushedView {
    int iteration = 0;
    std::vector<Eigen::Vector3d> centroids;
    std::size_t object = 0;
    Eigen::Vector3d direction = Eigen::Vector3d::Zero();
    double length_m = 0.0;  ///< the push's planned length
    std::string action;     ///< its text, e.g. "(push o1 dir2)"
  };
  std::vector<PushedView> pushed_views;  ///< in iteration order
  /// A segment singulated (LoopOptions::max_singulations): where it was, its box extents on
  /// the table (sorted, larger first), the push length, and the singulations at its place so
  /// far, this one included.
  struct Singulation {
    int iteration = 0;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    Eigen::Vector2d extents = Eigen::Vector2d::Zero();
    double length_m = 0.0;
    int count = 1;
  };
  std::vector<Singulation> singulations;  ///< in iteration order
  /// Table registration (LoopOptions::table_height_m): composed onto every reported camera
  /// pose before perceiving. Identity until the perceived table first differed from the known.
  Pose camera_correction = Pose::Identity();
};

/// What decide() chose, with everything the trace records about how.
struct Decision {
  /// The plan accepted at the rung used (kSolved with a non-empty plan when there is an
  /// action), the ik flags learned and the reduced goal.
  symbolic::BacktrackingResult planned;
  geometry::StateResult state;                  ///< state generation at the rung used
  int rung = 0;                                 ///< index into LoopOptions::ladder
  std::vector<symbolic::Backtrack> backtracks;  ///< over every rung tried
  std::vector<int> revisits;                   ///< cycle rule: earlier iterations this view repeats
  std::vector<std::string> barred_pushes;      ///< and the pushes barred for it
  bool barred_pushes_released = false;         ///< nothing was actionable with them barred
  std::optional<MissedPush> missed_push;       ///< the last iteration's push, when missed
  std::vector<std::string> dropped_from_goal;  ///< perceived names, sorted
  /// The action to execute (the plan's first), its waypoints and the IK solutions for them.
  /// For a push only the five push waypoints (the grasp at the new pose was checked, not done);
  /// a singulation has just its five.
  std::optional<symbolic::Action> action;
  std::string action_text;
  std::vector<geometry::Waypoint> waypoints;
  std::vector<Eigen::VectorXd> joints;
  /// The IK solutions the oracle found for every waypoint it checked (before the cut above).
  std::vector<Eigen::VectorXd> checked_joints;
  double state_ms = 0.0;         ///< all rungs tried
  double planning_ms = 0.0;      ///< planner calls, without IK
  double reachability_ms = 0.0;  ///< IK (and motion planning) of the proposed actions
  /// The reachability check's answer for `action` (its motion segments when planned).
  ActionReach motion;
  /// Free-segment path planning over every action proposed (all rungs tried).
  MotionStats motion_stats;
  /// The lookahead on predicted push outcomes (LoopOptions::lookahead), when it ran: it may
  /// have replaced the plan's first action (then `planned.result.plan` starts with its choice,
  /// followed by the symbolic plan from there).
  Lookahead lookahead;
  /// The tight grasps rolled out at the rung used (LoopOptions::grasp_rollouts), and the time
  /// all rungs' rollouts took (ms; not in state_ms).
  std::vector<GraspCheck> grasp_checks;
  double grasp_check_ms = 0.0;
  /// Reachability queries answered "IK timed out" by the injected fault
  /// (LoopOptions::ik_timeout_probability), all rungs tried.
  int ik_timeouts = 0;
};

/// Stop rule, part 1 (loop.hpp), before planning: cleared, the iteration limit, no progress,
/// no table seen, or nothing seen while ground truth has objects. `table_clear` is ground truth's
/// word where the environment has it, else the view's (a table seen with no object on it).
std::optional<StopReason> stopBeforePlanning(const PerceivedView& view, bool table_clear,
                                             const LoopMemory& memory, const LoopOptions& options);

/// The state options every rung shares for this view: the width tolerance, turned grasps, the
/// workspace ring around `robot`'s shoulder and the camera's image (LoopOptions).
geometry::StateOptions viewStateOptions(const PerceivedView& view,
                                        const kinematics::RobotModel& robot,
                                        const LoopOptions& options);

/// Whether a point (scene frame) projects into the view's image at least `border_px` inside its
/// border; empty (no constraint) without the view's camera.
std::function<bool(const Eigen::Vector3d&)> inView(const PerceivedView& view, int border_px);

/// The decision of one iteration: state generation and planning down the relaxation ladder from
/// the stall rule's rung, with the cycle rule's pushes barred (released when nothing at all is
/// actionable with them), the strategy's planner, the reach of the proposed actions asked of
/// `backends.checker` (required) from where the arm is, and the lookahead on
/// `backends.predictor`'s predictions (when there is one and LoopOptions::lookahead is on).
/// `robot` places the push workspace ring (its shoulder). Deterministic when the backends are: a
/// function of its arguments (its times aside).
/// \throws InvalidArgument without a checker.
Decision decide(const PerceivedView& view, const LoopMemory& memory,
                const kinematics::RobotModel& robot, const LoopOptions& options,
                const Backends& backends);

/// The memory after an executed iteration `record` (its action and outcome): idle actions, the
/// stall rule's rung, the cycle rule's views.
void remember(LoopMemory& memory, const IterationRecord& record, const LoopOptions& options);

/// The singulations made so far at the place of `segment` (LoopOptions::singulation_match_m):
/// the largest count of the remembered singulations it matches, 0 for none.
int singulationsAt(const LoopMemory& memory, const ObjectModel& segment,
                   const LoopOptions& options);

/// For each object of `now`, the index of the object of `then` within `tolerance_m` of it, one
/// to one (nearest first); empty unless every object of both views is matched.
std::vector<std::size_t> matchViews(const std::vector<Eigen::Vector3d>& now,
                                    const std::vector<Eigen::Vector3d>& then, double tolerance_m);

}  // namespace tableclear::pipeline
