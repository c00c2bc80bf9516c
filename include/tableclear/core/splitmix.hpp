#pragma once

/// splitmix64 (Steele, Lea and Flood, 2014): seeded random numbers that are the same on every
/// platform and compiler, which the standard library's distributions are not — so that the same
/// seed gives the same trace everywhere. The one copy in the project: IK's random restarts, the
/// faults' draws, the push rollouts' perturbations, the reactive baseline's tie-breaking.

#include <cmath>
#include <cstdint>

namespace tableclear {

/// splitmix64's output for the state `x`: x advanced by the golden gamma, then mixed. Also a
/// well-mixed hash of `x`.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// The splitmix64 stream from `seed`.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    const std::uint64_t z = splitmix64(state_);
    state_ += 0x9E3779B97F4A7C15ull;
    return z;
  }
  /// Uniform in [0, 1), 53 bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box–Muller, one of the pair; two uniforms per call).
  double normal() {
    const double u = 1.0 - uniform();  // (0, 1]: log(u) finite
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * 3.14159265358979323846 * uniform());
  }

 private:
  std::uint64_t state_;
};

}  // namespace tableclear
