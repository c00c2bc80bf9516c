#pragma once
// Ctrl-C for the long commands (`run`, `bench`): while an InterruptGuard lives, SIGINT and
// SIGTERM set a flag instead of killing the process, so the command can stop its work within a
// moment (core/termination.hpp: the loop's planner, IK, OMPL, rollouts and simulated action all
// check it), write what it has — marked "interrupted" — and exit with code 21 (docs/cli.md). A
// second signal gets the default action: a user who presses Ctrl-C twice means it.

#include <atomic>

#include "tableclear/core/termination.hpp"

namespace tableclear::cli {

class InterruptGuard {
 public:
  InterruptGuard();   ///< installs the handlers (sigaction, SA_RESETHAND)
  ~InterruptGuard();  ///< puts the previous handlers back
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  /// True once SIGINT or SIGTERM arrived while a guard lived.
  static bool interrupted();
  /// A termination condition that says stop once interrupted.
  static Termination termination();
};

}  // namespace tableclear::cli
