#include "tableclear/motion/cartesian.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "tableclear/core/error.hpp"

namespace tableclear::motion {

void CartesianOptions::validate() const {
  auto positive = [](double v, const char* what) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw InvalidArgument(std::string("CartesianOptions::") + what +
                            " must be finite and > 0, got " + std::to_string(v));
    }
  };
  positive(step_m, "step_m");
  positive(step_rad, "step_rad");
  if (!(limit_escape >= 0.0 && limit_escape < 1.0))
    throw InvalidArgument("CartesianOptions::limit_escape must be in [0, 1), got " +
                          std::to_string(limit_escape));
  positive(max_joint_step_rad, "max_joint_step_rad");
  ik.validate();
}

CartesianResult cartesianSegment(const kinematics::RobotModel& robot,
                                 kinematics::IkWorkspace& workspace, const Eigen::VectorXd& q_start,
                                 const Pose& to, const CartesianOptions& options) {
  options.validate();
  if (q_start.size() != robot.dof()) {
    throw InvalidArgument("cartesianSegment: q_start must have " + std::to_string(robot.dof()) +
                          " entries");
  }
  const Pose from = kinematics::forwardKinematics(robot, q_start, workspace);
  const Eigen::Vector3d p0 = from.translation();
  const Eigen::Vector3d p1 = to.translation();
  const Eigen::Quaterniond r0(from.linear());
  const Eigen::Quaterniond r1(to.linear());
  const double length = (p1 - p0).norm();
  const double angle = r0.angularDistance(r1);
  // 0.1 % of slack: IK's residual at the start (1 µm) must not add a step to a 0.2 m push.
  const int steps = std::max({1, static_cast<int>(std::ceil(length / options.step_m - 1e-3)),
                              static_cast<int>(std::ceil(angle / options.step_rad - 1e-3))});

  kinematics::IkOptions ik = options.ik;
  ik.max_restarts = 0;  // the seeded attempt only: a restart may land on another branch
  // ... so it is given its whole iteration budget: near a wrist singularity (forearm and hand
  // both vertical) the step from the last solution converges slowly, and abandoning it as
  // stalled would end the line with no IK where a few more iterations reach it.
  ik.stall_iterations = ik.max_iterations;
  CartesianResult out;
  out.joints.push_back(q_start);
  Eigen::VectorXd q = q_start;
  for (int i = 1; i <= steps; ++i) {
    const double s = static_cast<double>(i) / steps;
    Pose target = Pose::Identity();
    target.linear() = r0.slerp(s, r1).toRotationMatrix();
    target.translation() = p0 + s * (p1 - p0);
    kinematics::IkResult r = kinematics::solveIk(robot, target, q, ik, workspace);
    if (r.status != kinematics::IkStatus::kSolved) {
      // Stuck at a joint limit, most often: the least-squares step from the last solution
      // has no null-space motion to leave it. Seeding from a point a little towards the
      // middle of every joint's range lets the redundant arm slide away from the limit while
      // staying on the same branch (the joint-jump check below still applies).
      Eigen::VectorXd seed = q;
      for (int j = 0; j < robot.dof(); ++j) {
        const kinematics::JointLimits& l = robot.limits()[static_cast<std::size_t>(j)];
        seed[j] += options.limit_escape * (0.5 * (l.lower + l.upper) - q[j]);
      }
      r = kinematics::solveIk(robot, target, seed, ik, workspace);
    }
    char where[96];
    std::snprintf(where, sizeof where, "step %d of %d (%.3f m along)", i, steps, s * length);
    if (r.status != kinematics::IkStatus::kSolved) {
      out.status = CartesianResult::Status::kNoIk;
      out.failed_step = i;
      out.message = std::string(where) + ": no IK (" + kinematics::ikStatusName(r.status) + ")";
      return out;
    }
    const double jump = (r.q - q).cwiseAbs().maxCoeff();
    if (jump > options.max_joint_step_rad) {
      out.status = CartesianResult::Status::kJointJump;
      out.failed_step = i;
      out.message = std::string(where) + ": a joint jumps " + std::to_string(jump) +
                    " rad (limit " + std::to_string(options.max_joint_step_rad) + ")";
      return out;
    }
    q = r.q;
    out.joints.push_back(q);
  }
  out.status = CartesianResult::Status::kSolved;
  return out;
}

}  // namespace tableclear::motion
