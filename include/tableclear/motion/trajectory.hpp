#pragma once
/// \file trajectory.hpp
/// Time parametrisation of a joint-space path (issue 16, item 3): the path's waypoints are
/// joined by straight joint-space segments, and each segment is traversed with a trapezoidal
/// velocity profile along its path parameter, starting and ending at rest. All joints move in
/// step (the path's shape is kept exactly) and no joint exceeds its velocity or acceleration
/// limit; the slowest joint of a segment sets its duration. Stopping at every waypoint is
/// conservative (a blended profile would be faster) but needs no look-ahead and keeps contact
/// segments (push, approach) exactly straight.

#include <vector>

#include <Eigen/Core>

#include "tableclear/kinematics/robot_model.hpp"

namespace tableclear::motion {

struct TimingOptions {
  std::vector<double> max_velocity_rad_s;       ///< per joint, > 0
  std::vector<double> max_acceleration_rad_s2;  ///< per joint, > 0
  double sample_period_s = 0.01;                ///< spacing of the samples returned (> 0)
  /// \throws InvalidArgument naming the first bad field (sizes must be `dof`).
  void validate(int dof) const;
};

/// The WAM's limits. Velocities are those of data/robots/wam7.urdf's <limit velocity> (2.0,
/// 2.0, 2.0, 2.0, 2.5, 2.5, 3.0 rad/s: the data sheet's order of magnitude, not calibrated);
/// accelerations are a conservative 4 rad/s² for the four large joints and 8 rad/s² for the
/// wrist — chosen, not taken from a data sheet.
TimingOptions wamTimingOptions();

/// The limits of any arm: each joint's URDF <limit velocity> (1 rad/s where the URDF gives
/// none) and an acceleration of twice that per second (full speed in 0.5 s) — chosen, as the
/// URDF has no acceleration limits. For the WAM: 4, 4, 4, 4, 5, 5, 6 rad/s².
TimingOptions timingOptionsFor(const kinematics::RobotModel& robot);

/// A joint trajectory: q[i] at time t_s[i], t_s[0] = 0, increasing; the last sample is the
/// path's last waypoint.
struct TimedTrajectory {
  std::vector<double> t_s;
  std::vector<Eigen::VectorXd> q;
  /// Times at which each waypoint of the path is reached (at rest), one per waypoint.
  std::vector<double> waypoint_t_s;
  double durationS() const { return t_s.empty() ? 0.0 : t_s.back(); }
};

/// The trajectory through `path` (at least one waypoint, all of size options' dof).
/// \throws InvalidArgument for an empty path, waypoints of other sizes or non-finite
///   values, or invalid options.
TimedTrajectory timeParametrize(const std::vector<Eigen::VectorXd>& path,
                                const TimingOptions& options);

/// A densely sampled path (a contact segment: one configuration per Cartesian step of ≤ 1 cm;
/// or one straight joint segment cut into small pieces) traversed without stopping: one
/// rest-to-rest trapezoid on the path parameter u ∈ [0, n] (piece i = [i, i + 1], joints
/// linear in u on each piece), its peak speed and acceleration bounded so that every joint on
/// every piece keeps its limits, and — when `piece_lengths_m` (the TCP's travel on each piece)
/// and a positive `max_speed_mps` / `max_accel_mps2` are given — so that the TCP on the
/// longest piece keeps that speed and acceleration (a piece is short enough that its speed
/// barely varies along it). The acceleration at the joins of the pieces (u̇² times the change
/// of direction) is not bounded: it is small where the pieces follow a smooth curve, as the
/// steps of a straight TCP line or of one joint segment do. `waypoint_t_s` holds the start and
/// the end only.
/// \throws as timeParametrize; InvalidArgument for negative lengths, speed or
///   acceleration, or piece_lengths_m of a size other than path.size() − 1 (when not empty).
TimedTrajectory timeAlongPath(const std::vector<Eigen::VectorXd>& path,
                              const TimingOptions& options,
                              const std::vector<double>& piece_lengths_m = {},
                              double max_speed_mps = 0.0, double max_accel_mps2 = 0.0);

}  // namespace tableclear::motion
