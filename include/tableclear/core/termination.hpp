#pragma once
/// \file termination.hpp
/// When long work must stop — OMPL's PlannerTerminationCondition for all of tableclear: a
/// deadline, a cancel flag, a predicate, any of them or none ("never"). One value travels from
/// the caller (the loop's per-step deadline, Ctrl-C in the CLI, KeyboardInterrupt in Python)
/// into every call that can take long: the planner (symbolic::PlannerOptions::stop), IK
/// (kinematics::IkOptions::stop), OMPL (motion::PathPlannerOptions::stop) and the push
/// rollouts (pipeline::PredictionOptions::stop). Each of them also keeps its own budget; it
/// stops at whichever comes first and reports how it ended as a status (kTimeout, kStopped …),
/// never by an exception.
///
/// A Termination is a small value (a time point, a pointer, a shared predicate): copy it
/// freely. The flag it points to must outlive every copy. Checking it costs a clock read and an
/// atomic load (plus the predicate's call, when there is one): the callers check it every few
/// iterations, not every instruction, so a stop takes effect within a millisecond or so.

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <utility>

namespace tableclear {

/// The message of a result that a Termination ended ("stopped by the caller"): the planner, IK,
/// the path planner, perception and the push rollouts all say it in these words.
inline constexpr const char* kStoppedByTheCaller = "stopped by the caller";

class Termination {
 public:
  using Clock = std::chrono::steady_clock;

  /// Never stops.
  Termination() = default;

  /// Stops `seconds` of wall time from now (0 or less: at once).
  static Termination afterSeconds(double seconds) { return Termination().within(seconds); }
  /// Stops once `flag` is true (a signal handler or another thread sets it). `flag` must
  /// outlive the Termination and its copies.
  static Termination onFlag(const std::atomic<bool>& flag) {
    Termination t;
    t.flag_ = &flag;
    return t;
  }
  /// Stops once `predicate` returns true (e.g. a check of Python's pending signals). It is
  /// called as often as the work checks, from whichever threads do it (the rollouts run on
  /// several at once): it must be safe to call concurrently.
  static Termination when(std::function<bool()> predicate) {
    Termination t;
    t.predicate_ = std::make_shared<const std::function<bool()>>(std::move(predicate));
    return t;
  }

  /// This one, also stopping `seconds` from now if that is earlier than its deadline.
  Termination within(double seconds) const {
    Termination t = *this;
    const auto now = Clock::now();
    const Clock::time_point at = seconds <= 0.0 ? now
                                 : seconds >= 1e9
                                     ? Clock::time_point::max()
                                     : now + std::chrono::duration_cast<Clock::duration>(
                                                 std::chrono::duration<double>(seconds));
    if (at < t.deadline_) t.deadline_ = at;
    return t;
  }
  /// Stops when either stops: the earlier deadline, and both flags and predicates. At most one
  /// flag and one predicate are kept from each side: when both have one, the result checks
  /// both through a predicate.
  Termination operator|(const Termination& other) const {
    Termination t = *this;
    if (other.deadline_ < t.deadline_) t.deadline_ = other.deadline_;
    if (!t.flag_) {
      t.flag_ = other.flag_;
    } else if (other.flag_ && other.flag_ != t.flag_) {
      const std::atomic<bool>* f = other.flag_;
      t = t | when([f] { return f->load(std::memory_order_relaxed); });
    }
    if (!t.predicate_) {
      t.predicate_ = other.predicate_;
    } else if (other.predicate_ && other.predicate_ != t.predicate_) {
      auto a = t.predicate_, b = other.predicate_;
      t.predicate_ =
          std::make_shared<const std::function<bool()>>([a, b] { return (*a)() || (*b)(); });
    }
    return t;
  }

  /// True when the work must stop now.
  bool operator()() const { return expired() || cancelled(); }
  /// True once the deadline has passed.
  bool expired() const {
    return deadline_ != Clock::time_point::max() && Clock::now() >= deadline_;
  }
  /// True once the flag is set or the predicate said so (not the deadline).
  bool cancelled() const {
    return (flag_ && flag_->load(std::memory_order_relaxed)) || (predicate_ && (*predicate_)());
  }
  /// False for the default ("never"): callers may skip the checks.
  bool active() const {
    return deadline_ != Clock::time_point::max() || flag_ != nullptr || predicate_ != nullptr;
  }
  /// The deadline (Clock::time_point::max() when none).
  Clock::time_point deadline() const { return deadline_; }

 private:
  Clock::time_point deadline_ = Clock::time_point::max();
  const std::atomic<bool>* flag_ = nullptr;
  std::shared_ptr<const std::function<bool()>> predicate_;
};

}  // namespace tableclear
