// World (world.hpp): the options' checks, the construction of the simulated scene (World::Impl,
// world_impl.hpp), and the queries of its state.
#include "tableclear/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "tableclear/core/error.hpp"
#include "tableclear/core/mesh.hpp"
#include "world_impl.hpp"

namespace tableclear::sim {
namespace {

using detail::require;

constexpr const char* kModelFile = "tableclear_world.xml";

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
    case ActionStatus::kStopped:
      return "stopped";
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

World::Impl::Impl(const Scene& input, const SimOptions& opt) : scene(input), options(opt) {
  options.validate();
  detail::installMujocoHandlers();
  loadMeshes();
  detail::BuiltModel built = detail::buildModel(scene, options);
  notes = std::move(built.notes);
  loadModel(built.xml);
  findAddresses(built);
  if (options.textured) writeTextures();
  if (!arm) cancelGripperWeight();
  home = detail::homePose(scene, options);
  commanded = home;
  setFingers(true);  // parked closed, as a push needs them
  settle();
  if (unstable) notes.push_back("the simulation diverged while the objects settled");
  collectWarnings();
}

// Mesh objects built in code may carry only a path: load it as readScene would have.
void World::Impl::loadMeshes() {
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
}

/// MuJoCo's model of the scene, from its XML text in a virtual file, and the model's data.
void World::Impl::loadModel(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();  // ≈ 2 MB: not on the stack
  mj_defaultVFS(vfs.get());
  const int size = static_cast<int>(xml.size());
  if (mj_makeEmptyFileVFS(vfs.get(), kModelFile, size) != 0) {
    throw std::runtime_error("sim: could not create MuJoCo's virtual model file");
  }
  const int index = mj_findFileVFS(vfs.get(), kModelFile);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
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
  data = mj_makeData(model);
  data_owner.reset(data);
  if (!data) throw std::runtime_error("sim: MuJoCo could not allocate its data");
}

/// The model's addresses of the objects, the gripper (or the arm), the camera and the
/// chessboard.
void World::Impl::findAddresses(const detail::BuiltModel& built) {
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
}

// The arm holds its tool up: cancel the weight of the gripper's bodies (applied at their
// centres of mass), so the weld only has to follow the target. (A simulated arm carries its
// gripper's weight itself: qfrc_bias holds it.)
void World::Impl::cancelGripperWeight() {
  for (const char* name : {detail::kGripperBody, detail::kFingerLeft, detail::kFingerRight}) {
    const int b = id(mjOBJ_BODY, name);
    data->xfrc_applied[6 * b + 2] = -model->opt.gravity[2] * model->body_mass[b];
  }
}

/// The objects at rest before the first action: settle_steps physics steps, the gripper (or the
/// arm) holding its home pose.
void World::Impl::settle() {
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
}

World::World(const Scene& scene, const SimOptions& options)
    : impl_(std::make_unique<Impl>(scene, options)) {}
World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

bool World::hasArm() const { return impl_->arm != nullptr; }

Eigen::VectorXd World::armConfiguration() const {
  return impl_->arm ? impl_->arm->configuration(impl_->data) : Eigen::VectorXd();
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

void World::setStop(Termination stop) {
  impl_->stop = std::move(stop);
  impl_->steps_since_check = 0;
}

}  // namespace tableclear::sim
