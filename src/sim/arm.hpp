#pragma once
/// \file arm.hpp
/// (internal) The simulated arm (SimOptions::arm): its computed-torque servo, the interpolation
/// of its scripts, and what it observes (tracking errors, contacts of its links). World steps
/// the physics; this holds the arm's addresses in MuJoCo's model and its commanded state.

#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <mujoco/mujoco.h>
#include <Eigen/Core>

#include "model_builder.hpp"
#include "tableclear/kinematics/ik.hpp"
#include "tableclear/kinematics/robot_model.hpp"
#include "tableclear/sim/world.hpp"

namespace tableclear::sim::detail {

/// \throws InvalidArgument for a malformed script (World::executeArm's contract): a
///   trajectory with no samples, t_s and q of different lengths, a q of another size than
///   `dof`, a negative or decreasing time, a non-finite value; a negative or non-finite
///   `seconds` for the other kinds.
void checkArmScript(const std::vector<ArmMotion>& script, int dof);

/// Simulated duration of a script: each trajectory to its last sample time, the rest their
/// `seconds`.
double armScriptDuration(const std::vector<ArmMotion>& script);

/// The piecewise-linear interpolation of a kTrajectory step's samples (clamped to the first
/// sample before t_s[0] and to the last after t_s.back()), for non-decreasing t.
class TrajectorySampler {
 public:
  explicit TrajectorySampler(const ArmMotion& motion) : m_(motion) {}
  void at(double t, Eigen::VectorXd* q);

 private:
  const ArmMotion& m_;
  size_t seg_ = 0;
};

/// The arm in one World: joint addresses, the commanded state (q_d, q̇_d, q̈_d), the servo
/// that turns it into joint torques, and the tables that name what an arm geom touches.
class ArmServo {
 public:
  /// \param[in] arm_geoms the builder's list (BuiltModel::arm_geoms)
  /// \param[in] object_body body id of each Scene object; `object_names` their Scene names
  ArmServo(const mjModel* m, const SimOptions& options, const std::vector<ArmGeom>& arm_geoms,
           const std::vector<int>& object_body, const std::vector<std::string>& object_names);

  const kinematics::RobotModel& robot() const { return *robot_; }
  int dof() const { return robot_->dof(); }

  /// Puts the arm at `q` at rest (qpos, qvel) and commands it to stay there.
  void place(mjData* d, const Eigen::VectorXd& q);
  /// The commanded state; `hold()` keeps q_d with zero velocity and acceleration.
  void command(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd);
  void hold();
  const Eigen::VectorXd& desired() const { return q_d_; }

  /// Computed torque (world.hpp, ArmSimOptions) into d->qfrc_applied at the arm's dofs. Call
  /// after mj_step1 (which leaves M(q) in qM and c(q, q̇) in qfrc_bias) and before mj_step2.
  void applyTorque(const mjModel* m, mjData* d);

  Eigen::VectorXd configuration(const mjData* d) const;
  /// Writes `q` into d->qpos only (no velocity, no command): a pose to render, not to simulate.
  void writePositions(mjData* d, const Eigen::VectorXd& q) const;

  /// A new script step begins: contacts already reported are reported again in it.
  void beginStep(const std::string& label);
  /// After a physics step: the joint and TCP errors against q_d and the arm's new contacts
  /// (`script_time_s`: since the script began), into `tracking`.
  void observe(const mjData* d, double script_time_s, ArmTracking* tracking);

 private:
  std::shared_ptr<const kinematics::RobotModel> robot_;
  kinematics::IkWorkspace fk_;
  std::vector<int> qpos_;  ///< qpos address of each arm joint, chain order
  std::vector<int> dof_;   ///< dof address of each arm joint
  std::vector<double> effort_;
  double kp_ = 0.0;
  double kd_ = 0.0;
  Eigen::VectorXd q_d_, qd_d_, qdd_d_;
  Eigen::VectorXd q_;                ///< scratch: the configuration now
  std::vector<mjtNum> acc_, force_;  ///< scratch, size nv
  std::vector<int> geom_link_;       ///< per geom: index into link_names_, or −1
  std::vector<std::string> link_names_;
  std::vector<int> geom_other_;  ///< per geom: index into other_names_, or −1
  std::vector<std::string> other_names_;
  std::set<std::pair<int, int>> seen_;  ///< (link, other) already reported in this step
  std::string step_label_;
};

}  // namespace tableclear::sim::detail
