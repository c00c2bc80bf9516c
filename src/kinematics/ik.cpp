#include "tableclear/kinematics/ik.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include <Eigen/Cholesky>

#include "tableclear/core/error.hpp"
#include "tableclear/core/splitmix.hpp"

namespace tableclear::kinematics {

using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>;
using JacobianStorage = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxDof>;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

struct IkWorkspace::Impl {
  explicit Impl(int n) : dof(n), jacobian(6, n), q(n), q_trial(n), q_best(n), dq(n) {}
  int dof;
  // World-frame joint axes and origins and the TCP, from the last computeFrames().
  std::array<Eigen::Vector3d, kMaxDof> axis;
  std::array<Eigen::Vector3d, kMaxDof> origin;
  Eigen::Matrix3d tcp_rotation;
  Eigen::Vector3d tcp_position;
  JacobianStorage jacobian;  // rows weighted as the IK needs them
  JointVector q, q_trial, q_best, dq;
  Matrix6 normal;
  Eigen::LLT<Matrix6> llt;
};

namespace detail {
struct WorkspaceAccess {
  using Impl = IkWorkspace::Impl;
  static IkWorkspace::Impl& get(IkWorkspace& w) { return *w.impl_; }
};
}  // namespace detail

IkWorkspace::IkWorkspace(const RobotModel& model) : impl_(std::make_unique<Impl>(model.dof())) {}
IkWorkspace::~IkWorkspace() = default;
IkWorkspace::IkWorkspace(IkWorkspace&&) noexcept = default;
IkWorkspace& IkWorkspace::operator=(IkWorkspace&&) noexcept = default;
IkWorkspace::IkWorkspace(const IkWorkspace& other)
    : impl_(std::make_unique<Impl>(other.impl_->dof)) {}
IkWorkspace& IkWorkspace::operator=(const IkWorkspace& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(other.impl_->dof);
  return *this;
}
int IkWorkspace::dof() const { return impl_->dof; }

namespace {

using Impl = detail::WorkspaceAccess::Impl;
using Clock = std::chrono::steady_clock;

Impl& access(const RobotModel& model, IkWorkspace& workspace, const char* who) {
  Impl& w = detail::WorkspaceAccess::get(workspace);
  if (w.dof != model.dof()) {
    throw InvalidArgument(std::string(who) + ": workspace is for " + std::to_string(w.dof) +
                          " joints, the model has " + std::to_string(model.dof()));
  }
  return w;
}

void checkJointVector(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                      const char* who) {
  if (q.size() != model.dof() || !q.allFinite()) {
    std::ostringstream text;
    text << who << ": need " << model.dof() << " finite joint angles, got " << q.size() << " ("
         << q.transpose() << ")";
    throw InvalidArgument(text.str());
  }
}

/// R ← R · Rot(axis, θ). Every WAM joint turns about its frame's z, which gets a cheaper path
/// than Rodrigues' formula.
void rotateAbout(Eigen::Matrix3d& r, const Eigen::Vector3d& axis, double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  if (axis.x() == 0.0 && axis.y() == 0.0) {
    const double sz = axis.z() > 0.0 ? s : -s;
    const Eigen::Vector3d x = r.col(0);
    r.col(0) = c * x + sz * r.col(1);
    r.col(1) = c * r.col(1) - sz * x;
    return;
  }
  Eigen::Matrix3d k;
  k << 0, -axis.z(), axis.y(), axis.z(), 0, -axis.x(), -axis.y(), axis.x(), 0;
  const Eigen::Matrix3d rot = Eigen::Matrix3d::Identity() + s * k + (1.0 - c) * (k * k);
  r = r * rot;
}

/// World-frame joint axes, origins and the TCP at q.
void computeFrames(const RobotModel& model, const double* q, Impl& w) {
  Eigen::Matrix3d r = model.mount().linear();
  Eigen::Vector3d p = model.mount().translation();
  const std::vector<ChainJoint>& joints = model.joints();
  for (int i = 0; i < w.dof; ++i) {
    const ChainJoint& joint = joints[static_cast<std::size_t>(i)];
    const std::size_t k = static_cast<std::size_t>(i);
    p.noalias() += r * joint.origin.translation();
    r = r * joint.origin.linear();
    w.axis[k].noalias() = r * joint.axis;
    w.origin[k] = p;
    rotateAbout(r, joint.axis, q[i]);
  }
  const Pose& tip = model.tipToTcp();
  w.tcp_position = p + r * tip.translation();
  w.tcp_rotation.noalias() = r * tip.linear();
}

/// Geometric Jacobian from the frames of the last computeFrames(), angular rows scaled by
/// `angular_weight`.
void fillJacobian(Impl& w, double angular_weight) {
  for (int i = 0; i < w.dof; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    w.jacobian.col(i).head<3>() = w.axis[k].cross(w.tcp_position - w.origin[k]);
    w.jacobian.col(i).tail<3>() = angular_weight * w.axis[k];
  }
}

/// Rotation vector (axis · angle, angle in [0, π]) of a rotation matrix, via the quaternion:
/// robust at every angle, unlike acos of the trace.
Eigen::Vector3d rotationVector(const Eigen::Matrix3d& r) {
  Eigen::Quaterniond quat(r);
  if (quat.w() < 0.0) quat.coeffs() = -quat.coeffs();
  const double s = quat.vec().norm();
  if (s < 1e-12) return 2.0 * quat.vec();
  return quat.vec() * (2.0 * std::atan2(s, quat.w()) / s);
}

void requireRigid(const Pose& pose, const char* who) {
  const Eigen::Matrix3d& r = pose.linear();
  if (!pose.matrix().allFinite() ||
      (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      r.determinant() < 0.0) {
    std::ostringstream text;
    text << who << ": the target must be a rigid transform (orthonormal rotation, finite), got\n"
         << pose.matrix();
    throw InvalidArgument(text.str());
  }
}

struct Target {
  Eigen::Matrix3d rotation;
  Eigen::Vector3d position;
};

/// The IK loop over attempts; one object per solveIk call, living on the stack.
class Solver {
 public:
  Solver(const RobotModel& model, const IkOptions& options, Impl& w)
      : model_(model),
        options_(options),
        w_(w),
        start_(Clock::now()),
        deadline_(start_ + options.deadline),
        rng_(0x5EEDULL * (static_cast<std::uint64_t>(options.seed) + 1)) {}

  /// Runs attempts over `targets` (1 or 2). Attempt k aims at targets[k % count]; the first
  /// `count` attempts start at the seed, the rest at random configurations.
  IkResult run(const Target* targets, int count, const Eigen::Ref<const Eigen::VectorXd>& seed) {
    const int n = w_.dof;
    const int attempts = count + options_.max_restarts;
    bool timed_out = false;
    int begun = 0;
    for (int attempt = 0; attempt < attempts; ++attempt) {
      if ((attempt > 0 && Clock::now() >= deadline_) || callerStopped()) {
        timed_out = true;
        break;
      }
      ++begun;
      if (attempt < count) {
        for (int i = 0; i < n; ++i) w_.q[i] = clampJoint(i, seed[i]);
      } else {
        for (int i = 0; i < n; ++i) {
          const JointLimits& l = model_.limits()[static_cast<std::size_t>(i)];
          w_.q[i] = l.lower + (l.upper - l.lower) * rng_.uniform();
        }
      }
      const int index = attempt % count;
      const Outcome outcome = descend(targets[index], index);
      if (outcome == Outcome::kConverged) {
        return finish(IkStatus::kSolved, std::max(0, attempt - count + 1), "converged");
      }
      if (outcome == Outcome::kTimeout) {
        timed_out = true;
        break;
      }
    }
    const int restarts = std::max(0, begun - count);
    if (timed_out && caller_stopped_)
      return finish(IkStatus::kTimeout, restarts, kStoppedByTheCaller);
    return timed_out ? finish(IkStatus::kTimeout, restarts, "deadline passed before convergence")
                     : finish(IkStatus::kNotReachable, options_.max_restarts,
                              "no attempt converged (seed and every restart)");
  }

  IkResult refuse(const char* message) { return finish(IkStatus::kNotReachable, 0, message); }

 private:
  enum class Outcome { kConverged, kGaveUp, kTimeout };

  double clampJoint(int i, double value) const {
    const JointLimits& l = model_.limits()[static_cast<std::size_t>(i)];
    return std::min(std::max(value, l.lower), l.upper);
  }

  /// Weighted squared error ½|[e_p; w·e_o]|² at the frames just computed; also the plain norms.
  double evaluate(const Target& target, double& position_error, double& orientation_error,
                  Vector6& error) const {
    error.head<3>() = target.position - w_.tcp_position;
    error.tail<3>() = rotationVector(target.rotation * w_.tcp_rotation.transpose());
    position_error = error.head<3>().norm();
    orientation_error = error.tail<3>().norm();
    error.tail<3>() *= options_.orientation_weight_m_per_rad;
    return 0.5 * error.squaredNorm();
  }

  bool converged(double position_error, double orientation_error) const {
    return position_error <= options_.position_tolerance_m &&
           orientation_error <= options_.orientation_tolerance_rad;
  }

  /// Remembers the configuration with the smallest weighted error, except that a converged one
  /// always wins: a non-converged q can have the smaller weighted error (a position error just
  /// over its tolerance, no rotation error) and must not be returned in its place.
  void keepIfBest(double cost, double position_error, double orientation_error, int index,
                  bool is_solution = false) {
    if (cost < best_cost_ || is_solution) {
      best_cost_ = cost;
      w_.q_best = w_.q;
      best_position_error_ = position_error;
      best_orientation_error_ = orientation_error;
      best_index_ = index;
    }
  }

  /// One Levenberg–Marquardt descent from w_.q. The damping λ = μ·(E + ε) follows the error E
  /// (Sugihara 2011): large far away, where the linearisation is poor, vanishing near the
  /// answer, where Gauss–Newton converges quadratically. μ grows on a rejected step and shrinks
  /// on an accepted one. Steps are clamped into the limits; a clamped joint simply stops there.
  Outcome descend(const Target& target, int index) {
    const int n = w_.dof;
    const double weight = options_.orientation_weight_m_per_rad;
    constexpr double kDampingFloor = 1e-9;  // keeps the normal equations positive definite
    double position_error = 0.0;
    double orientation_error = 0.0;
    Vector6 error;
    computeFrames(model_, w_.q.data(), w_);
    double cost = evaluate(target, position_error, orientation_error, error);
    if (converged(position_error, orientation_error)) {
      keepIfBest(cost, position_error, orientation_error, index, true);
      return Outcome::kConverged;
    }
    keepIfBest(cost, position_error, orientation_error, index);
    fillJacobian(w_, weight);

    double mu = 1.0;
    double reference_cost = cost;  // for stall detection
    int reference_iteration = 0;
    Vector6 trial_error;
    for (int it = 1; it <= options_.max_iterations; ++it) {
      ++iterations_;
      if ((iterations_ & 7) == 0 && (Clock::now() >= deadline_ || callerStopped()))
        return Outcome::kTimeout;

      w_.normal.noalias() = w_.jacobian * w_.jacobian.transpose();
      w_.normal.diagonal().array() += mu * cost + kDampingFloor;
      w_.llt.compute(w_.normal);
      const Vector6 y = w_.llt.solve(error);
      w_.dq.noalias() = w_.jacobian.transpose() * y;
      for (int i = 0; i < n; ++i) w_.q_trial[i] = clampJoint(i, w_.q[i] + w_.dq[i]);

      computeFrames(model_, w_.q_trial.data(), w_);
      double trial_position_error = 0.0;
      double trial_orientation_error = 0.0;
      const double trial_cost =
          evaluate(target, trial_position_error, trial_orientation_error, trial_error);
      if (trial_cost < cost) {
        w_.q.swap(w_.q_trial);
        cost = trial_cost;
        error = trial_error;
        position_error = trial_position_error;
        orientation_error = trial_orientation_error;
        if (converged(position_error, orientation_error)) {
          keepIfBest(cost, position_error, orientation_error, index, true);
          return Outcome::kConverged;
        }
        keepIfBest(cost, position_error, orientation_error, index);
        fillJacobian(w_, weight);  // frames are at the accepted q
        mu = std::max(mu * 0.5, 1e-3);
      } else {
        // The frames now describe the rejected trial; the Jacobian and error still hold for q.
        mu *= 8.0;
      }
      if (it - reference_iteration >= options_.stall_iterations) {
        if (cost > 0.81 * reference_cost) return Outcome::kGaveUp;  // |e| fell < 10 %
        reference_cost = cost;
        reference_iteration = it;
      }
    }
    return Outcome::kGaveUp;
  }

  IkResult finish(IkStatus status, int restarts, const char* message) {
    IkResult result;
    result.status = status;
    result.q = w_.q_best.head(w_.dof);
    result.position_error_m = best_position_error_;
    result.orientation_error_rad = best_orientation_error_;
    result.iterations = iterations_;
    result.restarts = restarts;
    result.flipped = best_index_ == 1;
    result.message = message;
    result.time_ms = std::chrono::duration<double, std::milli>(Clock::now() - start_).count();
    return result;
  }

 public:
  void setBestForRefusal(const Eigen::Ref<const Eigen::VectorXd>& seed, const Target& target) {
    for (int i = 0; i < w_.dof; ++i) w_.q[i] = clampJoint(i, seed[i]);
    computeFrames(model_, w_.q.data(), w_);
    double position_error = 0.0;
    double orientation_error = 0.0;
    Vector6 error;
    const double cost = evaluate(target, position_error, orientation_error, error);
    keepIfBest(cost, position_error, orientation_error, 0);
  }

  /// Rotation angle between the TCP at the seed and `target`: which symmetric target is nearer.
  double seedAngleTo(const Eigen::Ref<const Eigen::VectorXd>& seed, const Target& target) {
    for (int i = 0; i < w_.dof; ++i) w_.q[i] = clampJoint(i, seed[i]);
    computeFrames(model_, w_.q.data(), w_);
    return rotationVector(target.rotation * w_.tcp_rotation.transpose()).norm();
  }

 private:
  const RobotModel& model_;
  const IkOptions& options_;
  Impl& w_;
  /// IkOptions::stop, remembered once it said stop (for the message).
  bool callerStopped() {
    if (!caller_stopped_ && options_.stop()) caller_stopped_ = true;
    return caller_stopped_;
  }

  Clock::time_point start_;
  Clock::time_point deadline_;
  bool caller_stopped_ = false;
  SplitMix64 rng_;
  int iterations_ = 0;
  double best_cost_ = std::numeric_limits<double>::infinity();
  double best_position_error_ = std::numeric_limits<double>::infinity();
  double best_orientation_error_ = std::numeric_limits<double>::infinity();
  int best_index_ = 0;
};

IkResult solve(const char* who, const RobotModel& model, const Pose& target_tcp,
               const Eigen::Ref<const Eigen::VectorXd>& seed_q, const IkOptions& options,
               IkWorkspace& workspace, bool symmetric) {
  options.validate();
  Impl& w = access(model, workspace, who);
  checkJointVector(model, seed_q, who);
  requireRigid(target_tcp, who);

  Target targets[2];
  targets[0] = {target_tcp.linear(), target_tcp.translation()};
  // Turning the gripper by π about its approach axis z negates its x and y axes.
  targets[1] = {target_tcp.linear() * Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal(),
                target_tcp.translation()};
  Solver solver(model, options, w);
  if ((target_tcp.translation() - model.shoulder()).norm() > model.reachRadius()) {
    solver.setBestForRefusal(seed_q, targets[0]);
    return solver.refuse("target farther from the shoulder than the arm's reach");
  }
  if (!symmetric) return solver.run(targets, 1, seed_q);

  // Start with the turn nearer the seed's orientation: it is likelier to be solved from there,
  // and with less wrist motion.
  if (solver.seedAngleTo(seed_q, targets[1]) < solver.seedAngleTo(seed_q, targets[0])) {
    std::swap(targets[0], targets[1]);
    IkResult result = solver.run(targets, 2, seed_q);
    result.flipped = !result.flipped;
    return result;
  }
  return solver.run(targets, 2, seed_q);
}

}  // namespace

Pose forwardKinematics(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                       IkWorkspace& workspace) {
  Impl& w = access(model, workspace, "forwardKinematics");
  checkJointVector(model, q, "forwardKinematics");
  computeFrames(model, q.data(), w);
  Pose pose = Pose::Identity();
  pose.linear() = w.tcp_rotation;
  pose.translation() = w.tcp_position;
  return pose;
}

void jacobian(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
              IkWorkspace& workspace, Eigen::Matrix<double, 6, Eigen::Dynamic>& jacobian) {
  Impl& w = access(model, workspace, "jacobian");
  checkJointVector(model, q, "jacobian");
  computeFrames(model, q.data(), w);
  fillJacobian(w, 1.0);
  jacobian = w.jacobian;
}

const char* ikStatusName(IkStatus status) {
  switch (status) {
    case IkStatus::kSolved:
      return "solved";
    case IkStatus::kNotReachable:
      return "not_reachable";
    case IkStatus::kTimeout:
      return "timeout";
  }
  return "unknown";
}

void IkOptions::validate() const {
  auto positive = [](double value, const char* name) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw InvalidArgument(std::string("IkOptions::") + name +
                            " must be a finite number > 0, got " + std::to_string(value));
    }
  };
  positive(position_tolerance_m, "position_tolerance_m");
  positive(orientation_tolerance_rad, "orientation_tolerance_rad");
  positive(orientation_weight_m_per_rad, "orientation_weight_m_per_rad");
  positive(max_iterations, "max_iterations");
  positive(stall_iterations, "stall_iterations");
  positive(static_cast<double>(deadline.count()), "deadline (µs)");
  if (max_restarts < 0) {
    throw InvalidArgument("IkOptions::max_restarts must be ≥ 0, got " +
                          std::to_string(max_restarts));
  }
}

IkResult solveIk(const RobotModel& model, const Pose& target_tcp,
                 const Eigen::Ref<const Eigen::VectorXd>& seed_q, const IkOptions& options,
                 IkWorkspace& workspace) {
  return solve("solveIk", model, target_tcp, seed_q, options, workspace, false);
}

IkResult solveIkSymmetricGrasp(const RobotModel& model, const Pose& target_tcp,
                               const Eigen::Ref<const Eigen::VectorXd>& seed_q,
                               const IkOptions& options, IkWorkspace& workspace) {
  return solve("solveIkSymmetricGrasp", model, target_tcp, seed_q, options, workspace, true);
}

}  // namespace tableclear::kinematics
