#pragma once
/// \file ik.hpp
/// Forward kinematics, the geometric Jacobian and full 6-D pose inverse kinematics within joint
/// limits, on an immutable RobotModel with preallocated scratch (IkWorkspace).
///
/// All poses are in the scene frame and are of the TCP (RobotModel's tool), m and rad. Joint
/// vectors have RobotModel::dof() entries in chain order. Functions here never allocate except
/// for the IkResult::q they return, and never throw on a well-formed call; malformed calls (a
/// joint vector of the wrong size, a target that is not a rigid transform, options that fail
/// validate()) throw InvalidArgument naming the value.

#include <chrono>
#include <cstdint>
#include <memory>

#include <Eigen/Core>

#include "tableclear/core/pose.hpp"
#include "tableclear/core/termination.hpp"
#include "tableclear/kinematics/robot_model.hpp"

namespace tableclear::kinematics {

namespace detail {
struct WorkspaceAccess;  // ik.cpp's door into IkWorkspace
}  // namespace detail

/// Scratch memory for one model's dof: per-joint frames, the Jacobian, the damped normal
/// equations. Allocated once here (fixed capacity kMaxDof); FK, Jacobian and IK then run without
/// allocating. One workspace per thread; it may be reused for any model of the same dof.
class IkWorkspace {
 public:
  explicit IkWorkspace(const RobotModel& model);
  ~IkWorkspace();
  IkWorkspace(IkWorkspace&&) noexcept;
  IkWorkspace& operator=(IkWorkspace&&) noexcept;
  /// A copy is a fresh workspace of the same dof (scratch contents are never meaningful).
  IkWorkspace(const IkWorkspace& other);
  IkWorkspace& operator=(const IkWorkspace& other);

  int dof() const;

 private:
  friend struct detail::WorkspaceAccess;
  struct Impl;  // defined in ik.cpp
  std::unique_ptr<Impl> impl_;
};

/// TCP pose in the scene frame at joint angles q (rad, size dof()).
Pose forwardKinematics(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                       IkWorkspace& workspace);

/// Geometric Jacobian of the TCP at q, in the scene frame: rows 0–2 the linear velocity of the
/// TCP origin (m/s per rad/s), rows 3–5 the angular velocity (rad/s per rad/s); column i is joint
/// i. `jacobian` is resized to 6 × dof() if needed (that resize is the only allocation, once).
void jacobian(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
              IkWorkspace& workspace, Eigen::Matrix<double, 6, Eigen::Dynamic>& jacobian);

enum class IkStatus {
  kSolved,        ///< q within limits reaches the target within both tolerances
  kNotReachable,  ///< the target is beyond reachRadius() (proved, no iteration), or every
                  ///< attempt (seed + max_restarts) failed: almost surely out of reach within
                  ///< the limits
  kTimeout,       ///< the deadline passed before the attempts were used up
};
/// "solved", "not_reachable", "timeout".
const char* ikStatusName(IkStatus status);

struct IkOptions {
  double position_tolerance_m = 1e-6;       ///< |p_tcp − p_target| at a solution
  double orientation_tolerance_rad = 1e-5;  ///< angle of R_target · R_tcpᵀ at a solution
  int max_iterations = 200;                 ///< Levenberg–Marquardt steps per attempt
  int max_restarts = 40;                    ///< random restarts after the seeded attempt
  /// An attempt is abandoned (and the next restart begins) when its error has not dropped by
  /// 10 % over this many steps: a stalled attempt is usually pinned at a joint limit or near a
  /// singular pose, and a fresh start is cheaper than waiting it out.
  int stall_iterations = 12;
  /// Weight of the rotation error (rad) against the position error (m) in the least-squares
  /// step. 0.4 treats 1 rad like 0.4 m, about half the WAM's reach; it only shapes the path, not
  /// what counts as solved.
  double orientation_weight_m_per_rad = 0.4;
  /// Wall-clock budget for the whole call: a guard against a runaway call, not the limit that
  /// decides. max_restarts and max_iterations bound the work; a deadline that can cut them
  /// short makes the answer depend on the
  /// machine's load (the loop's traces changed from run to run on a busy machine with 20 ms),
  /// so it is set far beyond them. Same inputs and seed → same answer, unless it expires.
  std::chrono::microseconds deadline{1000000};
  /// The caller's termination condition (core/termination.hpp: the loop's step deadline, a
  /// cancel flag), checked before every attempt and every 8 iterations: kTimeout with the
  /// message "stopped by the caller". Default: never.
  Termination stop;
  std::uint32_t seed = 1;  ///< seeds the restarts: same inputs and seed → same answer
  /// \throws InvalidArgument naming the first field that is not finite and > 0
  ///   (max_restarts may be 0).
  void validate() const;
};

struct IkResult {
  IkStatus status = IkStatus::kNotReachable;
  /// The solution when kSolved (within limits exactly); otherwise the best configuration met
  /// (smallest error), also within limits. Size dof().
  Eigen::VectorXd q;
  double position_error_m = 0.0;       ///< at q
  double orientation_error_rad = 0.0;  ///< at q
  int iterations = 0;  ///< LM steps over all attempts; 0 when rejected by the reach test
  int restarts = 0;    ///< random restarts used (0: the seed's attempt succeeded)
  double time_ms = 0.0;
  /// True when solveIkSymmetricGrasp answered with the target turned by π about its z axis.
  bool flipped = false;
  const char* message = "";  ///< why it ended, one static sentence
};

/// Full 6-D pose IK within joint limits. The first attempt starts at `seed_q` (clamped into the
/// limits; pass the previous waypoint's solution so that consecutive waypoints stay on one
/// branch), then up to max_restarts attempts start from configurations drawn uniformly within
/// the limits (deterministic, from options.seed). Each attempt is damped least squares
/// (Levenberg–Marquardt with error-scaled damping) on [position; rotation vector], clamping every
/// step into the limits.
/// A target farther from model.shoulder() than model.reachRadius() is refused at once:
/// kNotReachable with iterations == 0.
/// \param[in] target_tcp TCP pose in the scene frame
/// \param[in] seed_q     rad, size dof()
IkResult solveIk(const RobotModel& model, const Pose& target_tcp,
                 const Eigen::Ref<const Eigen::VectorXd>& seed_q, const IkOptions& options,
                 IkWorkspace& workspace);

/// IK for a symmetric two-finger grasp, which works just as well turned by π about the approach
/// axis: tries `target_tcp` and `target_tcp · Rz(π)` (the one whose orientation is nearer the
/// seed's first), alternating attempts, within one deadline and one restart budget. `flipped`
/// tells which one was solved.
IkResult solveIkSymmetricGrasp(const RobotModel& model, const Pose& target_tcp,
                               const Eigen::Ref<const Eigen::VectorXd>& seed_q,
                               const IkOptions& options, IkWorkspace& workspace);

}  // namespace tableclear::kinematics
