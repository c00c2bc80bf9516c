#include "arm.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include "tableclear/core/error.hpp"

namespace tableclear::sim::detail {
namespace {

std::string stepName(const ArmMotion& m, size_t index) {
  return "executeArm: step " + std::to_string(index) + " ('" + m.label + "')";
}

void checkTrajectory(const ArmMotion& m, size_t index, int dof) {
  const std::string name = stepName(m, index);
  if (m.t_s.empty() || m.q.empty()) throw InvalidArgument(name + ": a trajectory with no samples");
  if (m.t_s.size() != m.q.size()) {
    throw InvalidArgument(name + ": " + std::to_string(m.t_s.size()) + " times but " +
                          std::to_string(m.q.size()) + " configurations");
  }
  for (size_t k = 0; k < m.t_s.size(); ++k) {
    const double t = m.t_s[k];
    std::ostringstream s;
    s << name << ": sample " << k << ": ";
    if (!std::isfinite(t) || t < 0.0) {
      s << "time must be finite and >= 0, got " << t;
      throw InvalidArgument(s.str());
    }
    if (k > 0 && t < m.t_s[k - 1]) {
      s << "time " << t << " s is before the previous sample's " << m.t_s[k - 1] << " s";
      throw InvalidArgument(s.str());
    }
    if (m.q[k].size() != dof) {
      s << "q has " << m.q[k].size() << " entries, the robot " << dof << " joints";
      throw InvalidArgument(s.str());
    }
    if (!m.q[k].allFinite()) {
      s << "q is not finite";
      throw InvalidArgument(s.str());
    }
  }
}

}  // namespace

void checkArmScript(const std::vector<ArmMotion>& script, int dof) {
  for (size_t i = 0; i < script.size(); ++i) {
    const ArmMotion& m = script[i];
    if (m.kind == ArmMotion::Kind::kTrajectory) {
      checkTrajectory(m, i, dof);
    } else if (!(std::isfinite(m.seconds) && m.seconds >= 0.0)) {
      std::ostringstream s;
      s << stepName(m, i) << ": seconds must be finite and >= 0, got " << m.seconds;
      throw InvalidArgument(s.str());
    }
  }
}

double armScriptDuration(const std::vector<ArmMotion>& script) {
  double total = 0.0;
  for (const ArmMotion& m : script) {
    total += m.kind == ArmMotion::Kind::kTrajectory ? m.t_s.back() : m.seconds;
  }
  return total;
}

void TrajectorySampler::at(double t, Eigen::VectorXd* q) {
  const std::vector<double>& ts = m_.t_s;
  // Advance past every sample at or before t (samples at equal times: the later one wins).
  while (seg_ + 1 < ts.size() && t >= ts[seg_ + 1]) ++seg_;
  if (seg_ + 1 >= ts.size()) {
    *q = m_.q.back();
  } else if (t <= ts[seg_]) {
    *q = m_.q[seg_];
  } else {
    const double f = (t - ts[seg_]) / (ts[seg_ + 1] - ts[seg_]);
    *q = (1.0 - f) * m_.q[seg_] + f * m_.q[seg_ + 1];
  }
}

ArmServo::ArmServo(const mjModel* m, const SimOptions& options,
                   const std::vector<ArmGeom>& arm_geoms, const std::vector<int>& object_body,
                   const std::vector<std::string>& object_names)
    : robot_(options.arm.robot), fk_(*options.arm.robot) {
  const int n = robot_->dof();
  for (int k = 0; k < n; ++k) {
    const int j = mj_name2id(m, mjOBJ_JOINT, armJointName(k).c_str());
    if (j < 0) throw std::logic_error("sim: model has no joint '" + armJointName(k) + "'");
    qpos_.push_back(m->jnt_qposadr[j]);
    dof_.push_back(m->jnt_dofadr[j]);
    effort_.push_back(robot_->joints()[static_cast<size_t>(k)].effort_nm);
  }
  const double w = 2.0 * M_PI * options.arm.servo_frequency_hz;
  kp_ = w * w;
  kd_ = 2.0 * w;
  q_d_ = robot_->home();
  qd_d_ = Eigen::VectorXd::Zero(n);
  qdd_d_ = Eigen::VectorXd::Zero(n);
  q_ = Eigen::VectorXd::Zero(n);
  acc_.assign(static_cast<size_t>(m->nv), 0.0);
  force_.assign(static_cast<size_t>(m->nv), 0.0);

  // What an arm geom touches, by name: objects (any geom of their body), table, bin, floor.
  geom_link_.assign(static_cast<size_t>(m->ngeom), -1);
  geom_other_.assign(static_cast<size_t>(m->ngeom), -1);
  for (const ArmGeom& g : arm_geoms) {
    const int id = mj_name2id(m, mjOBJ_GEOM, g.geom.c_str());
    if (id < 0) throw std::logic_error("sim: model has no geom '" + g.geom + "'");
    auto it = std::find(link_names_.begin(), link_names_.end(), g.link);
    if (it == link_names_.end()) it = link_names_.insert(link_names_.end(), g.link);
    geom_link_[static_cast<size_t>(id)] = static_cast<int>(it - link_names_.begin());
  }
  auto other = [this](const std::string& name) {
    auto it = std::find(other_names_.begin(), other_names_.end(), name);
    if (it == other_names_.end()) it = other_names_.insert(other_names_.end(), name);
    return static_cast<int>(it - other_names_.begin());
  };
  for (int g = 0; g < m->ngeom; ++g) {
    if (geom_link_[static_cast<size_t>(g)] >= 0) continue;
    const auto body = std::find(object_body.begin(), object_body.end(), m->geom_bodyid[g]);
    const char* name = mj_id2name(m, mjOBJ_GEOM, g);
    const std::string geom_name = name ? name : "";
    std::string label;
    if (body != object_body.end()) {
      label = object_names[static_cast<size_t>(body - object_body.begin())];
    } else if (geom_name.rfind("bin_", 0) == 0) {
      label = "bin";
    } else if (!geom_name.empty()) {
      label = geom_name;  // "table", "floor", and anything else by its own name
    } else {
      const char* b = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]);
      label = b ? b : "geom" + std::to_string(g);
    }
    geom_other_[static_cast<size_t>(g)] = other(label);
  }
}

void ArmServo::place(mjData* d, const Eigen::VectorXd& q) {
  for (int k = 0; k < dof(); ++k) {
    d->qpos[qpos_[static_cast<size_t>(k)]] = q[k];
    d->qvel[dof_[static_cast<size_t>(k)]] = 0.0;
  }
  q_d_ = q;
  hold();
}

void ArmServo::command(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                       const Eigen::VectorXd& qdd) {
  q_d_ = q;
  qd_d_ = qd;
  qdd_d_ = qdd;
}

void ArmServo::hold() {
  qd_d_.setZero();
  qdd_d_.setZero();
}

void ArmServo::applyTorque(const mjModel* m, mjData* d) {
  std::fill(acc_.begin(), acc_.end(), 0.0);
  for (int k = 0; k < dof(); ++k) {
    const size_t i = static_cast<size_t>(k);
    const double e = q_d_[k] - d->qpos[qpos_[i]];
    const double ed = qd_d_[k] - d->qvel[dof_[i]];
    acc_[static_cast<size_t>(dof_[i])] = qdd_d_[k] + kp_ * e + kd_ * ed;
  }
  mj_mulM(m, d, force_.data(), acc_.data());
  for (int k = 0; k < dof(); ++k) {
    const size_t i = static_cast<size_t>(k);
    const int v = dof_[i];
    // The joint's viscous damping is part of the model, so it is compensated like gravity:
    // without this the light wrist joints lag their targets by ~0.02 rad on a 3 s move.
    double tau = force_[static_cast<size_t>(v)] + d->qfrc_bias[v] + m->dof_damping[v] * d->qvel[v];
    if (effort_[i] > 0.0) tau = std::clamp(tau, -effort_[i], effort_[i]);
    d->qfrc_applied[v] = tau;
  }
}

Eigen::VectorXd ArmServo::configuration(const mjData* d) const {
  Eigen::VectorXd q(dof());
  for (int k = 0; k < dof(); ++k) q[k] = d->qpos[qpos_[static_cast<size_t>(k)]];
  return q;
}

void ArmServo::writePositions(mjData* d, const Eigen::VectorXd& q) const {
  for (int k = 0; k < dof(); ++k) d->qpos[qpos_[static_cast<size_t>(k)]] = q[k];
}

void ArmServo::beginStep(const std::string& label) {
  step_label_ = label;
  seen_.clear();
}

void ArmServo::observe(const mjData* d, double script_time_s, ArmTracking* tracking) {
  for (int k = 0; k < dof(); ++k) q_[k] = d->qpos[qpos_[static_cast<size_t>(k)]];
  tracking->max_joint_error_rad =
      std::max(tracking->max_joint_error_rad, (q_d_ - q_).cwiseAbs().maxCoeff());
  const Eigen::Vector3d at = kinematics::forwardKinematics(*robot_, q_, fk_).translation();
  const Eigen::Vector3d want = kinematics::forwardKinematics(*robot_, q_d_, fk_).translation();
  tracking->max_tcp_error_m = std::max(tracking->max_tcp_error_m, (at - want).norm());
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    if (con.exclude != 0) continue;
    for (int side = 0; side < 2; ++side) {
      const int a = side == 0 ? con.geom1 : con.geom2;
      const int b = side == 0 ? con.geom2 : con.geom1;
      const int link = geom_link_[static_cast<size_t>(a)];
      const int other = geom_other_[static_cast<size_t>(b)];
      if (link < 0 || other < 0 || !seen_.insert({link, other}).second) continue;
      ArmContact report;
      report.link = link_names_[static_cast<size_t>(link)];
      report.other = other_names_[static_cast<size_t>(other)];
      report.step = step_label_;
      report.time_s = script_time_s;
      tracking->contacts.push_back(std::move(report));
    }
  }
}

}  // namespace tableclear::sim::detail
