#include "tableclear/core/perception_status.hpp"

namespace tableclear {

const char* perceptionStatusName(PerceptionStatus status) {
  switch (status) {
    case PerceptionStatus::kOk:
      return "ok";
    case PerceptionStatus::kEmptyCloud:
      return "empty_cloud";
    case PerceptionStatus::kNoTable:
      return "no_table";
    case PerceptionStatus::kStopped:
      return "stopped";
  }
  return "unknown";
}

}  // namespace tableclear
