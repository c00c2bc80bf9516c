#pragma once
/// \file backends.hpp
/// What the loop core does not do itself: segmenting depth frames (Perceiver), checking that the
/// arm can do an action (ActionChecker) and predicting what a push will do (OutcomePredictor).
/// The caller hands them to the Loop; the loop core links none of their libraries (PCL, OpenCV,
/// OMPL, MuJoCo). The standard ones are in pipeline/standard_backends.hpp.

#include "tableclear/pipeline/action_check.hpp"
#include "tableclear/pipeline/lookahead.hpp"
#include "tableclear/pipeline/perceiver.hpp"

namespace tableclear::pipeline {

/// The loop's backends, not owned: each must outlive the loop (or decide() call) it is given to.
struct Backends {
  /// Segments the observed depth frames (PerceptionSource::kPointCloud). Null: only
  /// ground-truth perception is possible (the Loop throws for kPointCloud without one).
  Perceiver* perceiver = nullptr;
  /// Whether the arm can do an action, and how. Required.
  ActionChecker* checker = nullptr;
  /// Push outcomes for the lookahead (LoopOptions::lookahead). Null: no lookahead (the symbolic
  /// plan's first action is taken, as the thesis does).
  OutcomePredictor* predictor = nullptr;
};

}  // namespace tableclear::pipeline
