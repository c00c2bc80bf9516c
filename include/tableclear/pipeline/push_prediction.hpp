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
/// The lookahead that chooses the first action on these predictions is the loop's
/// (lookahead.hpp); PhysicsPredictor hands it this file's predictions.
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
#include "tableclear/pipeline/lookahead.hpp"
#include "tableclear/sim/world.hpp"
#include "tableclear/symbolic/planner.hpp"

namespace tableclear::pipeline {

struct PredictionOptions {
  int rollouts = 4;  ///< K, per push (sample 0 nominal, the others perturbed)
  int threads = 0;   ///< 0: std::thread::hardware_concurrency(), at most `rollouts`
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
  double moved_threshold_m = 0.01;  ///< an object moved when it translated more than this
  /// Cost to go added per goal object the predicted state cannot clear (blocked for good).
  /// PhysicsPredictor sets it from the request (LookaheadOptions::unclearable_cost).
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
  /// Grasp rollouts (PushPredictor::predictGrasp, issue 32). Their worlds are perturbed by
  /// what was measured of the question they answer, the gap between a finger and a neighbour:
  /// perception put that gap 0–2.2 mm wider than it was (docs/results.md, the clearance
  /// sweep). The footprints are inflated by the error's middle, 1 mm (the push's 3 mm would
  /// close gaps that are really there), and the positions perturbed by its spread, σ = 1 mm
  /// (the push's 3 mm is perception's error in where an object is, larger than its error in
  /// a gap).
  double grasp_footprint_inflation_m = 0.001;
  double grasp_position_sigma_m = 0.001;
  double grasp_yaw_sigma_deg = 1.0;
  /// A grasp rollout lifted its target when the target's centre of mass rose at least this
  /// share of the planned lift (post-grasp above grasp) and stayed up while held.
  double grasp_lifted_fraction = 0.5;
  /// ... and left its neighbours in place when none moved more than this. 5 mm: in the
  /// clearance sweep, clean grasps moved the neighbour at most 3.2 mm, a finger landing on it
  /// 10 mm.
  double grasp_neighbour_tolerance_m = 0.005;
  /// Combined with the request's seed (PredictionRequest::seed: the loop's and the iteration).
  std::uint32_t seed = 1;
  /// The caller's termination condition (core/termination.hpp; the loop sets its step's): no
  /// rollout starts after it says stop, and running ones stop mid-push (sim::World::setStop);
  /// the push then has no prediction (PushPrediction::error "stopped by the caller").
  /// Default: never.
  Termination stop;
  /// Throws InvalidArgument naming the bad field.
  void validate() const;
};

/// The rollout world of sample `sample` (0: nominal) of `objects` on `table` (see the file
/// comment). `on` gives, for each object, the index of the object it stands on or −1.
/// \param[out] prisms when not null: each object's prism vertices, scene frame (for tests).
Scene rolloutScene(const std::vector<ObjectModel>& objects, const TablePlane& table,
                   const std::vector<int>& on, const PredictionOptions& options,
                   std::uint32_t sample_seed, int sample,
                   std::vector<std::vector<Eigen::Vector3d>>* prisms = nullptr);

/// Predicts pushes of one view by physics; builds its rollout worlds once, on first use.
class PushPredictor : public PushOutcomes {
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
  ~PushPredictor() override;
  PushPredictor(const PushPredictor&) = delete;
  PushPredictor& operator=(const PushPredictor&) = delete;

  /// K rollouts of push `dir` of object `object`. Never throws for a world MuJoCo rejects:
  /// the prediction's `error` says why (and it has no rollouts).
  PushPrediction predict(symbolic::ObjectId object, symbolic::DirectionId dir) override;
  /// K rollouts of the grasp `state` chose for `object` (its three waypoints, the lift
  /// WaypointOptions plans), in worlds with grasp_footprint_inflation_m. Never throws for a
  /// world MuJoCo rejects: the prediction's `error` says why.
  GraspPrediction predictGrasp(symbolic::ObjectId object) override;
  int rollouts() const override { return rollouts_; }

 private:
  struct Worlds;
  struct RolloutTally {
    int graspable = 0, fell = 0, left_workspace = 0, left_view = 0, lost_any = 0;
    double cost = 0.0;
  };
  /// The K worlds simulating `members` for a push or, with `grasp`, for a grasp (its
  /// footprint inflation and perturbations; built on first use, then kept).
  Worlds& worldsFor(const std::vector<std::size_t>& members, bool grasp);
  /// Why no rollout can start in `w` (it could not be built, or the caller says stop); empty
  /// when they can.
  std::string notReady(const Worlds& w) const;
  /// The objects an action on `object` may move (PredictionOptions::involved_margin_m from
  /// the target's path from its centroid to `to`, table coordinates): only those are
  /// simulated; the others stay where they are.
  std::vector<std::size_t> involved(std::size_t object, const Eigen::Vector2d& to) const;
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

/// The loop's outcome predictor by physics (lookahead.hpp): a PushPredictor per view.
class PhysicsPredictor : public OutcomePredictor {
 public:
  /// \throws InvalidArgument for invalid options (PredictionOptions::validate).
  explicit PhysicsPredictor(PredictionOptions options = {});
  std::unique_ptr<PushOutcomes> forView(const PredictionRequest& request) override;
  void setStop(const Termination& stop) override { options_.stop = stop; }
  const PredictionOptions& options() const { return options_; }

 private:
  PredictionOptions options_;
};

}  // namespace tableclear::pipeline
