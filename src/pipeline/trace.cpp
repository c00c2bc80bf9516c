#include "tableclear/pipeline/trace.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

namespace tableclear::pipeline {
namespace {

using Json = nlohmann::ordered_json;

Json vec(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

Json facts(const symbolic::State& s) {
  auto name = [&](symbolic::ObjectId o) { return s.objects[static_cast<std::size_t>(o)].name; };
  Json on = Json::array(), grasp = Json::array(), push = Json::array(), ikg = Json::array(),
       ikd = Json::array();
  for (const auto& f : s.on) on.push_back({name(f.top), name(f.bottom)});
  for (const auto& f : s.block_grasp) grasp.push_back({name(f.blocker), name(f.blocked)});
  for (const auto& f : s.block_push)
    push.push_back({name(f.blocker), name(f.pushed), symbolic::directionName(f.dir)});
  for (auto o : s.ik_unfeasible_grasp) ikg.push_back(name(o));
  for (const auto& f : s.ik_unfeasible_dir)
    ikd.push_back({name(f.object), symbolic::directionName(f.dir)});
  Json out{{"on", on},
           {"block_grasp", grasp},
           {"block_push", push},
           {"ik_unfeasible_grasp", ikg},
           {"ik_unfeasible_dir", ikd}};
  // Issue 17's facts only where there are some, so that other traces read as before.
  if (!s.ik_unfeasible_singulate.empty()) {
    Json iks = Json::array();
    for (auto o : s.ik_unfeasible_singulate) iks.push_back(name(o));
    out["ik_unfeasible_singulate"] = iks;
  }
  return out;
}

/// An object's singulation in the trace's objects (only for an ambiguous object, or one taken
/// for one object after LoopOptions::max_singulations).
void addSingulation(const geometry::ObjectState& g, Json& object) {
  const geometry::PushInfo& p = g.singulation.push;
  if (g.ambiguous) {
    object["ambiguous"] = true;
    object["singulation"] = {{"status", geometry::pushStatusName(p.status)},
                             {"end", g.singulation.end},
                             {"length_m", p.length_m},
                             {"cost", p.cost}};
  } else if (p.status == geometry::PushStatus::kTooManySingulations) {
    object["singulation"] = {{"status", geometry::pushStatusName(p.status)}};
  }
}

/// The executed singulation's push geometry (trace.hpp).
Json singulationJson(const geometry::SingulationInfo& s) {
  return Json{{"end", s.end},
              {"direction", vec(s.push.direction)},
              {"length_m", s.push.length_m},
              {"clearance_m", s.push.clearance_m},
              {"cost", s.push.cost},
              {"pushing_position", vec(s.push.pushing_pose.translation())},
              {"part_centroid", vec(s.part_centroid)}};
}

Json names(const std::vector<std::string>& v) { return Json(v); }

/// The reason a backtracked action's motion failed: the prefix of its why ("no_ik",
/// "path_blocked", "contact_segment_collides"), or "" for an oracle that gives none.
std::string reasonOf(const std::string& why) {
  for (auto f : {MotionFailure::kNoIk, MotionFailure::kPathBlocked,
                 MotionFailure::kContactSegmentCollides}) {
    const std::string name = motionFailureName(f);
    if (why.rfind(name + ":", 0) == 0) return name;
  }
  return "";
}

Json joints(const Eigen::VectorXd& q) { return std::vector<double>(q.data(), q.data() + q.size()); }

/// A motion segment: its kind, ends, planner and path, subsampled to at most 8 configurations
/// (the first and the last kept).
Json segmentJson(const MotionSegment& seg) {
  Json j{{"kind", segmentKindName(seg.kind)}, {"from", seg.from}, {"to", seg.to}};
  if (seg.kind == MotionSegment::Kind::kFree || seg.kind == MotionSegment::Kind::kContact) {
    j["planner"] = seg.planner;
    j["configurations"] = seg.path.size();
    Json path = Json::array();
    const std::size_t n = seg.path.size();
    const std::size_t keep = std::min<std::size_t>(n, 8);
    for (std::size_t k = 0; k < keep; ++k)
      path.push_back(joints(seg.path[keep > 1 ? k * (n - 1) / (keep - 1) : 0]));
    j["path"] = path;
    j["times_ms"] = {{"planning", seg.planning_ms}};
  }
  return j;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

void strip(nlohmann::json& j) {
  if (j.is_object()) {
    j.erase("times_ms");
    j.erase("timings_s");
    j.erase("path_planning_ms_median");
    j.erase("ms");  // look_again's wall time
    for (auto& [key, value] : j.items()) strip(value);
  } else if (j.is_array()) {
    for (auto& value : j) strip(value);
  }
}

double rounded(double v) { return std::round(v * 1e4) / 1e4; }

/// The lookahead of an iteration that rolled pushes out (LoopOptions::lookahead).
Json lookaheadJson(const Lookahead& look, const IterationRecord& r) {
  auto name = [&r](std::size_t i) {
    return i < r.objects.size() ? r.objects[i].name : std::to_string(i);
  };
  Json predictions = Json::array();
  for (const PushPrediction& p : look.predictions) {
    Json moved = Json::object();
    for (std::size_t i = 0; i < p.p_moved.size(); ++i) {
      if (p.p_moved[i] <= 0) continue;
      moved[name(i)] = {{"p", rounded(p.p_moved[i])}, {"mean_xyz", vec(p.mean_displacement[i])}};
    }
    predictions.push_back({{"push", symbolic::toString(p.push, r.state)},
                           {"rollouts", p.rollouts},
                           {"p_target_graspable", rounded(p.p_target_graspable)},
                           {"p_fell", rounded(p.p_fell)},
                           {"p_left_workspace", rounded(p.p_left_workspace)},
                           {"p_left_view", rounded(p.p_left_view)},
                           {"risk", rounded(p.risk)},
                           {"expected_cost_to_go", rounded(p.expected_cost_to_go)},
                           {"moved", moved},
                           {"error", p.error}});
  }
  Json candidates = Json::array();
  for (const LookaheadCandidate& c : look.candidates) {
    if (!c.predicted && !c.unreachable && candidates.size() >= 6) continue;
    candidates.push_back({{"action", c.text},
                          {"symbolic_value", rounded(c.symbolic_value)},
                          {"value", std::isfinite(c.value) ? Json(rounded(c.value)) : Json()},
                          {"predicted", c.predicted},
                          {"risky", c.risky},
                          {"unreachable", c.unreachable}});
  }
  const std::string chosen =
      look.chosen >= 0 ? look.candidates[static_cast<std::size_t>(look.chosen)].text : "";
  return {{"chosen", chosen},        {"changed", look.changed},  {"rollouts", look.rollouts},
          {"message", look.message}, {"candidates", candidates}, {"predictions", predictions}};
}

/// What the loop did about faults and pose errors, only when it did something: fault-free
/// traces are unchanged.
void addRecoveryKeys(const IterationRecord& r, Json& j) {
  if (!r.faults.empty()) j["faults"] = names(r.faults);  // injected (faults.hpp)
  if (r.perception_retries > 0) j["perception_retries"] = r.perception_retries;
  if (r.table_registration.applied) {
    j["table_registration"] = {{"tilt_deg", r.table_registration.tilt_deg},
                               {"offset_m", r.table_registration.offset_m}};
  }
}

/// The perceived objects, each with its grasp, pushes and singulation where the state has them.
Json objectsJson(const IterationRecord& r) {
  Json objects = Json::array();
  for (std::size_t i = 0; i < r.objects.size(); ++i) {
    const ObjectModel& o = r.objects[i];
    Json object{{"name", o.name},
                {"centroid", vec(o.centroid)},
                {"size", vec(o.box.size)},
                {"points", o.top_points.size()}};
    if (i < r.geometry.size()) {
      const geometry::ObjectState& g = r.geometry[i];
      object["grasp"] = {{"width_m", g.grasp.width_m},
                         {"fits", g.grasp.fits},
                         {"yaw_deg", g.grasp.yaw_deg},
                         {"clearance_m", g.grasp.clearance_m},
                         {"candidates", g.grasp.candidates}};
      if (g.grasp.raise_m > 0) object["grasp"]["raise_m"] = g.grasp.raise_m;
      Json pushes = Json::array();
      for (const auto& p : g.pushes) {
        pushes.push_back({{"status", geometry::pushStatusName(p.status)},
                          {"length_m", p.length_m},
                          {"cost", p.cost}});
      }
      object["pushes"] = pushes;
      addSingulation(g, object);
    }
    objects.push_back(object);
  }
  return objects;
}

/// The executed action: its text, waypoints (with joints for the arm), singulation and motion.
Json actionJson(const IterationRecord& r) {
  Json waypoints = Json::array();
  for (std::size_t i = 0; i < r.waypoints.size(); ++i) {
    Json w{{"name", r.waypoints[i].name}, {"xyz", vec(r.waypoints[i].pose.translation())}};
    if (i < r.joints.size())
      w["q"] = std::vector<double>(r.joints[i].data(), r.joints[i].data() + r.joints[i].size());
    waypoints.push_back(w);
  }
  Json action = {{"text", r.action_text}, {"waypoints", waypoints}};
  const auto target = static_cast<std::size_t>(r.action->object);
  if (r.action->kind == symbolic::Action::Kind::kSingulate && target < r.geometry.size()) {
    action["kind"] = "singulate";
    action["singulation"] = singulationJson(r.geometry[target].singulation);
  }
  if (!r.segments.empty()) {
    Json segments = Json::array();
    for (const auto& seg : r.segments) segments.push_back(segmentJson(seg));
    action["motion"] = segments;
  }
  return action;
}

/// What the executed action did: in the simulator's truth, and for the arm where there is one.
Json outcomeJson(const IterationRecord& r) {
  Json outcome = {{"completed", r.outcome.completed},
                  {"grasp_succeeded", r.outcome.grasp_succeeded},
                  {"moved", names(r.outcome.moved)},
                  {"removed", names(r.outcome.removed)},
                  {"fell_off_table", names(r.outcome.fell_off_table)},
                  {"sim_s", r.outcome.sim_s},
                  {"message", r.outcome.message}};
  if (!r.outcome.fault.empty()) outcome["fault"] = r.outcome.fault;
  if (r.outcome.arm.used) {
    outcome["arm"] = {{"motion_s", r.outcome.arm.motion_s},
                      {"max_joint_error_rad", r.outcome.arm.max_joint_error_rad},
                      {"max_tcp_error_m", r.outcome.arm.max_tcp_error_m},
                      {"unplanned_contacts", names(r.outcome.arm.contacts)},
                      {"moved_untargeted", names(r.outcome.moved_untargeted)}};
  }
  if (!r.outcome.on_table_after.empty()) {
    Json truth = Json::array();
    for (const auto& t : r.outcome.on_table_after) {
      truth.push_back({{"name", t.name}, {"xyz", vec(t.xyz)}, {"tilt_deg", t.tilt_deg}});
    }
    outcome["on_table_after"] = truth;
  }
  return outcome;
}

}  // namespace

std::string traceLine(const IterationRecord& r) {
  Json j;
  j["iteration"] = r.iteration;
  j["observation"] = {{"points", r.observed_points},
                      {"perception", perceptionStatusName(r.perception_status)}};
  j["objects"] = objectsJson(r);
  j["rung"] = {{"index", r.rung},
               {"grasp_clearance_m", r.grasp_clearance_m},
               {"path_blocks_push", r.path_blocks_push},
               {"gripper_path_blocks_push", r.gripper_path_blocks_push}};
  j["facts"] = facts(r.state);
  Json plan = Json::array();
  for (const auto& a : r.plan.plan) plan.push_back(symbolic::toString(a, r.state));
  j["plan"] = {{"status", symbolic::planStatusName(r.plan.status)},
               {"cost", r.plan.cost},
               {"actions", plan},
               {"expanded", r.plan.expanded}};
  Json backtracks = Json::array();
  for (const auto& b : r.backtracks)
    backtracks.push_back({{"action", symbolic::toString(b.action, r.state)},
                          {"reason", reasonOf(b.reason)},
                          {"why", b.reason}});
  j["backtracks"] = backtracks;
  j["dropped_from_goal"] = names(r.dropped_from_goal);
  addRecoveryKeys(r, j);
  if (r.look_again.taken) {
    j["look_again"] = {{"objects_before", r.look_again.objects_before},
                       {"ambiguous_before", r.look_again.ambiguous_before},
                       {"objects_after", r.look_again.objects_after},
                       {"ambiguous_after", r.look_again.ambiguous_after},
                       {"second_view_points", r.look_again.points},
                       {"ms", r.look_again.ms}};
  }
  if (!r.lookahead.predictions.empty() || r.lookahead.changed)
    j["lookahead"] = lookaheadJson(r.lookahead, r);
  if (!r.grasp_checks.empty()) {
    Json checks = Json::array();
    for (const GraspCheck& c : r.grasp_checks) {
      Json k = {{"object", c.object},
                {"blockers", c.blockers},
                {"clearance_m", c.clearance_m},
                {"rollouts", c.prediction.rollouts},
                {"p_lifted", c.prediction.p_lifted},
                {"p_clean", c.prediction.p_clean},
                {"max_neighbour_moved_m", c.prediction.max_neighbour_moved_m},
                {"taken", c.unblocked}};
      if (!c.prediction.error.empty()) k["error"] = c.prediction.error;
      checks.push_back(std::move(k));
    }
    j["grasp_rollouts"] = std::move(checks);
  }
  if (!r.revisits.empty()) {
    j["cycle"] = {{"repeats_iterations", r.revisits},
                  {"barred_pushes", names(r.barred_pushes)},
                  {"released", r.barred_pushes_released}};
  }
  if (r.missed_push) {
    const MissedPush& m = *r.missed_push;
    j["missed_push"] = {{"iteration", m.iteration},   {"action", m.action},
                        {"planned_m", m.planned_m},   {"moved_m", m.moved_m},
                        {"sideways_m", m.sideways_m}, {"why", m.why}};
  }
  if (r.action) {
    j["action"] = actionJson(r);
    j["outcome"] = outcomeJson(r);
  } else {
    j["action"] = nullptr;
  }
  if (r.motion.paths_planned > 0)
    j["paths"] = {{"planned", r.motion.paths_planned}, {"failed", r.motion.path_failures}};
  j["times_ms"] = {{"observe", r.times.observe_ms},
                   {"perception", r.times.perception_ms},
                   {"state", r.times.state_ms},
                   {"planning", r.times.planning_ms},
                   {"reachability", r.times.reachability_ms},
                   {"prediction", r.times.prediction_ms},
                   {"motion_planning", r.times.motion_planning_ms},
                   {"execution", r.times.execution_ms},
                   {"decision", r.times.decisionMs()}};
  return j.dump();
}

double medianPathPlanningMs(const RunResult& run) {
  std::vector<double> ms;
  for (const IterationRecord& r : run.records)
    if (r.action) ms.push_back(r.times.motion_planning_ms);
  return median(ms);
}

std::string summaryJson(const RunResult& run, const RunInfo& info) {
  Json j;
  j["format"] = "tableclear-run/1";
  j["scene"] = info.scene;
  j["strategy"] = info.strategy;
  j["perception"] = info.perception;
  j["seed"] = info.seed;
  j["cleared"] = run.cleared;
  j["success"] = run.success;
  j["stop"] = stopReasonName(run.stop);
  if (info.interrupted) j["interrupted"] = true;
  j["final_perception"] = run.final_perception;
  if (!info.faults.empty() && info.faults != "none") j["faults"] = info.faults;
  if (!run.faults.empty()) j["faults_fired"] = run.faults;
  j["objects_total"] = info.objects_total;
  j["objects_removed"] = run.removed.size();
  j["actions"] = run.actions;
  j["pushes"] = run.pushes;
  j["missed_pushes"] = run.missed_pushes;
  // Action efficiency (issue 32): the objects put in the bin per action; null without actions.
  j["objects_per_action"] =
      run.actions > 0 ? Json(static_cast<double>(run.removed.size()) / run.actions) : Json();
  if (run.singulations > 0) j["singulations"] = run.singulations;
  if (run.looks_again > 0) j["looks_again"] = run.looks_again;
  j["prediction"] = {{"pushes_predicted", run.pushes_predicted},
                     {"rollouts", run.rollouts},
                     {"first_actions_changed", run.first_actions_changed},
                     {"grasps_checked", run.grasps_checked},
                     {"grasps_unblocked", run.grasps_unblocked}};
  j["grasps"] = run.grasps;
  j["failed_grasps"] = run.failed_grasps;
  j["backtracks"] = run.backtracks;
  j["iterations"] = run.iterations;
  j["dropped_from_goal"] = names(run.dropped_from_goal);
  j["fell_off_table"] = names(run.fell_off_table);
  j["on_floor"] = names(run.on_floor);
  j["removed"] = names(run.removed);
  j["arm"] = {{"model", info.arm},
              {"paths_planned", run.motion.paths_planned},
              {"path_failures", run.motion.path_failures},
              {"unplanned_contacts", run.unplanned_arm_contacts},
              {"path_planning_ms_median", medianPathPlanningMs(run)},
              {"motion_time_s", run.arm_motion_s}};
  const double n = std::max(1, static_cast<int>(run.records.size()));
  j["timings_s"] = {{"observation", run.times.observe_ms / 1000.0},
                    {"perception", run.times.perception_ms / 1000.0},
                    {"state", run.times.state_ms / 1000.0},
                    {"planning", run.times.planning_ms / 1000.0},
                    {"reachability", run.times.reachability_ms / 1000.0},
                    {"prediction", run.times.prediction_ms / 1000.0},
                    {"motion_planning", run.times.motion_planning_ms / 1000.0},
                    {"execution_sim", run.times.execution_sim_s},
                    {"execution_wall", run.times.execution_ms / 1000.0},
                    {"decision_per_iteration", run.times.decisionMs() / 1000.0 / n}};
  return j.dump(2) + "\n";
}

std::string timingFreeJson(const std::string& text) {
  std::istringstream in(text);
  std::string out;
  // A document per line (JSON lines), or one pretty-printed document.
  nlohmann::json whole = nlohmann::json::parse(text, nullptr, false);
  if (!whole.is_discarded()) {
    strip(whole);
    return whole.dump() + "\n";
  }
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    nlohmann::json j = nlohmann::json::parse(line);
    strip(j);
    out += j.dump() + "\n";
  }
  return out;
}

}  // namespace tableclear::pipeline
