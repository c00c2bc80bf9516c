#include "tableclear/pipeline/sim_environment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "tableclear/core/error.hpp"
#include "tableclear/kinematics/ik.hpp"
#include "tableclear/motion/trajectory.hpp"

namespace tableclear::pipeline {

namespace {
sim::SimOptions withNoise(sim::SimOptions options, const DepthNoiseOptions& noise) {
  options.camera.noise = noise;
  return options;
}
/// The TCP's travel on each piece of a path.
std::vector<double> tcpPieces(const kinematics::RobotModel& robot,
                              const std::vector<Eigen::VectorXd>& path) {
  kinematics::IkWorkspace workspace(robot);
  std::vector<double> pieces;
  Eigen::Vector3d last =
      kinematics::forwardKinematics(robot, path.front(), workspace).translation();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector3d p =
        kinematics::forwardKinematics(robot, path[i], workspace).translation();
    pieces.push_back((p - last).norm());
    last = p;
  }
  return pieces;
}

/// A free path timed segment by segment, each straight joint segment rest to rest (the path
/// bends at its waypoints) within the joints' limits and the TCP's transfer speed and
/// acceleration: each segment is cut into pieces of at most 0.02 rad so that the TCP's speed
/// is bounded where it is fastest, not on average.
motion::TimedTrajectory timeFreePath(const kinematics::RobotModel& robot,
                                     const std::vector<Eigen::VectorXd>& path,
                                     const motion::TimingOptions& timing,
                                     const sim::SimOptions& o) {
  motion::TimedTrajectory out;
  out.t_s.push_back(0.0);
  out.q.push_back(path.front());
  for (std::size_t k = 1; k < path.size(); ++k) {
    const int n = std::max(1, static_cast<int>(std::ceil((path[k] - path[k - 1]).norm() / 0.02)));
    std::vector<Eigen::VectorXd> dense;
    for (int i = 0; i <= n; ++i)
      dense.push_back(path[k - 1] + (path[k] - path[k - 1]) * (static_cast<double>(i) / n));
    const motion::TimedTrajectory piece = motion::timeAlongPath(
        dense, timing, tcpPieces(robot, dense), o.transfer_speed_mps, o.accel_mps2);
    const double t0 = out.t_s.back();
    for (std::size_t i = 1; i < piece.t_s.size(); ++i) {
      out.t_s.push_back(t0 + piece.t_s[i]);
      out.q.push_back(piece.q[i]);
    }
  }
  return out;
}

sim::ArmMotion trajectoryStep(const motion::TimedTrajectory& t, std::string label) {
  sim::ArmMotion m;
  m.kind = sim::ArmMotion::Kind::kTrajectory;
  m.label = std::move(label);
  m.t_s = t.t_s;
  m.q = t.q;
  return m;
}

/// The script the simulated arm runs for a planned motion: each free path timed rest to rest
/// at every waypoint within the joints' limits and SimOptions::transfer_speed_mps, each
/// contact segment timed as one motion at SimOptions::speed_mps (both at accel_mps2, as the
/// floating gripper moves), a dwell after each, the fingers given finger_time_s.
std::vector<sim::ArmMotion> armScript(const kinematics::RobotModel& robot,
                                      const std::vector<MotionSegment>& segments,
                                      const sim::SimOptions& o) {
  const motion::TimingOptions timing = motion::timingOptionsFor(robot);
  std::vector<sim::ArmMotion> script;
  bool seen_contact = false, first_contact = false;
  for (const MotionSegment& seg : segments) {
    const std::string label =
        std::string(segmentKindName(seg.kind)) + " " + seg.from + " -> " + seg.to;
    switch (seg.kind) {
      case MotionSegment::Kind::kFree:
        script.push_back(trajectoryStep(timeFreePath(robot, seg.path, timing, o), label));
        break;
      case MotionSegment::Kind::kContact:
        first_contact = !seen_contact;
        seen_contact = true;
        script.push_back(
            trajectoryStep(motion::timeAlongPath(seg.path, timing, tcpPieces(robot, seg.path),
                                                 o.speed_mps, o.accel_mps2),
                           label));
        break;
      case MotionSegment::Kind::kOpenFingers:
      case MotionSegment::Kind::kCloseFingers: {
        sim::ArmMotion m;
        m.kind = seg.kind == MotionSegment::Kind::kOpenFingers
                     ? sim::ArmMotion::Kind::kOpenFingers
                     : sim::ArmMotion::Kind::kCloseFingers;
        m.label = std::string(segmentKindName(seg.kind)) + " at " + seg.from;
        // Closing at home (after a drop, before a push) waits for nothing.
        m.seconds = seg.from == "home" ? 0.0 : o.finger_time_s;
        script.push_back(std::move(m));
        continue;
      }
    }
    sim::ArmMotion hold;
    hold.kind = sim::ArmMotion::Kind::kHold;
    hold.label = "dwell at " + seg.to;
    hold.seconds = o.dwell_s;
    hold.snapshot = first_contact;  // the arm at the object, for the report
    first_contact = false;
    script.push_back(std::move(hold));
  }
  return script;
}

/// Where a stalled push stops: on the way from "pushing" to "final" where the object has been
/// pushed half its length — the gripper first closes the gap of pushing_offset_m (the state
/// generator's default), then pushes; it stops after half of the rest.
Eigen::Vector3d stallPoint(const std::vector<geometry::Waypoint>& w) {
  const Eigen::Vector3d from = w[1].pose.translation();
  const Eigen::Vector3d travel = w[3].pose.translation() - from;
  const double t = travel.norm();
  const double gap = std::min(t, geometry::StateOptions{}.pushing_offset_m);
  return t > 0 ? Eigen::Vector3d(from + travel * ((gap + 0.5 * (t - gap)) / t)) : from;
}

/// A stalled push of the floating gripper: "midway" and "final" moved to the stall point, and
/// "post-push" with them (the gripper lifts off where it stopped).
std::vector<geometry::Waypoint> stalledPush(std::vector<geometry::Waypoint> w) {
  if (w.size() != 5) return w;
  const Eigen::Vector3d stop = stallPoint(w);
  const Eigen::Vector3d back = stop - w[3].pose.translation();
  w[2].pose.translation() = 0.5 * (w[1].pose.translation() + stop);
  w[3].pose.translation() = stop;
  w[4].pose.translation() += back;
  return w;
}

/// A stalled push of the arm: the contact segment (pre-push → pushing → midway → final →
/// post-push, one joint path) cut where the TCP is nearest the stall point, then every motion so
/// far retraced backwards to where the arm started — continuous, and collision-free as the planned
/// motion is.
std::vector<MotionSegment> stalledArmPush(const kinematics::RobotModel& robot,
                                          const std::vector<MotionSegment>& segments,
                                          const Eigen::Vector3d& stop) {
  const auto contact = std::find_if(segments.begin(), segments.end(), [](const MotionSegment& s) {
    return s.kind == MotionSegment::Kind::kContact && s.path.size() >= 2;
  });
  if (contact == segments.end()) return segments;
  kinematics::IkWorkspace workspace(robot);
  std::size_t cut = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < contact->path.size(); ++i) {
    const double d =
        (kinematics::forwardKinematics(robot, contact->path[i], workspace).translation() - stop)
            .norm();
    if (d < best) best = d, cut = i;
  }
  cut = std::max<std::size_t>(cut, 1);
  std::vector<MotionSegment> out(segments.begin(), contact);
  MotionSegment forward = *contact;
  forward.path.resize(cut + 1);
  forward.to = "stalled";
  MotionSegment back = forward;
  std::reverse(back.path.begin(), back.path.end());
  back.from = forward.to;
  back.to = contact->from;
  out.push_back(forward);
  out.push_back(back);
  for (auto it = std::make_reverse_iterator(contact); it != segments.rend(); ++it) {
    if (it->kind != MotionSegment::Kind::kFree && it->kind != MotionSegment::Kind::kContact)
      continue;
    MotionSegment r = *it;
    std::reverse(r.path.begin(), r.path.end());
    std::swap(r.from, r.to);
    out.push_back(std::move(r));
  }
  return out;
}

/// A slipping grasp of the arm: the fingers open after the lift (the first trajectory after
/// the fingers closed, and its dwell), so the object falls back onto the table.
void slipAfterLift(std::vector<sim::ArmMotion>& script, double finger_time_s) {
  const auto close = std::find_if(script.begin(), script.end(), [](const sim::ArmMotion& m) {
    return m.kind == sim::ArmMotion::Kind::kCloseFingers && m.seconds > 0;
  });
  if (close == script.end()) return;
  auto lift = std::find_if(close, script.end(), [](const sim::ArmMotion& m) {
    return m.kind == sim::ArmMotion::Kind::kTrajectory;
  });
  if (lift == script.end()) return;
  ++lift;
  if (lift != script.end() && lift->kind == sim::ArmMotion::Kind::kHold) ++lift;
  sim::ArmMotion open;
  open.kind = sim::ArmMotion::Kind::kOpenFingers;
  open.label = "fault grasp_slip: open after the lift";
  open.seconds = finger_time_s;
  script.insert(lift, std::move(open));
}

}  // namespace

SimEnvironment::SimEnvironment(const Scene& scene, const sim::SimOptions& options,
                               DepthNoiseOptions noise, FaultOptions faults)
    : world_(scene, withNoise(options, faultyNoise(noise, faults))),
      second_camera_(turnedCamera(scene.camera, 0.5 * EIGEN_PI)),
      noise_(faultyNoise(noise, faults)),
      faults_(faults) {
  faults_.validate();
  for (const auto& o : world_.objects()) placements_.push_back(o.placement);
}

Camera turnedCamera(const Camera& camera, double angle_rad) {
  Camera turned = camera;
  const Eigen::Vector2d offset = camera.xyz.head<2>() - camera.look_at.head<2>();
  turned.xyz.head<2>() =
      camera.look_at.head<2>() + Eigen::Rotation2Dd(angle_rad).toRotationMatrix() * offset;
  return turned;
}

std::optional<DepthFrame> SimEnvironment::observeAgain() {
  if (!second_camera_) return std::nullopt;
  sim::ViewCamera view;
  view.optical_to_scene = cameraPose(*second_camera_);
  view.width = second_camera_->width;
  view.height = second_camera_->height;
  view.fovy_deg = second_camera_->fovy_deg;
  DepthFrame frame;
  sim::RgbImage rgb;
  world_.renderView(view, &frame, &rgb);  // exact depth: the sensor's noise is added here
  frame.rgb = std::move(rgb.rgb);
  if (noise_.enabled) {
    DepthNoiseOptions noise = noise_;
    noise.seed += 0x9E3779B9u + second_views_;  // a sequence of its own, apart from observe()'s
    applyDepthNoise(frame, noise);
  }
  ++second_views_;
  return frame;
}

DepthFrame SimEnvironment::observe() {
  // An RGB-D camera: depth and registered colour from one render.
  DepthFrame frame;
  sim::RgbImage rgb;
  world_.render(&frame, &rgb);
  frame.rgb = std::move(rgb.rgb);
  if (reported_camera_pose_) frame.camera_to_scene = *reported_camera_pose_;
  frame.camera_to_scene = faultyCameraPose(frame.camera_to_scene, faults_);
  last_observation_fault_.clear();
  if (faultFires(faults_.seed, kFaultDroppedFrame, observations_++, faults_.drop_probability)) {
    dropFrame(frame);
    last_observation_fault_ = kFaultDroppedFrame;
  }
  return frame;
}

namespace {
/// Whether the action ran to its end: not refused (too long), diverged or stopped.
bool ranToItsEnd(sim::ActionStatus status) {
  return status != sim::ActionStatus::kTimeLimit && status != sim::ActionStatus::kUnstable &&
         status != sim::ActionStatus::kStopped;
}
}  // namespace

ExecutionReport SimEnvironment::execute(const symbolic::Action& action, const ObjectModel& target,
                                        const std::vector<geometry::Waypoint>& waypoints,
                                        const ActionReach& plan) {
  const bool grasp = action.kind == symbolic::Action::Kind::kGrasp;
  const bool slip =
      grasp && faultFires(faults_.seed, kFaultGraspSlip, grasps_++, faults_.slip_probability);
  const bool stall =
      !grasp && waypoints.size() == 5 &&
      faultFires(faults_.seed, kFaultPushStall, pushes_++, faults_.stall_probability);
  sim::ActionOutcome outcome;
  action_snapshot_.reset();
  if (world_.hasArm()) {
    if (plan.segments.empty()) {
      throw InvalidArgument(
          "SimEnvironment: the simulated arm executes planned motions only: turn on "
          "reach::MotionOptions::plan_paths (or simulate the floating gripper)");
    }
    // The object acted on: for a grasp the one nearest the closing point (as the floating
    // gripper's grasp judges it), for a push the one nearest the perceived centroid.
    const Eigen::Vector3d aim = grasp && waypoints.size() >= 2
                                    ? Eigen::Vector3d(waypoints[1].pose.translation())
                                    : target.centroid;
    const kinematics::RobotModel& robot = *world_.options().arm.robot;
    std::vector<sim::ArmMotion> script = armScript(
        robot, stall ? stalledArmPush(robot, plan.segments, stallPoint(waypoints)) : plan.segments,
        world_.options());
    if (slip) slipAfterLift(script, world_.options().finger_time_s);
    outcome = world_.executeArm(script, grasp, aim);
  } else if (grasp) {
    std::vector<geometry::Waypoint> w = waypoints;
    if (slip && w.size() == 3) w[1] = w[0];  // the fingers close at the approach: above it
    outcome = world_.grasp(w);
  } else {
    outcome = world_.push(stall ? stalledPush(waypoints) : waypoints);
  }
  ExecutionReport report;
  if (!outcome.snapshots.empty()) action_snapshot_ = std::move(outcome.snapshots.front());
  if (world_.hasArm()) {
    report.arm.used = true;
    report.arm.motion_s = outcome.arm.motion_s;
    report.arm.max_joint_error_rad = outcome.arm.max_joint_error_rad;
    report.arm.max_tcp_error_m = outcome.arm.max_tcp_error_m;
    const std::string target_name =
        outcome.target >= 0 ? outcome.objects[static_cast<std::size_t>(outcome.target)].name : "";
    for (const sim::ArmContact& c : outcome.arm.contacts) {
      // Planned: the palm against the object acted on, from the descent to the lift (the
      // contact segments and the dwells and finger moves between them;
      // reach::MotionOptions::contact_links), and against any object in a push planned to
      // shove (ActionReach::gripper_may_shove). The sim reports no finger contacts.
      // (And the palm against the object it carries, on the way to the bin.)
      const bool during_contact = c.step.rfind("free home ", 0) != 0 &&
                                  c.step.rfind("free drop ", 0) != 0 &&
                                  c.step.rfind("free above drop ", 0) != 0;
      const bool object = c.other != "table" && c.other != "bin" && c.other != "floor";
      if (c.link == "gripper_palm" && during_contact &&
          (c.other == target_name || (plan.gripper_may_shove && object)))
        continue;
      report.arm.contacts.push_back(c.link + " vs " + c.other + " (" + c.step + ")");
    }
    for (int i : outcome.moved)
      if (i != outcome.target)
        report.moved_untargeted.push_back(outcome.objects[static_cast<std::size_t>(i)].name);
  }
  report.completed = ranToItsEnd(outcome.status);
  report.grasp_succeeded = grasp && outcome.succeeded();
  report.message = std::string(sim::actionStatusName(outcome.status)) +
                   (outcome.message.empty() ? std::string() : ": " + outcome.message);
  for (int i : outcome.moved)
    report.moved.push_back(outcome.objects[static_cast<std::size_t>(i)].name);
  // Only what changed during this action: objects already in the bin or on the floor stay
  // reported once.
  for (std::size_t i = 0; i < outcome.objects.size(); ++i) {
    const sim::Placement now = outcome.objects[i].placement_after;
    if (now != placements_[i]) {
      if (now == sim::Placement::kInBin) report.removed.push_back(outcome.objects[i].name);
      if (now == sim::Placement::kFell) {
        report.fell_off_table.push_back(outcome.objects[i].name);
        const Eigen::Vector3d at = outcome.objects[i].after.translation();
        char where[160];
        std::snprintf(where, sizeof where, "; %s fell, now at (%.3f, %.3f, %.3f)",
                      outcome.objects[i].name.c_str(), at.x(), at.y(), at.z());
        report.message += where;
      }
    }
    placements_[i] = now;
    if (now == sim::Placement::kOnTable) {
      const Pose& after = outcome.objects[i].after;
      const double cos_tilt = std::clamp(after.linear()(2, 2), -1.0, 1.0);
      report.on_table_after.push_back(
          {outcome.objects[i].name, after.translation(), std::acos(cos_tilt) * 180.0 / M_PI});
    }
  }
  if (slip || stall) {
    report.fault = slip ? kFaultGraspSlip : kFaultPushStall;
    report.message = "fault " + report.fault + ": " +
                     (slip ? (world_.hasArm() ? "the fingers opened after the lift; "
                                              : "the fingers closed above the object; ")
                           : "the push stopped half-way and the gripper backed off; ") +
                     report.message;
  }
  report.sim_s = outcome.sim_seconds;
  report.wall_ms = outcome.wall_seconds * 1000.0;
  return report;
}

}  // namespace tableclear::pipeline
