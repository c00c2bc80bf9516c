#pragma once
/// \file standard_backends.hpp
/// The loop's standard backends (backends.hpp) and a loop that owns them:
///
///   PointCloudPerceiver  perception::perceive (PCL RANSAC table, Euclidean clusters; OpenCV)
///   reach::ArmChecker    IK of every waypoint, and the whole motion with OMPL + FCL
///                        (reach/arm_checker.hpp)
///   PhysicsPredictor     MuJoCo rollouts of each candidate push (push_prediction.hpp)
///
/// StandardLoopOptions is LoopOptions with the three backends' options; StandardLoop and this
/// file's runLoop build the backends from it. This target (tableclear::pipeline, with the
/// simulated environments) links PCL, OpenCV, OMPL and MuJoCo; the loop itself
/// (tableclear::loop) links none of them.

#include <memory>
#include <optional>
#include <vector>

#include "tableclear/kinematics/robot_model.hpp"
#include "tableclear/perception/perceive.hpp"
#include "tableclear/pipeline/backends.hpp"
#include "tableclear/pipeline/loop.hpp"
#include "tableclear/pipeline/push_prediction.hpp"
#include "tableclear/reach/arm_checker.hpp"
#include "tableclear/reach/reachability.hpp"

namespace tableclear::pipeline {

/// The loop's options and its standard backends' options: how a standard run is configured
/// (loopOptionsFor in experiment.hpp assembles one).
struct StandardLoopOptions : LoopOptions {
  /// The point-cloud perceiver's (PerceptionSource::kPointCloud only).
  perception::PerceptionOptions perception;
  /// The arm checker's. Its waypoints are not used (LoopOptions::waypoints are).
  reach::ReachOptions reach;
  /// The physics predictor's (the lookahead itself: LoopOptions::lookahead).
  PredictionOptions prediction;
  /// \throws InvalidArgument naming the bad field.
  void validate() const;
};

/// The loop's perceiver on perception::perceive: one frame in the camera's pose, or two fused in
/// the scene frame (perception::fuseViews at the options' decimation).
class PointCloudPerceiver : public Perceiver {
 public:
  /// \throws InvalidArgument for invalid options (PerceptionOptions::validate).
  explicit PointCloudPerceiver(perception::PerceptionOptions options = {});
  /// keep_clipped drops PerceptionOptions::image_border_px and table_edge_margin_m to 0 (the
  /// table seen ends at the image border too).
  Segmentation perceive(const std::vector<const DepthFrame*>& frames, bool keep_clipped) override;
  int imageBorderPx() const override { return options_.image_border_px; }
  void setStop(const Termination& stop) override { stop_ = stop; }
  const perception::PerceptionOptions& options() const { return options_; }

 private:
  perception::PerceptionOptions options_;
  Termination stop_;
};

/// The three standard backends, owned: the perceiver only for point-cloud perception.
class StandardBackends {
 public:
  /// Keeps a reference to `robot` (the checker's): it must outlive this.
  /// \throws InvalidArgument for invalid backend options.
  StandardBackends(const kinematics::RobotModel& robot, const StandardLoopOptions& options);
  StandardBackends(const StandardBackends&) = delete;
  StandardBackends& operator=(const StandardBackends&) = delete;
  /// Pointers to the owned backends, for Loop and decide(): valid while this lives.
  Backends backends();

 private:
  std::optional<PointCloudPerceiver> perceiver_;
  reach::ArmChecker checker_;
  PhysicsPredictor predictor_;
};

namespace detail {
/// Constructed before the Loop base of StandardLoop, which points into it (base-from-member).
struct OwnedBackends {
  OwnedBackends(const kinematics::RobotModel& robot, const StandardLoopOptions& options)
      : owned(robot, options) {}
  StandardBackends owned;
};
}  // namespace detail

/// A Loop with the standard backends it owns: Loop's whole interface (step, run, …).
class StandardLoop : private detail::OwnedBackends, public Loop {
 public:
  /// Keeps references to the environment and the robot: they must outlive it.
  /// \throws InvalidArgument for invalid options.
  StandardLoop(Environment& environment, const kinematics::RobotModel& robot,
               const StandardLoopOptions& options = {});
  StandardLoop(const StandardLoop&) = delete;
  StandardLoop& operator=(const StandardLoop&) = delete;
};

/// runLoop (loop.hpp) with the standard backends built from `options`.
/// \throws InvalidArgument for invalid options.
RunResult runLoop(Environment& environment, const kinematics::RobotModel& robot,
                  const StandardLoopOptions& options = {},
                  const TerminationCondition& terminate = {});

}  // namespace tableclear::pipeline
