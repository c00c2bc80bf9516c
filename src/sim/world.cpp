#include "tableclear/sim/world.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <mujoco/mujoco.h>

#include "arm.hpp"
#include "model_builder.hpp"
#include "mujoco_errors.hpp"
#include "offscreen.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/mesh.hpp"

namespace tableclear::sim {
namespace {

constexpr const char* kModelFile = "tableclear_world.xml";

void require(bool ok, const std::string& what, double value) {
  if (!ok) {
    std::ostringstream s;
    s << what << ", got " << value;
    throw std::invalid_argument(s.str());
  }
}

std::string vec3(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << '(' << v.x() << ", " << v.y() << ", " << v.z() << ')';
  return s.str();
}

/// Time a trapezoidal velocity profile needs for `distance` (triangular when it never reaches
/// `speed`).
double trapezoidTime(double distance, double speed, double accel) {
  if (distance <= 0.0) return 0.0;
  if (distance <= speed * speed / accel) return 2.0 * std::sqrt(distance / accel);
  return distance / speed + speed / accel;
}

/// Distance covered at time t (0 ≤ t ≤ T) by that profile.
double trapezoidPosition(double t, double distance, double speed, double accel) {
  const double total = trapezoidTime(distance, speed, accel);
  if (t >= total) return distance;
  const double ramp = distance <= speed * speed / accel ? 0.5 * total : speed / accel;
  const double peak = accel * ramp;
  if (t < ramp) return 0.5 * accel * t * t;
  if (t > total - ramp) {
    const double left = total - t;
    return distance - 0.5 * accel * left * left;
  }
  return 0.5 * peak * ramp + peak * (t - ramp);
}

/// One straight-line move of the gripper: translation and rotation interpolated by the same
/// fraction, timed by whichever of the two needs longer.
struct Move {
  Pose from;
  Pose to;
  double duration = 0.0;
  double distance = 0.0;  ///< of the dominant (linear m or angular rad)
  double speed = 0.0;
  double accel = 0.0;

  Move(const Pose& a, const Pose& b, double linear_speed, const SimOptions& o) : from(a), to(b) {
    const double length = (b.translation() - a.translation()).norm();
    const double angle =
        Eigen::Quaterniond(a.linear()).angularDistance(Eigen::Quaterniond(b.linear()));
    const double t_lin = trapezoidTime(length, linear_speed, o.accel_mps2);
    const double t_ang = trapezoidTime(angle, o.angular_speed_radps, o.angular_accel_radps2);
    const bool linear = t_lin >= t_ang;
    duration = linear ? t_lin : t_ang;
    distance = linear ? length : angle;
    speed = linear ? linear_speed : o.angular_speed_radps;
    accel = linear ? o.accel_mps2 : o.angular_accel_radps2;
  }

  Pose at(double t) const {
    const double f = distance > 0.0 ? trapezoidPosition(t, distance, speed, accel) / distance : 1.0;
    Pose p = Pose::Identity();
    p.translation() = (1.0 - f) * from.translation() + f * to.translation();
    p.linear() = Eigen::Quaterniond(from.linear())
                     .slerp(f, Eigen::Quaterniond(to.linear()))
                     .normalized()
                     .toRotationMatrix();
    return p;
  }
};

/// A step of an action's script.
struct Op {
  enum Kind { kMove, kHold, kFingers } kind = kHold;
  Pose to = Pose::Identity();  ///< kMove
  double speed = 0.0;          ///< kMove
  double seconds = 0.0;        ///< kHold, kFingers
  bool close = true;           ///< kFingers
};

Op moveOp(const Pose& to, double speed) {
  Op op;
  op.kind = Op::kMove;
  op.to = to;
  op.speed = speed;
  return op;
}
Op holdOp(double seconds) {
  Op op;
  op.kind = Op::kHold;
  op.seconds = seconds;
  return op;
}
Op fingersOp(bool close, double seconds) {
  Op op;
  op.kind = Op::kFingers;
  op.close = close;
  op.seconds = seconds;
  return op;
}

void checkWaypoints(const std::vector<geometry::Waypoint>& waypoints, size_t expected,
                    const char* action) {
  if (waypoints.size() != expected) {
    throw std::invalid_argument(std::string("World::") + action + ": expected " +
                                std::to_string(expected) + " waypoints, got " +
                                std::to_string(waypoints.size()));
  }
  for (const auto& w : waypoints) {
    const Eigen::Matrix3d r = w.pose.linear();
    if (!w.pose.matrix().allFinite()) {
      throw std::invalid_argument(std::string("World::") + action + ": waypoint '" + w.name +
                                  "' has a non-finite pose");
    }
    if (w.pose.translation().norm() > 10.0) {
      throw std::invalid_argument(std::string("World::") + action + ": waypoint '" + w.name +
                                  "' at " + vec3(w.pose.translation()) +
                                  " is more than 10 m from the scene origin");
    }
    if (!((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() < 1e-6 && r.determinant() > 0)) {
      throw std::invalid_argument(std::string("World::") + action + ": waypoint '" + w.name +
                                  "' has a rotation that is not orthonormal and right-handed");
    }
  }
}

}  // namespace

const char* placementName(Placement placement) {
  switch (placement) {
    case Placement::kOnTable:
      return "on_table";
    case Placement::kInBin:
      return "in_bin";
    case Placement::kFell:
      return "fell";
  }
  return "?";
}

const char* actionStatusName(ActionStatus status) {
  switch (status) {
    case ActionStatus::kDone:
      return "done";
    case ActionStatus::kNotInBin:
      return "not_in_bin";
    case ActionStatus::kUnstable:
      return "unstable";
    case ActionStatus::kTimeLimit:
      return "time_limit";
  }
  return "?";
}

void CameraOptions::validate() const {
  noise.validate();
  require(std::isfinite(znear_m) && znear_m > 0, "CameraOptions::znear_m must be > 0", znear_m);
  require(std::isfinite(zfar_m) && zfar_m > znear_m, "CameraOptions::zfar_m must exceed znear_m",
          zfar_m);
  require(cylinder_slices >= 8 && cylinder_slices <= 1000,
          "CameraOptions::cylinder_slices must be in [8, 1000]", cylinder_slices);
}

void ChessboardTarget::validate() const {
  require(cols >= 2 && cols <= 40, "ChessboardTarget::cols must be in [2, 40]", cols);
  require(rows >= 2 && rows <= 40, "ChessboardTarget::rows must be in [2, 40]", rows);
  require(std::isfinite(square_m) && square_m > 0.002 && square_m <= 1.0,
          "ChessboardTarget::square_m must be in (0.002, 1] m", square_m);
}

void ArmSimOptions::validate() const {
  require(std::isfinite(servo_frequency_hz) && servo_frequency_hz > 0,
          "ArmSimOptions::servo_frequency_hz must be > 0", servo_frequency_hz);
  require(std::isfinite(joint_damping) && joint_damping >= 0,
          "ArmSimOptions::joint_damping must be >= 0", joint_damping);
}

void SimOptions::validate() const {
  arm.validate();
  gripper.validate();
  camera.validate();
  if (chessboard.enabled) chessboard.validate();
  auto positive = [](double v, const char* name) {
    require(std::isfinite(v) && v > 0, std::string("SimOptions::") + name + " must be > 0", v);
  };
  auto non_negative = [](double v, const char* name) {
    require(std::isfinite(v) && v >= 0, std::string("SimOptions::") + name + " must be >= 0", v);
  };
  require(std::isfinite(timestep_s) && timestep_s > 0 && timestep_s <= 0.01,
          "SimOptions::timestep_s must be in (0, 0.01]", timestep_s);
  require(settle_steps >= 0, "SimOptions::settle_steps must be >= 0", settle_steps);
  positive(object_friction, "object_friction");
  positive(finger_friction, "finger_friction");
  positive(grip_force_n, "grip_force_n");
  positive(palm_mass_kg, "palm_mass_kg");
  positive(finger_mass_kg, "finger_mass_kg");
  positive(table_thickness_m, "table_thickness_m");
  positive(table_height_m, "table_height_m");
  positive(bin_wall_m, "bin_wall_m");
  positive(speed_mps, "speed_mps");
  positive(transfer_speed_mps, "transfer_speed_mps");
  positive(accel_mps2, "accel_mps2");
  positive(angular_speed_radps, "angular_speed_radps");
  positive(angular_accel_radps2, "angular_accel_radps2");
  non_negative(dwell_s, "dwell_s");
  non_negative(finger_time_s, "finger_time_s");
  non_negative(settle_after_s, "settle_after_s");
  positive(max_tracking_error_m, "max_tracking_error_m");
  require(home_xyz.allFinite(), "SimOptions::home_xyz must be finite", home_xyz.norm());
  non_negative(drop_clearance_m, "drop_clearance_m");
  positive(moved_threshold_m, "moved_threshold_m");
  positive(max_action_sim_s, "max_action_sim_s");
  require(max_constraints >= 100 && max_contacts >= 20 && solver_iterations >= 1,
          "SimOptions::max_constraints >= 100, max_contacts >= 20, solver_iterations >= 1",
          std::min({static_cast<double>(max_constraints), static_cast<double>(max_contacts),
                    static_cast<double>(solver_iterations)}));
}

struct World::Impl {
  Scene scene;
  SimOptions options;
  // Owners first, so that a constructor that throws frees what it made.
  std::unique_ptr<mjModel, void (*)(mjModel*)> model_owner{nullptr, mj_deleteModel};
  std::unique_ptr<mjData, void (*)(mjData*)> data_owner{nullptr, mj_deleteData};
  mjModel* model = nullptr;
  mjData* data = nullptr;
  std::vector<int> object_body;
  std::vector<int> object_qpos;
  int gripper_body = -1;
  int gripper_qpos = -1;
  int target_mocap = -1;
  int act_left = -1;
  int act_right = -1;
  int camera = -1;
  int chessboard_mocap = -1;              ///< SimOptions::chessboard only
  std::unique_ptr<detail::ArmServo> arm;  ///< SimOptions::arm.robot only
  Pose home = Pose::Identity();
  Pose commanded = Pose::Identity();  ///< where the gripper is told to be (before clamping)
  bool unstable = false;
  std::uint32_t depth_renders = 0;  ///< advances the noise seed: each frame gets its own noise
  std::vector<std::string> notes;
  std::unique_ptr<mjData, void (*)(mjData*)> render_data{nullptr, mj_deleteData};
  std::unique_ptr<detail::Offscreen> gl;

  Impl(const Scene& input, const SimOptions& opt);
  ~Impl() { gl.reset(); }  // the GL context goes before the model it renders

  int id(mjtObj type, const char* name) const {
    const int i = mj_name2id(model, type, name);
    if (i < 0) throw std::logic_error(std::string("sim: model has no '") + name + "'");
    return i;
  }

  /// Seeded grey-level noise in texture `tex` (SimOptions::textured): the sum of a coarse
  /// (8-texel) and a fine (3-texel) block noise and a per-texel one, bilinearly filtered by
  /// OpenGL; 0.35–1 so it modulates the geom's colour without hiding it. A texture of its own
  /// per geom (`salt`), so that no two surfaces repeat each other's pattern.
  void writeTexture(int tex, std::uint32_t salt) {
    const int w = model->tex_width[tex];
    const int h = model->tex_height[tex];
    std::mt19937 rng(options.texture_seed * 7919u + salt);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    auto grid = [&](int cell) {
      const int gw = w / cell + 2;
      const int gh = h / cell + 2;
      std::vector<double> g(static_cast<size_t>(gw) * static_cast<size_t>(gh));
      for (double& v : g) v = unit(rng);
      return std::make_pair(gw, g);
    };
    const auto coarse = grid(8);
    const auto fine = grid(3);
    mjtByte* rgb = model->tex_rgb + model->tex_adr[tex];
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const double value =
            0.4 * coarse.second[static_cast<size_t>((v / 8) * coarse.first + u / 8)] +
            0.4 * fine.second[static_cast<size_t>((v / 3) * fine.first + u / 3)] + 0.2 * unit(rng);
        const auto byte = static_cast<mjtByte>(std::lround(255.0 * (0.35 + 0.65 * value)));
        mjtByte* texel =
            rgb + 3 * (static_cast<size_t>(v) * static_cast<size_t>(w) + static_cast<size_t>(u));
        texel[0] = texel[1] = texel[2] = byte;
      }
    }
  }

  void setFingers(bool close) {
    const double u = close ? options.grip_force_n : -options.grip_force_n;
    data->ctrl[act_left] = u;
    data->ctrl[act_right] = u;
  }

  int warningCount() const {
    return data->warning[mjWARN_BADQACC].number + data->warning[mjWARN_BADQVEL].number +
           data->warning[mjWARN_BADQPOS].number;
  }

  /// One physics step with the gripper target at `desired`, kept within max_tracking_error_m
  /// of the gripper (a guarded move).
  void step(const Pose& desired) {
    const Eigen::Map<const Eigen::Vector3d> gripper(data->qpos + gripper_qpos);
    Eigen::Vector3d target = desired.translation();
    const Eigen::Vector3d error = target - gripper;
    const double limit = options.max_tracking_error_m;
    if (error.norm() > limit) target = gripper + error * (limit / error.norm());
    const Eigen::Quaterniond q(desired.linear());
    double* pos = data->mocap_pos + 3 * target_mocap;
    double* quat = data->mocap_quat + 4 * target_mocap;
    pos[0] = target.x(), pos[1] = target.y(), pos[2] = target.z();
    quat[0] = q.w(), quat[1] = q.x(), quat[2] = q.y(), quat[3] = q.z();
    const int bad = warningCount();
    mj_step(model, data);
    if (warningCount() != bad) unstable = true;
  }

  /// One physics step of the arm towards its commanded state (computed torque, ArmServo).
  void armStep() {
    const int bad = warningCount();
    mj_step1(model, data);
    arm->applyTorque(model, data);
    mj_step2(model, data);
    if (warningCount() != bad) unstable = true;
  }

  /// Arm scripts (executeArm): each step, then settle_after_s holding the last command.
  /// `snapshot` renders the image of a step marked ArmMotion::snapshot.
  void runArmScript(const std::vector<ArmMotion>& script, ArmTracking* tracking,
                    const std::function<void()>& snapshot = {});
  void runArmTrajectory(const ArmMotion& m, double script_t0, ArmTracking* tracking);
  void holdArm(double seconds, double script_t0, ArmTracking* tracking);
  /// push()/grasp()/executeArm's outcome: per-object before/after, moved, fell, in_bin.
  void fillOutcome(const std::vector<ObjectPose>& before, ActionOutcome* out) const;
  /// A grasp's status: kNotInBin unless the target ended in the bin (kDone outcomes only).
  static void judgeGrasp(int target, ActionOutcome* out);

  /// Puts the floating gripper (and its target) at `pose` at rest, at once.
  void placeGripper(const Pose& pose) {
    const Eigen::Quaterniond q(pose.linear());
    double* qpos = data->qpos + gripper_qpos;
    qpos[0] = pose.translation().x(), qpos[1] = pose.translation().y();
    qpos[2] = pose.translation().z();
    qpos[3] = q.w(), qpos[4] = q.x(), qpos[5] = q.y(), qpos[6] = q.z();
    const int dof = model->body_dofadr[gripper_body];
    for (int k = 0; k < 6; ++k) data->qvel[dof + k] = 0.0;
    double* pos = data->mocap_pos + 3 * target_mocap;
    double* quat = data->mocap_quat + 4 * target_mocap;
    pos[0] = qpos[0], pos[1] = qpos[1], pos[2] = qpos[2];
    quat[0] = q.w(), quat[1] = q.x(), quat[2] = q.y(), quat[3] = q.z();
    commanded = pose;
    mj_forward(model, data);
  }

  void hold(double seconds) {
    const long n = std::lround(seconds / options.timestep_s);
    for (long k = 0; k < n; ++k) step(commanded);
  }

  void move(const Pose& to, double speed) {
    const Move m(commanded, to, speed, options);
    const double dt = options.timestep_s;
    const long n = static_cast<long>(std::ceil(m.duration / dt - 1e-9));
    for (long k = 1; k <= n; ++k) step(m.at(std::min(static_cast<double>(k) * dt, m.duration)));
    commanded = to;
  }

  /// Simulated duration of a script started from the commanded pose.
  double duration(const std::vector<Op>& ops) const {
    double total = 0.0;
    Pose at = commanded;
    for (const Op& op : ops) {
      if (op.kind == Op::kMove) {
        total += Move(at, op.to, op.speed, options).duration;
        at = op.to;
      } else {
        total += op.seconds;
      }
    }
    return total;
  }

  void run(const std::vector<Op>& ops) {
    for (const Op& op : ops) {
      switch (op.kind) {
        case Op::kMove:
          move(op.to, op.speed);
          break;
        case Op::kHold:
          hold(op.seconds);
          break;
        case Op::kFingers:
          setFingers(op.close);
          hold(op.seconds);
          break;
      }
    }
  }

  ObjectPose objectPose(int i) const {
    ObjectPose o;
    o.name = scene.objects[static_cast<size_t>(i)].name;
    const double* q = data->qpos + object_qpos[static_cast<size_t>(i)];
    o.pose = Pose::Identity();
    o.pose.translation() = Eigen::Vector3d(q[0], q[1], q[2]);
    o.pose.linear() = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
    const double* ipos = model->body_ipos + 3 * object_body[static_cast<size_t>(i)];
    o.com = o.pose * Eigen::Vector3d(ipos[0], ipos[1], ipos[2]);
    o.placement = placement(o.com);
    return o;
  }

  /// An object resting on a pile of others may stick out above the rim and is still in the bin.
  static constexpr double kBinPileAboveRimM = 0.15;

  Placement placement(const Eigen::Vector3d& com) const {
    const Bin& bin = scene.bin;
    const double w = options.bin_wall_m;
    if (std::abs(com.x() - bin.xyz.x()) < 0.5 * bin.size.x() - w &&
        std::abs(com.y() - bin.xyz.y()) < 0.5 * bin.size.y() - w && com.z() >= bin.xyz.z() &&
        com.z() <= bin.xyz.z() + bin.size.z() + kBinPileAboveRimM) {
      return Placement::kInBin;
    }
    if (com.z() > 0.0 && scene.table.contains(com.head<2>())) return Placement::kOnTable;
    return Placement::kFell;
  }

  std::vector<ObjectPose> objects() const {
    std::vector<ObjectPose> out;
    out.reserve(scene.objects.size());
    for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i) out.push_back(objectPose(i));
    return out;
  }

  void collectWarnings() {
    for (auto& w : detail::takeMujocoWarnings()) {
      if (notes.size() < 50) notes.push_back("MuJoCo warning: " + w);
    }
  }

  ActionOutcome execute(const std::vector<Op>& ops, int target);
};

World::Impl::Impl(const Scene& input, const SimOptions& opt) : scene(input), options(opt) {
  options.validate();
  detail::installMujocoHandlers();
  // Mesh objects built in code may carry only a path: load it as readScene would have.
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    SceneObject& o = scene.objects[i];
    if (o.shape != ShapeType::kMesh || !o.mesh.vertices.empty()) continue;
    const std::string label = "sim: object " + std::to_string(i) + " ('" + o.name + "')";
    if (o.mesh_file.empty()) {
      throw InputError(ExitCode::kInvalidContent,
                       label + ": a mesh object with neither mesh data nor a mesh file");
    }
    try {
      o.mesh = loadMesh(o.mesh_file);
    } catch (const InputError& e) {
      throw InputError(e.code(), label + ": " + e.what());
    }
    for (auto& v : o.mesh.vertices) v = v.cwiseProduct(o.mesh_scale);
  }

  detail::BuiltModel built = detail::buildModel(scene, options);
  notes = std::move(built.notes);

  {
    auto vfs = std::make_unique<mjVFS>();  // ≈ 2 MB: not on the stack
    mj_defaultVFS(vfs.get());
    const int size = static_cast<int>(built.xml.size());
    if (mj_makeEmptyFileVFS(vfs.get(), kModelFile, size) != 0) {
      throw std::runtime_error("sim: could not create MuJoCo's virtual model file");
    }
    const int index = mj_findFileVFS(vfs.get(), kModelFile);
    std::memcpy(vfs->filedata[index], built.xml.data(), built.xml.size());
    char error[1024] = "";
    try {
      const std::lock_guard<std::mutex> lock(detail::mujocoLoadMutex());
      model = mj_loadXML(kModelFile, vfs.get(), error, sizeof(error));
    } catch (const detail::MujocoError& e) {
      mj_deleteVFS(vfs.get());
      throw InputError(ExitCode::kInvalidContent,
                       "sim: MuJoCo rejected the model of scene '" + scene.name + "': " + e.what());
    }
    mj_deleteVFS(vfs.get());
    if (!model) {
      throw InputError(ExitCode::kInvalidContent,
                       "sim: MuJoCo rejected the model of scene '" + scene.name + "': " + error);
    }
    model_owner.reset(model);
  }
  data = mj_makeData(model);
  data_owner.reset(data);
  if (!data) throw std::runtime_error("sim: MuJoCo could not allocate its data");

  for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i) {
    const int body = id(mjOBJ_BODY, detail::objectBodyName(i).c_str());
    object_body.push_back(body);
    object_qpos.push_back(model->jnt_qposadr[model->body_jntadr[body]]);
  }
  gripper_body = id(mjOBJ_BODY, detail::kGripperBody);
  if (options.arm.robot) {
    std::vector<std::string> names;
    for (const auto& o : scene.objects) names.push_back(o.name);
    arm = std::make_unique<detail::ArmServo>(model, options, built.arm_geoms, object_body, names);
  } else {
    gripper_qpos = model->jnt_qposadr[model->body_jntadr[gripper_body]];
    target_mocap = model->body_mocapid[id(mjOBJ_BODY, detail::kGripperTarget)];
  }
  act_left = id(mjOBJ_ACTUATOR, detail::kActuatorLeft);
  act_right = id(mjOBJ_ACTUATOR, detail::kActuatorRight);
  camera = id(mjOBJ_CAMERA, detail::kCamera);
  if (options.chessboard.enabled) {
    chessboard_mocap = model->body_mocapid[id(mjOBJ_BODY, detail::kChessboardBody)];
  }
  if (options.textured) {
    writeTexture(id(mjOBJ_TEXTURE, detail::kTableTexture), 0);
    for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i) {
      writeTexture(id(mjOBJ_TEXTURE, detail::objectTextureName(i).c_str()),
                   static_cast<std::uint32_t>(i + 1));
    }
  }

  // The arm holds its tool up: cancel the weight of the gripper's bodies (applied at their
  // centres of mass), so the weld only has to follow the target. (A simulated arm carries its
  // gripper's weight itself: qfrc_bias holds it.)
  if (!arm) {
    for (const char* name : {detail::kGripperBody, detail::kFingerLeft, detail::kFingerRight}) {
      const int b = id(mjOBJ_BODY, name);
      data->xfrc_applied[6 * b + 2] = -model->opt.gravity[2] * model->body_mass[b];
    }
  }

  home = detail::homePose(scene, options);
  commanded = home;
  setFingers(true);  // parked closed, as a push needs them
  try {
    if (arm) arm->place(data, arm->robot().home());
    mj_forward(model, data);
    for (int k = 0; k < options.settle_steps; ++k) {
      if (arm) {
        armStep();
      } else {
        step(commanded);
      }
    }
  } catch (const detail::MujocoError& e) {
    throw InputError(ExitCode::kInvalidContent,
                     "sim: MuJoCo failed while settling scene '" + scene.name + "': " + e.what());
  }
  if (unstable) notes.push_back("the simulation diverged while the objects settled");
  collectWarnings();
}

ActionOutcome World::Impl::execute(const std::vector<Op>& ops, int target) {
  const auto wall0 = std::chrono::steady_clock::now();
  const double sim0 = data->time;
  ActionOutcome out;
  out.target = target;
  const std::vector<ObjectPose> before = objects();
  const double planned = duration(ops);
  if (planned > options.max_action_sim_s) {
    out.status = ActionStatus::kTimeLimit;
    out.message = "the motion would take " + std::to_string(planned) +
                  " s, more than max_action_sim_s = " + std::to_string(options.max_action_sim_s);
  } else {
    unstable = false;
    run(ops);
    if (unstable) {
      out.status = ActionStatus::kUnstable;
      out.message = "the simulation diverged (MuJoCo reset its state): poses are not physical";
    }
  }
  collectWarnings();
  fillOutcome(before, &out);
  out.sim_seconds = data->time - sim0;
  out.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

void World::Impl::fillOutcome(const std::vector<ObjectPose>& before, ActionOutcome* out) const {
  const std::vector<ObjectPose> after = objects();
  for (size_t i = 0; i < after.size(); ++i) {
    ActionOutcome::Object o;
    o.name = after[i].name;
    o.before = before[i].pose;
    o.after = after[i].pose;
    o.moved_m = (o.after.translation() - o.before.translation()).norm();
    o.placement_before = before[i].placement;
    o.placement_after = after[i].placement;
    const int index = static_cast<int>(i);
    if (o.moved_m > options.moved_threshold_m) out->moved.push_back(index);
    if (o.placement_after == Placement::kFell) out->fell.push_back(index);
    if (o.placement_after == Placement::kInBin) out->in_bin.push_back(index);
    out->objects.push_back(std::move(o));
  }
}

void World::Impl::judgeGrasp(int target, ActionOutcome* out) {
  if (out->status != ActionStatus::kDone) return;
  if (target < 0) {
    out->status = ActionStatus::kNotInBin;
    out->message = "no object on the table to grasp";
  } else if (out->objects[static_cast<size_t>(target)].placement_after != Placement::kInBin) {
    out->status = ActionStatus::kNotInBin;
    out->message = "object '" + out->objects[static_cast<size_t>(target)].name + "' ended " +
                   placementName(out->objects[static_cast<size_t>(target)].placement_after) +
                   ", not in the bin";
  }
}

// Arm scripts. A trajectory step is sampled at the physics step, t_k = min(k·dt, T), k = 0 … n,
// n = ⌈T/dt⌉: q_d(t_k) is the interpolation, q̇_d(t_k) = (q_d(t_k) − q_d(t_{k−1}))/dt its backward
// difference (0 at k = 0: a trajectory starts at rest) and q̈_d the forward difference of q̇_d.
// Physics step k, from t_{k−1} to t_k, servoes on q_d(t_{k−1}), q̇_d(t_{k−1}) with the
// feed-forward (q̇_d(t_k) − q̇_d(t_{k−1}))/dt: with MuJoCo's semi-implicit Euler that lands a
// perfectly modelled arm on q_d(t_k) exactly (commanding q_d(t_k) instead would make the arm
// run one step ahead, an error of dt·q̇ whatever the gains). After the step the arm holds its last
// sample with q̇_d = q̈_d = 0 (a trajectory is expected to end at rest). Tracking errors and
// contacts are observed after every physics step of the script (not of the settling after it).

void World::Impl::runArmTrajectory(const ArmMotion& m, double script_t0, ArmTracking* tracking) {
  const double dt = options.timestep_s;
  const double total = m.t_s.back();
  const long n = static_cast<long>(std::ceil(total / dt - 1e-9));
  detail::TrajectorySampler sampler(m);
  const int dof = arm->dof();
  Eigen::VectorXd q(dof), q_next(dof), v = Eigen::VectorXd::Zero(dof), v_next(dof);
  sampler.at(0.0, &q);
  for (long k = 1; k <= n; ++k) {
    sampler.at(std::min(static_cast<double>(k) * dt, total), &q_next);
    v_next = (q_next - q) / dt;
    arm->command(q, v, (v_next - v) / dt);
    armStep();
    arm->command(q_next, v_next, Eigen::VectorXd::Zero(dof));  // what q now is compared with
    arm->observe(data, data->time - script_t0, tracking);
    q.swap(q_next);
    v.swap(v_next);
  }
  arm->command(m.q.back(), Eigen::VectorXd::Zero(dof), Eigen::VectorXd::Zero(dof));
  tracking->motion_s += static_cast<double>(n) * dt;
}

void World::Impl::holdArm(double seconds, double script_t0, ArmTracking* tracking) {
  arm->hold();
  const long n = std::lround(seconds / options.timestep_s);
  for (long k = 0; k < n; ++k) {
    armStep();
    if (tracking) arm->observe(data, data->time - script_t0, tracking);
  }
}

void World::Impl::runArmScript(const std::vector<ArmMotion>& script, ArmTracking* tracking,
                               const std::function<void()>& snapshot) {
  const double t0 = data->time;
  for (const ArmMotion& m : script) {
    arm->beginStep(m.label);
    switch (m.kind) {
      case ArmMotion::Kind::kTrajectory:
        runArmTrajectory(m, t0, tracking);
        break;
      case ArmMotion::Kind::kOpenFingers:
      case ArmMotion::Kind::kCloseFingers:
        setFingers(m.kind == ArmMotion::Kind::kCloseFingers);
        holdArm(m.seconds, t0, tracking);
        break;
      case ArmMotion::Kind::kHold:
        holdArm(m.seconds, t0, tracking);
        break;
    }
    if (m.snapshot && snapshot) snapshot();
  }
  holdArm(options.settle_after_s, t0, nullptr);
}

World::World(const Scene& scene, const SimOptions& options)
    : impl_(std::make_unique<Impl>(scene, options)) {}
World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

namespace {
constexpr const char* kUseExecuteArm =
    "the world simulates an arm: use executeArm (the arm needs joint trajectories)";
}  // namespace

ActionOutcome World::push(const std::vector<geometry::Waypoint>& waypoints) {
  if (impl_->arm) throw std::logic_error("World::push: " + std::string(kUseExecuteArm));
  checkWaypoints(waypoints, 5, "push");
  const SimOptions& o = impl_->options;
  std::vector<Op> ops;
  ops.push_back(fingersOp(true, 0.0));
  ops.push_back(moveOp(waypoints[0].pose, o.transfer_speed_mps));  // home → pre-push
  ops.push_back(holdOp(o.dwell_s));
  for (size_t i = 1; i < 5; ++i) {  // pushing, midway, final, post-push
    ops.push_back(moveOp(waypoints[i].pose, o.speed_mps));
    ops.push_back(holdOp(o.dwell_s));
  }
  ops.push_back(moveOp(impl_->home, o.transfer_speed_mps));
  ops.push_back(holdOp(o.settle_after_s));
  return impl_->execute(ops, -1);
}

ActionOutcome World::rolloutPush(const std::vector<geometry::Waypoint>& waypoints) {
  if (impl_->arm) throw std::logic_error("World::rolloutPush: " + std::string(kUseExecuteArm));
  checkWaypoints(waypoints, 5, "push");
  impl_->placeGripper(waypoints[0].pose);
  const SimOptions& o = impl_->options;
  std::vector<Op> ops;
  ops.push_back(fingersOp(true, 0.0));
  ops.push_back(holdOp(o.dwell_s));
  for (size_t i = 1; i < 5; ++i) {  // pushing, midway, final, post-push
    ops.push_back(moveOp(waypoints[i].pose, o.speed_mps));
    ops.push_back(holdOp(o.dwell_s));
  }
  ops.push_back(holdOp(o.settle_after_s));
  return impl_->execute(ops, -1);
}

namespace {
template <typename T>
std::vector<double> copyOf(const T* p, int n) {
  return std::vector<double>(p, p + n);
}
void copyInto(const std::vector<double>& v, double* p, int n, const char* what) {
  if (static_cast<int>(v.size()) != n)
    throw std::invalid_argument(std::string("World::restoreState: ") + what +
                                " has another size: a state of another world");
  std::copy(v.begin(), v.end(), p);
}
}  // namespace

WorldState World::saveState() const {
  const mjModel* m = impl_->model;
  const mjData* d = impl_->data;
  WorldState s;
  s.qpos = copyOf(d->qpos, m->nq);
  s.qvel = copyOf(d->qvel, m->nv);
  s.act = copyOf(d->act, m->na);
  s.ctrl = copyOf(d->ctrl, m->nu);
  s.mocap_pos = copyOf(d->mocap_pos, 3 * m->nmocap);
  s.mocap_quat = copyOf(d->mocap_quat, 4 * m->nmocap);
  s.qacc_warmstart = copyOf(d->qacc_warmstart, m->nv);
  s.time = d->time;
  s.commanded = impl_->commanded;
  return s;
}

void World::restoreState(const WorldState& s) {
  const mjModel* m = impl_->model;
  mjData* d = impl_->data;
  copyInto(s.qpos, d->qpos, m->nq, "qpos");
  copyInto(s.qvel, d->qvel, m->nv, "qvel");
  copyInto(s.act, d->act, m->na, "act");
  copyInto(s.ctrl, d->ctrl, m->nu, "ctrl");
  copyInto(s.mocap_pos, d->mocap_pos, 3 * m->nmocap, "mocap_pos");
  copyInto(s.mocap_quat, d->mocap_quat, 4 * m->nmocap, "mocap_quat");
  copyInto(s.qacc_warmstart, d->qacc_warmstart, m->nv, "qacc_warmstart");
  d->time = s.time;
  impl_->commanded = s.commanded;
  impl_->unstable = false;
  mj_forward(impl_->model, d);
}

ActionOutcome World::grasp(const std::vector<geometry::Waypoint>& waypoints) {
  if (impl_->arm) throw std::logic_error("World::grasp: " + std::string(kUseExecuteArm));
  checkWaypoints(waypoints, 3, "grasp");
  const SimOptions& o = impl_->options;
  const Pose& approach = waypoints[0].pose;
  const Pose& grasp_pose = waypoints[1].pose;
  const Pose& post = waypoints[2].pose;

  // The object aimed at: centre of mass nearest the closing point, among those still in play.
  int target = -1;
  double best = std::numeric_limits<double>::infinity();
  const std::vector<ObjectPose> now = impl_->objects();
  for (size_t i = 0; i < now.size(); ++i) {
    if (now[i].placement != Placement::kOnTable) continue;
    const double d = (now[i].com - grasp_pose.translation()).norm();
    if (d < best) best = d, target = static_cast<int>(i);
  }

  const Bin& bin = impl_->scene.bin;
  Pose drop = post;
  drop.translation() = Eigen::Vector3d(
      bin.xyz.x(), bin.xyz.y(),
      std::max(post.translation().z(), bin.xyz.z() + bin.size.z() + o.drop_clearance_m));

  std::vector<Op> ops;
  ops.push_back(moveOp(post, o.transfer_speed_mps));  // home → above the object
  ops.push_back(fingersOp(false, o.finger_time_s));
  ops.push_back(moveOp(approach, o.speed_mps));
  ops.push_back(holdOp(o.dwell_s));
  ops.push_back(moveOp(grasp_pose, o.speed_mps));
  ops.push_back(holdOp(o.dwell_s));
  ops.push_back(fingersOp(true, o.finger_time_s));
  ops.push_back(moveOp(post, o.speed_mps));
  ops.push_back(holdOp(o.dwell_s));
  ops.push_back(moveOp(drop, o.transfer_speed_mps));
  ops.push_back(holdOp(o.dwell_s));
  ops.push_back(fingersOp(false, o.finger_time_s));
  ops.push_back(moveOp(impl_->home, o.transfer_speed_mps));
  ops.push_back(fingersOp(true, 0.0));
  ops.push_back(holdOp(o.settle_after_s));
  ActionOutcome out = impl_->execute(ops, target);
  Impl::judgeGrasp(target, &out);
  return out;
}

ActionOutcome World::executeArm(const std::vector<ArmMotion>& script, bool grasp,
                                const Eigen::Vector3d& target_xyz) {
  Impl& w = *impl_;
  if (!w.arm) {
    throw std::logic_error("World::executeArm: the world has no arm (SimOptions::arm.robot)");
  }
  detail::checkArmScript(script, w.arm->dof());
  if (!target_xyz.allFinite()) {
    throw std::invalid_argument("World::executeArm: target_xyz " + vec3(target_xyz) +
                                " is not finite");
  }
  const auto wall0 = std::chrono::steady_clock::now();
  const double sim0 = w.data->time;
  ActionOutcome out;
  const std::vector<ObjectPose> before = w.objects();
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < before.size(); ++i) {
    if (before[i].placement != Placement::kOnTable) continue;
    const double d = (before[i].com - target_xyz).norm();
    if (d < best) best = d, out.target = static_cast<int>(i);
  }
  const double planned = detail::armScriptDuration(script);
  if (planned > w.options.max_action_sim_s) {
    out.status = ActionStatus::kTimeLimit;
    out.message = "the motion would take " + std::to_string(planned) +
                  " s, more than max_action_sim_s = " + std::to_string(w.options.max_action_sim_s);
  } else {
    w.unstable = false;
    w.runArmScript(script, &out.arm, [this, &out] { out.snapshots.push_back(renderRgb()); });
    if (w.unstable) {
      out.status = ActionStatus::kUnstable;
      out.message = "the simulation diverged (MuJoCo reset its state): poses are not physical";
    }
  }
  w.collectWarnings();
  w.fillOutcome(before, &out);
  if (grasp) Impl::judgeGrasp(out.target, &out);
  out.sim_seconds = w.data->time - sim0;
  out.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

bool World::hasArm() const { return impl_->arm != nullptr; }

Eigen::VectorXd World::armConfiguration() const {
  return impl_->arm ? impl_->arm->configuration(impl_->data) : Eigen::VectorXd();
}

void World::render(DepthFrame* depth, RgbImage* rgb) {
  const Camera& cam = impl_->scene.camera;
  ViewCamera view;
  view.optical_to_scene = cameraPose(cam);
  view.width = cam.width;
  view.height = cam.height;
  view.fovy_deg = cam.fovy_deg;
  renderImpl(view, depth, rgb, /*scene_camera=*/true, nullptr, nullptr);
}

void World::renderView(const ViewCamera& view, DepthFrame* depth, RgbImage* rgb,
                       const Pose* chessboard_to_scene, const Eigen::VectorXd* arm_configuration) {
  const Camera& cam = impl_->scene.camera;
  require(view.width >= 1 && view.width <= cam.width,
          "ViewCamera::width must be in [1, the scene camera's width]", view.width);
  require(view.height >= 1 && view.height <= cam.height,
          "ViewCamera::height must be in [1, the scene camera's height]", view.height);
  require(std::isfinite(view.fovy_deg) && view.fovy_deg > 1 && view.fovy_deg < 170,
          "ViewCamera::fovy_deg must be in (1, 170)", view.fovy_deg);
  require(view.optical_to_scene.matrix().allFinite(), "ViewCamera::optical_to_scene must be finite",
          0.0);
  if (chessboard_to_scene) {
    if (!impl_->options.chessboard.enabled) {
      throw std::invalid_argument(
          "renderView: a chessboard pose, but SimOptions::chessboard is not enabled");
    }
    require(chessboard_to_scene->matrix().allFinite(),
            "renderView: the chessboard pose must be finite", 0.0);
  }
  if (arm_configuration) {
    if (!impl_->arm)
      throw std::invalid_argument("renderView: an arm configuration, but the world has no arm");
    require(arm_configuration->size() == impl_->arm->dof(),
            "renderView: the arm configuration must have the robot's dof entries",
            static_cast<double>(arm_configuration->size()));
    require(arm_configuration->allFinite(), "renderView: the arm configuration must be finite",
            0.0);
  }
  renderImpl(view, depth, rgb, /*scene_camera=*/false, chessboard_to_scene, arm_configuration);
}

void World::renderImpl(const ViewCamera& view, DepthFrame* depth, RgbImage* rgb, bool scene_camera,
                       const Pose* chessboard_to_scene, const Eigen::VectorXd* arm_configuration) {
  Impl& w = *impl_;
  const Camera& cam = w.scene.camera;
  if (!w.gl) {
    w.gl = std::make_unique<detail::Offscreen>(w.model, cam.width, cam.height, w.camera);
  }
  // Geometry at the current state (mj_step leaves the positions it started from). Computed in
  // a copy: running mj_kinematics on the live data was seen to change later steps' results in
  // their last bits, and rendering must leave the physics bit-identical.
  if (!w.render_data) w.render_data.reset(mj_makeData(w.model));
  mj_copyData(w.render_data.get(), w.model, w.data);
  if (w.chessboard_mocap >= 0 && chessboard_to_scene) {
    Eigen::Map<Eigen::Vector3d>(w.render_data->mocap_pos + 3 * w.chessboard_mocap) =
        chessboard_to_scene->translation();
    const Eigen::Quaterniond q(chessboard_to_scene->linear());
    double* mq = w.render_data->mocap_quat + 4 * w.chessboard_mocap;
    mq[0] = q.w();
    mq[1] = q.x();
    mq[2] = q.y();
    mq[3] = q.z();
  }
  if (w.arm && arm_configuration) w.arm->writePositions(w.render_data.get(), *arm_configuration);
  mj_kinematics(w.model, w.render_data.get());
  mj_camlight(w.model, w.render_data.get());
  // Another viewpoint: the scene camera moved (in the copy) to the view's pose. MuJoCo's camera
  // looks along its −z with +y up; the optical frame looks along +z with +y down.
  const double saved_fovy = w.model->cam_fovy[w.camera];
  if (!scene_camera) {
    Eigen::Matrix3d mj_axes = view.optical_to_scene.linear();
    mj_axes.col(1) = -mj_axes.col(1);
    mj_axes.col(2) = -mj_axes.col(2);
    Eigen::Map<Eigen::Vector3d>(w.render_data->cam_xpos + 3 * w.camera) =
        view.optical_to_scene.translation();
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(w.render_data->cam_xmat +
                                                             9 * w.camera) = mj_axes;
    w.model->cam_fovy[w.camera] = view.fovy_deg;
  }
  const int width = view.width;
  const int height = view.height;
  const size_t pixels = static_cast<size_t>(width) * static_cast<size_t>(height);
  std::vector<unsigned char> gl_rgb(rgb ? 3 * pixels : 0);
  std::vector<float> gl_depth(depth ? pixels : 0);
  try {
    w.gl->render(w.model, w.render_data.get(), rgb ? gl_rgb.data() : nullptr,
                 depth ? gl_depth.data() : nullptr, width, height);
  } catch (...) {
    w.model->cam_fovy[w.camera] = saved_fovy;
    throw;
  }
  w.model->cam_fovy[w.camera] = saved_fovy;

  // OpenGL rows start at the bottom of the image; ours at the top.
  if (rgb) {
    rgb->width = width;
    rgb->height = height;
    rgb->rgb.resize(3 * pixels);
    const size_t row = 3 * static_cast<size_t>(width);
    for (int v = 0; v < height; ++v) {
      std::memcpy(rgb->rgb.data() + static_cast<size_t>(v) * row,
                  gl_rgb.data() + static_cast<size_t>(height - 1 - v) * row, row);
    }
  }
  if (depth) {
    // Window depth d ∈ [0, 1] of a perspective projection → eye-space (optical) z:
    // z = n / (1 − d·(1 − n/f)); d = 1 is the cleared background: no return.
    const double n = w.model->vis.map.znear * w.model->stat.extent;
    const double f = w.model->vis.map.zfar * w.model->stat.extent;
    depth->intrinsics = CameraIntrinsics::fromFovy(width, height, view.fovy_deg);
    depth->camera_to_scene = view.optical_to_scene;
    depth->depth_m.resize(pixels);
    for (int v = 0; v < height; ++v) {
      const float* src =
          gl_depth.data() + static_cast<size_t>(height - 1 - v) * static_cast<size_t>(width);
      float* dst = depth->depth_m.data() + static_cast<size_t>(v) * static_cast<size_t>(width);
      for (int u = 0; u < width; ++u) {
        const double d = src[u];
        dst[u] = d >= 1.0 ? std::numeric_limits<float>::quiet_NaN()
                          : static_cast<float>(n / (1.0 - d * (1.0 - n / f)));
      }
    }
    // Sensor noise: the one place it is applied to simulated depth; frame k uses seed + k.
    // Other views are exact (a stereo rig's depth comes from matching, not from this model).
    if (scene_camera) {
      if (w.options.camera.noise.enabled) {
        DepthNoiseOptions noise = w.options.camera.noise;
        noise.seed += w.depth_renders;
        applyDepthNoise(*depth, noise);
      }
      ++w.depth_renders;
    }
  }
}

DepthFrame World::renderDepth() {
  DepthFrame frame;
  render(&frame, nullptr);
  return frame;
}

RgbImage World::renderRgb() {
  RgbImage image;
  render(nullptr, &image);
  return image;
}

std::vector<ObjectPose> World::objects() const { return impl_->objects(); }

Scene World::currentScene() const {
  Scene out = impl_->scene;
  out.objects.clear();
  const std::vector<ObjectPose> now = impl_->objects();
  for (size_t i = 0; i < now.size(); ++i) {
    if (now[i].placement != Placement::kOnTable) continue;
    SceneObject o = impl_->scene.objects[i];
    o.pose = now[i].pose;
    out.objects.push_back(std::move(o));
  }
  return out;
}

double World::simTime() const { return impl_->data->time; }
const std::vector<std::string>& World::notes() const { return impl_->notes; }
const SimOptions& World::options() const { return impl_->options; }

}  // namespace tableclear::sim
