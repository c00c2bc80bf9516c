#pragma once
// The CLI's progress bar on stderr (bench, perception-bench): redrawn in place on a terminal,
// one line per finished item otherwise; and durations as m:ss or h:mm:ss.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>
#include <utility>

#include <fmt/core.h>

namespace tableclear::cli {

inline std::string duration(double s) {
  const long t = std::lround(std::max(0.0, s));
  return t >= 3600 ? fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60)
                   : fmt::format("{}:{:02}", t / 60, t % 60);
}

/// The progress bar on stderr: redrawn in place on a terminal, one line per finished item
/// otherwise. `unit` names the items ("runs", "scenes"). Thread-safe.
class Progress {
  using Clock = std::chrono::steady_clock;

 public:
  Progress(std::size_t total, std::string unit, bool quiet)
      : total_(total),
        unit_(std::move(unit)),
        quiet_(quiet),
        tty_(::isatty(2) != 0),
        start_(Clock::now()) {
    draw("");
  }
  void done(const std::string& what) {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    draw(what);
    if (done_ == total_ && tty_ && !quiet_) std::fputc('\n', stderr);
  }

 private:
  void draw(const std::string& what) {
    if (quiet_) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const int width = 30;
    const int filled = total_ ? static_cast<int>(width * done_ / total_) : width;
    const std::string eta =
        done_ ? duration(elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_))
              : "?";
    const std::string bar = std::string(static_cast<std::size_t>(filled), '#') +
                            std::string(static_cast<std::size_t>(width - filled), '.');
    if (tty_) {
      fmt::print(stderr, "\r[{}] {}/{} {}  elapsed {}  ETA {}  {:<40.40}", bar, done_, total_,
                 unit_, duration(elapsed), eta, what);
    } else if (done_ > 0) {
      fmt::print(stderr, "[{}] {}/{} {}  elapsed {}  ETA {}  {}\n", bar, done_, total_, unit_,
                 duration(elapsed), eta, what);
    }
    std::fflush(stderr);
  }

  std::mutex mutex_;
  std::size_t total_;
  std::string unit_;
  std::size_t done_ = 0;
  bool quiet_;
  bool tty_;
  Clock::time_point start_;
};

}  // namespace tableclear::cli
