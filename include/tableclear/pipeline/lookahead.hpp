#pragma once
/// \file lookahead.hpp
/// The lookahead that chooses the loop's first action on predicted push outcomes (issue 18), and
/// its contract with whatever predicts them. The search is the loop's; the predictions come from
/// an OutcomePredictor the caller provides (Backends, backends.hpp) — the physics rollouts of
/// pipeline::PhysicsPredictor (push_prediction.hpp, MuJoCo) or a user's own model, learned or
/// analytic. The loop core links no simulator.
///
/// **The lookahead** (lookahead()): a one-step search over the first action, with the optimal
/// symbolic planner as its value function at the leaves. Every applicable first action a of
/// the state gets the symbolic value Q(a) = cost(a) + the optimal cost from the state after a
/// (the planner's own model: optimistic for a push). Best first: while the best value belongs
/// to a push not yet predicted (and the budget of max_pushes allows), that push is predicted
/// and its value replaced by cost(push) + its expected cost to go (∞ when its risk is above
/// risk_threshold: it is infeasible). The first action is then the best value's; a grasp's
/// value needs no prediction (the object leaves). A push that moves a touching neighbour along
/// is thereby modelled as moving both — the predicted state has both moved — neither forbidden
/// nor ignored.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/object_model.hpp"
#include "tableclear/core/termination.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/geometry/waypoints.hpp"
#include "tableclear/symbolic/planner.hpp"

namespace tableclear::pipeline {

/// How the planner strategy uses predictions (LoopOptions::lookahead).
struct LookaheadOptions {
  /// The planner strategy chooses its first action by the lookahead, when the loop has an
  /// OutcomePredictor. Off: the symbolic plan's first action, as the thesis. Grasp-only and
  /// reactive never use it.
  bool enabled = true;
  int max_pushes = 3;  ///< pushes predicted per decision, at most
  /// A push whose predicted outcomes lose an object (off the table, out of the workspace or the
  /// view) more often than this is infeasible (PushPrediction::risky).
  double risk_threshold = 0.25;
  /// Cost to go added per goal object a state cannot clear (blocked for good): in the symbolic
  /// values and, through PredictionRequest, in the predicted ones.
  double unclearable_cost = 4.0;
  /// \throws InvalidArgument naming the bad field.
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
  /// The risk is above `threshold` (LookaheadOptions::risk_threshold): the push is infeasible.
  bool risky(double threshold) const { return risk > threshold; }
};

/// What the rollouts of one grasp say (issue 32): the grasp the state chose for the object,
/// rolled out with the floating gripper on the perceived world (sim::World::rolloutGrasp).
/// A rollout is clean when the target rose at least PredictionOptions::grasp_lifted_fraction
/// of the planned lift and no other object moved more than grasp_neighbour_tolerance_m.
struct GraspPrediction {
  symbolic::ObjectId object = 0;
  int rollouts = 0;
  double p_lifted = 0.0;  ///< the target held up
  double p_clean = 0.0;   ///< lifted and every neighbour in place
  /// The largest displacement of an object other than the target, over the rollouts (m).
  double max_neighbour_moved_m = 0.0;
  std::string error;  ///< non-empty when the rollout world could not be built or simulated
};

/// The first action chosen on predicted outcomes, and how.
struct LookaheadCandidate {
  symbolic::Action action;
  std::string text;             ///< e.g. "(push o1 dir2)"
  double symbolic_value = 0.0;  ///< cost(a) + optimal cost after a, symbolically
  double value = 0.0;           ///< the value used: predicted for a rolled-out push
  bool predicted = false;       ///< rolled out
  bool risky = false;           ///< rolled out, risk above the threshold: infeasible
  bool unreachable = false;     ///< the arm cannot do it (the action checker)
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

/// What the loop asks a predictor about: the pushes (and grasps) of one view's state. The
/// pointed-to objects outlive the PushOutcomes made for them.
struct PredictionRequest {
  const std::vector<ObjectModel>* objects = nullptr;  ///< the perceived objects
  const TablePlane* table = nullptr;
  /// The view's state (its facts give the `on` relations, its pushes the waypoints).
  const geometry::StateResult* state = nullptr;
  /// Those `state` was generated with (predicted states use them; their in_view says where an
  /// object is lost from the camera's view).
  geometry::StateOptions state_options;
  geometry::WaypointOptions waypoints;  ///< the pushes' gripper poses (LoopOptions::waypoints)
  /// The state whose goal the predicted states take (by name; the planner's reduced goal);
  /// null: `state`'s.
  const symbolic::State* goal = nullptr;
  /// Derived from the loop's seed and the iteration: a predictor's random choices take it, so
  /// a run repeats for a seed.
  std::uint32_t seed = 0;
  /// Cost to go per goal object a predicted state cannot clear: lookahead() sets it from
  /// LookaheadOptions::unclearable_cost.
  double unclearable_cost = 4.0;
};

/// The predictions for one view's pushes.
class PushOutcomes {
 public:
  virtual ~PushOutcomes() = default;
  /// What push `dir` of object `object` will do. Never throws for a push it cannot predict:
  /// PushPrediction::error says why (the lookahead then keeps the symbolic first action).
  virtual PushPrediction predict(symbolic::ObjectId object, symbolic::DirectionId dir) = 0;
  /// What the grasp the state chose for `object` will do (issue 32). The default predicts
  /// nothing (GraspPrediction::error says so): a predictor that does not simulate grasps.
  virtual GraspPrediction predictGrasp(symbolic::ObjectId object) {
    GraspPrediction p;
    p.object = object;
    p.error = "this predictor does not predict grasps";
    return p;
  }
  /// Simulated pushes and grasps so far (0 for a predictor that does not simulate).
  virtual int rollouts() const { return 0; }
};

class OutcomePredictor {
 public:
  virtual ~OutcomePredictor() = default;
  virtual std::unique_ptr<PushOutcomes> forView(const PredictionRequest& request) = 0;
  /// The termination condition of the step in progress (set by the loop before deciding,
  /// cleared after): no prediction should start after it says stop. The default ignores it.
  virtual void setStop(const Termination& stop) { (void)stop; }
};

/// The optimal symbolic cost to clear `state`'s goal: the plan's cost for the objects that can
/// be cleared, plus `unclearable_cost` per goal object that cannot.
double costToGo(const symbolic::State& state, double unclearable_cost);

/// Decides whether action `a` can be done by the arm (the loop's action checker); may be empty
/// (every action reachable).
using ReachCheck = std::function<bool(const symbolic::Action&)>;

/// The lookahead of the file comment on the request's state, valued on the symbolic state
/// `*request.goal` (the rung's state, with the plan's ik flags), from the plan's first action
/// `planned_first` (reachable). Returns the candidates, the predictions and the chosen first
/// action (planned_first when nothing beats it).
/// \pre request.goal, objects, table and state are set
Lookahead lookahead(const PredictionRequest& request, const symbolic::Action& planned_first,
                    const LookaheadOptions& options, OutcomePredictor& predictor,
                    const ReachCheck& reachable);

}  // namespace tableclear::pipeline
