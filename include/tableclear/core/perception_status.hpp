#pragma once
/// \file perception_status.hpp
/// How one perception of a depth frame ended. Defined in core, not in the perception module,
/// because the loop core (pipeline/loop.hpp) reads it from whatever perceiver the caller hands
/// it (pipeline/perceiver.hpp) and must not link the point-cloud pipeline (PCL, OpenCV) to do so;
/// perception/perceive.hpp names it perception::PerceptionStatus.

namespace tableclear {

enum class PerceptionStatus {
  kOk,          ///< table found (there may be no objects on it)
  kEmptyCloud,  ///< no finite point left after cropping
  kNoTable,     ///< no plane satisfying the table rules
  kStopped,     ///< the caller's termination condition said stop between two stages: no result
};

/// "ok", "empty_cloud", "no_table", "stopped".
const char* perceptionStatusName(PerceptionStatus status);

}  // namespace tableclear
