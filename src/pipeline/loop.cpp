#include "tableclear/pipeline/loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "tableclear/core/error.hpp"
#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/core/stopwatch.hpp"
#include "tableclear/pipeline/faults.hpp"

namespace tableclear::pipeline {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kDegPerRad = 57.295779513082321;

/// Observe → perceive: the perceiver on the frame, or ground truth modelled from above. The
/// perceiver is there for point-cloud perception (Loop's constructor checks).
PerceivedView perceiveObservation(Environment& env, Perceiver* perceiver,
                                  const LoopOptions& options, const DepthFrame& frame) {
  PerceivedView out;
  if (const std::optional<Eigen::VectorXd> q = env.armConfiguration()) out.arm_q = *q;
  out.intrinsics = frame.intrinsics;
  out.camera_to_scene = frame.camera_to_scene;
  out.points = static_cast<std::size_t>(std::count_if(frame.depth_m.begin(), frame.depth_m.end(),
                                                      [](float d) { return std::isfinite(d); }));
  if (options.perception_source == PerceptionSource::kGroundTruth) {
    const std::optional<Scene> truth = env.groundTruth();
    if (!truth) {
      throw InvalidArgument(
          "perception source ground_truth needs an environment with ground truth");
    }
    PerfectPerceptionResult seen = perceiveGroundTruth(*truth, options.ground_truth_perception);
    out.table = std::move(seen.table);
    out.objects = std::move(seen.models);
    return out;
  }
  Segmentation r = perceiver->perceive({&frame}, false);
  if (options.act_on_clipped_objects && r.status == PerceptionStatus::kOk && r.objects.empty() &&
      r.dropped_at_image_border > 0) {
    // Only objects cut by the image border are left (shoved there by a neighbour, or fallen
    // over and rolled): model them from what is seen rather than stop with them on the table.
    r = perceiver->perceive({&frame}, true);
    r.message += " (objects at the image's edge kept: nothing else is left)";
  }
  out.status = r.status;
  out.message = r.message;
  out.table = std::move(r.table);
  out.objects = std::move(r.objects);
  return out;
}

/// An observation perception found a table in, or the last of the tries.
struct Observation {
  DepthFrame frame;  ///< its camera pose corrected (LoopMemory::camera_correction)
  PerceivedView seen;
  double observe_ms = 0.0;
  double perception_ms = 0.0;
  int retries = 0;                  ///< observations perception failed on before `frame`
  std::vector<std::string> faults;  ///< injected into the observations (dropped frames)
  IterationRecord::TableRegistration registration;
  bool stopped = false;  ///< the step's termination condition said stop: `seen` is not a view
};

/// Table registration (LoopOptions::table_height_m): the rigid motion that puts the perceived
/// table plane onto the known one — the rotation between their normals about the perceived
/// table's middle (its outline's mean; without an outline, the point under the camera), then
/// the shift along the known normal. nullopt when the two agree within the _min_ bounds or
/// differ beyond the _max_ ones.
std::optional<Pose> tableCorrection(const TablePlane& seen, const Pose& camera_to_scene,
                                    const LoopOptions& o,
                                    IterationRecord::TableRegistration* registration) {
  const TablePlane known{Eigen::Vector3d::UnitZ(), -*o.table_height_m, {}};
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : seen.outline) pivot += p;
  pivot = seen.outline.empty() ? seen.project(camera_to_scene.translation())
                               : seen.project(pivot / static_cast<double>(seen.outline.size()));
  const Eigen::Vector3d up = seen.normal.dot(known.normal) < 0 ? -seen.normal : seen.normal;
  const double tilt_deg =
      std::acos(std::clamp(up.normalized().dot(known.normal), -1.0, 1.0)) * kDegPerRad;
  const double offset_m = known.signedDistance(pivot);
  registration->tilt_deg = tilt_deg;
  registration->offset_m = offset_m;
  if (!std::isfinite(tilt_deg) || !std::isfinite(offset_m)) return std::nullopt;
  if (tilt_deg < o.table_registration_min_deg && std::abs(offset_m) < o.table_registration_min_m)
    return std::nullopt;
  if (tilt_deg > o.table_registration_max_deg || std::abs(offset_m) > o.table_registration_max_m)
    return std::nullopt;
  const Eigen::Matrix3d r =
      Eigen::Quaterniond::FromTwoVectors(up.normalized(), known.normal).toRotationMatrix();
  Pose c = Pose::Identity();
  c.linear() = r;
  c.translation() = known.project(pivot) - r * pivot;
  return c;
}

/// Observe → perceive; when perception finds no table (a dropped or empty frame, a glitch),
/// observe again, up to LoopOptions::perception_retries times, before stop rule 4 may stop.
/// Each frame's reported camera pose is corrected by table registration first; a table that
/// still differs from the known one refines the correction and the frame is perceived again.
Observation observeUntilPerceived(Environment& env, Perceiver* perceiver,
                                  const LoopOptions& options, LoopMemory& memory,
                                  const Termination& stop) {
  Observation obs;
  for (;;) {
    auto t0 = Clock::now();
    obs.frame = env.observe();
    obs.observe_ms += msSince(t0);
    if (std::string f = env.lastObservationFault(); !f.empty()) obs.faults.push_back(std::move(f));
    obs.frame.camera_to_scene = memory.camera_correction * obs.frame.camera_to_scene;
    if (stop()) {
      obs.stopped = true;
      return obs;
    }
    t0 = Clock::now();
    obs.seen = perceiveObservation(env, perceiver, options, obs.frame);
    const bool ok = obs.seen.status == PerceptionStatus::kOk;
    if (ok && options.table_height_m &&
        options.perception_source == PerceptionSource::kPointCloud) {
      if (const std::optional<Pose> c = tableCorrection(obs.seen.table, obs.frame.camera_to_scene,
                                                        options, &obs.registration)) {
        obs.registration.applied = true;
        memory.camera_correction = *c * memory.camera_correction;
        obs.frame.camera_to_scene = *c * obs.frame.camera_to_scene;
        obs.seen = perceiveObservation(env, perceiver, options, obs.frame);
      }
    }
    obs.perception_ms += msSince(t0);
    if (obs.seen.status == PerceptionStatus::kStopped) {
      obs.stopped = true;
      return obs;
    }
    if (obs.seen.status == PerceptionStatus::kOk || obs.retries >= options.perception_retries)
      return obs;
    ++obs.retries;
  }
}

/// How many perceived objects are wider than the gripper opens, both ways: they may be several
/// objects seen as one (LoopOptions::look_again, geometry's ambiguous rule).
std::size_t countWiderThanTheGripper(const std::vector<ObjectModel>& objects,
                                     const LoopOptions& options) {
  return static_cast<std::size_t>(
      std::count_if(objects.begin(), objects.end(), [&options](const ObjectModel& m) {
        return geometry::widerThanTheGripper(m, options.state);
      }));
}

/// The auxiliary look-again (LoopOptions::look_again): when the first view has a segment that
/// may be several objects and the environment has a second view, both views fused, perceived
/// again; `seen` becomes that view when perception succeeds on it.
LookAgain lookAgain(Environment& env, Perceiver* perceiver, const LoopOptions& options,
                    const DepthFrame& first, PerceivedView* seen) {
  LookAgain look;
  if (!options.look_again || options.perception_source != PerceptionSource::kPointCloud ||
      seen->status != PerceptionStatus::kOk) {
    return look;
  }
  look.ambiguous_before = countWiderThanTheGripper(seen->objects, options);
  if (look.ambiguous_before == 0) return look;
  const auto t0 = Clock::now();
  const std::optional<DepthFrame> second = env.observeAgain();
  if (!second) return look;
  look.taken = true;
  look.objects_before = seen->objects.size();
  look.points = static_cast<std::size_t>(std::count_if(
      second->depth_m.begin(), second->depth_m.end(), [](float d) { return std::isfinite(d); }));
  Segmentation r = perceiver->perceive({&first, &*second}, false);
  if (r.status == PerceptionStatus::kOk) {
    seen->message = r.message + " (two views fused)";
    seen->table = std::move(r.table);
    seen->objects = std::move(r.objects);
  }
  look.objects_after = seen->objects.size();
  look.ambiguous_after = countWiderThanTheGripper(seen->objects, options);
  look.ms = msSince(t0);
  return look;
}

/// The record of an iteration that planned, from its view and decision.
IterationRecord recordOf(int iteration, PerceivedView&& view, Decision&& d,
                         const LoopOptions& options) {
  IterationRecord rec;
  rec.iteration = iteration;
  rec.observed_points = view.points;
  rec.perception_status = view.status;
  rec.objects = std::move(view.objects);
  rec.times.state_ms = d.state_ms;
  rec.times.planning_ms = d.planning_ms;
  rec.times.reachability_ms = d.reachability_ms;
  rec.times.prediction_ms = d.lookahead.ms + d.grasp_check_ms;
  rec.lookahead = std::move(d.lookahead);
  rec.grasp_checks = std::move(d.grasp_checks);
  rec.rung = d.rung;
  const LoopOptions::Rung& rung = options.ladder[static_cast<std::size_t>(d.rung)];
  rec.grasp_clearance_m = rung.grasp_clearance_m;
  rec.path_blocks_push = rung.path_blocks_push;
  rec.gripper_path_blocks_push = rung.gripper_path_blocks_push;
  rec.revisits = std::move(d.revisits);
  rec.barred_pushes = std::move(d.barred_pushes);
  rec.barred_pushes_released = d.barred_pushes_released;
  rec.missed_push = std::move(d.missed_push);
  rec.backtracks = std::move(d.backtracks);
  rec.state = std::move(d.planned.state);
  rec.geometry = std::move(d.state.objects);
  rec.plan = std::move(d.planned.result);
  rec.dropped_from_goal = std::move(d.dropped_from_goal);
  rec.joints = std::move(d.checked_joints);
  rec.action = d.action;
  rec.action_text = std::move(d.action_text);
  rec.waypoints = std::move(d.waypoints);
  rec.segments = d.motion.segments;
  rec.motion = std::move(d.motion_stats);
  rec.times.motion_planning_ms = rec.motion.totalMs();
  return rec;
}

}  // namespace

const char* strategyName(Strategy strategy) {
  switch (strategy) {
    case Strategy::kPlanner:
      return "planner";
    case Strategy::kGraspOnly:
      return "grasp-only";
    case Strategy::kReactive:
      return "reactive";
  }
  return "?";
}

Strategy strategyFromName(const std::string& name) {
  for (Strategy s : {Strategy::kPlanner, Strategy::kGraspOnly, Strategy::kReactive}) {
    if (name == strategyName(s)) return s;
  }
  throw InvalidArgument("unknown strategy '" + name +
                        "' (expected planner, grasp-only or reactive)");
}

const char* stopReasonName(StopReason reason) {
  switch (reason) {
    case StopReason::kCleared:
      return "cleared";
    case StopReason::kMaxIterations:
      return "max_iterations";
    case StopReason::kNoProgress:
      return "no_progress";
    case StopReason::kNothingActionable:
      return "nothing_actionable";
    case StopReason::kPerceptionFailed:
      return "perception_failed";
    case StopReason::kCancelled:
      return "cancelled";
    case StopReason::kStepDeadline:
      return "step_deadline";
  }
  return "?";
}

void LoopOptions::validate() const {
  if (ladder.empty()) throw InvalidArgument("LoopOptions::ladder is empty");
  for (std::size_t i = 0; i < ladder.size(); ++i) {
    const double c = ladder[i].grasp_clearance_m;
    if (!std::isfinite(c) || c < 0.0)
      throw InvalidArgument("LoopOptions::ladder: clearance must be finite and >= 0");
    if (i == 0) continue;
    const Rung& p = ladder[i - 1];
    const Rung& r = ladder[i];
    const bool no_stricter = c <= p.grasp_clearance_m &&
                             (!r.path_blocks_push || p.path_blocks_push) &&
                             (!r.gripper_path_blocks_push || p.gripper_path_blocks_push);
    const bool same = c == p.grasp_clearance_m && r.path_blocks_push == p.path_blocks_push &&
                      r.gripper_path_blocks_push == p.gripper_path_blocks_push;
    if (!no_stricter || same) {
      throw InvalidArgument(
          "LoopOptions::ladder: each rung must be more relaxed than the one before");
    }
  }
  if (push_view_border_px < 0)
    throw InvalidArgument("LoopOptions::push_view_border_px must be >= 0");
  if (!(grasp_width_tolerance_m >= 0))
    throw InvalidArgument("LoopOptions::grasp_width_tolerance_m must be >= 0");
  if (!(push_workspace_radius_m >= 0))
    throw InvalidArgument("LoopOptions::push_workspace_radius_m must be >= 0");
  if (!(push_workspace_min_radius_m >= 0) ||
      (push_workspace_radius_m > 0 && push_workspace_min_radius_m >= push_workspace_radius_m)) {
    throw InvalidArgument(
        "LoopOptions::push_workspace_min_radius_m must be >= 0 and below push_workspace_radius_m");
  }
  if (perception_retries < 0) throw InvalidArgument("LoopOptions::perception_retries must be >= 0");
  if (!(step_deadline_s >= 0) || !std::isfinite(step_deadline_s))
    throw InvalidArgument("LoopOptions::step_deadline_s must be finite and >= 0, got " +
                          std::to_string(step_deadline_s));
  if (!(ik_timeout_probability >= 0 && ik_timeout_probability <= 1))
    throw InvalidArgument("LoopOptions::ik_timeout_probability must be in [0, 1], got " +
                          std::to_string(ik_timeout_probability));
  if (table_height_m && !std::isfinite(*table_height_m))
    throw InvalidArgument("LoopOptions::table_height_m must be finite");
  if (!(table_registration_min_m >= 0 && table_registration_min_m <= table_registration_max_m) ||
      !(table_registration_min_deg >= 0 &&
        table_registration_min_deg <= table_registration_max_deg))
    throw InvalidArgument(
        "LoopOptions::table_registration_min_m/_deg must be >= 0 and <= their _max_");
  if (ik_timeout_retries < 0) throw InvalidArgument("LoopOptions::ik_timeout_retries must be >= 0");
  if (max_iterations < 1) throw InvalidArgument("LoopOptions::max_iterations must be >= 1");
  if (no_progress_limit < 1) throw InvalidArgument("LoopOptions::no_progress_limit must be >= 1");
  if (slipped_grasp_limit < 1)
    throw InvalidArgument("LoopOptions::slipped_grasp_limit must be >= 1");
  if (!(missed_push_fraction >= 0.0 && missed_push_fraction <= 1.0))
    throw InvalidArgument("LoopOptions::missed_push_fraction must be in [0, 1]");
  if (stall_pushes < 0) throw InvalidArgument("LoopOptions::stall_pushes must be >= 0");
  if (!(revisit_tolerance_m >= 0))
    throw InvalidArgument("LoopOptions::revisit_tolerance_m must be >= 0");
  if (max_singulations < 0) throw InvalidArgument("LoopOptions::max_singulations must be >= 0");
  if (!(singulation_match_m >= 0))
    throw InvalidArgument("LoopOptions::singulation_match_m must be >= 0");
  if (!(grasp_rollouts.min_clearance_m >= 0 && std::isfinite(grasp_rollouts.min_clearance_m)))
    throw InvalidArgument("LoopOptions::grasp_rollouts.min_clearance_m must be finite and >= 0");
  if (!(grasp_rollouts.min_p_clean > 0.0 && grasp_rollouts.min_p_clean <= 1.0))
    throw InvalidArgument("LoopOptions::grasp_rollouts.min_p_clean must be in (0, 1]");
  ground_truth_perception.validate();
  lookahead.validate();
}

MotionStats& MotionStats::operator+=(const MotionStats& o) {
  paths_planned += o.paths_planned;
  path_failures += o.path_failures;
  path_ms.insert(path_ms.end(), o.path_ms.begin(), o.path_ms.end());
  return *this;
}

double MotionStats::totalMs() const {
  double total = 0.0;
  for (double ms : path_ms) total += ms;
  return total;
}

StageTimes& StageTimes::operator+=(const StageTimes& o) {
  observe_ms += o.observe_ms;
  perception_ms += o.perception_ms;
  state_ms += o.state_ms;
  planning_ms += o.planning_ms;
  reachability_ms += o.reachability_ms;
  prediction_ms += o.prediction_ms;
  motion_planning_ms += o.motion_planning_ms;
  execution_ms += o.execution_ms;
  execution_sim_s += o.execution_sim_s;
  return *this;
}

TerminationCondition deadlineAfter(double seconds) {
  return [end = Termination::afterSeconds(seconds)] { return end(); };
}

Loop::Loop(Environment& environment, const kinematics::RobotModel& robot, Backends backends,
           LoopOptions options)
    : env_(environment), robot_(robot), backends_(backends), options_(std::move(options)) {
  options_.validate();
  if (!backends_.checker) throw InvalidArgument("Loop: Backends::checker is required");
  if (options_.perception_source == PerceptionSource::kPointCloud && !backends_.perceiver) {
    throw InvalidArgument(
        "Loop: perception source point_cloud needs a perceiver (Backends::perceiver)");
  }
}

Loop::Step Loop::stopWith(StopReason reason, const std::string& final_perception) {
  run_.final_perception = final_perception;
  run_.stop = reason;
  run_.cleared = reason == StopReason::kCleared;
  // On the floor at the end: fell off the table and never reached the bin (an object that went
  // over the edge and hung there can still be grasped from where it is).
  run_.on_floor.clear();
  for (const std::string& n : run_.fell_off_table) {
    if (std::find(run_.removed.begin(), run_.removed.end(), n) == run_.removed.end())
      run_.on_floor.push_back(n);
  }
  run_.success = run_.cleared && run_.on_floor.empty();
  result_ = reason;
  return Step{reason, nullptr};
}

void Loop::setStop(const Termination& stop) {
  options_.planning.planner.stop = stop;
  if (backends_.perceiver) backends_.perceiver->setStop(stop);
  backends_.checker->setStop(stop);
  if (backends_.predictor) backends_.predictor->setStop(stop);
  env_.setStop(stop);
}

Loop::Step Loop::step(const TerminationCondition& terminate) {
  if (result_) return Step{result_, nullptr};
  if (terminate && terminate()) return stopWith(StopReason::kCancelled, run_.final_perception);
  // One termination condition for the whole step — the caller's and the step's deadline —
  // handed to the planner, IK, OMPL, the rollouts and the environment's execution; cleared
  // when the step returns.
  Termination stop = terminate ? Termination::when(terminate) : Termination();
  if (options_.step_deadline_s > 0) stop = stop.within(options_.step_deadline_s);
  setStop(stop);
  // Cleared however the step ends, a throw included: `terminate` may refer to the caller's
  // stack, and nothing may call it after step() returned.
  struct ClearStop {
    Loop& loop;
    ~ClearStop() { loop.setStop(Termination()); }
  } clear{*this};
  return stepUntil(stop);
}

void Loop::tallyAction(const symbolic::Action& action, const ExecutionReport& outcome) {
  ++run_.actions;
  if (action.kind == symbolic::Action::Kind::kGrasp) {
    ++run_.grasps;
    if (!outcome.grasp_succeeded) ++run_.failed_grasps;
  } else if (action.kind == symbolic::Action::Kind::kSingulate) {
    ++run_.singulations;
  } else {
    ++run_.pushes;
  }
  for (const auto& n : outcome.removed) run_.removed.push_back(n);
  run_.arm = run_.arm || outcome.arm.used;
  run_.unplanned_arm_contacts += static_cast<int>(outcome.arm.contacts.size());
  run_.arm_motion_s += outcome.arm.motion_s;
  for (const auto& n : outcome.fell_off_table) run_.fell_off_table.push_back(n);
}

void Loop::tallyDecision(const IterationRecord& rec) {
  run_.looks_again += rec.look_again.taken ? 1 : 0;
  run_.missed_pushes += rec.missed_push ? 1 : 0;
  run_.pushes_predicted += static_cast<int>(rec.lookahead.predictions.size());
  run_.rollouts += rec.lookahead.rollouts;
  for (const GraspCheck& c : rec.grasp_checks) {
    ++run_.grasps_checked;
    run_.grasps_unblocked += c.unblocked ? 1 : 0;
    run_.rollouts += c.prediction.rollouts;
  }
  run_.first_actions_changed += rec.lookahead.changed ? 1 : 0;
  run_.dropped_from_goal = rec.dropped_from_goal;
  run_.backtracks += static_cast<int>(rec.backtracks.size());
}

std::optional<StopReason> Loop::stoppedBy(const Termination& stop) {
  if (stop.cancelled()) return StopReason::kCancelled;
  if (stop.expired()) return StopReason::kStepDeadline;
  return std::nullopt;
}

Loop::Step Loop::stepUntil(const Termination& stop) {
  ++memory_.iteration;

  // --- observe, perceive (looking again after a frame without a table), look again
  Observation obs = observeUntilPerceived(env_, backends_.perceiver, options_, memory_, stop);
  if (obs.stopped)
    return stopWith(stoppedBy(stop).value_or(StopReason::kCancelled),
                    "stopped before perception finished");
  PerceivedView& seen = obs.seen;
  std::vector<std::string>& faults = obs.faults;
  auto t0 = Clock::now();
  const LookAgain look =
      stop() ? LookAgain{} : lookAgain(env_, backends_.perceiver, options_, obs.frame, &seen);
  const double observe_ms = obs.observe_ms;
  const double perception_ms = obs.perception_ms + msSince(t0);
  for (const std::string& f : faults) ++run_.faults[f];

  // --- stop rule, part 1
  const std::optional<Scene> truth = env_.groundTruth();
  const bool table_clear = truth ? truth->objects.empty()
                                 : (seen.status == PerceptionStatus::kOk && seen.objects.empty());
  if (const auto reason = stopBeforePlanning(seen, table_clear, memory_, options_))
    return stopWith(*reason, seen.message);
  if (const auto reason = stoppedBy(stop)) return stopWith(*reason, seen.message);

  // --- state, plan and reach: the decision
  Decision decision = decide(seen, memory_, robot_, options_, backends_);
  // Stopped while deciding: what was decided may rest on answers cut short (a plan search, IK
  // or a motion reported as failed because it was stopped), so nothing is executed.
  if (const auto reason = stoppedBy(stop)) return stopWith(*reason, seen.message);
  const int decision_ik_timeouts = decision.ik_timeouts;
  const std::string message = seen.message;
  const std::optional<symbolic::Action> action = decision.action;
  ActionReach plan = decision.motion;
  plan.joints = decision.joints;  // the executed waypoints' (a push's checked grasp cut off)
  const std::size_t target = action ? static_cast<std::size_t>(action->object) : 0;
  ObjectModel target_model = action ? seen.objects[target] : ObjectModel{};
  if (action && action->kind == symbolic::Action::Kind::kSingulate) {
    // What the singulation pushes is its end part (and, for the environment, the object there).
    const Eigen::Vector3d part = decision.state.objects[target].singulation.part_centroid;
    target_model.centroid = part;
    target_model.top_centroid.head<2>() = part.head<2>();
  }
  IterationRecord rec = recordOf(memory_.iteration, std::move(seen), std::move(decision), options_);
  rec.times.observe_ms = observe_ms;
  rec.times.perception_ms = perception_ms;
  rec.look_again = look;
  rec.perception_retries = obs.retries;
  rec.table_registration = obs.registration;
  for (int i = 0; i < decision_ik_timeouts; ++i) faults.emplace_back(kFaultIkTimeout);
  if (decision_ik_timeouts > 0) run_.faults[kFaultIkTimeout] += decision_ik_timeouts;
  rec.faults = faults;
  tallyDecision(rec);
  if (!action) {
    run_.records.push_back(std::move(rec));
    run_.times += run_.records.back().times;
    run_.motion += run_.records.back().motion;
    if (options_.on_iteration) options_.on_iteration(run_.records.back());
    run_.iterations = memory_.iteration;
    Step s = stopWith(StopReason::kNothingActionable, message);
    s.record = &run_.records.back();
    return s;
  }

  // --- execute the first action
  t0 = Clock::now();
  rec.outcome = env_.execute(*action, target_model, rec.waypoints, plan);
  if (!rec.outcome.fault.empty()) {
    rec.faults.push_back(rec.outcome.fault);
    ++run_.faults[rec.outcome.fault];
  }
  rec.times.execution_ms = msSince(t0);
  rec.times.execution_sim_s = rec.outcome.sim_s;

  tallyAction(*action, rec.outcome);
  remember(memory_, rec, options_);

  run_.records.push_back(std::move(rec));
  run_.times += run_.records.back().times;
  run_.motion += run_.records.back().motion;
  run_.iterations = memory_.iteration;
  if (options_.on_iteration) options_.on_iteration(run_.records.back());
  // Stopped during the action: it is recorded as far as it went, and the loop ends.
  if (const auto reason = stoppedBy(stop)) {
    Step s = stopWith(*reason, message);
    s.record = &run_.records.back();
    return s;
  }
  return Step{std::nullopt, &run_.records.back()};
}

RunResult runLoop(Environment& env, const kinematics::RobotModel& robot, const Backends& backends,
                  const LoopOptions& options, const TerminationCondition& terminate) {
  Loop loop(env, robot, backends, options);
  while (!loop.done()) loop.step(terminate);
  return loop.takeRun();
}

}  // namespace tableclear::pipeline
