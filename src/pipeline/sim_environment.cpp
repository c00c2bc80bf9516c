#include "tableclear/pipeline/sim_environment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tableclear::pipeline {

namespace {
sim::SimOptions withNoise(sim::SimOptions options, const DepthNoiseOptions& noise) {
  options.camera.noise = noise;
  return options;
}
}  // namespace

SimEnvironment::SimEnvironment(const Scene& scene, const sim::SimOptions& options,
                               DepthNoiseOptions noise)
    : world_(scene, withNoise(options, noise)) {
  for (const auto& o : world_.objects()) placements_.push_back(o.placement);
}

DepthFrame SimEnvironment::observe() {
  // An RGB-D camera: depth and registered colour from one render.
  DepthFrame frame;
  sim::RgbImage rgb;
  world_.render(&frame, &rgb);
  frame.rgb = std::move(rgb.rgb);
  return frame;
}

ExecutionReport SimEnvironment::execute(const symbolic::Action& action,
                                        const ObjectModel& /*target*/,
                                        const std::vector<geometry::Waypoint>& waypoints,
                                        const std::vector<Eigen::VectorXd>& /*joints*/) {
  const sim::ActionOutcome outcome = action.kind == symbolic::Action::Kind::kGrasp
                                         ? world_.grasp(waypoints)
                                         : world_.push(waypoints);
  ExecutionReport report;
  report.completed = outcome.status != sim::ActionStatus::kTimeLimit &&
                     outcome.status != sim::ActionStatus::kUnstable;
  report.grasp_succeeded = action.kind == symbolic::Action::Kind::kGrasp && outcome.succeeded();
  report.message = std::string(sim::actionStatusName(outcome.status)) +
                   (outcome.message.empty() ? std::string() : ": " + outcome.message);
  for (int i : outcome.moved)
    report.moved.push_back(outcome.objects[static_cast<std::size_t>(i)].name);
  // Only what changed during this action: objects already in the bin or on the floor stay
  // reported once.
  for (std::size_t i = 0; i < outcome.objects.size(); ++i) {
    const sim::Placement now = outcome.objects[i].placement_after;
    if (now != placements_[i]) {
      if (now == sim::Placement::kInBin) report.removed.push_back(outcome.objects[i].name);
      if (now == sim::Placement::kFell) {
        report.fell_off_table.push_back(outcome.objects[i].name);
        const Eigen::Vector3d at = outcome.objects[i].after.translation();
        char where[160];
        std::snprintf(where, sizeof where, "; %s fell, now at (%.3f, %.3f, %.3f)",
                      outcome.objects[i].name.c_str(), at.x(), at.y(), at.z());
        report.message += where;
      }
    }
    placements_[i] = now;
    if (now == sim::Placement::kOnTable) {
      const Pose& after = outcome.objects[i].after;
      const double cos_tilt = std::clamp(after.linear()(2, 2), -1.0, 1.0);
      report.on_table_after.push_back(
          {outcome.objects[i].name, after.translation(), std::acos(cos_tilt) * 180.0 / M_PI});
    }
  }
  report.sim_s = outcome.sim_seconds;
  report.wall_ms = outcome.wall_seconds * 1000.0;
  return report;
}

}  // namespace tableclear::pipeline
