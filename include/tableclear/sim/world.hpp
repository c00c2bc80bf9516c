#pragma once
/// \file world.hpp
/// The MuJoCo stand-in for the robot, the table and the depth sensor (docs/design.md module `sim`).
///
/// A World is built from a Scene: the table (a static box, its top at z = 0), every object as a
/// free body with its shape, pose, colour and mass, the bin (Scene::bin) beside the table, and a
/// two-finger gripper shaped as geometry::gripperParts() (gripper frame: origin at the closing
/// point, +z approach, +y closing). The gripper is a free body held by a weld constraint to a
/// mocap target that is moved along straight Cartesian lines; its two fingers are slide joints
/// driven by force actuators. Everything an action does to the objects is what MuJoCo's contact
/// physics says.
///
/// Frames and units: the scene frame (table top at z = 0, z up); metres, seconds, kilograms,
/// newtons. Object poses are Scene poses (box/cylinder: centre; mesh: mesh origin).
///
/// Physical parameters (documented here because they decide outcomes):
///  - time step 2 ms, Euler integrator, elliptic friction cones, impratio 10 (stiff tangential
///    contacts, so grasped objects do not creep out of the fingers);
///  - sliding friction: objects and table μ = 0.5 (cardboard / wood on wood), bin 0.5, fingers
///    μ = 1.0 (rubber pads; MuJoCo takes the larger of the two geoms' coefficients); torsional
///    0.005 m and rolling 0.0001 m (MuJoCo defaults), finger contacts with torsional friction
///    (condim 4) so a held object does not spin about the closing axis;
///  - MuJoCo 2.2.2 rejects meshes with inconsistently oriented faces, so a mesh object is given
///    to MuJoCo as its convex hull's vertices only and simulated (and rendered) by that hull;
///    notes() says so for each such object;
///  - MuJoCo 2.2.2 collides cylinders and meshes with boxes (the table, the fingers) by MPR: one
///    contact point per pair, so an upright cylinder rocks and a flat-bottomed mesh sinks ≈ 7 mm
///    into the table. Each cylinder therefore also carries 16 massless 1 mm contact spheres
///    just inside each rim, and each mesh one inside each hull vertex (up to 256): exact
///    multi-point support, never rendered;
///  - the gripper's weight is cancelled by an applied force (a real arm holds its tool up), so
///    it follows its target without sagging; the target is kept within
///    SimOptions::max_tracking_error_m of the gripper, which bounds how hard a blocked gripper
///    presses (a guarded move: ≈ 10 N with the defaults) instead of crushing what blocks it.
///
/// The floating gripper is never seen by the camera: its geoms are in a geom group the renderer
/// hides, and between actions it is parked at SimOptions::home_xyz. (The arm is seen: see
/// ArmSimOptions.)
///
/// Determinism: MuJoCo is single-threaded and the model text is written with round-trip
/// precision, so the same Scene, options and calls give bit-identical poses and times.
///
/// Thread-safety: one World per thread; distinct Worlds may be used from distinct threads.
/// Only the headers of this library are seen by users: MuJoCo and OSMesa stay in src/sim.

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/pose.hpp"
#include "tableclear/core/scene.hpp"
#include "tableclear/core/termination.hpp"
#include "tableclear/geometry/gripper.hpp"
#include "tableclear/geometry/waypoints.hpp"
#include "tableclear/kinematics/robot_model.hpp"

namespace tableclear::sim {

/// The offscreen OpenGL context (OSMesa) could not be created or MuJoCo's renderer could not
/// start in it. Thrown by the first render call (the context is created lazily, so a World
/// used only for physics never needs OpenGL).
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The virtual camera. Pose, image size and field of view come from Scene::camera.
struct CameraOptions {
  /// Depth noise model for renderDepth() (core/depth_camera.hpp, applyDepthNoise). The k-th
  /// depth frame of a World (from 0) uses seed + k, so frames differ but runs repeat. Set
  /// `enabled = false` for exact depths.
  DepthNoiseOptions noise;
  double znear_m = 0.05;     ///< near clip plane (nearer surfaces are not seen)
  double zfar_m = 10.0;      ///< far clip plane; nothing is farther in a table scene
  int cylinder_slices = 64;  ///< polygon sides of rendered cylinders (radial error ≤ 0.12 % r)
  void validate() const;
};

/// A chessboard calibration target (for the stereo rig): a white plate with a one-square
/// border and (cols + 1) × (rows + 1) squares, black where the square's (column + row) is even,
/// held by a mocap body that never collides. It is out of sight (far below the floor) except
/// in a renderView() call that places it.
/// Board frame: origin at the board's centre, x along the columns, y along the rows, z out of
/// the printed face (the face to show a camera); inner corner (i, j) (i < cols, j < rows) is at
/// ((i − (cols − 1)/2)·square_m, (j − (rows − 1)/2)·square_m, kChessboardFaceZ).
struct ChessboardTarget {
  bool enabled = false;
  int cols = 7;  ///< inner corners along x
  int rows = 7;  ///< inner corners along y
  double square_m = 0.0625;
  void validate() const;
};
/// Height of the printed face above the board frame's origin (the black squares' top), m.
inline constexpr double kChessboardFaceZ = 0.0021;

/// The arm (issue 16): instead of the floating gripper, a serial arm built from a RobotModel
/// (its URDF): one body per link of the chain, hinge joints with the URDF's axes and limits,
/// each link's <inertial> mass and inertia (links without one get their collision shapes'
/// volume at 1000 kg/m³), viscous joint damping, and the collision shapes of every chain link
/// as geoms. The model's *tool* links (LinkGeometry::tool: the gripper fixed below the tip) are
/// replaced by the simulator's actuated two-finger gripper (the same palm, fingers and force
/// limits as the floating one), mounted on the tip link so that its frame is the robot's TCP
/// (RobotModel::tipToTcp()). The arm stands at RobotModel::mount() and starts at
/// RobotModel::home().
///
/// Control: computed torque, τ = M(q)·(q̈_d + K_p·e + K_d·ė) + c(q, q̇) + D·q̇ (gravity and
/// Coriolis, MuJoCo's qfrc_bias, and the joints' own damping D compensated), e = q_d − q, with
/// K_p = ω², K_d = 2ω (critically damped, ω = 2π ·
/// servo_frequency_hz), each joint's torque clamped to its URDF effort limit (when given). So a
/// blocked arm presses with at most its joints' torque limits, not arbitrarily hard.
///
/// Arm geoms never collide with each other (self-collision is motion planning's job); they
/// collide with everything else. They are rendered like the scene (the camera sees the arm)
/// unless `visible_to_camera` is false.
struct ArmSimOptions {
  /// The arm to simulate; null: the floating gripper (a free body welded to a mocap target).
  std::shared_ptr<const kinematics::RobotModel> robot;
  double servo_frequency_hz = 5.0;  ///< ω/2π of the computed-torque loop
  double joint_damping = 1.0;       ///< viscous damping of every arm joint, N m s/rad
  bool visible_to_camera = true;    ///< false: the arm is hidden from every render
  /// Throws InvalidArgument naming the first bad field.
  void validate() const;
};

/// One step of an arm script (World::executeArm).
struct ArmMotion {
  enum class Kind {
    kTrajectory,    ///< follow t_s / q
    kOpenFingers,   ///< command the fingers open, then wait `seconds`
    kCloseFingers,  ///< command the fingers closed (grip_force_n), then wait `seconds`
    kHold,          ///< hold the last commanded configuration for `seconds`
  };
  Kind kind = Kind::kHold;
  /// Names the step in contact reports, e.g. "home -> pre-push".
  std::string label;
  /// kTrajectory: sample times (s, from 0, increasing) and joint configurations (robot dof),
  /// linearly interpolated between samples; the desired velocity and acceleration are the
  /// finite differences of that interpolation. The first sample should be where the previous
  /// step ended.
  std::vector<double> t_s;
  std::vector<Eigen::VectorXd> q;
  double seconds = 0.0;  ///< kOpenFingers, kCloseFingers, kHold
  /// Render the scene camera's colour image when this step ends (ActionOutcome::snapshots):
  /// the arm at work, for reports. Physics and the depth noise sequence are unchanged.
  bool snapshot = false;
};

/// A contact of an arm link (not a finger) with anything, as it began.
struct ArmContact {
  std::string link;     ///< URDF link name, or "gripper_palm" for the simulator's palm
  std::string other;    ///< object name (Scene), "table", "bin", "floor"
  std::string step;     ///< ArmMotion::label of the step during which it began
  double time_s = 0.0;  ///< since the start of the script
};

/// How the arm followed a script.
struct ArmTracking {
  double max_joint_error_rad = 0.0;  ///< largest |q_d − q| of any joint at any step
  double max_tcp_error_m = 0.0;      ///< largest distance of the TCP from where q_d puts it
  double motion_s = 0.0;             ///< simulated duration of the kTrajectory steps
  /// Each (link, other) pair once per script step in which it touched (a new contact after
  /// a step boundary is reported again).
  std::vector<ArmContact> contacts;
};

/// Physical and motion parameters; every field has a documented default.
struct SimOptions {
  /// The arm (ArmSimOptions); the default, robot = null, is the floating gripper.
  ArmSimOptions arm;
  geometry::GripperParams gripper;  ///< finger and palm dimensions (gripper.hpp)
  CameraOptions camera;
  /// Stereo matching needs texture, which the plain colours of the default model lack: when
  /// true, the table and every object get a seeded grey-level noise texture (≈ 1 mm texels,
  /// features of a few mm) that modulates their colour, and no specular highlights (which
  /// differ between two viewpoints). Physics is unchanged; the depth camera is unchanged.
  bool textured = false;
  std::uint32_t texture_seed = 1;  ///< every texel comes from this seed
  ChessboardTarget chessboard;     ///< calibration target (off by default)

  double timestep_s = 0.002;        ///< physics step
  int settle_steps = 500;           ///< steps simulated at construction so objects come to rest
  double object_friction = 0.5;     ///< sliding μ of objects, table and bin
  double finger_friction = 1.0;     ///< sliding μ of the finger pads
  double grip_force_n = 10.0;       ///< force of each finger when closing (its force limit)
  double palm_mass_kg = 0.3;        ///< gripper body without fingers
  double finger_mass_kg = 0.05;     ///< each finger
  double table_thickness_m = 0.04;  ///< the table top slab; its top is at z = 0
  double table_height_m = 0.75;     ///< floor (hidden from the camera) at z = −table_height_m
  double bin_wall_m = 0.03;  ///< bin wall and floor thickness (inside Scene::bin.size); thick so a
                             ///< dropped flat object cannot tunnel through

  /// Peak Cartesian speed between an action's waypoints (pushing, approaching, lifting).
  double speed_mps = 0.15;
  /// Peak speed of the free-space transfers: home → first waypoint, post-grasp → over the bin,
  /// last pose → home.
  double transfer_speed_mps = 0.25;
  double accel_mps2 = 1.0;           ///< trapezoidal velocity profile's acceleration
  double angular_speed_radps = 1.0;  ///< peak rotation speed (moves last long enough for both)
  double angular_accel_radps2 = 4.0;
  double dwell_s = 0.2;         ///< pause at each waypoint so the gripper catches its target
  double finger_time_s = 0.5;   ///< time given to opening or closing the fingers
  double settle_after_s = 1.0;  ///< simulated after an action before the outcome is measured
  /// The weld target is kept within this distance of the gripper (see the file comment).
  double max_tracking_error_m = 0.01;
  /// Parking pose of the gripper's closing point, relative to Scene::robot.base_xyz, scene axes;
  /// approach pointing down. Default: above the robot, outside the default camera's view.
  Eigen::Vector3d home_xyz{0.25, 0.0, 0.5};
  /// Drop pose over the bin: this high above the bin's rim (or the post-grasp height if higher).
  double drop_clearance_m = 0.15;

  double moved_threshold_m = 0.01;  ///< ActionOutcome::moved: translation beyond this
  /// An action whose motion would take longer than this (simulated seconds) is not executed
  /// and ends with ActionStatus::kTimeLimit.
  double max_action_sim_s = 300.0;

  /// MuJoCo's constraint and contact capacity (<size njmax nconmax>): its data arena is sized
  /// by them, and zeroing it is most of a World's construction (≈ 0.4 s at the defaults, which
  /// the WAM's scenes need). Push prediction's small rollout worlds use less.
  int max_constraints = 4000;
  int max_contacts = 1000;
  /// Newton solver iterations per step (MuJoCo's default 100): prediction's rollouts trade a
  /// little accuracy of each step for speed.
  int solver_iterations = 100;

  /// Throws InvalidArgument naming the first bad field and its value.
  void validate() const;
};

/// RGB image, row-major, top row first, 3 bytes per pixel: rgb[3·(v·width + u) + c].
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
};

/// A camera other than the scene's, for renderView(): the optical frame (z forward, x right,
/// y down, as cameraPose()) in the scene frame, square pixels, principal point centred
/// (CameraIntrinsics::fromFovy). Its image may not be larger than Scene::camera's (the
/// offscreen buffer is made for that one).
struct ViewCamera {
  Pose optical_to_scene = Pose::Identity();
  int width = 640;
  int height = 480;
  double fovy_deg = 45.0;
};

/// Where an object is, judged from its centre of mass.
enum class Placement {
  kOnTable,  ///< above the table top level, inside the table rectangle
  kInBin,    ///< inside the bin's walls, below its rim or on the pile up to 0.15 m above it
  kFell,     ///< anywhere else: below the table top level or outside the table, not in the bin
};
const char* placementName(Placement placement);

/// Ground truth of one object now.
struct ObjectPose {
  std::string name;
  Pose pose = Pose::Identity();  ///< as Scene poses: box/cylinder centre, mesh origin
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  ///< centre of mass, scene frame
  Placement placement = Placement::kOnTable;
};

enum class ActionStatus {
  kDone,       ///< push: executed; grasp: the grasped object ended in the bin
  kNotInBin,   ///< grasp executed, but the object it aimed at is not in the bin
  kUnstable,   ///< the simulation diverged (MuJoCo reset its state); poses are not physical
  kTimeLimit,  ///< not executed: the motion would exceed SimOptions::max_action_sim_s
  kStopped,    ///< cut short by World::setStop's termination condition (the world is mid-action)
};
const char* actionStatusName(ActionStatus status);

/// What an action did, per object and in total. Indices are Scene::objects indices.
struct ActionOutcome {
  ActionStatus status = ActionStatus::kDone;
  std::string message;  ///< why, for any status but kDone
  struct Object {
    std::string name;
    Pose before = Pose::Identity();
    Pose after = Pose::Identity();
    double moved_m = 0.0;  ///< translation of the pose between before and after
    Placement placement_before = Placement::kOnTable;
    Placement placement_after = Placement::kOnTable;
  };
  std::vector<Object> objects;
  std::vector<int> moved;   ///< translated more than SimOptions::moved_threshold_m
  std::vector<int> fell;    ///< Placement::kFell now (whether or not this action caused it)
  std::vector<int> in_bin;  ///< Placement::kInBin now
  /// Grasp: the object aimed at (centre of mass nearest the "grasp" waypoint's closing point,
  /// among those not yet in the bin or fallen); −1 for a push or when there is none.
  /// executeArm: the object on the table whose centre of mass is nearest `target_xyz`.
  int target = -1;
  /// executeArm only: how the arm followed the script.
  ArmTracking arm;
  /// executeArm only: the images of the steps marked ArmMotion::snapshot, in order.
  std::vector<RgbImage> snapshots;
  double sim_seconds = 0.0;   ///< simulated time the action took
  double wall_seconds = 0.0;  ///< real time it took (not deterministic, unlike the rest)
  bool succeeded() const { return status == ActionStatus::kDone; }
};

/// The physical state of a World (World::saveState): every position, velocity, control and
/// the gripper's command, to go back to with World::restoreState — so that one world can try
/// several actions from the same start (push prediction's rollouts). Opaque to callers.
struct WorldState {
  std::vector<double> qpos, qvel, act, ctrl, mocap_pos, mocap_quat, qacc_warmstart;
  double time = 0.0;
  Pose commanded = Pose::Identity();
};

/// A simulated table scene. Not copyable (it owns MuJoCo's model, data and a GL context).
class World {
 public:
  /// Builds and settles the world (SimOptions::settle_steps).
  /// \throws InputError for a bad scene: a mesh object whose mesh is empty and whose file
  ///   cannot be loaded (the mesh reader's code: kFileNotFound / kMalformedFile), a shape with
  ///   a non-positive or non-finite size or mass (kInvalidContent), or a model MuJoCo rejects
  ///   (kInvalidContent, with MuJoCo's message).
  /// \throws InvalidArgument for invalid options.
  explicit World(const Scene& scene, const SimOptions& options = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  /// Depth image of the scene's camera (Scene::camera): optical-z depth in metres, NaN where
  /// the pixel sees nothing (beyond the table). Intrinsics: CameraIntrinsics::fromFovy of the
  /// camera; camera_to_scene: cameraPose(camera). The gripper is not rendered.
  /// \throws RenderError when no offscreen OpenGL context can be made (first call).
  DepthFrame renderDepth();
  /// Colour image of the same camera, same pixels.
  RgbImage renderRgb();
  /// Both from one render pass (half the cost of calling the two).
  void render(DepthFrame* depth, RgbImage* rgb);

  /// Renders from `view` instead of the scene's camera (e.g. one camera of a stereo rig), with
  /// exact depth (no noise; the depth noise sequence of renderDepth() does not advance).
  /// \param[in] chessboard_to_scene where the chessboard target is for this picture (needs
  ///   SimOptions::chessboard.enabled), or null to keep it out of sight. Physics is unchanged.
  /// \param[in] arm_configuration the arm's joints for this picture (rad, size dof; needs an
  ///   arm), or null for where the arm is: e.g. an arm holding a hand-eye calibration board.
  ///   Only the picture moves the arm; physics is unchanged.
  /// \throws InvalidArgument for an image larger than Scene::camera's or a bad fovy, a
  ///   chessboard pose without the target, or an arm configuration without an arm, of the wrong
  ///   size or not finite; RenderError as render().
  void renderView(const ViewCamera& view, DepthFrame* depth, RgbImage* rgb,
                  const Pose* chessboard_to_scene = nullptr,
                  const Eigen::VectorXd* arm_configuration = nullptr);

  /// Executes a push: home → pre-push → pushing → midway → final → post-push → home, fingers
  /// closed, straight lines between the poses (SimOptions speeds).
  /// \param[in] waypoints exactly the 5 push waypoints of geometry::pushWaypoints (gripper
  ///   frame poses, scene frame); names are not checked.
  /// \throws InvalidArgument for a wrong count or a non-finite / far-away pose.
  ActionOutcome push(const std::vector<geometry::Waypoint>& waypoints);

  /// The push alone, for prediction (pipeline/push_prediction.hpp): the floating gripper is
  /// put at the pre-push pose (waypoints[0]) at once, closed, and follows pre-push → pushing →
  /// midway → final → post-push as push() does; then SimOptions::settle_after_s. No transfer
  /// from or back home: the outcome is the push's, in a fraction of push()'s simulated time.
  /// \throws as push().
  ActionOutcome rolloutPush(const std::vector<geometry::Waypoint>& waypoints);

  /// The world's physical state now, and a return to it (bit-identical physics from there).
  WorldState saveState() const;
  /// \throws InvalidArgument for a state saved from a world of another model.
  void restoreState(const WorldState& state);

  /// The termination condition every later action checks while it is simulated (push, grasp,
  /// rolloutPush, executeArm; every 64 physics steps): when it says stop, the action ends where
  /// it is with ActionStatus::kStopped — the objects and the arm stay mid-action, the outcome
  /// reports them as they are. A default Termination (never) turns it off.
  void setStop(Termination stop);

  /// Executes a grasp (docs/design.md): home → post-grasp pose, open, approach, grasp, close (force
  /// SimOptions::grip_force_n), post-grasp, over the bin (Scene::bin, SimOptions::
  /// drop_clearance_m), open, home; then reports whether the target object is in the bin.
  /// \param[in] waypoints exactly the 3 grasp waypoints of geometry::graspWaypoints: approach,
  ///   grasp, post-grasp.
  /// \throws InvalidArgument as push().
  ActionOutcome grasp(const std::vector<geometry::Waypoint>& waypoints);

  /// The grasp alone, for prediction (pipeline/push_prediction.hpp, issue 32): the floating
  /// gripper is put at the approach pose (waypoints[0]) at once, opened, and follows approach →
  /// grasp → close → post-grasp as grasp() does; then SimOptions::settle_after_s holding the
  /// object up. No transfer, no bin: the outcome says where every object is with the gripper
  /// still closed at the post-grasp pose (its `target` as grasp()'s; status kDone unless
  /// stopped).
  /// \throws as grasp().
  ActionOutcome rolloutGrasp(const std::vector<geometry::Waypoint>& waypoints);

  /// Runs an arm script (SimOptions::arm.robot must be set): each step in order, then
  /// SimOptions::settle_after_s at rest; the outcome as push()/grasp() give it, plus `arm`.
  /// \param[in] grasp true when the script is a grasp: the status is then kNotInBin unless
  ///   the target ends in the bin (as grasp())
  /// \param[in] target_xyz where the object acted on is (scene frame): the target is the
  ///   object on the table whose centre of mass is nearest it
  /// \throws std::logic_error without an arm; InvalidArgument for a trajectory step with
  ///   no samples, sizes other than the robot's dof, decreasing times or non-finite values.
  ///   A script longer than SimOptions::max_action_sim_s is not run (kTimeLimit).
  ActionOutcome executeArm(const std::vector<ArmMotion>& script, bool grasp,
                           const Eigen::Vector3d& target_xyz);
  /// True when the world simulates an arm (SimOptions::arm.robot).
  bool hasArm() const;
  /// The arm's joint configuration now (empty without an arm).
  Eigen::VectorXd armConfiguration() const;

  /// Every object of the scene, in Scene::objects order, including those in the bin or fallen.
  std::vector<ObjectPose> objects() const;
  /// The input scene with each object at its current pose, without those in the bin or fallen
  /// (ground truth for perfect-perception baselines and tests).
  Scene currentScene() const;
  /// Simulated seconds since construction (settling included).
  double simTime() const;
  /// Remarks on how the scene was modelled (e.g. a mesh object simulated by its convex hull).
  const std::vector<std::string>& notes() const;
  const SimOptions& options() const;

 private:
  void renderImpl(const ViewCamera& view, DepthFrame* depth, RgbImage* rgb, bool scene_camera,
                  const Pose* chessboard_to_scene, const Eigen::VectorXd* arm_configuration);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tableclear::sim
