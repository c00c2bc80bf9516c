#include "tableclear/motion/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "tableclear/core/error.hpp"

namespace tableclear::motion {
namespace {

/// A rest-to-rest trapezoid on s ∈ [0, 1] with peak speed `v` and acceleration `a` (in s per
/// second): its duration, and s(t).
struct Trapezoid {
  double v = 0.0;
  double a = 0.0;
  double t_ramp = 0.0;  ///< accelerating (and decelerating) time
  double t_total = 0.0;
  double v_peak = 0.0;

  Trapezoid(double v_max, double a_max) : v(v_max), a(a_max) {
    if (v * v / a >= 1.0) {  // never reaches v: a triangle
      t_ramp = std::sqrt(1.0 / a);
      t_total = 2.0 * t_ramp;
      v_peak = a * t_ramp;
    } else {
      t_ramp = v / a;
      t_total = 1.0 / v + v / a;
      v_peak = v;
    }
  }

  double s(double t) const {
    if (t <= 0.0) return 0.0;
    if (t >= t_total) return 1.0;
    if (t < t_ramp) return 0.5 * a * t * t;
    const double s_ramp = 0.5 * a * t_ramp * t_ramp;
    if (t <= t_total - t_ramp) return s_ramp + v_peak * (t - t_ramp);
    const double left = t_total - t;
    return 1.0 - 0.5 * a * left * left;
  }
};

void requirePositive(const std::vector<double>& values, int dof, const char* what) {
  if (static_cast<int>(values.size()) != dof) {
    throw InvalidArgument(std::string("TimingOptions::") + what + " must have " +
                          std::to_string(dof) + " entries, has " + std::to_string(values.size()));
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!(values[i] > 0.0) || !std::isfinite(values[i])) {
      throw InvalidArgument(std::string("TimingOptions::") + what + "[" + std::to_string(i) +
                            "] must be finite and > 0, got " + std::to_string(values[i]));
    }
  }
}

/// \throws InvalidArgument, naming `who` and the `item` (waypoint, sample) at fault,
///   for an empty path, entries of other sizes or non-finite ones, or invalid options.
void checkPath(const std::vector<Eigen::VectorXd>& path, const TimingOptions& options,
               const char* who, const char* item) {
  if (path.empty()) throw InvalidArgument(std::string(who) + ": the path has no waypoint");
  const int dof = static_cast<int>(path.front().size());
  options.validate(dof);
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (path[i].size() != dof || !path[i].allFinite()) {
      throw InvalidArgument(std::string(who) + ": " + item + " " + std::to_string(i) +
                            " must have " + std::to_string(dof) + " finite entries");
    }
  }
}

/// Tightens the bounds on the speed `v` and acceleration `a` of a path parameter that moves
/// the joints by `delta` per unit: joint j moves at |delta_j| times it.
void tightenForJoints(const Eigen::VectorXd& delta, const TimingOptions& options, double* v,
                      double* a) {
  for (Eigen::Index j = 0; j < delta.size(); ++j) {
    const double d = std::abs(delta[j]);
    if (d == 0.0) continue;
    *v = std::min(*v, options.max_velocity_rad_s[static_cast<std::size_t>(j)] / d);
    *a = std::min(*a, options.max_acceleration_rad_s2[static_cast<std::size_t>(j)] / d);
  }
}

}  // namespace

void TimingOptions::validate(int dof) const {
  requirePositive(max_velocity_rad_s, dof, "max_velocity_rad_s");
  requirePositive(max_acceleration_rad_s2, dof, "max_acceleration_rad_s2");
  if (!(sample_period_s > 0.0) || !std::isfinite(sample_period_s)) {
    throw InvalidArgument("TimingOptions::sample_period_s must be finite and > 0, got " +
                          std::to_string(sample_period_s));
  }
}

TimingOptions wamTimingOptions() {
  TimingOptions o;
  o.max_velocity_rad_s = {2.0, 2.0, 2.0, 2.0, 2.5, 2.5, 3.0};
  o.max_acceleration_rad_s2 = {4.0, 4.0, 4.0, 4.0, 8.0, 8.0, 8.0};
  return o;
}

TimingOptions timingOptionsFor(const kinematics::RobotModel& robot) {
  TimingOptions o;
  for (const kinematics::ChainJoint& j : robot.joints()) {
    const double v = j.velocity_rad_s > 0.0 ? j.velocity_rad_s : 1.0;
    o.max_velocity_rad_s.push_back(v);
    o.max_acceleration_rad_s2.push_back(2.0 * v);
  }
  return o;
}

TimedTrajectory timeParametrize(const std::vector<Eigen::VectorXd>& path,
                                const TimingOptions& options) {
  checkPath(path, options, "timeParametrize", "waypoint");
  TimedTrajectory out;
  out.t_s.push_back(0.0);
  out.q.push_back(path.front());
  out.waypoint_t_s.push_back(0.0);
  double t0 = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Eigen::VectorXd delta = path[k] - path[k - 1];
    // q(t) = q_a + delta · s(t): joint j moves at |delta_j| · ds/dt, so the speed and
    // acceleration of s are bounded by the tightest joint.
    double v = std::numeric_limits<double>::infinity();
    double a = std::numeric_limits<double>::infinity();
    tightenForJoints(delta, options, &v, &a);
    if (!std::isfinite(v)) {  // a repeated waypoint: no motion, no time
      out.waypoint_t_s.push_back(t0);
      continue;
    }
    const Trapezoid profile(v, a);
    const int steps =
        std::max(1, static_cast<int>(std::ceil(profile.t_total / options.sample_period_s)));
    for (int i = 1; i <= steps; ++i) {
      const double t = i == steps ? profile.t_total : i * options.sample_period_s;
      out.t_s.push_back(t0 + t);
      out.q.push_back(i == steps ? path[k] : Eigen::VectorXd(path[k - 1] + profile.s(t) * delta));
    }
    t0 += profile.t_total;
    out.waypoint_t_s.push_back(t0);
  }
  return out;
}

TimedTrajectory timeAlongPath(const std::vector<Eigen::VectorXd>& path,
                              const TimingOptions& options,
                              const std::vector<double>& piece_lengths_m, double max_speed_mps,
                              double max_accel_mps2) {
  checkPath(path, options, "timeAlongPath", "sample");
  if (!(max_speed_mps >= 0.0) || !(max_accel_mps2 >= 0.0) || !std::isfinite(max_speed_mps) ||
      !std::isfinite(max_accel_mps2))
    throw InvalidArgument("timeAlongPath: speed and acceleration must be >= 0");
  if (!piece_lengths_m.empty() && piece_lengths_m.size() + 1 != path.size())
    throw InvalidArgument("timeAlongPath: piece_lengths_m needs one length per piece");
  double longest = 0.0;
  for (double l : piece_lengths_m) {
    if (!(l >= 0.0) || !std::isfinite(l))
      throw InvalidArgument("timeAlongPath: piece lengths must be finite and >= 0");
    longest = std::max(longest, l);
  }
  TimedTrajectory out;
  out.t_s.push_back(0.0);
  out.q.push_back(path.front());
  out.waypoint_t_s.push_back(0.0);
  const auto pieces = static_cast<double>(path.size() - 1);
  // Bounds on u̇ and ü (pieces per second), normalised to s = u / n ∈ [0, 1] for Trapezoid.
  double v = std::numeric_limits<double>::infinity();
  double a = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < path.size(); ++k)
    tightenForJoints(path[k] - path[k - 1], options, &v, &a);
  if (longest > 0.0 && max_speed_mps > 0.0) v = std::min(v, max_speed_mps / longest);
  if (longest > 0.0 && max_accel_mps2 > 0.0) a = std::min(a, max_accel_mps2 / longest);
  if (!std::isfinite(v) || !std::isfinite(a) || path.size() < 2) {  // no motion, no time
    out.waypoint_t_s.push_back(0.0);
    return out;
  }
  const Trapezoid profile(v / pieces, a / pieces);
  const int steps =
      std::max(1, static_cast<int>(std::ceil(profile.t_total / options.sample_period_s)));
  for (int i = 1; i <= steps; ++i) {
    const double t = i == steps ? profile.t_total : i * options.sample_period_s;
    const double u = std::min(pieces, profile.s(t) * pieces);
    const auto k = std::min(static_cast<std::size_t>(u), path.size() - 2);
    const double f = u - static_cast<double>(k);
    out.t_s.push_back(t);
    out.q.push_back(i == steps ? path.back()
                               : Eigen::VectorXd((1.0 - f) * path[k] + f * path[k + 1]));
  }
  out.waypoint_t_s.push_back(profile.t_total);
  return out;
}

}  // namespace tableclear::motion
