#include "tableclear/pipeline/decision.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "tableclear/core/error.hpp"
#include "tableclear/core/stopwatch.hpp"
#include "tableclear/pipeline/faults.hpp"
#include "tableclear/pipeline/lookahead.hpp"
#include "tableclear/pipeline/reactive.hpp"

namespace tableclear::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

std::vector<Eigen::Vector3d> centroidsOf(const std::vector<ObjectModel>& objects) {
  std::vector<Eigen::Vector3d> c;
  c.reserve(objects.size());
  for (const ObjectModel& o : objects) c.push_back(o.centroid);
  return c;
}

/// The grasp-only strategy: no push exists.
void disallowPushes(geometry::StateResult& s) {
  for (std::size_t o = 0; o < s.objects.size(); ++o) {
    for (std::size_t d = 0; d < symbolic::kNumDirections; ++d) {
      geometry::markPushInfeasible(s, o, d, geometry::PushStatus::kNotAllowed);
    }
  }
}

/// The singulations of the view's ambiguous segments: none when no push is allowed; a segment
/// singulated LoopOptions::max_singulations times at its place is one object after all.
void limitSingulations(const PerceivedView& view, const LoopMemory& memory,
                       const LoopOptions& options, bool pushes_allowed, geometry::StateResult& s) {
  for (std::size_t o = 0; o < s.objects.size(); ++o) {
    if (!s.objects[o].ambiguous) continue;
    if (singulationsAt(memory, view.objects[o], options) >= options.max_singulations) {
      geometry::dropAmbiguity(s, o);
    } else if (!pushes_allowed) {
      geometry::markSingulationInfeasible(s, o, geometry::PushStatus::kNotAllowed);
    }
  }
}

Eigen::Vector2d tableExtents(const ObjectModel& o) {
  const double a = o.box.size.x(), b = o.box.size.y();
  return {std::max(a, b), std::min(a, b)};
}

/// A push the cycle rule bars: object `object` of the current view, along `direction`.
struct BarredPush {
  std::size_t object;
  Eigen::Vector3d direction;
  geometry::PushStatus status = geometry::PushStatus::kRepeatsACycle;
  /// Lifted, with the others so marked, when nothing is actionable with them barred.
  bool releasable = true;
};

/// The cycle rule (LoopOptions::revisit_tolerance_m): for every earlier push whose view `now`
/// repeats, that push's object in `now` and its direction. The earlier iterations go to
/// `revisits`.
std::vector<BarredPush> cyclePushes(const std::vector<Eigen::Vector3d>& now,
                                    const std::vector<LoopMemory::PushedView>& earlier_views,
                                    double tolerance_m, std::vector<int>* revisits) {
  std::vector<BarredPush> barred;
  for (const LoopMemory::PushedView& earlier : earlier_views) {
    const auto match = matchViews(now, earlier.centroids, tolerance_m);
    if (match.empty()) continue;
    revisits->push_back(earlier.iteration);
    for (std::size_t i = 0; i < match.size(); ++i) {
      if (match[i] == earlier.object) barred.push_back({i, earlier.direction});
    }
  }
  return barred;
}

/// The distance from `point` to the nearest object of `view` other than `skip` (infinity when
/// there is none).
double nearestObject(const PerceivedView& view, const Eigen::Vector3d& point,
                     std::optional<std::size_t> skip = std::nullopt) {
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < view.objects.size(); ++i) {
    if (i != skip) nearest = std::min(nearest, (view.objects[i].centroid - point).norm());
  }
  return nearest;
}

/// Whether a neighbour of the pushed object (centroids within 15 cm before the push) moved with
/// it: it is now within 1.5 cm of where the object's displacement `delta` took it, and no
/// longer where it was. `now_target` is the pushed object in `view`.
bool shovedAlong(const PerceivedView& view, const LoopMemory::PushedView& last,
                 std::size_t now_target, const Eigen::Vector3d& delta) {
  constexpr double kNeighbourM = 0.15, kAlongM = 0.015, kStillM = 0.01;
  const Eigen::Vector3d& from = last.centroids[last.object];
  for (std::size_t k = 0; k < last.centroids.size(); ++k) {
    if (k == last.object || (last.centroids[k] - from).norm() > kNeighbourM) continue;
    if (nearestObject(view, last.centroids[k] + delta, now_target) < kAlongM &&
        nearestObject(view, last.centroids[k], now_target) > kStillM) {
      return true;
    }
  }
  return false;
}

/// The missed-push rule (LoopOptions::missed_push_fraction): when the last action was a push,
/// where its object is in `view` — the one nearest the planned path, within 5 cm of it — and
/// whether it moved less than the fraction of the planned length along the push, or moved with
/// a neighbour (shovedAlong). A missed push's object and direction go to `bar`; one shoved
/// along may be released with the cycle rule's bars (it did move something).
std::optional<MissedPush> missedPush(const PerceivedView& view, const LoopMemory& memory,
                                     const LoopOptions& options, std::vector<BarredPush>* bar) {
  if (memory.pushed_views.empty() || options.missed_push_fraction <= 0.0) return std::nullopt;
  const LoopMemory::PushedView& last = memory.pushed_views.back();
  if (last.iteration != memory.iteration - 1 || !(last.length_m > 0.0) ||
      last.object >= last.centroids.size()) {
    return std::nullopt;
  }
  const Eigen::Vector3d from = last.centroids[last.object];
  const Eigen::Vector3d& dir = last.direction;
  constexpr double kMatchM = 0.05;   // farther from the planned path: not that object
  constexpr double kStillM = 0.01;   // moved less than this: did not move
  constexpr double kToppleM = 0.03;  // centroid lower by more: toppled
  std::optional<std::size_t> best;
  double best_distance = kMatchM;
  for (std::size_t i = 0; i < view.objects.size(); ++i) {
    const Eigen::Vector3d delta = view.objects[i].centroid - from;
    const double along = std::clamp(delta.dot(dir), 0.0, last.length_m);
    const double distance = (delta - along * dir).norm();
    if (distance < best_distance) {
      best_distance = distance;
      best = i;
    }
  }
  if (!best) return std::nullopt;  // gone from where it could be: off the table, or far
  const Eigen::Vector3d delta = view.objects[*best].centroid - from;
  MissedPush m;
  m.iteration = last.iteration;
  m.action = last.action;
  m.planned_m = last.length_m;
  m.moved_m = delta.dot(dir);
  m.sideways_m =
      (delta - m.moved_m * dir - delta.dot(view.table.normal) * view.table.normal).norm();
  if (m.moved_m >= options.missed_push_fraction * last.length_m) {
    if (!shovedAlong(view, last, *best, delta)) return std::nullopt;
    // It moved, but so did a neighbour, with it: it did not move away from that one.
    m.why = "shoved_along";
    bar->push_back({*best, dir, geometry::PushStatus::kMissedBefore, /*releasable=*/true});
    return m;
  }
  bool others_moved = false;
  for (std::size_t k = 0; k < last.centroids.size(); ++k) {
    if (k != last.object)
      others_moved = others_moved || nearestObject(view, last.centroids[k]) > kStillM;
  }
  if (-delta.dot(view.table.normal) > kToppleM) {
    m.why = "toppled";
  } else if (m.sideways_m > std::max(m.moved_m, kStillM)) {
    m.why = "slipped";
  } else if (others_moved || m.moved_m > kStillM) {
    m.why = "blocked";
  } else {
    m.why = "no_contact";
  }
  bar->push_back({*best, dir, geometry::PushStatus::kMissedBefore, /*releasable=*/false});
  return m;
}

/// Makes the barred pushes (directions within 25° of a barred one) infeasible in `s`, with
/// the bar's status (kRepeatsACycle or kMissedBefore). Returns them as action texts, sorted, e.g.
/// "(push o1 dir2)".
std::vector<std::string> barPushesIn(const std::vector<BarredPush>& barred,
                                     geometry::StateResult& s) {
  const double cos_max = std::cos(25.0 * EIGEN_PI / 180.0);
  std::vector<std::string> texts;
  for (const BarredPush& b : barred) {
    for (std::size_t d = 0; d < symbolic::kNumDirections; ++d) {
      if (s.objects[b.object].pushes[d].direction.dot(b.direction) < cos_max) continue;
      geometry::markPushInfeasible(s, b.object, d, b.status);
      texts.push_back(
          symbolic::toString(symbolic::Action::push(static_cast<symbolic::ObjectId>(b.object),
                                                    static_cast<symbolic::DirectionId>(d)),
                             s.state));
    }
  }
  std::sort(texts.begin(), texts.end());
  texts.erase(std::unique(texts.begin(), texts.end()), texts.end());
  return texts;
}

/// State generation records what blocked a push on its way even when the push then turned out
/// infeasible (too long, off the table …); for the planner those facts mean nothing, and the
/// loop's states (and traces) carry none.
void dropBlockersOfInfeasiblePushes(symbolic::State& state) {
  auto& facts = state.block_push;
  facts.erase(std::remove_if(facts.begin(), facts.end(),
                             [&state](const symbolic::BlockPush& f) {
                               return !state.objects[static_cast<std::size_t>(f.pushed)]
                                           .push_feasible[static_cast<std::size_t>(f.dir)];
                             }),
              facts.end());
}

/// The injected IK timeout (LoopOptions::ik_timeout_probability) in front of the planner's
/// reachability oracle: a query that draws the fault timed out without asking IK. A timeout is
/// a budget that ran out, not an answer, so the query is asked again, up to
/// LoopOptions::ik_timeout_retries times; only when every try timed out is it answered "not
/// reachable", and the planner backtracks as it would on a real timeout. Draw k of a rung try
/// is index stream + k: the same seed gives the same timeouts.
class FaultyOracle : public symbolic::ReachabilityOracle {
 public:
  FaultyOracle(symbolic::ReachabilityOracle& inner, double p, int retries, std::uint32_t seed,
               std::uint64_t stream)
      : inner_(inner), p_(p), retries_(retries), seed_(seed), stream_(stream) {}
  bool reachable(const symbolic::State& state, const symbolic::Action& action,
                 std::string* why) override {
    for (int attempt = 0; attempt <= retries_; ++attempt) {
      if (!faultFires(seed_, kFaultIkTimeout, stream_ + queries_++, p_))
        return inner_.reachable(state, action, why);
      ++timeouts_;
    }
    if (why) *why = std::string(kFaultIkTimeout) + ": IK timed out (injected fault)";
    return false;
  }
  int timeouts() const { return timeouts_; }

 private:
  symbolic::ReachabilityOracle& inner_;
  double p_;
  int retries_;
  std::uint32_t seed_;
  std::uint64_t stream_;
  std::uint64_t queries_ = 0;
  int timeouts_ = 0;
};

/// The state and plan at one rung of the ladder.
struct RungTry {
  geometry::StateResult state;
  symbolic::BacktrackingResult planned;
  std::vector<std::string> barred_texts;
  ActionReach reach;  ///< the oracle's last answer
  MotionStats motion;
  double state_ms = 0.0;
  double planning_ms = 0.0;
  double ik_ms = 0.0;
  int ik_timeouts = 0;  ///< injected (LoopOptions::ik_timeout_probability)
  std::vector<GraspCheck> grasp_checks;
  double grasp_check_ms = 0.0;
};

geometry::StateOptions rungStateOptions(const geometry::StateOptions& base_state,
                                        const LoopOptions& options, std::size_t rung) {
  geometry::StateOptions state_options = base_state;
  state_options.grasp_clearance_m = options.ladder[rung].grasp_clearance_m;
  state_options.path_blocks_push = options.ladder[rung].path_blocks_push;
  state_options.gripper_path_blocks_push = options.ladder[rung].gripper_path_blocks_push;
  return state_options;
}

/// What the checker is asked about at a rung: the view's objects and the rung's state, from
/// where the arm is, with the contacts the rung accepts.
ActionCheckRequest rungCheckRequest(const PerceivedView& view, const geometry::StateResult& state,
                                    const LoopOptions& options, std::size_t rung) {
  ActionCheckRequest r;
  r.state = &state;
  r.table = &view.table;
  r.objects = &view.objects;
  r.start = view.arm_q;
  r.waypoints = options.waypoints;
  r.push_may_shove = !options.ladder[rung].gripper_path_blocks_push;
  r.grasp_may_touch =
      options.ladder[rung].grasp_clearance_m < options.ladder.front().grasp_clearance_m;
  return r;
}

/// The request a predictor is asked about `state` with: the view's objects, seeded by the
/// loop's seed and the iteration.
PredictionRequest predictionRequest(const PerceivedView& view, const LoopMemory& memory,
                                    const LoopOptions& options,
                                    const geometry::StateOptions& state_options,
                                    const geometry::StateResult& state) {
  PredictionRequest request;
  request.objects = &view.objects;
  request.table = &view.table;
  request.state = &state;
  request.state_options = state_options;
  request.waypoints = options.waypoints;
  request.seed = options.seed * 3266489917u + static_cast<std::uint32_t>(memory.iteration);
  return request;
}

/// A grasp rolled out in this decision: the rungs down the ladder choose the same candidate
/// again (the clearance changes which neighbours block it, not where it is), and its rollouts,
/// seeded by the iteration, would say the same again.
struct RolledGrasp {
  std::size_t object;
  Pose pose;
  GraspPrediction prediction;
};

/// Tight grasps checked by physics (LoopOptions::grasp_rollouts): each grasp the rung's
/// clearance blocks, though its open gripper touches no perceived neighbour, is rolled out
/// (unless `rolled` has it from an earlier rung; new ones are added); a clean one loses its
/// block_grasp facts. The checks, in object order.
std::vector<GraspCheck> checkTightGrasps(const PerceivedView& view, const LoopMemory& memory,
                                         OutcomePredictor& predictor, const LoopOptions& options,
                                         const geometry::StateOptions& state_options,
                                         geometry::StateResult& state,
                                         std::vector<RolledGrasp>* rolled) {
  const LoopOptions::GraspRollouts& o = options.grasp_rollouts;
  std::vector<GraspCheck> checks;
  std::unique_ptr<PushOutcomes> outcomes;  // its worlds are built only for a tight grasp
  symbolic::State& s = state.state;
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const geometry::ObjectState& object = state.objects[i];
    if (!object.grasp.fits || object.ambiguous || !s.objects[i].grasp_feasible ||
        object.grasp.clearance_m < o.min_clearance_m) {
      continue;
    }
    const auto id = static_cast<symbolic::ObjectId>(i);
    GraspCheck c;
    for (const symbolic::BlockGrasp& f : s.block_grasp)
      if (f.blocked == id)
        c.blockers.push_back(s.objects[static_cast<std::size_t>(f.blocker)].name);
    if (c.blockers.empty()) continue;
    c.object = s.objects[i].name;
    c.clearance_m = object.grasp.clearance_m;
    const auto earlier = std::find_if(rolled->begin(), rolled->end(), [&](const RolledGrasp& r) {
      return r.object == i && r.pose.matrix() == object.grasp.pose.matrix();
    });
    if (earlier != rolled->end()) {
      c.prediction = earlier->prediction;
    } else {
      if (!outcomes)
        outcomes =
            predictor.forView(predictionRequest(view, memory, options, state_options, state));
      c.prediction = outcomes->predictGrasp(id);
      rolled->push_back({i, object.grasp.pose, c.prediction});
    }
    c.unblocked = c.prediction.error.empty() && c.prediction.p_clean >= o.min_p_clean;
    if (c.unblocked) {
      s.block_grasp.erase(
          std::remove_if(s.block_grasp.begin(), s.block_grasp.end(),
                         [id](const symbolic::BlockGrasp& f) { return f.blocked == id; }),
          s.block_grasp.end());
    }
    checks.push_back(std::move(c));
  }
  return checks;
}

RungTry tryRung(const PerceivedView& view, const LoopMemory& memory, const Backends& backends,
                const LoopOptions& options, const geometry::StateOptions& base_state,
                std::size_t rung, const std::vector<BarredPush>& barred, int try_index,
                std::vector<RolledGrasp>* rolled) {
  RungTry t;
  ActionChecker& checker = *backends.checker;
  const geometry::StateOptions state_options = rungStateOptions(base_state, options, rung);
  auto t0 = Clock::now();
  t.state = geometry::generateState(view.objects, view.table, state_options);
  const bool pushes_allowed = options.allow_pushes && options.strategy != Strategy::kGraspOnly;
  if (backends.predictor && options.grasp_rollouts.enabled &&
      options.strategy == Strategy::kPlanner) {
    const auto g0 = Clock::now();
    t.grasp_checks = checkTightGrasps(view, memory, *backends.predictor, options, state_options,
                                      t.state, rolled);
    t.grasp_check_ms = msSince(g0);
  }
  if (!pushes_allowed) disallowPushes(t.state);
  limitSingulations(view, memory, options, pushes_allowed, t.state);
  t.barred_texts = barPushesIn(barred, t.state);
  dropBlockersOfInfeasiblePushes(t.state.state);
  t.state_ms = msSince(t0) - t.grasp_check_ms;

  const std::unique_ptr<ActionOracle> checked =
      checker.oracleFor(rungCheckRequest(view, t.state, options, rung));
  ActionOracle& oracle = *checked;
  const std::uint64_t stream = (static_cast<std::uint64_t>(memory.iteration) << 32) +
                               (static_cast<std::uint64_t>(try_index) << 20);
  FaultyOracle faulty(oracle, options.ik_timeout_probability, options.ik_timeout_retries,
                      options.fault_seed, stream);
  symbolic::ReachabilityOracle& asked = options.ik_timeout_probability > 0
                                            ? static_cast<symbolic::ReachabilityOracle&>(faulty)
                                            : oracle;
  t0 = Clock::now();
  if (options.strategy == Strategy::kReactive) {
    ReactiveOptions reactive;
    reactive.seed = options.seed * 2654435761u + static_cast<std::uint32_t>(memory.iteration);
    reactive.max_backtracks = options.planning.max_backtracks;
    t.planned = reactiveDecision(t.state.state, asked, reactive);
  } else {
    t.planned = symbolic::planWithBacktracking(t.state.state, asked, options.planning);
  }
  t.ik_timeouts = faulty.timeouts();
  const double total_ms = msSince(t0);
  t.ik_ms = oracle.ikTimeMs();
  t.planning_ms = total_ms - oracle.ikTimeMs();
  t.reach = oracle.last();
  t.motion.paths_planned = oracle.pathsPlanned();
  t.motion.path_failures = oracle.pathFailures();
  t.motion.path_ms = oracle.pathMs();
  return t;
}

bool hasAction(const symbolic::BacktrackingResult& planned) {
  return planned.result.status == symbolic::PlanStatus::kSolved && !planned.result.plan.empty();
}

/// The executed part of the plan's first action: its waypoints and IK solutions. For a push,
/// actionWaypoints appends the grasp at the pushed pose (checked, not executed now): cut it.
void setAction(const PerceivedView& view, const LoopOptions& options, Decision& d) {
  const symbolic::Action action = d.planned.result.plan.front();
  d.action = action;
  d.action_text = symbolic::toString(action, d.planned.state);
  d.waypoints = geometry::actionWaypoints(d.state, action, view.table, options.waypoints);
  d.joints = d.checked_joints;
  if (action.kind == symbolic::Action::Kind::kPush) {
    const auto& push = d.state.objects[static_cast<std::size_t>(action.object)]
                           .pushes[static_cast<std::size_t>(action.dir)];
    const std::size_t push_waypoints =
        geometry::pushWaypoints(push, view.table, options.waypoints).size();
    d.waypoints.resize(std::min(d.waypoints.size(), push_waypoints));
    if (d.joints.size() > push_waypoints) d.joints.resize(push_waypoints);
  }
}

/// The lookahead (LoopOptions::lookahead) on the accepted rung's state: when it chooses
/// another first action, that action's reach replaces the plan's, and the plan becomes the
/// choice followed by the symbolic plan from the state after it.
void lookAhead(const PerceivedView& view, const LoopMemory& memory, const Backends& backends,
               const LoopOptions& options, const geometry::StateOptions& base_state, Decision& d) {
  const auto rung = static_cast<std::size_t>(d.rung);
  geometry::StateOptions state_options = rungStateOptions(base_state, options, rung);
  // A predicted object is lost from view where perception would drop it (cut by the image's
  // border), not where a push is refused (the border plus a slack for sliding).
  if (state_options.in_view) {
    state_options.in_view =
        inView(view, backends.perceiver ? backends.perceiver->imageBorderPx() : 0);
  }
  // The oracle (its collision world of the perceived hulls) is built only when the lookahead
  // asks for the reach of an action other than the plan's: most iterations never do.
  std::unique_ptr<ActionOracle> oracle;
  const symbolic::State& s = d.planned.state;
  const ReachCheck reachable = [&](const symbolic::Action& a) {
    if (!oracle)
      oracle = backends.checker->oracleFor(rungCheckRequest(view, d.state, options, rung));
    std::string why;
    return oracle->reachable(s, a, &why);
  };
  PredictionRequest request = predictionRequest(view, memory, options, state_options, d.state);
  request.goal = &s;
  d.lookahead = lookahead(request, d.planned.result.plan.front(), options.lookahead,
                          *backends.predictor, reachable);
  if (oracle) {
    d.reachability_ms += oracle->ikTimeMs();
    d.lookahead.ms -= oracle->ikTimeMs();
  }
  if (!d.lookahead.changed) return;  // a changed choice was checked: the oracle exists
  const symbolic::Action chosen =
      d.lookahead.candidates[static_cast<std::size_t>(d.lookahead.chosen)].action;
  symbolic::State after = s;
  symbolic::applyAction(after, chosen);
  const symbolic::PlanResult rest = symbolic::plan(after, options.planning.planner);
  symbolic::PlanResult& plan = d.planned.result;
  plan.plan = {chosen};
  plan.cost = symbolic::actionCost(chosen, s);
  if (rest.status == symbolic::PlanStatus::kSolved) {
    plan.plan.insert(plan.plan.end(), rest.plan.begin(), rest.plan.end());
    plan.cost += rest.cost;
  }
  d.checked_joints = oracle->last().joints;
  d.motion = oracle->last();
}

}  // namespace

std::function<bool(const Eigen::Vector3d&)> inView(const PerceivedView& view, int border_px) {
  if (!view.intrinsics) return {};
  return [intrinsics = *view.intrinsics, border = static_cast<double>(border_px),
          to_camera = view.camera_to_scene.inverse()](const Eigen::Vector3d& p) {
    return intrinsics.projectsInside(to_camera * p, border);
  };
}

int singulationsAt(const LoopMemory& memory, const ObjectModel& segment,
                   const LoopOptions& options) {
  const Eigen::Vector2d extents = tableExtents(segment);
  int count = 0;
  for (const LoopMemory::Singulation& s : memory.singulations) {
    const bool same_size =
        (extents - s.extents).cwiseAbs().maxCoeff() <= options.singulation_match_m;
    const bool near =
        (segment.centroid - s.centroid).norm() <= s.length_m + options.singulation_match_m;
    if (same_size && near) count = std::max(count, s.count);
  }
  return count;
}

std::vector<std::size_t> matchViews(const std::vector<Eigen::Vector3d>& now,
                                    const std::vector<Eigen::Vector3d>& then, double tolerance_m) {
  if (now.empty() || now.size() != then.size()) return {};
  std::vector<std::size_t> match(now.size());
  std::vector<char> used(then.size(), 0);
  for (std::size_t i = 0; i < now.size(); ++i) {
    double best = tolerance_m;
    std::size_t best_j = then.size();
    for (std::size_t j = 0; j < then.size(); ++j) {
      const double d = (now[i] - then[j]).norm();
      if (!used[j] && d <= best) {
        best = d;
        best_j = j;
      }
    }
    if (best_j == then.size()) return {};
    used[best_j] = 1;
    match[i] = best_j;
  }
  return match;
}

std::optional<StopReason> stopBeforePlanning(const PerceivedView& view, bool table_clear,
                                             const LoopMemory& memory, const LoopOptions& options) {
  if (table_clear) return StopReason::kCleared;
  if (memory.iteration > options.max_iterations) return StopReason::kMaxIterations;
  if (memory.idle_actions >= options.no_progress_limit ||
      memory.slipped_grasps >= options.slipped_grasp_limit)
    return StopReason::kNoProgress;
  if (view.status != PerceptionStatus::kOk) return StopReason::kPerceptionFailed;
  // Ground truth has objects the camera cannot separate from the table (or hidden ones).
  if (view.objects.empty()) return StopReason::kNothingActionable;
  return std::nullopt;
}

geometry::StateOptions viewStateOptions(const PerceivedView& view,
                                        const kinematics::RobotModel& robot,
                                        const LoopOptions& options) {
  geometry::StateOptions s = options.state;
  if (options.push_view_border_px > 0 &&
      options.perception_source == PerceptionSource::kPointCloud && view.intrinsics) {
    s.in_view = inView(view, options.push_view_border_px);
  }
  s.width_tolerance_m = std::max(s.width_tolerance_m, options.grasp_width_tolerance_m);
  s.singulation = s.singulation || options.max_singulations > 0;
  s.turned_grasps = s.turned_grasps || options.turned_grasps;
  if (s.grasp_yaw_step_deg <= 0.0) s.grasp_yaw_step_deg = options.grasp_yaw_step_deg;
  if (s.grasp_raise_step_m <= 0.0) s.grasp_raise_step_m = options.grasp_raise_step_m;
  s.low_pushes = s.low_pushes || options.low_pushes;
  if (options.push_workspace_radius_m > 0 || options.push_workspace_min_radius_m > 0) {
    s.workspace_center = robot.shoulder();
    if (options.push_workspace_radius_m > 0) s.workspace_radius_m = options.push_workspace_radius_m;
    s.workspace_min_radius_m = options.push_workspace_min_radius_m;
  }
  return s;
}

Decision decide(const PerceivedView& view, const LoopMemory& memory,
                const kinematics::RobotModel& robot, const LoopOptions& options,
                const Backends& backends) {
  if (!backends.checker) throw InvalidArgument("decide: Backends::checker is required");
  Decision d;
  const geometry::StateOptions base_state = viewStateOptions(view, robot, options);
  // Cycle rule: the pushes made from an earlier view that this one repeats.
  std::vector<BarredPush> barred = options.revisit_tolerance_m > 0
                                       ? cyclePushes(centroidsOf(view.objects), memory.pushed_views,
                                                     options.revisit_tolerance_m, &d.revisits)
                                       : std::vector<BarredPush>{};
  // A missed push stays barred in both passes: it is never repeated unchanged.
  std::vector<BarredPush> missed;
  d.missed_push = missedPush(view, memory, options, &missed);
  barred.insert(barred.end(), missed.begin(), missed.end());
  std::vector<BarredPush> kept;
  for (const BarredPush& b : barred)
    if (!b.releasable) kept.push_back(b);
  // Down the ladder (from the stall rule's rung) with the cycle rule's pushes barred; when
  // nothing at all is actionable without them, once more with them allowed: a repeated push
  // beats stopping with objects on the table (the next view may differ, and its own repeated
  // pushes are barred in turn).
  bool has_action = false;
  bool timed_out = false;
  int tries = 0;
  std::vector<RolledGrasp> rolled;  // the tight grasps rolled out so far, over all rungs
  for (int pass = 0; pass < 2 && !has_action && !timed_out; ++pass) {
    if (pass == 1) {
      if (barred.size() == kept.size()) break;
      barred = kept;
      d.barred_pushes_released = true;
    }
    for (std::size_t rung = memory.first_rung; rung < options.ladder.size(); ++rung) {
      RungTry t =
          tryRung(view, memory, backends, options, base_state, rung, barred, tries++, &rolled);
      d.ik_timeouts += t.ik_timeouts;
      if (d.barred_pushes.empty()) d.barred_pushes = std::move(t.barred_texts);
      d.state_ms += t.state_ms;
      d.planning_ms += t.planning_ms;
      d.reachability_ms += t.ik_ms;
      d.motion_stats += t.motion;
      d.grasp_check_ms += t.grasp_check_ms;
      d.grasp_checks = std::move(t.grasp_checks);
      d.rung = static_cast<int>(rung);
      for (const auto& b : t.planned.backtracks) d.backtracks.push_back(b);
      d.state = std::move(t.state);
      d.planned = std::move(t.planned);
      has_action = hasAction(d.planned);
      if (has_action) {
        d.checked_joints = t.reach.joints;
        d.motion = std::move(t.reach);
        break;
      }
      if (d.planned.result.status == symbolic::PlanStatus::kTimeout) {
        timed_out = true;
        break;
      }
    }
  }
  for (auto o : d.planned.unactionable)
    d.dropped_from_goal.push_back(d.planned.state.objects[static_cast<std::size_t>(o)].name);
  for (auto o : d.planned.uncleared)
    d.dropped_from_goal.push_back(d.planned.state.objects[static_cast<std::size_t>(o)].name);
  std::sort(d.dropped_from_goal.begin(), d.dropped_from_goal.end());
  if (has_action && backends.predictor && options.lookahead.enabled &&
      options.strategy == Strategy::kPlanner && options.allow_pushes) {
    lookAhead(view, memory, backends, options, base_state, d);
  }
  if (has_action) setAction(view, options, d);
  return d;
}

void remember(LoopMemory& memory, const IterationRecord& record, const LoopOptions& options) {
  if (!record.action) return;
  const symbolic::Action& action = *record.action;
  // A slipped grasp leaves idle_actions as it was: neither progress nor idleness
  // (LoopOptions::slipped_grasp_limit bounds it instead).
  if (record.outcome.progress()) {
    memory.idle_actions = 0;
    memory.slipped_grasps = 0;
  } else if (record.outcome.fault == kFaultGraspSlip) {
    ++memory.slipped_grasps;
  } else {
    ++memory.idle_actions;
  }
  if (!record.outcome.removed.empty() || !record.outcome.fell_off_table.empty()) {
    memory.stalled_pushes = 0;
    memory.first_rung = 0;
  } else if (action.kind == symbolic::Action::Kind::kPush && options.stall_pushes > 0 &&
             ++memory.stalled_pushes >= options.stall_pushes) {
    memory.stalled_pushes = 0;
    // Not into the last rung, whose pushes may shove others along: two objects moving
    // together are what stalls, and shoving is how they do.
    const std::size_t cap = options.ladder.size() >= 2 ? options.ladder.size() - 2 : 0;
    memory.first_rung =
        std::max(memory.first_rung, std::min(static_cast<std::size_t>(record.rung) + 1, cap));
  }
  if (action.kind == symbolic::Action::Kind::kSingulate) {
    const auto o = static_cast<std::size_t>(action.object);
    LoopMemory::Singulation s;
    s.iteration = record.iteration;
    s.centroid = record.objects[o].centroid;
    s.extents = tableExtents(record.objects[o]);
    s.length_m = record.geometry[o].singulation.push.length_m;
    s.count = singulationsAt(memory, record.objects[o], options) + 1;
    memory.singulations.push_back(s);
  }
  if (action.kind == symbolic::Action::Kind::kPush) {
    LoopMemory::PushedView view;
    view.iteration = record.iteration;
    view.centroids = centroidsOf(record.objects);
    view.object = static_cast<std::size_t>(action.object);
    const geometry::PushInfo& push =
        record.geometry[view.object].pushes[static_cast<std::size_t>(action.dir)];
    view.direction = push.direction;
    view.length_m = push.length_m;
    view.action = record.action_text;
    memory.pushed_views.push_back(std::move(view));
  }
}

}  // namespace tableclear::pipeline
