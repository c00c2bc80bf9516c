#pragma once
// The loop's grasp rules before issue 32, for tests of the relaxation ladder's mechanics on
// scenes that were deadlocked under them.

#include "tableclear/pipeline/loop_options.hpp"

namespace tableclear::test {

/// 2 cm of grasp clearance at the ladder's strictest rungs (the measured ladder starts at
/// 7.5 mm), only the two principal grasps (no yawed candidates), and no tight grasp checked by
/// rollouts.
inline void graspRulesBeforeIssue32(pipeline::LoopOptions& o) {
  o.ladder = {{0.02, true, true},
              {0.02, true, false},
              {0.01, true, false},
              {0.005, true, false},
              {0.005, false, false}};
  o.grasp_yaw_step_deg = 0.0;
  o.grasp_rollouts.enabled = false;
}

}  // namespace tableclear::test
