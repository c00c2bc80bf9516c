#pragma once
/// \file kinematic_environment.hpp
/// An Environment without physics: the scene's objects are moved by decree. A grasp removes
/// the object under the gripper; a push translates it (and whatever stands on it) by the push;
/// an object whose centre leaves the table falls off. The camera is the ray-casting virtual
/// depth camera (core/depth_camera.hpp) with its Kinect-like noise, seeded per observation.
///
/// It runs the loop in milliseconds, so it serves the loop's logic tests and large strategy
/// experiments; what it cannot show — slips, collateral pushes, objects toppling — is what the
/// MuJoCo environment (sim_environment.hpp) is for.

#include <cstdint>
#include <string>
#include <vector>

#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/scene.hpp"
#include "tableclear/pipeline/faults.hpp"
#include "tableclear/pipeline/loop.hpp"

namespace tableclear::pipeline {

class KinematicEnvironment : public Environment {
 public:
  /// \param[in] noise the camera's noise; its seed is advanced by one per observation
  /// \param[in] pushing_offset_m the gap between gripper and object at the pushing pose: a push
  ///   moves the object by the gripper's travel from "pushing" to "final" minus this gap
  /// \param[in] faults injected faults (faults.hpp; all off by default): camera pose, depth
  ///   noise, dropped frames; a slipping grasp leaves the object where it is, a stalled push
  ///   moves the object half as far as the push would have
  /// \throws InvalidArgument for invalid noise or faults
  explicit KinematicEnvironment(Scene scene, DepthNoiseOptions noise = {},
                                double pushing_offset_m = geometry::StateOptions{}.pushing_offset_m,
                                FaultOptions faults = {});

  DepthFrame observe() override;
  std::string lastObservationFault() const override { return last_observation_fault_; }
  std::optional<Scene> groundTruth() const override { return scene_; }
  ExecutionReport execute(const symbolic::Action& action, const ObjectModel& target,
                          const std::vector<geometry::Waypoint>& waypoints,
                          const ActionReach& plan) override;

  /// Names of the objects grasped so far, in order.
  const std::vector<std::string>& removed() const { return removed_; }

 private:
  Scene scene_;
  DepthNoiseOptions noise_;
  double pushing_offset_m_;
  std::uint32_t observations_ = 0;
  std::vector<std::string> removed_;
  FaultOptions faults_;
  std::uint64_t grasps_ = 0;  ///< grasps executed (the slip fault's draws)
  std::uint64_t pushes_ = 0;  ///< pushes executed (the stall fault's draws)
  std::string last_observation_fault_;
};

}  // namespace tableclear::pipeline
