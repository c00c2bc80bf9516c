#pragma once
/// \file loop.hpp
/// The closed loop of the thesis (Algorithm 1): observe → perceive → state → plan → reach →
/// execute the first action → observe again, until the table is clear or nothing more can be
/// done. The loop owns no robot and no simulator: it acts through an Environment
/// (environment.hpp: the MuJoCo world in sim_environment.hpp, a real arm elsewhere), and it
/// perceives, checks the arm's reach and predicts pushes through the Backends the caller hands
/// it (backends.hpp: the standard ones, PCL, OMPL and MuJoCo, in standard_backends.hpp; a
/// user's own, e.g. MoveIt for motion). This target (tableclear::loop) links none of those.
///
/// `Loop` runs it one iteration per step(); `runLoop` is a while over step(). What an iteration
/// decides is the pure function decide() of decision.hpp, over the perceived view and an explicit
/// LoopMemory: the rules below live there, not in the stepping.
///
/// Stop rule (decision.hpp: stopBeforePlanning, then decide), checked in this order at the
/// start of every iteration, before planning:
///   1. `cleared`          — the observation shows no object on the table (with ground truth:
///                           no object is left on the table);
///   2. `max_iterations`   — LoopOptions::max_iterations iterations have run;
///   3. `no_progress`      — the last LoopOptions::no_progress_limit executed actions moved and
///                           removed nothing (pushes that move but remove nothing escalate the
///                           relaxation ladder instead: LoopOptions::stall_pushes), grasps the
///                           environment reported slipped not counted; or the last
///                           LoopOptions::slipped_grasp_limit grasps all slipped;
///   4. `perception_failed` — no table was found in the observation, nor in any of the
///                           LoopOptions::perception_retries observations taken again at once
///                           (a dropped or empty frame makes the loop look again, bounded);
///   5. `nothing_actionable` — no object was seen although ground truth has some;
/// after planning:
///   6. `nothing_actionable` — even at the most relaxed rung of the clearance ladder the plan
///                           is empty while objects remain (every one unreachable or deadlocked);
/// and at any moment of a step (before it, after perceiving, while deciding, during the action):
///   `cancelled`     — the caller's termination condition said so (Ctrl-C, a run's time limit);
///   `step_deadline` — the step ran LoopOptions::step_deadline_s. The step's planner, IK, OMPL
///                     and rollouts stop at once and nothing more is executed; an action in
///                     progress stops where it is when the environment can stop it
///                     (Environment::setStop: the simulated ones can) and is recorded as far as
///                     it went.
///
/// Relaxation ladder. State generation is conservative: the open gripper must stay 2 cm from
/// every other object (docs/design.md block_grasp) and a push is blocked by anything in the pushed
/// object's path. In dense clutter that makes every object block another — a deadlock in which
/// no plan exists at all (thesis scene simple5_1 is one, and pushes in simulation often make
/// new ones). When, and only when, the plan at one rung is empty while objects remain, the
/// state is generated again at the next rung. Default: first pushes are also blocked by
/// anything the closed gripper's path sweeps (stricter than docs/design.md, which checks the
/// pushing pose only — in simulation the gripper's path otherwise shoves neighbours along, often
/// out of reach); then docs/design.md's facts; then grasp clearance 1 cm and 5 mm; last, pushes
/// allowed to shove other objects along (only the gripper at the pushing pose blocks a push). The
/// thesis relaxes its collision model the same way for the gripper's path (§4.4.4: "some collisions
/// must be permitted otherwise the task would be likely unsolvable"); physics then tells whether
/// the relaxed action worked, and the next observation absorbs the outcome.

#include <chrono>
#include <functional>
#include <optional>

#include "tableclear/core/termination.hpp"
#include "tableclear/kinematics/robot_model.hpp"
#include "tableclear/pipeline/backends.hpp"
#include "tableclear/pipeline/decision.hpp"
#include "tableclear/pipeline/environment.hpp"
#include "tableclear/pipeline/loop_options.hpp"
#include "tableclear/pipeline/records.hpp"

namespace tableclear::pipeline {

/// When to give up (OMPL's PlannerTerminationCondition): true = stop now. Checked before each
/// step and, through core/termination.hpp, throughout it (see the stop rule above). It is
/// called as often as the work checks, also from the push rollouts' worker threads at once:
/// it must be safe to call concurrently (read an atomic flag or a clock).
using TerminationCondition = std::function<bool()>;

/// A condition that becomes true `seconds` of wall time after it is made (0 or less: at once).
TerminationCondition deadlineAfter(double seconds);

/// The closed loop, one iteration per step(). Keeps references to the environment, the robot
/// and the backends: they must outlive it. Deterministic when the environment and the backends
/// are.
class Loop {
 public:
  /// \throws InvalidArgument for invalid options (LoopOptions::validate), without a
  ///   checker, or without a perceiver for PerceptionSource::kPointCloud.
  Loop(Environment& environment, const kinematics::RobotModel& robot, Backends backends,
       LoopOptions options = {});

  /// What one step did.
  struct Step {
    /// Set when the loop stopped at this step: then done() and the step executed nothing
    /// (except after `nothing_actionable`, whose iteration planned and is recorded).
    std::optional<StopReason> stop;
    /// This iteration's record when it planned (nullptr when it stopped before planning);
    /// valid until the next step().
    const IterationRecord* record = nullptr;
  };

  /// Runs one iteration: observe, perceive, stop rule, decide, execute the first action,
  /// remember its outcome. After the loop stopped, returns the stop again and does nothing.
  /// `terminate`, when given, stops it as `cancelled` when it says so — before the iteration
  /// or in the middle of it; LoopOptions::step_deadline_s stops it as `step_deadline`.
  Step step(const TerminationCondition& terminate = {});

  bool done() const { return result_.has_value(); }
  /// The run so far: counts, records and times; `stop` and `cleared` are meaningful once done().
  const RunResult& run() const { return run_; }
  RunResult takeRun() { return std::move(run_); }
  const LoopMemory& memory() const { return memory_; }
  const LoopOptions& options() const { return options_; }

 private:
  Step stopWith(StopReason reason, const std::string& final_perception);
  /// The iteration itself, under `stop` (step()'s termination condition).
  Step stepUntil(const Termination& stop);
  /// Adds an executed action and its outcome to run_ (counts, removed, fallen, the arm's).
  void tallyAction(const symbolic::Action& action, const ExecutionReport& outcome);
  /// Adds what the iteration's decision did (looks again, predictions, backtracks) to run_.
  void tallyDecision(const IterationRecord& rec);
  /// Hands `stop` to the planner, the backends and the environment.
  void setStop(const Termination& stop);
  /// kCancelled when the caller's condition said stop, kStepDeadline when the step's deadline
  /// passed; nullopt when neither.
  static std::optional<StopReason> stoppedBy(const Termination& stop);

  Environment& env_;
  const kinematics::RobotModel& robot_;
  Backends backends_;
  LoopOptions options_;
  LoopMemory memory_;
  RunResult run_;
  std::optional<StopReason> result_;
};

/// Runs the loop until the stop rule (or `terminate`) says so: `while (!loop.done()) loop.step()`.
/// Deterministic when the environment and the backends are. With the standard backends:
/// runLoop of standard_backends.hpp.
/// \throws InvalidArgument as Loop's constructor.
RunResult runLoop(Environment& environment, const kinematics::RobotModel& robot,
                  const Backends& backends, const LoopOptions& options = {},
                  const TerminationCondition& terminate = {});

}  // namespace tableclear::pipeline
