#pragma once
// Private to src/calibration: the option checks of hand_eye.cpp and hand_eye_sim.cpp.

#include <cmath>
#include <sstream>
#include <string>
#include "tableclear/core/error.hpp"

namespace tableclear::calibration::detail {

constexpr double kDeg = M_PI / 180.0;

/// \throws InvalidArgument "WHAT, got VALUE" unless `ok`.
inline void require(bool ok, const std::string& what, double value) {
  if (!ok) {
    std::ostringstream s;
    s << what << ", got " << value;
    throw InvalidArgument(s.str());
  }
}

}  // namespace tableclear::calibration::detail
