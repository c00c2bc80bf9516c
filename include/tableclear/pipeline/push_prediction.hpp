#pragma once
/// \file push_prediction.hpp
/// What a push will do, predicted by physics (issue 18), and the lookahead that chooses the
/// loop's first action on those predictions.
///
/// The symbolic planner assumes that a pushed object moves alone and that a push "until
/// graspable" makes it graspable. In MuJoCo (and on a real table) a touching neighbour often
/// moves along, and an object near the edge may go over it. So, for a candidate push of the
/// current view:
///
///  - **The rollout world** (rolloutScene): every *perceived* object as a prism — its table
///    footprint (ObjectModel::footprint, simplified to at most max_footprint_vertices and
///    inflated by footprint_inflation_m: perceived footprints come out 3–8 mm narrower than the
///    objects, and two touching objects must touch in the rollout too) extruded from the table
///    (or from the top of the object it stands on) to its top; the table is the perceived
///    outline's bounding rectangle. Sample k > 0 perturbs it: every object's position
///    (N(0, position_sigma_m) per axis) and yaw (N(0, yaw_sigma_deg)), its mass (nominal:
///    prism volume × density, clamped, times U[1 − mass_spread, 1 + mass_spread]) and the
///    friction (U[μ(1 − friction_spread), μ(1 + friction_spread)]); sample 0 is nominal.
///  - **A rollout**: the floating gripper executes the push's five waypoints in that world
///    (sim::World::rolloutPush: no transfer from home); the outcome is where every object
///    ended. K rollouts (`rollouts`), one world per sample, run on `threads` threads; each
///    world tries every push asked of it from the same saved start (World::saveState).
///  - **The prediction** (PushPrediction): over the rollouts, the probability that the target
///    is graspable afterwards, that each object moved (and its mean displacement), that any
///    object fell off the table, left the push workspace or the camera's view; and the
///    *expected cost to go*: the mean, over the rollouts, of the optimal symbolic plan's cost
///    from the predicted state (the perceived models moved as the rollout moved them, state
///    generation and the planner run on them), with a penalty per object lost.
///
/// **The lookahead** (lookahead()): a one-step search over the first action, with the optimal
/// symbolic planner as its value function at the leaves. Every applicable first action a of
/// the state gets the symbolic value Q(a) = cost(a) + the optimal cost from the state after a
/// (the planner's own model: optimistic for a push). Best first: while the best value belongs
/// to a push not yet rolled out (and the budget of max_pushes allows), that push is rolled out
/// and its value replaced by cost(push) + its expected cost to go (∞ when its risk is above
/// risk_threshold: it is infeasible). The first action is then the best value's; a grasp's
/// value needs no rollout (grasps are not predicted: the object leaves). A push that moves a
/// touching neighbour along is thereby modelled as moving both — the predicted state has both
/// moved — neither forbidden nor ignored.
///
/// Determinism: sample k of iteration i takes its own seed from (seed, i, k); the threads
/// change the order of work, never the results.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/object_model.hpp"
#include "tableclear/core/scene.hpp"
#include "tableclear/core/termination.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/geometry/waypoints.hpp"
#include "tableclear/sim/world.hpp"
#include "tableclear/symbolic/planner.hpp"

namespace tableclear::pipeline {

/// PushPrediction::error of a push whose rollouts PredictionOptions::stop cut short.
inline constexpr const char* kStoppedByTheCaller = "stopped by the caller";

struct PredictionOptions {
  /// The planner strategy chooses its first action by the lookahead (LoopOptions::prediction).
  /// Off: the symbolic plan's first action, as the thesis. Grasp-only and reactive never use it.
  bool enabled = true;
  int rollouts = 4;    ///< K, per push (sample 0 nominal, the others perturbed)
  int threads = 0;     ///< 0: std::thread::hardware_concurrency(), at most `rollouts`
  int max_pushes = 3;  ///< pushes rolled out per decision, at most
  /// Simulated are the pushed object and those within this of its swept path (footprint radii
  /// apart), with their stacks: objects farther away cannot be reached by a push of a few cm,
  /// and every object simulated costs time at every step.
  double involved_margin_m = 0.05;
  double friction = 0.5;         ///< nominal sliding μ of objects and table (sim::SimOptions)
  double friction_spread = 0.3;  ///< relative half-range of the sampled μ
  double density_kg_m3 = 700.0;  ///< nominal mass = prism volume × this, clamped below
  double mass_min_kg = 0.05;
  double mass_max_kg = 0.3;
  double mass_spread = 0.5;         ///< relative half-range of the sampled mass
  double position_sigma_m = 0.003;  ///< perception's error in an object's position, per axis
  double yaw_sigma_deg = 2.0;       ///< and in its yaw
  double footprint_inflation_m = 0.003;
  int max_footprint_vertices = 12;
  /// A push whose rollouts lose an object (off the table, out of the workspace or the view)
  /// more often than this is infeasible (PushPrediction::risky).
  double risk_threshold = 0.25;
  double moved_threshold_m = 0.01;  ///< an object moved when it translated more than this
  /// Cost to go added per goal object the predicted state cannot clear (blocked for good).
  double unclearable_cost = 4.0;
  /// ... per object that fell or left the view (a failure of the run), and per object left
  /// outside the workspace (it may still be graspable).
  double lost_cost = 20.0;
  double out_of_workspace_cost = 4.0;
  /// Simulation of a rollout: settling of the rollout world before the pushes, the dwell at
  /// each waypoint, the settling after the push (sim::SimOptions).
  /// The gripper moves as the executor's does (speed, acceleration, dwell: the dwell lets it
  /// catch up with its target, and a shorter one ends pushes short — measured: 3.5 cm instead
  /// of 7.5 at 0.05 s with twice the acceleration); the time step is twice the executor's
  /// (the touching pair's displacements agree within 0.3 mm, in half the time).
  int settle_steps = 100;
  double dwell_s = 0.2;
  double settle_after_s = 0.2;
  double accel_mps2 = 1.0;
  double timestep_s = 0.004;
  double push_speed_mps = 0.15;
  std::uint32_t seed = 1;
  /// Throws std::invalid_argument naming the bad field.
  /// The caller's termination condition (core/termination.hpp; the loop sets its step's): no
  /// rollout starts after it says stop, and running ones stop mid-push (sim::World::setStop);
  /// the push then has no prediction (PushPrediction::error "stopped by the caller").
  /// Default: never.
  Termination stop;
  void validate() const;
};

/// What the rollouts of one push say.
struct PushPrediction {
  symbolic::Action push;
  int rollouts = 0;
  double p_target_graspable = 0.0;  ///< its grasp feasible and unblocked in the predicted state
  double p_fell = 0.0;              ///< some object off the table
  double p_left_workspace = 0.0;    ///< some object outside the push workspace ring
  double p_left_view = 0.0;         ///< some object (partly) outside the camera's image
  double risk = 0.0;                ///< some object lost: any of the three
  std::vector<double> p_moved;      ///< per perceived object (the target included)
  std::vector<Eigen::Vector3d> mean_displacement;  ///< per perceived object, scene frame
  double expected_cost_to_go = 0.0;
  /// Per rollout, the predicted models (the perceived ones moved; lost objects left out).
  std::vector<std::vector<ObjectModel>> predicted;
  std::string error;  ///< non-empty when the rollout world could not be built or simulated
  bool risky(const PredictionOptions& o) const { return risk > o.risk_threshold; }
};

/// The rollout world of sample `sample` (0: nominal) of `objects` on `table` (see the file
/// comment). `on` gives, for each object, the index of the object it stands on or −1.
/// \param[out] prisms when not null: each object's prism vertices, scene frame (for tests).
Scene rolloutScene(const std::vector<ObjectModel>& objects, const TablePlane& table,
                   const std::vector<int>& on, const PredictionOptions& options,
                   std::uint32_t sample_seed, int sample,
                   std::vector<std::vector<Eigen::Vector3d>>* prisms = nullptr);

/// The first action chosen on predicted outcomes, and how.
struct LookaheadCandidate {
  symbolic::Action action;
  std::string text;             ///< e.g. "(push o1 dir2)"
  double symbolic_value = 0.0;  ///< cost(a) + optimal cost after a, symbolically
  double value = 0.0;           ///< the value used: predicted for a rolled-out push
  bool predicted = false;       ///< rolled out
  bool risky = false;           ///< rolled out, risk above the threshold: infeasible
  bool unreachable = false;     ///< the arm cannot do it (reach oracle)
  int prediction = -1;          ///< index into Lookahead::predictions
};

struct Lookahead {
  bool used = false;  ///< the lookahead ran (enabled, planner strategy, an action to choose)
  std::vector<LookaheadCandidate> candidates;  ///< every applicable first action, best first
  std::vector<PushPrediction> predictions;     ///< of the pushes rolled out, in that order
  int chosen = -1;                             ///< index into candidates
  bool changed = false;  ///< the chosen first action is not the symbolic plan's
  int rollouts = 0;      ///< simulated pushes in all
  double ms = 0.0;       ///< the whole lookahead: rollouts, predicted states, plans
  std::string message;   ///< why the symbolic first action was kept, when it was
};

/// Predicts pushes of one view; builds its rollout worlds once, on first use.
class PushPredictor {
 public:
  /// Keeps references to `objects`, `table`, `state` and `goal` (they must outlive the
  /// predictor); copies the options.
  /// \param[in] state the view's state (its facts give the `on` relations, its pushes the
  ///   waypoints)
  /// \param[in] state_options those `state` was generated with (predicted states use them;
  ///   their in_view says where an object is lost from the camera's view)
  /// \param[in] goal the state whose goal the predicted states take (by name; the planner's
  ///   reduced goal); null: `state`'s
  PushPredictor(const std::vector<ObjectModel>& objects, const TablePlane& table,
                const geometry::StateResult& state, const geometry::StateOptions& state_options,
                const geometry::WaypointOptions& waypoints, const PredictionOptions& options,
                std::uint32_t iteration_seed, const symbolic::State* goal = nullptr);
  ~PushPredictor();
  PushPredictor(const PushPredictor&) = delete;
  PushPredictor& operator=(const PushPredictor&) = delete;

  /// K rollouts of push `dir` of object `object`. Never throws for a world MuJoCo rejects:
  /// the prediction's `error` says why (and it has no rollouts).
  PushPrediction predict(symbolic::ObjectId object, symbolic::DirectionId dir);
  int rollouts() const { return rollouts_; }

 private:
  struct Worlds;
  struct RolloutTally {
    int graspable = 0, fell = 0, left_workspace = 0, left_view = 0, lost_any = 0;
    double cost = 0.0;
  };
  /// The K worlds simulating `members` (built on first use, then kept).
  Worlds& worldsFor(const std::vector<std::size_t>& members);
  /// The objects a push may move (PredictionOptions::involved_margin_m): only those are
  /// simulated; the others stay where they are.
  std::vector<std::size_t> involved(std::size_t object, const geometry::PushInfo& push) const;
  /// Rollout k's predicted models, its counts into `pred` and `tally`.
  std::vector<ObjectModel> predictedModels(const Worlds& w, std::size_t k,
                                           const sim::ActionOutcome& out, PushPrediction* pred,
                                           RolloutTally* tally) const;
  /// The cost to go of a predicted state; counts whether `target` is graspable in it.
  double predictedCost(const std::vector<ObjectModel>& predicted, const std::string& target,
                       RolloutTally* tally) const;
  const std::vector<ObjectModel>& objects_;
  const TablePlane& table_;
  const geometry::StateResult& state_;
  // The options are copied: a temporary passed for one of them (`{}` for the waypoints, as a
  // test did) outlived the constructor as a dangling reference (ASan: stack-use-after-scope).
  // The objects, table and state are kept by reference and must outlive the predictor.
  const geometry::StateOptions state_options_;
  const geometry::WaypointOptions waypoints_;
  const PredictionOptions options_;
  std::uint32_t seed_;
  const symbolic::State* goal_;
  std::vector<std::unique_ptr<Worlds>> worlds_;
  int rollouts_ = 0;
};

/// The optimal symbolic cost to clear `state`'s goal: the plan's cost for the objects that can
/// be cleared, plus options.unclearable_cost per goal object that cannot.
double costToGo(const symbolic::State& state, const PredictionOptions& options);

/// Decides whether action `a` can be done by the arm (the loop's reach oracle); may be empty
/// (every action reachable).
using ReachCheck = std::function<bool(const symbolic::Action&)>;

/// The lookahead of the file comment on `state` (the rung's state, with the plan's ik flags:
/// `symbolic`), the plan's first action `planned_first` (reachable). Returns the candidates,
/// the predictions and the chosen first action (planned_first when nothing beats it).
Lookahead lookahead(const std::vector<ObjectModel>& objects, const TablePlane& table,
                    const geometry::StateResult& state, const symbolic::State& symbolic,
                    const geometry::StateOptions& state_options,
                    const geometry::WaypointOptions& waypoints,
                    const symbolic::Action& planned_first, const PredictionOptions& options,
                    std::uint32_t iteration_seed, const ReachCheck& reachable);

}  // namespace tableclear::pipeline
