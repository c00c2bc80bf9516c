#include "tableclear/reach/reachability.hpp"

#include <algorithm>
#include <chrono>
#include <string>
#include <utility>

#include "tableclear/core/error.hpp"

namespace tableclear::reach {

Pose flippedAboutApproach(const Pose& p) {
  Pose out = p;
  out.linear() = p.linear() * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return out;
}

ActionReach reachWaypoints(const kinematics::RobotModel& robot, kinematics::IkWorkspace& workspace,
                           const std::vector<geometry::Waypoint>& waypoints,
                           const Eigen::VectorXd& start, const ReachOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  ActionReach out;
  for (int attempt = 0; attempt < (options.allow_flip ? 2 : 1); ++attempt) {
    const bool flip = attempt == 1;
    std::vector<Eigen::VectorXd> joints;
    Eigen::VectorXd q = start;
    bool ok = true;
    for (size_t i = 0; i < waypoints.size(); ++i) {
      const Pose target = flip ? flippedAboutApproach(waypoints[i].pose) : waypoints[i].pose;
      const kinematics::IkResult r = kinematics::solveIk(robot, target, q, options.ik, workspace);
      ++out.ik_calls;
      if (r.status != kinematics::IkStatus::kSolved) {
        if (!flip) {
          out.failed_waypoint = static_cast<int>(i);
          out.failure = MotionFailure::kNoIk;
          out.why = "no_ik: waypoint " + std::to_string(i + 1) + " (" + waypoints[i].name +
                    "): " + kinematics::ikStatusName(r.status);
        }
        ok = false;
        break;
      }
      q = r.q;
      joints.push_back(r.q);
    }
    if (ok) {
      out.reachable = true;
      out.flipped = flip;
      out.joints = std::move(joints);
      out.failed_waypoint = -1;
      out.failure = MotionFailure::kNone;
      out.why.clear();
      break;
    }
  }
  if (!out.reachable && options.allow_flip) out.why += " (also with the gripper turned by π)";
  out.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

namespace {

/// The perceived objects as obstacles, named as the state names them. A hull with no volume
/// (a degenerate segment) becomes the box around its points, at least 1 cm thick.
motion::CollisionWorld objectObstacles(const std::vector<ObjectModel>& objects,
                                       std::vector<std::string>* names) {
  motion::CollisionWorld world;
  for (const ObjectModel& o : objects) {
    names->push_back(o.name);
    if (o.hull.vertices.empty()) continue;
    try {
      world.addConvex(o.name, o.hull.vertices);
    } catch (const InvalidArgument&) {
      Eigen::AlignedBox3d box;
      for (const auto& v : o.hull.vertices) box.extend(v);
      Pose pose = Pose::Identity();
      pose.translation() = box.center();
      world.addBox(o.name, pose, box.sizes().cwiseMax(0.01));
    }
  }
  return world;
}

}  // namespace

ArmOracle::ArmOracle(const kinematics::RobotModel& robot, const geometry::StateResult& result,
                     const TablePlane& table, ReachOptions options,
                     const std::vector<ObjectModel>& objects, Eigen::VectorXd start)
    : robot_(robot),
      result_(result),
      table_(table),
      options_(std::move(options)),
      workspace_(robot),
      start_(start.size() == robot.dof() ? std::move(start) : robot.home()) {
  if (options_.motion.plan_paths) {
    options_.motion.validate();
    objects_ = objectObstacles(objects, &names_);
    for (const ObjectModel& o : objects) hulls_.push_back(o.hull.vertices);
  }
}

bool ArmOracle::reachable(const symbolic::State& state, const symbolic::Action& action,
                          std::string* why) {
  auto waypoints = geometry::actionWaypoints(result_, action, table_, options_.waypoints);
  if (options_.motion.plan_paths) {
    const bool grasp = action.kind == symbolic::Action::Kind::kGrasp;
    const std::size_t executed = grasp ? 3 : 5;
    const std::vector<geometry::Waypoint> checked(
        waypoints.begin() + static_cast<std::ptrdiff_t>(std::min(executed, waypoints.size())),
        waypoints.end());
    waypoints.resize(std::min(executed, waypoints.size()));
    const auto index = static_cast<std::size_t>(action.object);
    const std::string target = index < names_.size()          ? names_[index]
                               : index < state.objects.size() ? state.objects[index].name
                                                              : std::string();
    static const std::vector<Eigen::Vector3d> kNone;
    last_ = reachWithMotion(robot_, workspace_, grasp, waypoints, checked, objects_, target,
                            index < hulls_.size() ? hulls_[index] : kNone, start_, options_);
  } else {
    last_ = reachWaypoints(robot_, workspace_, waypoints, start_, options_);
  }
  ++queries_;
  ik_ms_ += last_.time_ms;
  paths_planned_ += last_.paths_planned;
  path_failures_ += last_.path_failures;
  path_ms_.insert(path_ms_.end(), last_.path_ms.begin(), last_.path_ms.end());
  if (!last_.reachable && why) *why = last_.why;
  return last_.reachable;
}

}  // namespace tableclear::reach
