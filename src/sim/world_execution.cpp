// World's actions (world.hpp): the floating gripper's scripts (push, rolloutPush, grasp) and
// the simulated arm's (executeArm), each stepped through the physics and judged by where the
// objects ended.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tableclear/core/error.hpp"
#include "world_impl.hpp"

namespace tableclear::sim {
namespace {

using detail::Op;

constexpr const char* kUseExecuteArm =
    "the world simulates an arm: use executeArm (the arm needs joint trajectories)";

std::string vec3(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << '(' << v.x() << ", " << v.y() << ", " << v.z() << ')';
  return s.str();
}

/// Time a trapezoidal velocity profile needs for `distance` (triangular when it never reaches
/// `speed`).
double trapezoidTime(double distance, double speed, double accel) {
  if (distance <= 0.0) return 0.0;
  if (distance <= speed * speed / accel) return 2.0 * std::sqrt(distance / accel);
  return distance / speed + speed / accel;
}

/// Distance covered at time t (0 ≤ t ≤ T) by that profile.
double trapezoidPosition(double t, double distance, double speed, double accel) {
  const double total = trapezoidTime(distance, speed, accel);
  if (t >= total) return distance;
  const double ramp = distance <= speed * speed / accel ? 0.5 * total : speed / accel;
  const double peak = accel * ramp;
  if (t < ramp) return 0.5 * accel * t * t;
  if (t > total - ramp) {
    const double left = total - t;
    return distance - 0.5 * accel * left * left;
  }
  return 0.5 * peak * ramp + peak * (t - ramp);
}

/// One straight-line move of the gripper: translation and rotation interpolated by the same
/// fraction, timed by whichever of the two needs longer.
struct Move {
  Pose from;
  Pose to;
  double duration = 0.0;
  double distance = 0.0;  ///< of the dominant (linear m or angular rad)
  double speed = 0.0;
  double accel = 0.0;

  Move(const Pose& a, const Pose& b, double linear_speed, const SimOptions& o) : from(a), to(b) {
    const double length = (b.translation() - a.translation()).norm();
    const double angle =
        Eigen::Quaterniond(a.linear()).angularDistance(Eigen::Quaterniond(b.linear()));
    const double t_lin = trapezoidTime(length, linear_speed, o.accel_mps2);
    const double t_ang = trapezoidTime(angle, o.angular_speed_radps, o.angular_accel_radps2);
    const bool linear = t_lin >= t_ang;
    duration = linear ? t_lin : t_ang;
    distance = linear ? length : angle;
    speed = linear ? linear_speed : o.angular_speed_radps;
    accel = linear ? o.accel_mps2 : o.angular_accel_radps2;
  }

  Pose at(double t) const {
    const double f = distance > 0.0 ? trapezoidPosition(t, distance, speed, accel) / distance : 1.0;
    Pose p = Pose::Identity();
    p.translation() = (1.0 - f) * from.translation() + f * to.translation();
    p.linear() = Eigen::Quaterniond(from.linear())
                     .slerp(f, Eigen::Quaterniond(to.linear()))
                     .normalized()
                     .toRotationMatrix();
    return p;
  }
};

Op moveOp(const Pose& to, double speed) {
  Op op;
  op.kind = Op::kMove;
  op.to = to;
  op.speed = speed;
  return op;
}
Op holdOp(double seconds) {
  Op op;
  op.kind = Op::kHold;
  op.seconds = seconds;
  return op;
}
Op fingersOp(bool close, double seconds) {
  Op op;
  op.kind = Op::kFingers;
  op.close = close;
  op.seconds = seconds;
  return op;
}

void checkWaypoints(const std::vector<geometry::Waypoint>& waypoints, size_t expected,
                    const char* action) {
  if (waypoints.size() != expected) {
    throw InvalidArgument(std::string("World::") + action + ": expected " +
                          std::to_string(expected) + " waypoints, got " +
                          std::to_string(waypoints.size()));
  }
  for (const auto& w : waypoints) {
    const Eigen::Matrix3d r = w.pose.linear();
    if (!w.pose.matrix().allFinite()) {
      throw InvalidArgument(std::string("World::") + action + ": waypoint '" + w.name +
                            "' has a non-finite pose");
    }
    if (w.pose.translation().norm() > 10.0) {
      throw InvalidArgument(std::string("World::") + action + ": waypoint '" + w.name + "' at " +
                            vec3(w.pose.translation()) +
                            " is more than 10 m from the scene origin");
    }
    if (!((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() < 1e-6 && r.determinant() > 0)) {
      throw InvalidArgument(std::string("World::") + action + ": waypoint '" + w.name +
                            "' has a rotation that is not orthonormal and right-handed");
    }
  }
}

}  // namespace

void World::Impl::placeGripper(const Pose& pose) {
  const Eigen::Quaterniond q(pose.linear());
  double* qpos = data->qpos + gripper_qpos;
  qpos[0] = pose.translation().x(), qpos[1] = pose.translation().y();
  qpos[2] = pose.translation().z();
  qpos[3] = q.w(), qpos[4] = q.x(), qpos[5] = q.y(), qpos[6] = q.z();
  const int dof = model->body_dofadr[gripper_body];
  for (int k = 0; k < 6; ++k) data->qvel[dof + k] = 0.0;
  double* pos = data->mocap_pos + 3 * target_mocap;
  double* quat = data->mocap_quat + 4 * target_mocap;
  pos[0] = qpos[0], pos[1] = qpos[1], pos[2] = qpos[2];
  quat[0] = q.w(), quat[1] = q.x(), quat[2] = q.y(), quat[3] = q.z();
  commanded = pose;
  mj_forward(model, data);
}

void World::Impl::hold(double seconds) {
  const long n = std::lround(seconds / options.timestep_s);
  for (long k = 0; k < n; ++k) step(commanded);
}

void World::Impl::move(const Pose& to, double speed) {
  const Move m(commanded, to, speed, options);
  const double dt = options.timestep_s;
  const long n = static_cast<long>(std::ceil(m.duration / dt - 1e-9));
  for (long k = 1; k <= n; ++k) step(m.at(std::min(static_cast<double>(k) * dt, m.duration)));
  commanded = to;
}

double World::Impl::duration(const std::vector<Op>& ops) const {
  double total = 0.0;
  Pose at = commanded;
  for (const Op& op : ops) {
    if (op.kind == Op::kMove) {
      total += Move(at, op.to, op.speed, options).duration;
      at = op.to;
    } else {
      total += op.seconds;
    }
  }
  return total;
}

void World::Impl::run(const std::vector<Op>& ops) {
  for (const Op& op : ops) {
    switch (op.kind) {
      case Op::kMove:
        move(op.to, op.speed);
        break;
      case Op::kHold:
        hold(op.seconds);
        break;
      case Op::kFingers:
        setFingers(op.close);
        hold(op.seconds);
        break;
    }
  }
}

ActionOutcome World::Impl::execute(const std::vector<Op>& ops, int target) {
  const auto wall0 = std::chrono::steady_clock::now();
  const double sim0 = data->time;
  ActionOutcome out;
  out.target = target;
  const std::vector<ObjectPose> before = objects();
  const double planned = duration(ops);
  if (planned > options.max_action_sim_s) {
    out.status = ActionStatus::kTimeLimit;
    out.message = "the motion would take " + std::to_string(planned) +
                  " s, more than max_action_sim_s = " + std::to_string(options.max_action_sim_s);
  } else {
    unstable = false;
    try {
      run(ops);
    } catch (const Stopped&) {
      out.status = ActionStatus::kStopped;
      out.message = std::string(kStoppedByTheCaller) + " during the action";
    }
    if (unstable && out.status == ActionStatus::kDone) {
      out.status = ActionStatus::kUnstable;
      out.message = "the simulation diverged (MuJoCo reset its state): poses are not physical";
    }
  }
  collectWarnings();
  fillOutcome(before, &out);
  out.sim_seconds = data->time - sim0;
  out.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

void World::Impl::fillOutcome(const std::vector<ObjectPose>& before, ActionOutcome* out) const {
  const std::vector<ObjectPose> after = objects();
  for (size_t i = 0; i < after.size(); ++i) {
    ActionOutcome::Object o;
    o.name = after[i].name;
    o.before = before[i].pose;
    o.after = after[i].pose;
    o.moved_m = (o.after.translation() - o.before.translation()).norm();
    o.placement_before = before[i].placement;
    o.placement_after = after[i].placement;
    const int index = static_cast<int>(i);
    if (o.moved_m > options.moved_threshold_m) out->moved.push_back(index);
    if (o.placement_after == Placement::kFell) out->fell.push_back(index);
    if (o.placement_after == Placement::kInBin) out->in_bin.push_back(index);
    out->objects.push_back(std::move(o));
  }
}

void World::Impl::judgeGrasp(int target, ActionOutcome* out) {
  if (out->status != ActionStatus::kDone) return;
  if (target < 0) {
    out->status = ActionStatus::kNotInBin;
    out->message = "no object on the table to grasp";
  } else if (out->objects[static_cast<size_t>(target)].placement_after != Placement::kInBin) {
    out->status = ActionStatus::kNotInBin;
    out->message = "object '" + out->objects[static_cast<size_t>(target)].name + "' ended " +
                   placementName(out->objects[static_cast<size_t>(target)].placement_after) +
                   ", not in the bin";
  }
}

// Arm scripts. A trajectory step is sampled at the physics step, t_k = min(k·dt, T), k = 0 … n,
// n = ⌈T/dt⌉: q_d(t_k) is the interpolation, q̇_d(t_k) = (q_d(t_k) − q_d(t_{k−1}))/dt its backward
// difference (0 at k = 0: a trajectory starts at rest) and q̈_d the forward difference of q̇_d.
// Physics step k, from t_{k−1} to t_k, servoes on q_d(t_{k−1}), q̇_d(t_{k−1}) with the
// feed-forward (q̇_d(t_k) − q̇_d(t_{k−1}))/dt: with MuJoCo's semi-implicit Euler that lands a
// perfectly modelled arm on q_d(t_k) exactly (commanding q_d(t_k) instead would make the arm
// run one step ahead, an error of dt·q̇ whatever the gains). After the step the arm holds its last
// sample with q̇_d = q̈_d = 0 (a trajectory is expected to end at rest). Tracking errors and
// contacts are observed after every physics step of the script (not of the settling after it).

void World::Impl::runArmTrajectory(const ArmMotion& m, double script_t0, ArmTracking* tracking) {
  const double dt = options.timestep_s;
  const double total = m.t_s.back();
  const long n = static_cast<long>(std::ceil(total / dt - 1e-9));
  detail::TrajectorySampler sampler(m);
  const int dof = arm->dof();
  Eigen::VectorXd q(dof), q_next(dof), v = Eigen::VectorXd::Zero(dof), v_next(dof);
  sampler.at(0.0, &q);
  for (long k = 1; k <= n; ++k) {
    sampler.at(std::min(static_cast<double>(k) * dt, total), &q_next);
    v_next = (q_next - q) / dt;
    arm->command(q, v, (v_next - v) / dt);
    armStep();
    arm->command(q_next, v_next, Eigen::VectorXd::Zero(dof));  // what q now is compared with
    arm->observe(data, data->time - script_t0, tracking);
    q.swap(q_next);
    v.swap(v_next);
  }
  arm->command(m.q.back(), Eigen::VectorXd::Zero(dof), Eigen::VectorXd::Zero(dof));
  tracking->motion_s += static_cast<double>(n) * dt;
}

void World::Impl::holdArm(double seconds, double script_t0, ArmTracking* tracking) {
  arm->hold();
  const long n = std::lround(seconds / options.timestep_s);
  for (long k = 0; k < n; ++k) {
    armStep();
    if (tracking) arm->observe(data, data->time - script_t0, tracking);
  }
}

void World::Impl::runArmScript(const std::vector<ArmMotion>& script, ArmTracking* tracking,
                               const std::function<void()>& snapshot) {
  const double t0 = data->time;
  for (const ArmMotion& m : script) {
    arm->beginStep(m.label);
    switch (m.kind) {
      case ArmMotion::Kind::kTrajectory:
        runArmTrajectory(m, t0, tracking);
        break;
      case ArmMotion::Kind::kOpenFingers:
      case ArmMotion::Kind::kCloseFingers:
        setFingers(m.kind == ArmMotion::Kind::kCloseFingers);
        holdArm(m.seconds, t0, tracking);
        break;
      case ArmMotion::Kind::kHold:
        holdArm(m.seconds, t0, tracking);
        break;
    }
    if (m.snapshot && snapshot) snapshot();
  }
  holdArm(options.settle_after_s, t0, nullptr);
}

ActionOutcome World::push(const std::vector<geometry::Waypoint>& waypoints) {
  if (impl_->arm) throw std::logic_error("World::push: " + std::string(kUseExecuteArm));
  checkWaypoints(waypoints, 5, "push");
  const SimOptions& o = impl_->options;
  std::vector<Op> ops;
  ops.push_back(fingersOp(true, 0.0));
  ops.push_back(moveOp(waypoints[0].pose, o.transfer_speed_mps));  // home → pre-push
  ops.push_back(holdOp(o.dwell_s));
  for (size_t i = 1; i < 5; ++i) {  // pushing, midway, final, post-push
    ops.push_back(moveOp(waypoints[i].pose, o.speed_mps));
    ops.push_back(holdOp(o.dwell_s));
  }
  ops.push_back(moveOp(impl_->home, o.transfer_speed_mps));
  ops.push_back(holdOp(o.settle_after_s));
  return impl_->execute(ops, -1);
}

ActionOutcome World::rolloutPush(const std::vector<geometry::Waypoint>& waypoints) {
  if (impl_->arm) throw std::logic_error("World::rolloutPush: " + std::string(kUseExecuteArm));
  checkWaypoints(waypoints, 5, "push");
  impl_->placeGripper(waypoints[0].pose);
  const SimOptions& o = impl_->options;
  std::vector<Op> ops;
  ops.push_back(fingersOp(true, 0.0));
  ops.push_back(holdOp(o.dwell_s));
  for (size_t i = 1; i < 5; ++i) {  // pushing, midway, final, post-push
    ops.push_back(moveOp(waypoints[i].pose, o.speed_mps));
    ops.push_back(holdOp(o.dwell_s));
  }
  ops.push_back(holdOp(o.settle_after_s));
  return impl_->execute(ops, -1);
}

namespace {

/// The object an action aims at: centre of mass nearest `point` (a grasp's closing point), among
/// those still on the table (−1 when there is none).
int nearestOnTable(const std::vector<ObjectPose>& now, const Eigen::Vector3d& point) {
  int target = -1;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < now.size(); ++i) {
    if (now[i].placement != Placement::kOnTable) continue;
    const double d = (now[i].com - point).norm();
    if (d < best) best = d, target = static_cast<int>(i);
  }
  return target;
}

}  // namespace

ActionOutcome World::rolloutGrasp(const std::vector<geometry::Waypoint>& waypoints) {
  if (impl_->arm) throw std::logic_error("World::rolloutGrasp: " + std::string(kUseExecuteArm));
  checkWaypoints(waypoints, 3, "grasp");
  const SimOptions& o = impl_->options;
  const int target = nearestOnTable(impl_->objects(), waypoints[1].pose.translation());
  impl_->placeGripper(waypoints[0].pose);
  std::vector<Op> ops;
  ops.push_back(fingersOp(false, 0.0));  // open at the approach, where nothing is near
  ops.push_back(holdOp(o.dwell_s));
  ops.push_back(moveOp(waypoints[1].pose, o.speed_mps));
  ops.push_back(holdOp(o.dwell_s));
  ops.push_back(fingersOp(true, o.finger_time_s));
  ops.push_back(moveOp(waypoints[2].pose, o.speed_mps));
  ops.push_back(holdOp(o.settle_after_s));  // held up: a slipping object has time to fall
  return impl_->execute(ops, target);
}

ActionOutcome World::grasp(const std::vector<geometry::Waypoint>& waypoints) {
  if (impl_->arm) throw std::logic_error("World::grasp: " + std::string(kUseExecuteArm));
  checkWaypoints(waypoints, 3, "grasp");
  const SimOptions& o = impl_->options;
  const Pose& approach = waypoints[0].pose;
  const Pose& grasp_pose = waypoints[1].pose;
  const Pose& post = waypoints[2].pose;

  const int target = nearestOnTable(impl_->objects(), grasp_pose.translation());

  const Bin& bin = impl_->scene.bin;
  Pose drop = post;
  drop.translation() = Eigen::Vector3d(
      bin.xyz.x(), bin.xyz.y(),
      std::max(post.translation().z(), bin.xyz.z() + bin.size.z() + o.drop_clearance_m));

  std::vector<Op> ops;
  ops.push_back(moveOp(post, o.transfer_speed_mps));  // home → above the object
  ops.push_back(fingersOp(false, o.finger_time_s));
  ops.push_back(moveOp(approach, o.speed_mps));
  ops.push_back(holdOp(o.dwell_s));
  ops.push_back(moveOp(grasp_pose, o.speed_mps));
  ops.push_back(holdOp(o.dwell_s));
  ops.push_back(fingersOp(true, o.finger_time_s));
  ops.push_back(moveOp(post, o.speed_mps));
  ops.push_back(holdOp(o.dwell_s));
  ops.push_back(moveOp(drop, o.transfer_speed_mps));
  ops.push_back(holdOp(o.dwell_s));
  ops.push_back(fingersOp(false, o.finger_time_s));
  ops.push_back(moveOp(impl_->home, o.transfer_speed_mps));
  ops.push_back(fingersOp(true, 0.0));
  ops.push_back(holdOp(o.settle_after_s));
  ActionOutcome out = impl_->execute(ops, target);
  Impl::judgeGrasp(target, &out);
  return out;
}

ActionOutcome World::executeArm(const std::vector<ArmMotion>& script, bool grasp,
                                const Eigen::Vector3d& target_xyz) {
  Impl& w = *impl_;
  if (!w.arm) {
    throw std::logic_error("World::executeArm: the world has no arm (SimOptions::arm.robot)");
  }
  detail::checkArmScript(script, w.arm->dof());
  if (!target_xyz.allFinite()) {
    throw InvalidArgument("World::executeArm: target_xyz " + vec3(target_xyz) + " is not finite");
  }
  const auto wall0 = std::chrono::steady_clock::now();
  const double sim0 = w.data->time;
  ActionOutcome out;
  const std::vector<ObjectPose> before = w.objects();
  out.target = nearestOnTable(before, target_xyz);
  const double planned = detail::armScriptDuration(script);
  if (planned > w.options.max_action_sim_s) {
    out.status = ActionStatus::kTimeLimit;
    out.message = "the motion would take " + std::to_string(planned) +
                  " s, more than max_action_sim_s = " + std::to_string(w.options.max_action_sim_s);
  } else {
    w.unstable = false;
    try {
      w.runArmScript(script, &out.arm, [this, &out] { out.snapshots.push_back(renderRgb()); });
    } catch (const Impl::Stopped&) {
      out.status = ActionStatus::kStopped;
      out.message = std::string(kStoppedByTheCaller) + " during the action";
    }
    if (w.unstable && out.status == ActionStatus::kDone) {
      out.status = ActionStatus::kUnstable;
      out.message = "the simulation diverged (MuJoCo reset its state): poses are not physical";
    }
  }
  w.collectWarnings();
  w.fillOutcome(before, &out);
  if (grasp) Impl::judgeGrasp(out.target, &out);
  out.sim_seconds = w.data->time - sim0;
  out.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace tableclear::sim
