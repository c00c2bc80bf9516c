#include "tableclear/pipeline/standard_backends.hpp"

#include <algorithm>

#include "tableclear/core/error.hpp"
#include "tableclear/perception/cloud.hpp"

namespace tableclear::pipeline {

void StandardLoopOptions::validate() const {
  LoopOptions::validate();
  if (perception_source == PerceptionSource::kPointCloud) perception.validate();
  reach.ik.validate();
  prediction.validate();
}

PointCloudPerceiver::PointCloudPerceiver(perception::PerceptionOptions options)
    : options_(std::move(options)) {
  options_.validate();
}

Segmentation PointCloudPerceiver::perceive(const std::vector<const DepthFrame*>& frames,
                                           bool keep_clipped) {
  if (frames.empty()) throw InvalidArgument("PointCloudPerceiver: no frame to perceive");
  perception::PerceptionOptions o = options_;
  if (keep_clipped) {
    o.image_border_px = 0;
    o.table_edge_margin_m = 0.0;
  }
  // One frame is perceived in its camera's pose; several are fused in the scene frame first.
  const perception::Cloud cloud = frames.size() == 1
                                      ? perception::cloudFromDepthFrame(*frames.front())
                                      : perception::fuseViews(frames, std::max(1, o.decimation));
  perception::PerceptionInput input;
  input.cloud = &cloud;
  input.frame =
      frames.size() == 1 ? perception::FrameSource::kCameraPose : perception::FrameSource::kScene;
  input.camera_to_scene = frames.front()->camera_to_scene;
  input.stop = stop_;
  perception::PerceptionResult r = perception::perceive(input, o);
  Segmentation out;
  out.status = r.status;
  out.message = std::move(r.message);
  out.table = std::move(r.table);
  out.objects = std::move(r.objects);
  out.dropped_at_image_border = static_cast<std::size_t>(std::max(0, r.dropped_at_image_border));
  return out;
}

StandardBackends::StandardBackends(const kinematics::RobotModel& robot,
                                   const StandardLoopOptions& options)
    : checker_(robot, options.reach), predictor_(options.prediction) {
  if (options.perception_source == PerceptionSource::kPointCloud)
    perceiver_.emplace(options.perception);
}

Backends StandardBackends::backends() {
  Backends b;
  b.perceiver = perceiver_ ? &*perceiver_ : nullptr;
  b.checker = &checker_;
  b.predictor = &predictor_;
  return b;
}

StandardLoop::StandardLoop(Environment& environment, const kinematics::RobotModel& robot,
                           const StandardLoopOptions& options)
    : detail::OwnedBackends(robot, options), Loop(environment, robot, owned.backends(), options) {}

RunResult runLoop(Environment& environment, const kinematics::RobotModel& robot,
                  const StandardLoopOptions& options, const TerminationCondition& terminate) {
  StandardBackends backends(robot, options);
  return runLoop(environment, robot, backends.backends(), options, terminate);
}

}  // namespace tableclear::pipeline
