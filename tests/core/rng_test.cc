#include "nomo/core/rng.h"

#include <gtest/gtest.h>

#include <cmath>

namespace nomo {
namespace {

TEST(RngTest, SameSeedSameStream) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const auto x = a.NextU64();
    EXPECT_EQ(x, b.NextU64());
    differs |= x != c.NextU64();
  }
  EXPECT_TRUE(differs);
}

TEST(RngTest, UniformAndNormalStatistics) {
  Rng rng(1);
  const int n = 200000;
  double sum = 0, sum2 = 0, usum = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform(-1.0, 3.0);
    ASSERT_GE(u, -1.0);
    ASSERT_LT(u, 3.0);
    usum += u;
    const double x = rng.Normal(2.0, 0.5);
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n;
  const double sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(usum / n, 1.0, 0.01);
  EXPECT_NEAR(mean, 2.0, 0.005);
  EXPECT_NEAR(sigma, 0.5, 0.005);
}

}  // namespace
}  // namespace nomo
