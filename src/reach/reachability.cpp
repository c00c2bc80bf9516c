#include "tableclear/reach/reachability.hpp"

#include <chrono>

namespace tableclear::reach {
namespace {

/// The same grasp with the gripper turned by π about its approach (z) axis.
Pose flippedAboutApproach(const Pose& p) {
  Pose out = p;
  out.linear() = p.linear() * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return out;
}

}  // namespace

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
          out.why = "waypoint " + std::to_string(i + 1) + " (" + waypoints[i].name +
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
      out.why.clear();
      break;
    }
  }
  if (!out.reachable && options.allow_flip) out.why += " (also with the gripper turned by π)";
  out.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

ArmOracle::ArmOracle(const kinematics::RobotModel& robot, const geometry::StateResult& result,
                     const TablePlane& table, ReachOptions options)
    : robot_(robot),
      result_(result),
      table_(table),
      options_(std::move(options)),
      workspace_(robot) {}

bool ArmOracle::reachable(const symbolic::State& /*state*/, const symbolic::Action& action,
                          std::string* why) {
  const auto waypoints = geometry::actionWaypoints(result_, action, table_, options_.waypoints);
  last_ = reachWaypoints(robot_, workspace_, waypoints, robot_.home(), options_);
  ++queries_;
  ik_ms_ += last_.time_ms;
  if (!last_.reachable && why) *why = last_.why;
  return last_.reachable;
}

}  // namespace tableclear::reach
