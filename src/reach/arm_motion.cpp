#include "tableclear/reach/arm_motion.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "tableclear/core/error.hpp"
#include "tableclear/core/stopwatch.hpp"
#include "tableclear/kinematics/ik.hpp"
#include "tableclear/reach/reachability.hpp"

namespace tableclear::reach {
namespace {

using Clock = std::chrono::steady_clock;

Pose translated(const Eigen::Vector3d& xyz) {
  Pose p = Pose::Identity();
  p.translation() = xyz;
  return p;
}

/// One try at an action's motion (one gripper orientation): the segments appended as they
/// are planned; the first failure stops it.
class MotionTry {
 public:
  MotionTry(const kinematics::RobotModel& robot, kinematics::IkWorkspace& workspace,
            const ReachOptions& options, const Eigen::VectorXd& start, ActionReach* out)
      : robot_(&robot), workspace_(&workspace), options_(&options), q_(start), out_(out) {}

  bool failed() const { return failure_ != MotionFailure::kNone; }
  MotionFailure failure() const { return failure_; }
  const std::string& why() const { return why_; }
  const Eigen::VectorXd& q() const { return q_; }
  std::vector<MotionSegment>& segments() { return segments_; }
  /// Each waypoint reached, in order, with the configuration there.
  const std::vector<std::pair<std::string, Eigen::VectorXd>>& reached() const { return reached_; }

  void fingers(bool close, const std::string& at) {
    if (failed()) return;
    MotionSegment s;
    s.kind = close ? MotionSegment::Kind::kCloseFingers : MotionSegment::Kind::kOpenFingers;
    s.from = s.to = at;
    segments_.push_back(std::move(s));
  }

  /// A free segment to an IK solution of `goal` (or to the configuration `goal_q` when given).
  /// `only_attempt` ≥ 0: that IK goal only (0 seeded from where the arm is, k the k-th drawn
  /// seed), as planWithGoalChoice tries them one by one.
  void freeTo(const std::string& from, const std::string& to, const Pose& goal,
              const motion::CollisionWorld& world, const Eigen::VectorXd* goal_q = nullptr,
              int only_attempt = -1) {
    if (failed()) return;
    const MotionOptions& m = options_->motion;
    std::mt19937 gen(m.path.seed * 2654435761u + static_cast<std::uint32_t>(segments_.size()));
    bool any_ik = false;
    std::string last;
    const int attempts = goal_q ? 1 : m.goal_ik_attempts;
    for (int attempt = 0; attempt < attempts; ++attempt) {
      const Eigen::VectorXd seed = attempt == 0 ? q_ : randomConfiguration(gen);
      if (only_attempt >= 0 && attempt != only_attempt) continue;
      Eigen::VectorXd q_goal;
      if (goal_q) {
        q_goal = *goal_q;
      } else {
        const kinematics::IkResult ik =
            kinematics::solveIk(*robot_, goal, seed, options_->ik, *workspace_);
        ++out_->ik_calls;
        if (ik.status != kinematics::IkStatus::kSolved) {
          if (last.empty())
            last = std::string("no IK (") + kinematics::ikStatusName(ik.status) + ")";
          continue;
        }
        q_goal = ik.q;
      }
      any_ik = true;
      const motion::PathResult path = motion::planPath(*robot_, world, q_, q_goal, m.path);
      // A goal posture in collision is an IK candidate rejected, not a path search.
      if (path.status == motion::PathResult::Status::kGoalInCollision) {
        ++out_->goals_in_collision;
        last = path.message;
        continue;
      }
      ++out_->paths_planned;
      out_->path_ms.push_back(path.planning_ms);
      if (path.status == motion::PathResult::Status::kSolved) {
        MotionSegment s;
        s.kind = MotionSegment::Kind::kFree;
        s.from = from;
        s.to = to;
        s.path = path.waypoints;
        s.planner = path.direct ? "direct" : "rrt_connect";
        s.planning_ms = path.planning_ms;
        segments_.push_back(std::move(s));
        q_ = q_goal;
        reached_.emplace_back(to, q_);
        return;
      }
      ++out_->path_failures;
      last = path.message;
      if (path.status == motion::PathResult::Status::kStartInCollision) break;  // no goal helps
    }
    fail(any_ik ? MotionFailure::kPathBlocked : MotionFailure::kNoIk,
         from + " -> " + to + ": " + last);
  }

  /// The last contact segment backwards, ending at `to` (a grasp's lift retraces its descent:
  /// the same straight line, and the same configurations — a fresh IK walk up the line could
  /// drift to another arm posture of the redundant arm).
  void retrace(const std::string& to) {
    if (failed()) return;
    const auto last = std::find_if(
        segments_.rbegin(), segments_.rend(),
        [](const MotionSegment& s) { return s.kind == MotionSegment::Kind::kContact; });
    MotionSegment s = *last;
    std::reverse(s.path.begin(), s.path.end());
    s.from = s.to;
    s.to = to;
    s.planning_ms = 0.0;
    q_ = s.path.back();
    reached_.emplace_back(to, q_);
    segments_.push_back(std::move(s));
  }

  /// A free segment to the first of `goals` it can reach (a goal without IK is skipped).
  void freeToAny(const std::string& from, const std::string& to, const std::vector<Pose>& goals,
                 const motion::CollisionWorld& world) {
    if (failed()) return;
    // Reported when none works: a blocked path (the arm could get there but for an obstacle)
    // rather than a pose out of reach.
    MotionFailure worst = MotionFailure::kNone;
    std::string worst_why;
    for (const Pose& goal : goals) {
      freeTo(from, to, goal, world);
      if (!failed()) return;
      if (worst != MotionFailure::kPathBlocked) worst = failure_, worst_why = why_;
      failure_ = MotionFailure::kNone;  // try the next pose
    }
    failure_ = worst;
    why_ = worst_why;
  }
  const kinematics::RobotModel& robot() const { return *robot_; }
  /// Where the TCP is now.
  Pose tcp() const { return kinematics::forwardKinematics(*robot_, q_, *workspace_); }

  /// A contact segment through `poses` (named `names`) along straight Cartesian lines.
  void contactThrough(const std::string& from, const std::vector<Pose>& poses,
                      const std::vector<std::string>& names, const motion::CollisionWorld& world) {
    if (failed()) return;
    const MotionOptions& m = options_->motion;
    const auto t0 = Clock::now();
    MotionSegment s;
    s.kind = MotionSegment::Kind::kContact;
    s.from = from;
    s.to = names.back();
    s.planner = "cartesian";
    s.path.push_back(q_);
    std::string at = from;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const motion::CartesianResult c =
          motion::cartesianSegment(*robot_, *workspace_, q_, poses[i], m.cartesian);
      out_->ik_calls += static_cast<int>(c.joints.size()) - 1 + (c.ok() ? 0 : 1);
      const std::string leg = at + " -> " + names[i];
      if (!c.ok()) return fail(MotionFailure::kNoIk, leg + ": " + c.message);
      std::string what;
      int index = -1;
      if (motion::pathCollides(*robot_, world, c.joints, m.contact_resolution_rad, &what, &index)) {
        return fail(MotionFailure::kContactSegmentCollides,
                    leg + ": step " + std::to_string(index + 1) + " of " +
                        std::to_string(c.joints.size() - 1) + ": " + what);
      }
      s.path.insert(s.path.end(), c.joints.begin() + 1, c.joints.end());
      q_ = c.joints.back();
      at = names[i];
      reached_.emplace_back(at, q_);
    }
    s.planning_ms = msSince(t0);
    segments_.push_back(std::move(s));
  }

 private:
  Eigen::VectorXd randomConfiguration(std::mt19937& gen) const {
    Eigen::VectorXd q(robot_->dof());
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int i = 0; i < robot_->dof(); ++i) {
      const kinematics::JointLimits& l = robot_->limits()[static_cast<std::size_t>(i)];
      q[i] = l.lower + (l.upper - l.lower) * unit(gen);
    }
    return q;
  }
  void fail(MotionFailure failure, std::string why) {
    failure_ = failure;
    why_ = std::string(motionFailureName(failure)) + ": " + std::move(why);
  }

  // Pointers, not references: a try is copied to explore alternatives (planWithGoalChoice).
  const kinematics::RobotModel* robot_;
  kinematics::IkWorkspace* workspace_;
  const ReachOptions* options_;
  Eigen::VectorXd q_;
  ActionReach* out_;
  std::vector<MotionSegment> segments_;
  std::vector<std::pair<std::string, Eigen::VectorXd>> reached_;
  MotionFailure failure_ = MotionFailure::kNone;
  std::string why_;
};

/// The obstacles of one action: everything, then (with the target allowed to touch the
/// fingers) for the contact segments, then without the target.
struct ActionWorlds {
  motion::CollisionWorld all;
  motion::CollisionWorld contact;
  motion::CollisionWorld without_target;
};

ActionWorlds worldsFor(const motion::CollisionWorld& objects, const std::string& target,
                       const MotionOptions& options, bool grasp) {
  ActionWorlds w;
  w.all = options.fixed;
  w.all.add(objects);
  w.contact = w.all;
  for (const std::string& link : options.contact_links) w.contact.allowContact(link, target);
  if (grasp ? options.grasp_may_touch : options.push_may_shove) {
    for (int i = 0; i < objects.size(); ++i)
      for (const std::string& link : options.contact_links)
        w.contact.allowContact(link, objects.name(i));
  }
  w.without_target = w.all;
  w.without_target.remove(target);
  return w;
}

/// A free segment to `goal`, then `then` (the contact segments that start there): the IK goals
/// are tried one at a time until both succeed, since a goal posture from which the straight
/// line cannot be followed (a joint limit halfway down) is no better than no goal. When none
/// works, the first goal's failure is reported.
template <class Then>
void freeThen(MotionTry& t, const std::string& from, const std::string& to, const Pose& goal,
              const motion::CollisionWorld& world, int attempts, Then then) {
  if (t.failed()) return;
  std::optional<MotionTry> furthest;
  for (int k = 0; k < attempts; ++k) {
    MotionTry trial = t;
    trial.freeTo(from, to, goal, world, nullptr, k);
    then(trial);
    if (!trial.failed()) {
      t = std::move(trial);
      return;
    }
    // Reported: the try that got furthest (a contact segment's collision says more than a
    // goal posture in collision), the first among equals.
    if (!furthest || trial.segments().size() > furthest->segments().size())
      furthest = std::move(trial);
  }
  t = std::move(*furthest);
}

/// How far the open gripper rises from the drop before it goes home.
constexpr double kDropRetreatM = 0.10;

/// Gripper poses to open over the bin, best first: the post-grasp orientation at drop_xyz,
/// then with the approach axis tilted away from the robot by 20° and 40° (which brings the
/// wrist back towards the shoulder: a bin at the edge of the workspace is reached tilted), each
/// also turned by 90° about the vertical; all of these at drop_xyz's height, then 0.1, 0.2 and
/// 0.3 m higher (a long object hanging from the fingers must clear the rim: the carried
/// object's collision check decides; a 30 cm one needs the highest).
std::vector<Pose> dropPoses(const Pose& post, const Eigen::Vector3d& drop_xyz,
                            const kinematics::RobotModel& robot) {
  Eigen::Vector3d out = drop_xyz - robot.shoulder();
  out.z() = 0.0;
  const Eigen::Vector3d tilt_axis = out.norm() > 1e-9
                                        ? Eigen::Vector3d::UnitZ().cross(out.normalized())
                                        : Eigen::Vector3d::UnitY();
  std::vector<Pose> poses;
  for (double raise : {0.0, 0.1, 0.2, 0.3}) {
    for (double yaw : {0.0, 0.5 * M_PI}) {
      for (double tilt_deg : {0.0, 20.0, 40.0}) {
        Pose p = post;
        p.translation() = drop_xyz + Eigen::Vector3d(0, 0, raise);
        p.linear() = Eigen::AngleAxisd(-tilt_deg * M_PI / 180.0, tilt_axis).toRotationMatrix() *
                     Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                     post.linear();
        poses.push_back(p);
      }
    }
  }
  return poses;
}

/// The world while the grasped object is carried: without it as an obstacle, with it attached
/// to the gripper as it was held at `grasp` (its hull in the TCP frame there). A hull that
/// spans no volume is carried unchecked.
motion::CollisionWorld carrying(const ActionWorlds& w, const std::string& target,
                                const std::vector<Eigen::Vector3d>& hull, const Pose& grasp) {
  motion::CollisionWorld world = w.without_target;
  if (hull.size() < 4) return world;
  std::vector<Eigen::Vector3d> in_tcp;
  in_tcp.reserve(hull.size());
  const Pose to_tcp = grasp.inverse();
  for (const auto& v : hull) in_tcp.push_back(to_tcp * v);
  try {
    world.attachToTool(target, in_tcp);
  } catch (const InvalidArgument&) {
  }
  return world;
}

void planGrasp(MotionTry& t, const std::vector<Pose>& p,
               const std::vector<geometry::Waypoint>& waypoints, const ActionWorlds& w,
               const motion::CollisionWorld& carried, const Eigen::Vector3d& drop_xyz,
               const Eigen::VectorXd& home, int attempts) {
  const std::string& approach = waypoints[0].name;
  const std::string& grasp = waypoints[1].name;
  const std::string& post = waypoints[2].name;
  freeThen(t, "home", post, p[2], w.all, attempts, [&](MotionTry& trial) {
    trial.fingers(false, post);
    trial.contactThrough(post, {p[0], p[1]}, {approach, grasp}, w.contact);
  });
  t.fingers(true, grasp);
  // The lift is the descent backwards when post-grasp, approach and grasp lie on one line (as
  // graspWaypoints makes them); otherwise its own straight line.
  const Eigen::Vector3d axis = p[1].translation() - p[2].translation();
  const Eigen::Vector3d off = p[0].translation() - p[2].translation();
  if (axis.norm() > 0.0 && off.cross(axis).norm() <= 1e-6 * axis.norm() * (1.0 + off.norm()) &&
      p[0].linear().isApprox(p[2].linear(), 1e-9) && p[1].linear().isApprox(p[2].linear(), 1e-9)) {
    t.retrace(post);
  } else {
    t.contactThrough(grasp, {p[2]}, {post}, w.contact);
  }
  t.freeToAny(post, "drop", dropPoses(p[2], drop_xyz, t.robot()), carried);
  t.fingers(false, "drop");
  // Up before away: the object just dropped lies on those already in the bin, close under the
  // open fingers, and a move sideways from the drop swept the palm through it.
  Pose above = t.tcp();
  above.translation().z() += kDropRetreatM;
  t.freeTo("drop", "above drop", above, w.without_target);
  t.freeTo("above drop", "home", Pose::Identity(), w.without_target, &home);
  t.fingers(true, "home");
}

void planPush(MotionTry& t, const std::vector<Pose>& p,
              const std::vector<geometry::Waypoint>& waypoints, const ActionWorlds& w,
              const Eigen::VectorXd& home, int attempts) {
  t.fingers(true, "home");
  std::vector<std::string> names;
  for (std::size_t i = 1; i < waypoints.size(); ++i) names.push_back(waypoints[i].name);
  freeThen(t, "home", waypoints[0].name, p[0], w.all, attempts, [&](MotionTry& trial) {
    trial.contactThrough(waypoints[0].name, std::vector<Pose>(p.begin() + 1, p.end()), names,
                         w.contact);
  });
  t.freeTo(waypoints.back().name, "home", Pose::Identity(), w.without_target, &home);
}

/// IK of `checked`, seeded from q, in order.
bool checkByIk(const kinematics::RobotModel& robot, kinematics::IkWorkspace& workspace,
               const std::vector<geometry::Waypoint>& checked, bool flip, Eigen::VectorXd q,
               const ReachOptions& options, ActionReach* out, std::string* why) {
  for (const auto& w : checked) {
    const Pose target = flip ? flippedAboutApproach(w.pose) : w.pose;
    const kinematics::IkResult r = kinematics::solveIk(robot, target, q, options.ik, workspace);
    ++out->ik_calls;
    if (r.status != kinematics::IkStatus::kSolved) {
      *why = std::string(motionFailureName(MotionFailure::kNoIk)) + ": waypoint " + w.name +
             " (checked after the push): " + kinematics::ikStatusName(r.status);
      return false;
    }
    q = r.q;
  }
  return true;
}

}  // namespace

void MotionOptions::validate() const {
  path.validate();
  cartesian.validate();
  if (goal_ik_attempts < 1)
    throw InvalidArgument("MotionOptions: goal_ik_attempts must be at least 1");
  if (!(contact_resolution_rad > 0.0) || !std::isfinite(contact_resolution_rad))
    throw InvalidArgument("MotionOptions: contact_resolution_rad must be positive");
  if (!drop_xyz.allFinite()) throw InvalidArgument("MotionOptions: drop_xyz is not finite");
}

MotionOptions motionOptionsFor(const Scene& scene, double bin_wall_m) {
  MotionOptions m;
  m.plan_paths = true;
  const Table& t = scene.table;
  m.fixed.addTableSlab(t.center.x() - 0.5 * t.size.x(), t.center.x() + 0.5 * t.size.x(),
                       t.center.y() - 0.5 * t.size.y(), t.center.y() + 0.5 * t.size.y());
  const Bin& b = scene.bin;
  const Eigen::Vector3d c = b.xyz;
  const Eigen::Vector3d s = b.size;
  const double w = std::min({bin_wall_m, 0.25 * s.x(), 0.25 * s.y()});
  m.fixed.addBox("bin", translated(c + Eigen::Vector3d(0, 0, 0.5 * w)), {s.x(), s.y(), w});
  for (int sign : {-1, 1}) {
    m.fixed.addBox("bin", translated(c + Eigen::Vector3d(sign * 0.5 * (s.x() - w), 0, 0.5 * s.z())),
                   {w, s.y(), s.z()});
    m.fixed.addBox("bin", translated(c + Eigen::Vector3d(0, sign * 0.5 * (s.y() - w), 0.5 * s.z())),
                   {s.x(), w, s.z()});
  }
  const double k = kCameraMountSizeM;
  m.fixed.addBox("camera", translated(scene.camera.xyz), {k, k, k});
  m.fixed.addBox("camera", translated(scene.camera.xyz + Eigen::Vector3d(0, 0, 0.5 * k + 0.15)),
                 {0.05, 0.05, 0.3});
  // 8 cm above the rim (dropPoses tries higher ones when the carried object would hit it): from
  // 15 cm, the default scene's last box bounced off the six objects already in the bin and out
  // to the floor (issue 32).
  m.drop_xyz = Eigen::Vector3d(c.x(), c.y(), c.z() + s.z() + 0.08);
  return m;
}

ActionReach reachWithMotion(const kinematics::RobotModel& robot, kinematics::IkWorkspace& workspace,
                            bool grasp, const std::vector<geometry::Waypoint>& waypoints,
                            const std::vector<geometry::Waypoint>& checked,
                            const motion::CollisionWorld& objects, const std::string& target,
                            const std::vector<Eigen::Vector3d>& target_hull,
                            const Eigen::VectorXd& start, const ReachOptions& options) {
  if (waypoints.size() != (grasp ? 3u : 5u))
    throw InvalidArgument("reachWithMotion: a " + std::string(grasp ? "grasp" : "push") + " has " +
                          (grasp ? "3" : "5") + " waypoints, got " +
                          std::to_string(waypoints.size()));
  const auto t0 = Clock::now();
  const ActionWorlds worlds = worldsFor(objects, target, options.motion, grasp);
  ActionReach out;
  for (int attempt = 0; attempt < (options.allow_flip ? 2 : 1); ++attempt) {
    const bool flip = attempt == 1;
    std::vector<Pose> poses;
    for (const auto& w : waypoints) poses.push_back(flip ? flippedAboutApproach(w.pose) : w.pose);
    MotionTry t(robot, workspace, options, start, &out);
    if (grasp) {
      planGrasp(t, poses, waypoints, worlds, carrying(worlds, target, target_hull, poses[1]),
                options.motion.drop_xyz, robot.home(), options.motion.goal_ik_attempts);
    } else {
      planPush(t, poses, waypoints, worlds, robot.home(), options.motion.goal_ik_attempts);
    }
    std::string why = t.why();
    bool ok = !t.failed();
    if (ok && !grasp) ok = checkByIk(robot, workspace, checked, flip, t.q(), options, &out, &why);
    if (ok) {
      out.reachable = true;
      out.flipped = flip;
      out.gripper_may_shove =
          grasp ? options.motion.grasp_may_touch : options.motion.push_may_shove;
      out.segments = std::move(t.segments());
      out.failure = MotionFailure::kNone;
      out.why.clear();
      // One configuration per waypoint, where the motion first reaches it (for the trace).
      for (const auto& w : waypoints) {
        for (const auto& [name, q] : t.reached()) {
          if (name == w.name) {
            out.joints.push_back(q);
            break;
          }
        }
      }
      break;
    }
    if (!flip) {  // the unflipped try's reason is the one reported
      out.failure = t.failed() ? t.failure() : MotionFailure::kNoIk;
      out.why = why;
    }
  }
  if (!out.reachable && options.allow_flip) out.why += " (also with the gripper turned by π)";
  out.time_ms = msSince(t0);
  return out;
}

}  // namespace tableclear::reach
