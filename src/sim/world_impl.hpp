#pragma once
/// \file world_impl.hpp
/// (internal) World's state (World::Impl): the MuJoCo model and data of one scene, the addresses
/// in them, and the physics step every part uses. World's jobs are split over world.cpp
/// (options, construction, queries), world_execution.cpp (actions), world_snapshots.cpp
/// (saveState/restoreState) and world_rendering.cpp (images and textures).

#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <Eigen/Geometry>

#include "arm.hpp"
#include "model_builder.hpp"
#include "mujoco_errors.hpp"
#include "offscreen.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/termination.hpp"
#include "tableclear/sim/world.hpp"

namespace tableclear::sim {
namespace detail {

/// Throws InvalidArgument("WHAT, got VALUE") unless `ok`.
inline void require(bool ok, const std::string& what, double value) {
  if (!ok) {
    std::ostringstream s;
    s << what << ", got " << value;
    throw InvalidArgument(s.str());
  }
}

/// A step of an action's script.
struct Op {
  enum Kind { kMove, kHold, kFingers } kind = kHold;
  Pose to = Pose::Identity();  ///< kMove
  double speed = 0.0;          ///< kMove
  double seconds = 0.0;        ///< kHold, kFingers
  bool close = true;           ///< kFingers
};

}  // namespace detail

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
  /// per geom (`salt`), so that no two surfaces repeat each other's pattern
  /// (world_rendering.cpp).
  void writeTexture(int tex, std::uint32_t salt);

  void setFingers(bool close) {
    const double u = close ? options.grip_force_n : -options.grip_force_n;
    data->ctrl[act_left] = u;
    data->ctrl[act_right] = u;
  }

  int warningCount() const {
    return data->warning[mjWARN_BADQACC].number + data->warning[mjWARN_BADQVEL].number +
           data->warning[mjWARN_BADQPOS].number;
  }

  /// World::setStop: checked every 64 physics steps; when it says stop, the step throws
  /// Stopped, which execute() and executeArm() turn into ActionStatus::kStopped.
  Termination stop;
  std::uint64_t steps_since_check = 0;
  struct Stopped {};
  void checkStop() {
    if (++steps_since_check < 64) return;
    steps_since_check = 0;
    if (stop()) throw Stopped{};
  }

  /// One physics step with the gripper target at `desired`, kept within max_tracking_error_m
  /// of the gripper (a guarded move).
  void step(const Pose& desired) {
    checkStop();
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
    checkStop();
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

  // The floating gripper's scripts (world_execution.cpp).
  /// Puts the floating gripper (and its target) at `pose` at rest, at once.
  void placeGripper(const Pose& pose);
  void hold(double seconds);
  void move(const Pose& to, double speed);
  /// Simulated duration of a script started from the commanded pose.
  double duration(const std::vector<detail::Op>& ops) const;
  void run(const std::vector<detail::Op>& ops);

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

  ActionOutcome execute(const std::vector<detail::Op>& ops, int target);

 private:
  // The constructor's steps (world.cpp), in its order.
  void loadMeshes();
  void loadModel(const std::string& xml);
  void findAddresses(const detail::BuiltModel& built);
  void writeTextures();  // world_rendering.cpp
  void cancelGripperWeight();
  void settle();
};

}  // namespace tableclear::sim
