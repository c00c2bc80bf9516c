#pragma once

/// Wall-clock timing of the pipeline's stages, reported in milliseconds. The steady clock: the
/// system clock may jump (NTP, a changed time zone) in the middle of a measurement.

#include <chrono>

namespace tableclear {

/// Milliseconds from `start` to now.
inline double msSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace tableclear
