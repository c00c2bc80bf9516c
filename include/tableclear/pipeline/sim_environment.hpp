#pragma once
/// \file sim_environment.hpp
/// The loop's Environment on the MuJoCo world (sim/world.hpp): observations are rendered
/// depth images with the Kinect-like noise of core/depth_camera.hpp (seeded, a new seed per
/// observation), actions are executed with real contacts, and the outcome is what physics
/// says: slips, collateral pushes, objects falling. With an arm (SimOptions::arm.robot) the
/// action's planned motion (ActionReach::segments) is timed (motion/trajectory.hpp) and
/// executed joint by joint; without one, the floating gripper follows the waypoints.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tableclear/core/depth_camera.hpp"
#include "tableclear/pipeline/faults.hpp"
#include "tableclear/pipeline/loop.hpp"
#include "tableclear/sim/world.hpp"

namespace tableclear::pipeline {

class SimEnvironment : public Environment {
 public:
  /// \param[in] noise camera noise (replaces options.camera.noise); the k-th observation uses
  ///   seed + k
  /// \param[in] faults injected faults (faults.hpp; all off by default): the camera pose
  ///   reported, the depth noise's σ, dropped frames, slipping grasps, stalled pushes (the IK
  ///   timeout is the loop's: LoopOptions::ik_timeout_probability)
  /// \throws as sim::World's constructor; InvalidArgument for invalid faults
  SimEnvironment(const Scene& scene, const sim::SimOptions& options, DepthNoiseOptions noise,
                 FaultOptions faults = {});

  /// The scene camera's frame; its camera_to_scene is the camera's true pose, or the one set by
  /// setReportedCameraPose (either moved by the camera fault, FaultOptions::camera_offset_m).
  /// A dropped frame (FaultOptions::drop_probability) has no valid depth.
  DepthFrame observe() override;
  std::string lastObservationFault() const override { return last_observation_fault_; }
  /// What observe() tells perception the camera's pose is: an estimate (a hand-eye
  /// calibration, `run --camera-pose-file`) instead of the simulator's truth, as a real camera
  /// is known only by its calibration. The image is still rendered from the true pose, so a
  /// wrong estimate misplaces what perception sees. nullopt (the default): the true pose. The
  /// second camera (observeAgain) keeps its true pose.
  void setReportedCameraPose(std::optional<Pose> camera_to_scene) {
    reported_camera_pose_ = std::move(camera_to_scene);
  }
  /// The second camera's frame (secondCamera()), with the same noise model on its own seed
  /// sequence; nullopt when it is turned off.
  std::optional<DepthFrame> observeAgain() override;
  /// The second fixed camera of observeAgain(). Default: the scene camera turned 90° about the
  /// vertical through the point it looks at (counter-clockwise seen from above), at the same
  /// height — it sees from the side what the first sees from the front. nullopt: none.
  const std::optional<Camera>& secondCamera() const { return second_camera_; }
  void setSecondCamera(std::optional<Camera> camera) { second_camera_ = std::move(camera); }
  std::optional<Scene> groundTruth() const override { return world_.currentScene(); }
  ExecutionReport execute(const symbolic::Action& action, const ObjectModel& target,
                          const std::vector<geometry::Waypoint>& waypoints,
                          const ActionReach& plan) override;

  /// The simulated action stops mid-motion when `stop` says so (sim::World::setStop).
  void setStop(const Termination& stop) override { world_.setStop(stop); }
  std::optional<Eigen::VectorXd> armConfiguration() const override {
    if (!world_.hasArm()) return std::nullopt;
    return world_.armConfiguration();
  }
  /// The scene camera's image during the last action (the arm at the end of its first straight
  /// segment, at the object), when the arm executed it; for reports.
  const std::optional<sim::RgbImage>& lastActionImage() const { return action_snapshot_; }
  const sim::World& world() const { return world_; }
  /// For rendering extra views (RGB for reports): rendering changes neither the physics nor
  /// the depth noise sequence.
  sim::World& world() { return world_; }

 private:
  sim::World world_;
  std::vector<sim::Placement> placements_;  ///< per scene object, after the last action
  std::optional<sim::RgbImage> action_snapshot_;
  std::optional<Camera> second_camera_;
  DepthNoiseOptions noise_;
  std::uint32_t second_views_ = 0;  ///< second-camera frames so far (their noise seeds)
  std::optional<Pose> reported_camera_pose_;
  FaultOptions faults_;
  std::uint64_t observations_ = 0;  ///< observe() calls (the drop fault's draws)
  std::uint64_t grasps_ = 0;        ///< grasps executed (the slip fault's draws)
  std::uint64_t pushes_ = 0;        ///< pushes and singulations executed (the stall fault's)
  std::string last_observation_fault_;
};

/// The scene camera turned `angle_rad` about the vertical through its look_at point.
Camera turnedCamera(const Camera& camera, double angle_rad);

}  // namespace tableclear::pipeline
