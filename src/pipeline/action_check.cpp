#include "tableclear/pipeline/action_check.hpp"

namespace tableclear::pipeline {

const char* segmentKindName(MotionSegment::Kind kind) {
  switch (kind) {
    case MotionSegment::Kind::kFree:
      return "free";
    case MotionSegment::Kind::kContact:
      return "contact";
    case MotionSegment::Kind::kOpenFingers:
      return "open_fingers";
    case MotionSegment::Kind::kCloseFingers:
      return "close_fingers";
  }
  return "unknown";
}

const char* motionFailureName(MotionFailure failure) {
  switch (failure) {
    case MotionFailure::kNone:
      return "";
    case MotionFailure::kNoIk:
      return "no_ik";
    case MotionFailure::kPathBlocked:
      return "path_blocked";
    case MotionFailure::kContactSegmentCollides:
      return "contact_segment_collides";
  }
  return "unknown";
}

}  // namespace tableclear::pipeline
