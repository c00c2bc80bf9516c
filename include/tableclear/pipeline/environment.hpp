#pragma once
/// \file environment.hpp
/// The world the loop acts on (the MuJoCo world in sim_environment.hpp, a real arm elsewhere),
/// and what executing one action did there.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/object_model.hpp"
#include "tableclear/core/scene.hpp"
#include "tableclear/core/termination.hpp"
#include "tableclear/geometry/waypoints.hpp"
#include "tableclear/pipeline/action_check.hpp"
#include "tableclear/symbolic/state.hpp"

namespace tableclear::pipeline {

/// What executing one action did, as the environment saw it. Names are the environment's
/// (ground-truth scene names in simulation).
struct ExecutionReport {
  bool completed = true;                    ///< the gripper followed every waypoint
  bool grasp_succeeded = false;             ///< a grasp whose object ended in the bin
  std::vector<std::string> moved;           ///< objects that moved more than 1 cm
  std::vector<std::string> removed;         ///< objects that ended in the bin during this action
  std::vector<std::string> fell_off_table;  ///< objects that left the table, not into the bin
  /// Where the objects still on the table are after the action (environments with ground
  /// truth only; empty otherwise): for reading failures from the trace.
  struct TruePose {
    std::string name;
    Eigen::Vector3d xyz = Eigen::Vector3d::Zero();  ///< scene frame
    double tilt_deg = 0.0;  ///< between the object's z axis and the table normal (toppled objects)
  };
  std::vector<TruePose> on_table_after;
  /// Moved objects other than the one acted on (environments that can tell; names as `moved`).
  std::vector<std::string> moved_untargeted;
  /// How the arm executed it (environments with an arm; `used` false otherwise).
  struct Arm {
    bool used = false;
    double motion_s = 0.0;             ///< time the arm moved (the trajectories)
    double max_joint_error_rad = 0.0;  ///< tracking error, worst joint, worst moment
    double max_tcp_error_m = 0.0;
    /// Contacts of an arm link (not a finger) with anything: "wam_link3 vs box (home ->
    /// pre-push)". None were planned: each is a failure of the motion's collision model.
    std::vector<std::string> contacts;
  };
  Arm arm;
  double sim_s = 0.0;    ///< simulated time the action took
  double wall_ms = 0.0;  ///< wall time of simulating it
  std::string message;
  /// The fault injected into this action (FaultOptions, faults.hpp): "grasp_slip",
  /// "push_stall", or empty when none was. `message` then starts with "fault <name>: ". An
  /// environment of a real arm sets "grasp_slip" when its gripper closed on nothing or lost the
  /// object: the loop then counts the grasp as slipped, not idle (LoopOptions::
  /// slipped_grasp_limit).
  std::string fault;
  /// True when the world changed: something moved or was removed.
  bool progress() const { return !moved.empty() || !removed.empty() || !fell_off_table.empty(); }
};

/// The world the loop acts on.
class Environment {
 public:
  virtual ~Environment() = default;
  /// A depth image of the table now (camera_to_scene set), the arm out of view.
  virtual DepthFrame observe() = 0;
  /// The fault injected into the last observe() (FaultOptions, faults.hpp): "dropped_frame",
  /// or empty (the default: environments without fault injection).
  virtual std::string lastObservationFault() const { return {}; }
  /// A second view of the table now, from another viewpoint (a second fixed camera, or one on
  /// the wrist), for what the first view cannot separate: the loop's auxiliary "look again"
  /// (loop.hpp), fused with observe()'s frame before segmenting. nullopt (the default): the
  /// environment has no second view.
  virtual std::optional<DepthFrame> observeAgain() { return std::nullopt; }
  /// The objects still on the table, from ground truth (a simulator knows it; a real robot
  /// returns nullopt). Used for the `ground_truth` perception source and for the stop rule.
  virtual std::optional<Scene> groundTruth() const { return std::nullopt; }
  /// Executes `action` on the perceived object `target` through `waypoints` (gripper poses,
  /// scene frame; for a push the five push waypoints only). `plan` is what the reachability
  /// check found: `plan.joints` the arm configurations at the waypoints and, when motion was
  /// planned (the checker planned it: reach::MotionOptions::plan_paths), `plan.segments` the
  /// whole motion to execute.
  virtual ExecutionReport execute(const symbolic::Action& action, const ObjectModel& target,
                                  const std::vector<geometry::Waypoint>& waypoints,
                                  const ActionReach& plan) = 0;
  /// Where the arm is now (the start of the next action's motion); nullopt: at its home
  /// configuration, or no arm.
  virtual std::optional<Eigen::VectorXd> armConfiguration() const { return std::nullopt; }
  /// The termination condition of the step in progress (core/termination.hpp: the loop's step
  /// deadline, the caller's cancel), set by the loop before execute() and cleared after it. An
  /// environment that can cut an action short honours it there (the simulated ones do: the
  /// action stops mid-motion, ExecutionReport::completed false); the default ignores it, so
  /// an action once started runs to its end (a real arm's own stop is its controller's).
  virtual void setStop(const Termination& stop) { (void)stop; }
};

}  // namespace tableclear::pipeline
