#include "tableclear/pipeline/kinematic_environment.hpp"

#include <algorithm>
#include <limits>

namespace tableclear::pipeline {
namespace {

/// Scene-frame bounds of an object's surface.
Eigen::AlignedBox3d bounds(const SceneObject& o) {
  Eigen::AlignedBox3d box;
  for (const auto& v : o.surfaceMesh(16).vertices) box.extend(v);
  return box;
}

/// The ground-truth object a perceived model stands for: the one whose top-view bounds contain
/// the model's top centroid, highest top first (a stack is seen from above); else the nearest
/// in the plane.
int matchObject(const Scene& scene, const ObjectModel& target) {
  const Eigen::Vector2d p = target.top_centroid.head<2>();
  int best = -1;
  double best_top = -std::numeric_limits<double>::infinity();
  double best_distance = std::numeric_limits<double>::infinity();
  int nearest = -1;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Eigen::AlignedBox3d b = bounds(scene.objects[i]);
    const bool inside = p.x() >= b.min().x() && p.x() <= b.max().x() && p.y() >= b.min().y() &&
                        p.y() <= b.max().y();
    if (inside && b.max().z() > best_top) {
      best_top = b.max().z();
      best = static_cast<int>(i);
    }
    const double d = (b.center().head<2>() - p).norm();
    if (d < best_distance) {
      best_distance = d;
      nearest = static_cast<int>(i);
    }
  }
  return best >= 0 ? best : nearest;
}

}  // namespace

KinematicEnvironment::KinematicEnvironment(Scene scene, DepthNoiseOptions noise,
                                           double pushing_offset_m, FaultOptions faults)
    : scene_(std::move(scene)),
      noise_(faultyNoise(noise, faults)),
      pushing_offset_m_(pushing_offset_m),
      faults_(faults) {
  noise_.validate();
  faults_.validate();
}

DepthFrame KinematicEnvironment::observe() {
  DepthNoiseOptions noise = noise_;
  const std::uint32_t k = observations_++;
  noise.seed = noise_.seed + k;
  DepthFrame frame = renderDepth(scene_, noise);
  frame.camera_to_scene = faultyCameraPose(frame.camera_to_scene, faults_);
  last_observation_fault_.clear();
  if (faultFires(faults_.seed, kFaultDroppedFrame, k, faults_.drop_probability)) {
    dropFrame(frame);
    last_observation_fault_ = kFaultDroppedFrame;
  }
  return frame;
}

ExecutionReport KinematicEnvironment::execute(const symbolic::Action& action,
                                              const ObjectModel& target,
                                              const std::vector<geometry::Waypoint>& waypoints,
                                              const ActionReach& /*plan*/) {
  ExecutionReport report;
  const int index = matchObject(scene_, target);
  if (index < 0) {
    report.completed = false;
    report.message = "no object under the gripper";
    return report;
  }
  const std::string name = scene_.objects[static_cast<std::size_t>(index)].name;
  if (action.kind == symbolic::Action::Kind::kGrasp) {
    if (faultFires(faults_.seed, kFaultGraspSlip, grasps_++, faults_.slip_probability)) {
      report.fault = kFaultGraspSlip;
      report.message = "fault grasp_slip: the fingers closed above " + name + " and lifted nothing";
      return report;
    }
    scene_.objects.erase(scene_.objects.begin() + index);
    removed_.push_back(name);
    report.removed.push_back(name);
    report.grasp_succeeded = true;
    report.message = "grasped " + name;
    return report;
  }
  // A push: from the "pushing" waypoint to the "final" one.
  auto find = [&](const std::string& n) {
    return std::find_if(waypoints.begin(), waypoints.end(),
                        [&](const geometry::Waypoint& w) { return w.name == n; });
  };
  const bool stall =
      faultFires(faults_.seed, kFaultPushStall, pushes_++, faults_.stall_probability);
  const auto from = find("pushing");
  const auto to = find("final");
  if (from == waypoints.end() || to == waypoints.end()) {
    report.completed = false;
    report.message = "push waypoints lack 'pushing' or 'final'";
    return report;
  }
  Eigen::Vector3d travel = to->pose.translation() - from->pose.translation();
  travel.z() = 0.0;
  const double travel_m = travel.norm();
  // A stalled push (FaultOptions::stall_probability) moves the object half as far.
  const double fraction = stall ? 0.5 : 1.0;
  const Eigen::Vector3d shift =
      travel_m > pushing_offset_m_
          ? Eigen::Vector3d(travel * (fraction * (travel_m - pushing_offset_m_) / travel_m))
          : Eigen::Vector3d::Zero();
  // The pushed object carries what stands on it.
  const Eigen::AlignedBox3d pushed_box = bounds(scene_.objects[static_cast<std::size_t>(index)]);
  std::vector<std::size_t> carried{static_cast<std::size_t>(index)};
  for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
    if (static_cast<int>(i) == index) continue;
    const Eigen::AlignedBox3d b = bounds(scene_.objects[i]);
    const Eigen::Vector2d c = b.center().head<2>();
    if (b.min().z() > pushed_box.max().z() - 0.01 && c.x() >= pushed_box.min().x() &&
        c.x() <= pushed_box.max().x() && c.y() >= pushed_box.min().y() &&
        c.y() <= pushed_box.max().y()) {
      carried.push_back(i);
    }
  }
  std::vector<std::size_t> fell;
  for (std::size_t i : carried) {
    SceneObject& o = scene_.objects[i];
    o.pose.translation() += shift;
    report.moved.push_back(o.name);
    if (!scene_.table.contains(o.pose.translation().head<2>())) fell.push_back(i);
  }
  std::sort(fell.rbegin(), fell.rend());
  for (std::size_t i : fell) {
    report.fell_off_table.push_back(scene_.objects[i].name);
    scene_.objects.erase(scene_.objects.begin() + static_cast<std::ptrdiff_t>(i));
  }
  report.message = "pushed " + name + " by " + std::to_string(shift.norm()) + " m";
  if (stall) {
    report.fault = kFaultPushStall;
    report.completed = false;
    report.message = "fault push_stall: the push stopped half-way; " + report.message;
  }
  return report;
}

}  // namespace tableclear::pipeline
