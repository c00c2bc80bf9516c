#include <algorithm>
#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include "tableclear/core/splitmix.hpp"

namespace tableclear {
namespace {

TEST(SplitMix64, GivesTheReferenceStream) {
  // The first outputs of the reference implementation (Vigna's splitmix64.c) seeded with 0:
  // the same numbers on every platform is the point of it.
  SplitMix64 r(0);
  EXPECT_EQ(r.next(), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(r.next(), 0x6E789E6AA1B965F4ull);
  EXPECT_EQ(r.next(), 0x06C45D188009454Full);
  static_assert(splitmix64(0) == 0xE220A8397B1DCDAFull, "the hash is the stream's first output");
}

TEST(SplitMix64, UniformAndNormalHaveTheirMoments) {
  SplitMix64 r(42);
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0, lo = 1, hi = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    lo = std::min(lo, u), hi = std::max(hi, u);
    su += u;
    const double z = r.normal();
    ASSERT_TRUE(std::isfinite(z));
    sn += z, sn2 += z * z;
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  EXPECT_NEAR(su / n, 0.5, 0.005);  // σ of the mean: 0.29/√n = 0.0006
  EXPECT_NEAR(sn / n, 0.0, 0.01);   // 0.0022
  EXPECT_NEAR(sn2 / n, 1.0, 0.02);  // 0.0032
  const double a = SplitMix64(7).uniform(2.0, 3.0);
  EXPECT_GE(a, 2.0);
  EXPECT_LT(a, 3.0);
}

}  // namespace
}  // namespace tableclear
