#include "tableclear/pipeline/loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/pipeline/reactive.hpp"

namespace tableclear::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// The grasp-only strategy: no push exists.
void removePushes(symbolic::State& state) {
  for (auto& o : state.objects) o.push_feasible.fill(false);
  state.block_push.clear();
}

/// For each object of `now`, the index of the object of `then` within `tolerance_m` of it, one
/// to one (nearest first); empty unless every object of both views is matched.
std::vector<std::size_t> matchViews(const std::vector<ObjectModel>& now, const std::vector<ObjectModel>& then,
                                    double tolerance_m) {
  if (now.empty() || now.size() != then.size()) return {};
  std::vector<std::size_t> match(now.size());
  std::vector<char> used(then.size(), 0);
  for (std::size_t i = 0; i < now.size(); ++i) {
    double best = tolerance_m;
    std::size_t best_j = then.size();
    for (std::size_t j = 0; j < then.size(); ++j) {
      const double d = (now[i].centroid - then[j].centroid).norm();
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

/// A push the cycle rule bars: object `object` of the current view, along `direction`.
struct BarredPush {
  std::size_t object;
  Eigen::Vector3d direction;
};

/// The cycle rule (LoopOptions::revisit_tolerance_m): for every earlier push whose view `now`
/// repeats, that push's object in `now` and its direction. The earlier iterations go to
/// `revisits`.
std::vector<BarredPush> cyclePushes(const std::vector<ObjectModel>& now, const std::vector<IterationRecord>& records,
                                    double tolerance_m, std::vector<int>* revisits) {
  std::vector<BarredPush> barred;
  for (const IterationRecord& earlier : records) {
    if (!earlier.action || earlier.action->kind != symbolic::Action::Kind::kPush) continue;
    const auto match = matchViews(now, earlier.objects, tolerance_m);
    if (match.empty()) continue;
    revisits->push_back(earlier.iteration);
    const auto pushed = static_cast<std::size_t>(earlier.action->object);
    const Eigen::Vector3d dir =
        earlier.geometry[pushed].pushes[static_cast<std::size_t>(earlier.action->dir)].direction;
    for (std::size_t i = 0; i < match.size(); ++i) {
      if (match[i] == pushed) barred.push_back({i, dir});
    }
  }
  return barred;
}

/// Makes the barred pushes (directions within 25° of a barred one) infeasible in `s`, with
/// status kRepeatsACycle, and drops their block_push facts. Returns them as action texts,
/// sorted, e.g. "(push o1 dir2)".
std::vector<std::string> barPushesIn(const std::vector<BarredPush>& barred, geometry::StateResult& s) {
  const double cos_max = std::cos(25.0 * EIGEN_PI / 180.0);
  std::vector<std::string> texts;
  for (const BarredPush& b : barred) {
    for (std::size_t d = 0; d < symbolic::kNumDirections; ++d) {
      geometry::PushInfo& push = s.objects[b.object].pushes[d];
      if (push.direction.dot(b.direction) < cos_max) continue;
      push.status = geometry::PushStatus::kRepeatsACycle;
      push.length_m = 0.0;
      s.state.objects[b.object].push_feasible[d] = false;
      texts.push_back(symbolic::toString(
          symbolic::Action::push(static_cast<symbolic::ObjectId>(b.object), static_cast<symbolic::DirectionId>(d)),
          s.state));
    }
  }
  // A barred push's blockers no longer matter.
  auto& facts = s.state.block_push;
  facts.erase(std::remove_if(facts.begin(), facts.end(),
                             [&s](const symbolic::BlockPush& f) {
                               return !s.state.objects[static_cast<std::size_t>(f.pushed)]
                                           .push_feasible[static_cast<std::size_t>(f.dir)];
                             }),
              facts.end());
  std::sort(texts.begin(), texts.end());
  texts.erase(std::unique(texts.begin(), texts.end()), texts.end());
  return texts;
}

struct Perceived {
  perception::PerceptionStatus status = perception::PerceptionStatus::kOk;
  std::string message;
  TablePlane table;
  std::vector<ObjectModel> objects;
  std::size_t points = 0;
};

Perceived perceiveObservation(Environment& env, const LoopOptions& options, const DepthFrame& frame) {
  Perceived out;
  out.points = static_cast<std::size_t>(std::count_if(frame.depth_m.begin(), frame.depth_m.end(),
                                                      [](float d) { return std::isfinite(d); }));
  if (options.perception_source == PerceptionSource::kGroundTruth) {
    const std::optional<Scene> truth = env.groundTruth();
    if (!truth) {
      throw std::invalid_argument("perception source ground_truth needs an environment with ground truth");
    }
    PerfectPerceptionResult seen = perceiveGroundTruth(*truth, options.ground_truth_perception);
    out.table = std::move(seen.table);
    out.objects = std::move(seen.models);
    return out;
  }
  const perception::Cloud cloud = perception::cloudFromDepthFrame(frame);
  perception::PerceptionInput input;
  input.cloud = &cloud;
  input.frame = perception::FrameSource::kCameraPose;
  input.camera_to_scene = frame.camera_to_scene;
  perception::PerceptionResult r = perception::perceive(input, options.perception);
  if (options.act_on_clipped_objects && r.status == perception::PerceptionStatus::kOk && r.objects.empty() &&
      r.dropped_at_image_border > 0) {
    // Only objects cut by the image border are left (shoved there by a neighbour, or fallen
    // over and rolled): model them from what is seen rather than stop with them on the table.
    perception::PerceptionOptions keep_clipped = options.perception;
    keep_clipped.image_border_px = 0;
    keep_clipped.table_edge_margin_m = 0.0;  // the table seen ends at the image border too
    r = perception::perceive(input, keep_clipped);
    r.message += " (objects at the image's edge kept: nothing else is left)";
  }
  out.status = r.status;
  out.message = r.message;
  out.table = std::move(r.table);
  out.objects = std::move(r.objects);
  return out;
}

}  // namespace

const char* strategyName(Strategy strategy) {
  switch (strategy) {
    case Strategy::kPlanner: return "planner";
    case Strategy::kGraspOnly: return "grasp-only";
    case Strategy::kReactive: return "reactive";
  }
  return "?";
}

Strategy strategyFromName(const std::string& name) {
  for (Strategy s : {Strategy::kPlanner, Strategy::kGraspOnly, Strategy::kReactive}) {
    if (name == strategyName(s)) return s;
  }
  throw std::invalid_argument("unknown strategy '" + name + "' (expected planner, grasp-only or reactive)");
}

const char* stopReasonName(StopReason reason) {
  switch (reason) {
    case StopReason::kCleared: return "cleared";
    case StopReason::kMaxIterations: return "max_iterations";
    case StopReason::kNoProgress: return "no_progress";
    case StopReason::kNothingActionable: return "nothing_actionable";
    case StopReason::kPerceptionFailed: return "perception_failed";
  }
  return "?";
}

void LoopOptions::validate() const {
  if (ladder.empty()) throw std::invalid_argument("LoopOptions::ladder is empty");
  for (std::size_t i = 0; i < ladder.size(); ++i) {
    const double c = ladder[i].grasp_clearance_m;
    if (!std::isfinite(c) || c < 0.0) throw std::invalid_argument("LoopOptions::ladder: clearance must be finite and >= 0");
    if (i == 0) continue;
    const Rung& p = ladder[i - 1];
    const Rung& r = ladder[i];
    const bool no_stricter = c <= p.grasp_clearance_m && (!r.path_blocks_push || p.path_blocks_push) &&
                             (!r.gripper_path_blocks_push || p.gripper_path_blocks_push);
    const bool same = c == p.grasp_clearance_m && r.path_blocks_push == p.path_blocks_push &&
                      r.gripper_path_blocks_push == p.gripper_path_blocks_push;
    if (!no_stricter || same) {
      throw std::invalid_argument("LoopOptions::ladder: each rung must be more relaxed than the one before");
    }
  }
  if (push_view_border_px < 0) throw std::invalid_argument("LoopOptions::push_view_border_px must be >= 0");
  if (!(grasp_width_tolerance_m >= 0)) throw std::invalid_argument("LoopOptions::grasp_width_tolerance_m must be >= 0");
  if (!(push_workspace_radius_m >= 0)) throw std::invalid_argument("LoopOptions::push_workspace_radius_m must be >= 0");
  if (!(push_workspace_min_radius_m >= 0) ||
      (push_workspace_radius_m > 0 && push_workspace_min_radius_m >= push_workspace_radius_m)) {
    throw std::invalid_argument("LoopOptions::push_workspace_min_radius_m must be >= 0 and below push_workspace_radius_m");
  }
  if (max_iterations < 1) throw std::invalid_argument("LoopOptions::max_iterations must be >= 1");
  if (no_progress_limit < 1) throw std::invalid_argument("LoopOptions::no_progress_limit must be >= 1");
  if (stall_pushes < 0) throw std::invalid_argument("LoopOptions::stall_pushes must be >= 0");
  if (!(revisit_tolerance_m >= 0)) throw std::invalid_argument("LoopOptions::revisit_tolerance_m must be >= 0");
  if (perception_source == PerceptionSource::kPointCloud) perception.validate();
  ground_truth_perception.validate();
  reach.ik.validate();
}

StageTimes& StageTimes::operator+=(const StageTimes& o) {
  observe_ms += o.observe_ms;
  perception_ms += o.perception_ms;
  state_ms += o.state_ms;
  planning_ms += o.planning_ms;
  reachability_ms += o.reachability_ms;
  execution_ms += o.execution_ms;
  execution_sim_s += o.execution_sim_s;
  return *this;
}

RunResult runLoop(Environment& env, const kinematics::RobotModel& robot, const LoopOptions& options) {
  options.validate();
  RunResult run;
  int idle_actions = 0;  // consecutive executed actions that changed nothing
  int stalled_pushes = 0;  // consecutive pushes that removed nothing
  std::size_t first_rung = 0;  // raised by the stall rule, reset when something is removed

  for (int iteration = 1;; ++iteration) {
    IterationRecord rec;
    rec.iteration = iteration;

    // --- observe, perceive
    auto t0 = Clock::now();
    const DepthFrame frame = env.observe();
    rec.times.observe_ms = msSince(t0);
    t0 = Clock::now();
    Perceived seen = perceiveObservation(env, options, frame);
    rec.times.perception_ms = msSince(t0);
    rec.observed_points = seen.points;
    rec.perception_status = seen.status;
    rec.objects = seen.objects;

    // --- stop rule, part 1
    const std::optional<Scene> truth = env.groundTruth();
    const bool table_clear = truth ? truth->objects.empty()
                                   : (seen.status == perception::PerceptionStatus::kOk && seen.objects.empty());
    std::optional<StopReason> stop;
    if (table_clear) {
      stop = StopReason::kCleared;
    } else if (iteration > options.max_iterations) {
      stop = StopReason::kMaxIterations;
    } else if (idle_actions >= options.no_progress_limit) {
      stop = StopReason::kNoProgress;
    } else if (seen.status != perception::PerceptionStatus::kOk) {
      stop = StopReason::kPerceptionFailed;
    } else if (seen.objects.empty()) {
      // Ground truth has objects the camera cannot separate from the table (or hidden ones).
      stop = StopReason::kNothingActionable;
    }
    if (stop) {
      run.final_perception = seen.message;
      run.stop = *stop;
      run.cleared = *stop == StopReason::kCleared;
      break;
    }

    // --- state and plan, down the clearance ladder until there is something to do
    symbolic::BacktrackingResult planned;
    geometry::StateResult state_result;
    double ik_ms = 0.0;
    double planning_ms = 0.0;
    // What does not change from rung to rung: the view, the width tolerance, turned grasps and
    // the workspace.
    geometry::StateOptions base_state = options.state;
    if (options.push_view_border_px > 0 && options.perception_source == PerceptionSource::kPointCloud) {
      base_state.in_view = [&frame, border = static_cast<double>(options.push_view_border_px),
                            to_camera = frame.camera_to_scene.inverse()](const Eigen::Vector3d& p) {
        return frame.intrinsics.projectsInside(to_camera * p, border);
      };
    }
    base_state.width_tolerance_m = std::max(base_state.width_tolerance_m, options.grasp_width_tolerance_m);
    base_state.turned_grasps = base_state.turned_grasps || options.turned_grasps;
    if (options.push_workspace_radius_m > 0 || options.push_workspace_min_radius_m > 0) {
      base_state.workspace_center = robot.shoulder();
      if (options.push_workspace_radius_m > 0) base_state.workspace_radius_m = options.push_workspace_radius_m;
      base_state.workspace_min_radius_m = options.push_workspace_min_radius_m;
    }
    // Cycle rule: the pushes made from an earlier view that this one repeats.
    std::vector<BarredPush> barred =
        options.revisit_tolerance_m > 0 ? cyclePushes(seen.objects, run.records, options.revisit_tolerance_m, &rec.revisits)
                                        : std::vector<BarredPush>{};
    // Down the ladder with the cycle rule's pushes barred; when nothing at all is actionable
    // without them, once more with them allowed: a repeated push beats stopping with objects on
    // the table (the next view may differ, and its own repeated pushes are barred in turn).
    bool has_action = false;
    bool timed_out = false;
    for (int pass = 0; pass < 2 && !has_action && !timed_out; ++pass) {
      if (pass == 1) {
        if (barred.empty()) break;
        barred.clear();
        rec.barred_pushes_released = true;
      }
      for (std::size_t rung = first_rung; rung < options.ladder.size(); ++rung) {
        geometry::StateOptions state_options = base_state;
        state_options.grasp_clearance_m = options.ladder[rung].grasp_clearance_m;
        state_options.path_blocks_push = options.ladder[rung].path_blocks_push;
        state_options.gripper_path_blocks_push = options.ladder[rung].gripper_path_blocks_push;
        t0 = Clock::now();
        state_result = geometry::generateState(seen.objects, seen.table, state_options);
        if (!options.allow_pushes || options.strategy == Strategy::kGraspOnly) removePushes(state_result.state);
        std::vector<std::string> barred_here = barPushesIn(barred, state_result);
        if (rec.barred_pushes.empty()) rec.barred_pushes = std::move(barred_here);
        rec.times.state_ms += msSince(t0);

        reach::ArmOracle rung_oracle(robot, state_result, seen.table, options.reach);
        t0 = Clock::now();
        if (options.strategy == Strategy::kReactive) {
          ReactiveOptions reactive;
          reactive.seed = options.seed * 2654435761u + static_cast<std::uint32_t>(iteration);
          reactive.max_backtracks = options.planning.max_backtracks;
          planned = reactiveDecision(state_result.state, rung_oracle, reactive);
        } else {
          planned = symbolic::planWithBacktracking(state_result.state, rung_oracle, options.planning);
        }
        const double total_ms = msSince(t0);
        ik_ms += rung_oracle.ikTimeMs();
        planning_ms += total_ms - rung_oracle.ikTimeMs();
        rec.rung = static_cast<int>(rung);
        rec.grasp_clearance_m = options.ladder[rung].grasp_clearance_m;
        rec.path_blocks_push = options.ladder[rung].path_blocks_push;
        rec.gripper_path_blocks_push = options.ladder[rung].gripper_path_blocks_push;
        for (const auto& b : planned.backtracks) rec.backtracks.push_back(b);
        has_action = planned.result.status == symbolic::PlanStatus::kSolved && !planned.result.plan.empty();
        if (has_action) {
          rec.joints = rung_oracle.last().joints;
          break;
        }
        if (planned.result.status == symbolic::PlanStatus::kTimeout) {
          timed_out = true;
          break;
        }
      }
    }
    rec.times.planning_ms = planning_ms;
    rec.times.reachability_ms = ik_ms;
    rec.state = planned.state;
    rec.geometry = state_result.objects;
    rec.plan = planned.result;
    for (auto o : planned.unactionable) rec.dropped_from_goal.push_back(planned.state.objects[static_cast<std::size_t>(o)].name);
    for (auto o : planned.uncleared) rec.dropped_from_goal.push_back(planned.state.objects[static_cast<std::size_t>(o)].name);
    std::sort(rec.dropped_from_goal.begin(), rec.dropped_from_goal.end());
    run.dropped_from_goal = rec.dropped_from_goal;
    run.backtracks += static_cast<int>(rec.backtracks.size());

    if (planned.result.status != symbolic::PlanStatus::kSolved || planned.result.plan.empty()) {
      run.records.push_back(rec);
      run.times += rec.times;
      if (options.on_iteration) options.on_iteration(run.records.back());
      run.iterations = iteration;
      run.final_perception = seen.message;
      run.stop = StopReason::kNothingActionable;
      break;
    }

    // --- execute the first action
    const symbolic::Action action = planned.result.plan.front();
    rec.action = action;
    rec.action_text = symbolic::toString(action, planned.state);
    std::vector<geometry::Waypoint> waypoints =
        geometry::actionWaypoints(state_result, action, seen.table, options.reach.waypoints);
    std::vector<Eigen::VectorXd> joints = rec.joints;
    if (action.kind == symbolic::Action::Kind::kPush) {
      // actionWaypoints appends the grasp at the pushed pose (checked, not executed now).
      const auto& push = state_result.objects[static_cast<std::size_t>(action.object)]
                             .pushes[static_cast<std::size_t>(action.dir)];
      const std::size_t push_waypoints = geometry::pushWaypoints(push, seen.table, options.reach.waypoints).size();
      waypoints.resize(std::min(waypoints.size(), push_waypoints));
      if (joints.size() > push_waypoints) joints.resize(push_waypoints);
    }
    rec.waypoints = waypoints;
    t0 = Clock::now();
    rec.outcome = env.execute(action, seen.objects[static_cast<std::size_t>(action.object)], waypoints, joints);
    rec.times.execution_ms = msSince(t0);
    rec.times.execution_sim_s = rec.outcome.sim_s;

    ++run.actions;
    if (action.kind == symbolic::Action::Kind::kGrasp) {
      ++run.grasps;
      if (!rec.outcome.grasp_succeeded) ++run.failed_grasps;
    } else {
      ++run.pushes;
    }
    for (const auto& n : rec.outcome.removed) run.removed.push_back(n);
    for (const auto& n : rec.outcome.fell_off_table) run.fell_off_table.push_back(n);
    idle_actions = rec.outcome.progress() ? 0 : idle_actions + 1;
    if (!rec.outcome.removed.empty() || !rec.outcome.fell_off_table.empty()) {
      stalled_pushes = 0;
      first_rung = 0;
    } else if (action.kind == symbolic::Action::Kind::kPush && options.stall_pushes > 0 &&
               ++stalled_pushes >= options.stall_pushes) {
      stalled_pushes = 0;
      // Not into the last rung, whose pushes may shove others along: two objects moving
      // together are what stalls, and shoving is how they do.
      const std::size_t cap = options.ladder.size() >= 2 ? options.ladder.size() - 2 : 0;
      first_rung = std::max(first_rung, std::min(static_cast<std::size_t>(rec.rung) + 1, cap));
    }

    run.records.push_back(rec);
    run.times += rec.times;
    run.iterations = iteration;
    if (options.on_iteration) options.on_iteration(run.records.back());
  }
  return run;
}

}  // namespace tableclear::pipeline
