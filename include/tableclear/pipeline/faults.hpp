#pragma once
/// \file faults.hpp
/// Faults injected into the closed loop (issue 20): what goes wrong on a real robot, on purpose
/// and seeded, to show that the loop survives it and says what happened. Every field's default
/// is "off", so FaultOptions{} changes nothing (the golden traces hold).
///
/// Who injects what:
///  - the simulated environments (SimEnvironment, KinematicEnvironment) take FaultOptions at
///    construction: camera pose, depth noise, dropped frames, slipping grasps, stalled pushes;
///  - the loop injects IK timeouts (LoopOptions::ik_timeout_probability, applyLoopFaults): the
///    reachability check is the loop's call, not the environment's (decision.cpp).
///
/// Every random choice is a hash of (seed, fault kind, a counter of that kind): the k-th
/// observation drops or not whatever the other faults did, and the same seed gives the same run.

#include <cstdint>
#include <string>

#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/pose.hpp"

namespace tableclear::pipeline {

struct LoopOptions;

struct FaultOptions {
  std::uint32_t seed = 1;  ///< every fault's random choices
  /// Calibration error: the pose DepthFrame::camera_to_scene reports is the true one moved by
  /// up to this (a random direction, a random fraction of it, fixed per run), scene frame …
  double camera_offset_m = 0.0;
  /// … and turned by up to this about a random axis through the camera. The image is rendered
  /// from the true pose, so perception misplaces what it sees.
  double camera_offset_deg = 0.0;
  /// The Kinect-like noise's σ (sigma_base_m and sigma_quadratic) multiplied by this (≥ 1).
  double depth_noise_scale = 1.0;
  /// Per observation (Environment::observe): the frame comes back with no valid depth.
  double drop_probability = 0.0;
  /// Per grasp: it slips. With the arm, the fingers open after the lift (the object falls back
  /// onto the table from the lift height); with the floating gripper and the kinematic world,
  /// the fingers close above the object and lift nothing.
  double slip_probability = 0.0;
  /// Per push (singulations included): the push stops half-way — the gripper stops where the
  /// object has been pushed half the push's length (past the gap of
  /// StateOptions::pushing_offset_m) and backs off: the floating gripper lifts from there, the
  /// arm retraces its motion back to where it started. The kinematic world moves the object
  /// half as far.
  double stall_probability = 0.0;
  /// Per reachability query of the planner's (decision.cpp): the answer is "not reachable:
  /// IK timed out" whatever IK would have said.
  double ik_timeout_probability = 0.0;

  /// True when any fault is on.
  bool any() const;
  /// Throws InvalidArgument naming the bad field and its value.
  void validate() const;
  /// `--faults default`: camera 1 cm / 1°, depth noise ×2, drop 0.1, slip 0.2, stall 0.2,
  /// IK timeout 0.05.
  static FaultOptions defaults();
};

/// The fault names used in traces and reports.
inline constexpr const char* kFaultDroppedFrame = "dropped_frame";
inline constexpr const char* kFaultGraspSlip = "grasp_slip";
inline constexpr const char* kFaultPushStall = "push_stall";
inline constexpr const char* kFaultIkTimeout = "ik_timeout";

/// "none", "default", or a spec "camera=M,DEG;depth=S;drop=P;slip=P;stall=P;ik_timeout=P"
/// (any subset, in any order; unnamed faults are off). The seed is not part of it.
/// \throws InvalidArgument naming the bad part.
FaultOptions parseFaultSpec(const std::string& text);
/// The spec of `faults` ("none" when none is on), as parseFaultSpec reads it.
std::string faultSpec(const FaultOptions& faults);

/// True with probability p for the index-th draw of fault `kind` under `seed`.
bool faultFires(std::uint32_t seed, const char* kind, std::uint64_t index, double p);

/// The reported camera pose for the true `camera_to_scene` under `faults` (the true one when the
/// camera fault is off): fixed by faults.seed.
Pose faultyCameraPose(const Pose& camera_to_scene, const FaultOptions& faults);

/// `noise` with its σ scaled by faults.depth_noise_scale.
DepthNoiseOptions faultyNoise(DepthNoiseOptions noise, const FaultOptions& faults);

/// Empties `frame`'s depth (every pixel NaN): a dropped frame.
void dropFrame(DepthFrame& frame);

/// The loop's share of `faults`: LoopOptions::ik_timeout_probability and fault_seed.
void applyLoopFaults(LoopOptions& options, const FaultOptions& faults);

/// A per-run fault seed from the bench's seed and the run's name (so runs differ but repeat).
std::uint32_t runFaultSeed(std::uint32_t seed, const std::string& run_name);

}  // namespace tableclear::pipeline
