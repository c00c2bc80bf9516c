// The perception pipeline (perceive.hpp): its stages (stages.hpp) in order, timed, with a
// stage's failure turned into the result's status.

#include "tableclear/perception/perceive.hpp"

#include <chrono>
#include <cstddef>
#include <string>
#include <utility>

#include <pcl/console/print.h>

#include "stages.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/stopwatch.hpp"

namespace tableclear::perception {
namespace {

using Clock = std::chrono::steady_clock;

constexpr const char* kStopped = kStoppedByTheCaller;

/// The result of a stage that failed: its status and message, the total time.
PerceptionResult failed(PerceptionResult result, PerceptionStatus status, std::string message,
                        Clock::time_point t_start) {
  result.status = status;
  result.message = std::move(message);
  result.timings.total_ms = msSince(t_start);
  return result;
}

/// Labels of every filtered point: table inliers, objects' candidates, none.
void labelPoints(const stages::CloudT& cloud, const stages::TableStage& table,
                 const stages::SegmentStage& segments, const stages::ModelStage& models,
                 PerceptionResult* result) {
  result->labelled_points.reserve(cloud.size());
  result->labels.assign(cloud.size(), kLabelNone);
  for (const auto& p : cloud) result->labelled_points.push_back(p.getVector3fMap());
  for (const auto i : table.inliers->indices)
    result->labels[static_cast<std::size_t>(i)] = kLabelTable;
  for (std::size_t k = 0; k < segments.prism.indices.size(); ++k) {
    if (models.candidate_object[k] >= 0) {
      result->labels[static_cast<std::size_t>(segments.prism.indices[k])] =
          kLabelFirstObject + models.candidate_object[k];
    }
  }
}

/// The one-line summary of a perception that found its table.
std::string summary(const PerceptionResult& result, const stages::TableStage& table,
                    const stages::ModelStage& m) {
  return std::to_string(result.objects.size()) + " objects on a table of " +
         std::to_string(table.inliers->indices.size()) + " points (" +
         std::to_string(result.filtered_points) + " points after filtering" +
         (m.degenerate > 0 ? ", " + std::to_string(m.degenerate) + " degenerate segments dropped"
                           : "") +
         (m.merged > 0 ? ", " + std::to_string(m.merged) + " segments merged" : "") +
         (m.notch_cuts > 0 ? ", " + std::to_string(m.notch_cuts) + " cut between notches" : "") +
         (m.thin > 0 ? ", " + std::to_string(m.thin) + " thin segments dropped" : "") +
         (m.cut > 0 ? ", " + std::to_string(m.cut) + " segments at the table's edge dropped" : "") +
         (m.clipped > 0 ? ", " + std::to_string(m.clipped) + " segments at the image's edge dropped"
                        : "") +
         ")";
}

/// The image-border test of the model stage: known for organised inputs whose pixels survived
/// the filters.
stages::ImageBorder imageBorder(const Cloud& in, const stages::FilterStage& filtered,
                                const stages::SegmentStage& segments, const PerceptionOptions& o) {
  stages::ImageBorder border;
  border.known =
      in.organised() && !filtered.pixel.empty() && o.image_border_px > 0 &&
      in.points.size() == static_cast<std::size_t>(in.width) * static_cast<std::size_t>(in.height);
  border.width = in.width;
  border.border_px = o.image_border_px;
  border.extent = filtered.depth_extent;
  border.pixel = &filtered.pixel;
  border.prism = &segments.prism.indices;
  return border;
}

}  // namespace

PerceptionResult perceive(const PerceptionInput& input, const PerceptionOptions& o) {
  o.validate();
  if (input.cloud == nullptr) throw InvalidArgument("perceive: input.cloud is null");
  if (!o.verbose) pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  PerceptionResult result;
  const auto t_start = Clock::now();

  auto t0 = Clock::now();
  stages::FilterStage filtered =
      stages::filterStage(input, o);  // the table stage may move its cloud
  result.input_points = filtered.input_points;
  result.filtered_points = filtered.cloud->size();
  result.timings.filter_ms = msSince(t0);
  if (filtered.status != PerceptionStatus::kOk)
    return failed(std::move(result), filtered.status, filtered.message, t_start);
  if (input.stop()) return failed(std::move(result), PerceptionStatus::kStopped, kStopped, t_start);

  t0 = Clock::now();
  const stages::TableStage table = stages::tableStage(filtered.cloud, input, o);
  if (table.plane_found) {
    result.table = table.table;
    if (table.camera_to_scene) result.camera_to_scene = *table.camera_to_scene;
  }
  result.timings.table_ms = msSince(t0);
  if (table.status != PerceptionStatus::kOk)
    return failed(std::move(result), table.status, table.message, t_start);
  if (input.stop()) return failed(std::move(result), PerceptionStatus::kStopped, kStopped, t_start);

  t0 = Clock::now();
  const stages::SegmentStage segments =
      stages::segmentStage(filtered.cloud, table, input.frame == FrameSource::kTable, o);
  result.prism_points = segments.candidates->size();
  result.timings.segment_ms = msSince(t0);
  if (input.stop()) return failed(std::move(result), PerceptionStatus::kStopped, kStopped, t_start);

  t0 = Clock::now();
  stages::ModelStage models =
      stages::modelStage(segments, table, imageBorder(*input.cloud, filtered, segments, o), o);
  result.objects = std::move(models.objects);
  result.object_points = std::move(models.object_points);
  result.timings.model_ms = msSince(t0);
  result.dropped_at_image_border = models.clipped;

  labelPoints(*filtered.cloud, table, segments, models, &result);
  result.timings.total_ms = msSince(t_start);
  result.message = summary(result, table, models);
  return result;
}

}  // namespace tableclear::perception
