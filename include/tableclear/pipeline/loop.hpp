#pragma once
/// \file loop.hpp
/// The closed loop of the thesis (Algorithm 1): observe → perceive → state → plan → reach →
/// execute the first action → observe again, until the table is clear or nothing more can be
/// done. The loop owns no robot and no simulator: it acts through an Environment (the MuJoCo
/// world in sim_environment.hpp, a real arm elsewhere).
///
/// Stop rule, checked in this order at the start of every iteration:
///   1. `cleared`          — the observation shows no object on the table (with ground truth:
///                           no object is left on the table);
///   2. `max_iterations`   — LoopOptions::max_iterations iterations have run;
///   3. `no_progress`      — the last LoopOptions::no_progress_limit executed actions moved and
///                           removed nothing (pushes that move but remove nothing escalate the
///                           relaxation ladder instead: LoopOptions::stall_pushes);
/// and after planning:
///   4. `nothing_actionable` — even at the most relaxed rung of the clearance ladder the plan
///                           is empty while objects remain (every one unreachable or deadlocked);
///   5. `perception_failed`  — no table was found in the observation.
///
/// Relaxation ladder. State generation is conservative: the open gripper must stay 2 cm from
/// every other object (DESIGN.md block_grasp) and a push is blocked by anything in the pushed
/// object's path. In dense clutter that makes every object block another — a deadlock in which
/// no plan exists at all (thesis scene simple5_1 is one, and pushes in simulation often make
/// new ones). When, and only when, the plan at one rung is empty while objects remain, the
/// state is generated again at the next rung. Default: first pushes are also blocked by
/// anything the closed gripper's path sweeps (stricter than DESIGN.md, which checks the pushing
/// pose only — in simulation the gripper's path otherwise shoves neighbours along, often out of
/// reach); then DESIGN.md's facts; then grasp clearance 1 cm and 5 mm; last, pushes allowed to
/// shove other objects along (only the gripper at the pushing pose blocks a push). The thesis relaxes its collision model the same way for the gripper's path
/// (§4.4.4: "some collisions must be permitted otherwise the task would be likely
/// unsolvable"); physics then tells whether the relaxed action worked, and the next
/// observation absorbs the outcome.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/core/scene.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/geometry/waypoints.hpp"
#include "tableclear/kinematics/robot_model.hpp"
#include "tableclear/perception/perceive.hpp"
#include "tableclear/reach/reachability.hpp"
#include "tableclear/symbolic/backtracking.hpp"

namespace tableclear::pipeline {

/// What executing one action did, as the environment saw it. Names are the environment's
/// (ground-truth scene names in simulation).
struct ExecutionReport {
  bool completed = true;               ///< the gripper followed every waypoint
  bool grasp_succeeded = false;        ///< a grasp whose object ended in the bin
  std::vector<std::string> moved;      ///< objects that moved more than 1 cm
  std::vector<std::string> removed;    ///< objects that ended in the bin during this action
  std::vector<std::string> fell_off_table;  ///< objects that left the table, not into the bin
  /// Where the objects still on the table are after the action (environments with ground
  /// truth only; empty otherwise): for reading failures from the trace.
  struct TruePose {
    std::string name;
    Eigen::Vector3d xyz = Eigen::Vector3d::Zero();  ///< scene frame
    double tilt_deg = 0.0;  ///< between the object's z axis and the table normal (toppled objects)
  };
  std::vector<TruePose> on_table_after;
  double sim_s = 0.0;                  ///< simulated time the action took
  double wall_ms = 0.0;                ///< wall time of simulating it
  std::string message;
  /// True when the world changed: something moved or was removed.
  bool progress() const { return !moved.empty() || !removed.empty() || !fell_off_table.empty(); }
};

/// The world the loop acts on.
class Environment {
 public:
  virtual ~Environment() = default;
  /// A depth image of the table now (camera_to_scene set), the arm out of view.
  virtual DepthFrame observe() = 0;
  /// The objects still on the table, from ground truth (a simulator knows it; a real robot
  /// returns nullopt). Used for the `ground_truth` perception source and for the stop rule.
  virtual std::optional<Scene> groundTruth() const { return std::nullopt; }
  /// Executes `action` on the perceived object `target` through `waypoints` (gripper poses,
  /// scene frame; for a push the five push waypoints only). `joints` are the arm
  /// configurations IK found for them.
  virtual ExecutionReport execute(const symbolic::Action& action, const ObjectModel& target,
                                  const std::vector<geometry::Waypoint>& waypoints,
                                  const std::vector<Eigen::VectorXd>& joints) = 0;
};

enum class PerceptionSource {
  kPointCloud,   ///< segment the observed depth image (perception module): the real system
  kGroundTruth,  ///< model the environment's ground truth from above (perfect perception)
};

/// How the loop chooses its action (thesis §7): the optimal planner with backtracking (ours);
/// the same planner with every push removed; or the reactive baseline of pipeline/reactive.hpp
/// (one target at a time, after Dogar & Srinivasa). All three share perception, state
/// generation, the relaxation ladder, the reachability oracle and execution.
enum class Strategy { kPlanner, kGraspOnly, kReactive };
/// "planner", "grasp-only", "reactive".
const char* strategyName(Strategy strategy);
/// The strategy named `name` (as strategyName writes it). 	hrows std::invalid_argument otherwise.
Strategy strategyFromName(const std::string& name);

enum class StopReason { kCleared, kMaxIterations, kNoProgress, kNothingActionable, kPerceptionFailed };
/// "cleared", "max_iterations", "no_progress", "nothing_actionable", "perception_failed".
const char* stopReasonName(StopReason reason);

struct IterationRecord;

struct LoopOptions {
  PerceptionSource perception_source = PerceptionSource::kPointCloud;
  perception::PerceptionOptions perception;
  PerfectPerceptionOptions ground_truth_perception;  ///< with kGroundTruth
  geometry::StateOptions state;  ///< grasp_clearance_m and path_blocks_push come from the ladder
  /// One rung of the relaxation ladder (see the file comment).
  struct Rung {
    double grasp_clearance_m;
    bool path_blocks_push;          ///< StateOptions::path_blocks_push
    bool gripper_path_blocks_push;  ///< StateOptions::gripper_path_blocks_push
  };
  /// Strictest first; each rung more relaxed than the one before. One rung = no relaxation.
  std::vector<Rung> ladder = {{0.02, true, true},  {0.02, true, false}, {0.01, true, false},
                              {0.005, true, false}, {0.005, false, false}};
  symbolic::BacktrackingOptions planning;
  reach::ReachOptions reach;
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
  int max_iterations = 40;
  int no_progress_limit = 3;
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
  /// Called after every iteration (progress lines, trace files). May be empty.
  std::function<void(const IterationRecord&)> on_iteration;
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

struct StageTimes {
  double observe_ms = 0.0;       ///< rendering / capturing the depth image
  double perception_ms = 0.0;    ///< depth image → object models
  double state_ms = 0.0;         ///< facts, push lengths and costs (all rungs tried)
  double planning_ms = 0.0;      ///< planner calls, without IK
  double reachability_ms = 0.0;  ///< IK of the actions the planner proposed
  double execution_ms = 0.0;     ///< wall time of executing the action (simulation)
  double execution_sim_s = 0.0;  ///< simulated time of the action
  /// perception + state + planning + reachability: the time to decide on an action.
  double decisionMs() const { return perception_ms + state_ms + planning_ms + reachability_ms; }
  StageTimes& operator+=(const StageTimes& o);
};

/// Everything one iteration saw, decided and did (one line of trace.jsonl).
struct IterationRecord {
  int iteration = 0;            ///< from 1
  std::size_t observed_points = 0;  ///< finite depth pixels
  perception::PerceptionStatus perception_status = perception::PerceptionStatus::kOk;
  std::vector<ObjectModel> objects;  ///< perceived, named o0, o1, … (or ground-truth names)
  symbolic::State state;        ///< facts at the rung used, with the ik flags learned and the goal reduced
  /// Per object (as `objects`), at the rung used: grasp width and fit, push statuses and lengths.
  std::vector<geometry::ObjectState> geometry;
  double grasp_clearance_m = 0.0;  ///< the rung used: its grasp clearance
  bool path_blocks_push = true;    ///< and whether objects in a push's path block it
  bool gripper_path_blocks_push = false;  ///< and whether the gripper's swept path does
  int rung = 0;                 ///< its index in the ladder
  symbolic::PlanResult plan;    ///< the accepted plan (empty when nothing to do)
  std::vector<symbolic::Backtrack> backtracks;
  std::vector<std::string> dropped_from_goal;  ///< perceived names
  /// Earlier iterations whose view this one repeats (LoopOptions::revisit_tolerance_m), and the
  /// pushes barred for it, e.g. "(push o1 dir2)".
  std::vector<int> revisits;
  std::vector<std::string> barred_pushes;
  /// Nothing was actionable with those pushes barred, so they were allowed again.
  bool barred_pushes_released = false;
  std::optional<symbolic::Action> action;      ///< what was executed
  std::string action_text;                     ///< e.g. "(push o1 dir2)"
  std::vector<geometry::Waypoint> waypoints;   ///< of the executed action
  std::vector<Eigen::VectorXd> joints;         ///< IK solutions of those waypoints
  ExecutionReport outcome;
  StageTimes times;
};

struct RunResult {
  StopReason stop = StopReason::kCleared;
  bool cleared = false;
  int iterations = 0;
  int actions = 0;
  int pushes = 0;
  int grasps = 0;
  int failed_grasps = 0;  ///< grasps after which the object was not in the bin
  int backtracks = 0;
  std::vector<std::string> removed;            ///< environment names, in order
  std::vector<std::string> fell_off_table;     ///< environment names
  std::vector<std::string> dropped_from_goal;  ///< at the last iteration that planned (perceived names)
  std::vector<IterationRecord> records;
  /// Perception's one-line summary of the observation that stopped the loop (what it kept and
  /// what it dropped, and why): the first thing to read when objects remain that it did not see.
  std::string final_perception;
  StageTimes times;  ///< sums over all iterations
};

/// Runs the loop until the stop rule says so. Deterministic when the environment is.
/// \throws std::invalid_argument for invalid options.
RunResult runLoop(Environment& environment, const kinematics::RobotModel& robot,
                  const LoopOptions& options = {});

}  // namespace tableclear::pipeline
