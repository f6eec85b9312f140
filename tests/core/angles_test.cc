#include "nomo/core/angles.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace nomo {
namespace {

TEST(AnglesTest, DegreesAndRadians) {
  EXPECT_DOUBLE_EQ(DegToRad(180.0), kPi);
  EXPECT_DOUBLE_EQ(RadToDeg(kPi / 2.0), 90.0);
  EXPECT_NEAR(RadToDeg(DegToRad(-37.25)), -37.25, 1e-12);
}

TEST(AnglesTest, NormalizeIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(NormalizeAngle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(NormalizeAngle(kPi), kPi);
  EXPECT_NEAR(NormalizeAngle(-kPi), kPi, 1e-15);
  EXPECT_NEAR(NormalizeAngle(3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(NormalizeAngle(kTwoPi + 0.5), 0.5, 1e-12);
  EXPECT_NEAR(NormalizeAngle(-kTwoPi - 0.5), -0.5, 1e-12);
  for (double a = -50.0; a < 50.0; a += 0.37) {
    const double n = NormalizeAngle(a);
    EXPECT_GT(n, -kPi);
    EXPECT_LE(n, kPi);
    EXPECT_NEAR(std::remainder(n - a, kTwoPi), 0.0, 1e-9);
  }
}

TEST(AnglesTest, DifferenceTakesShortWay) {
  EXPECT_NEAR(AngleDifference(DegToRad(170.0), DegToRad(-170.0)), DegToRad(-20.0), 1e-12);
  EXPECT_NEAR(AngleDifference(DegToRad(-170.0), DegToRad(170.0)), DegToRad(20.0), 1e-12);
}

}  // namespace
// The one-turn shortcut gives remainder's result to the bit, near the turn's edges too.
TEST(AnglesTest, NormalizeAngleMatchesRemainderToTheBit) {
  const auto reference = [](double rad) {
    if (rad > -kPi && rad <= kPi) return rad;
    double w = std::remainder(rad, kTwoPi);
    if (w <= -kPi) w += kTwoPi;
    return w;
  };
  std::uint64_t state = 12345;
  for (int i = 0; i < 200000; ++i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    const double x = (static_cast<double>(state >> 11) * 0x1.0p-53 - 0.5) * 8.0 * kPi;  // (-4 pi, 4 pi)
    ASSERT_EQ(NormalizeAngle(x), reference(x)) << x;
  }
  for (double edge : {kPi, 3.0 * kPi, -kPi, -3.0 * kPi}) {
    for (double x = edge, k = 0; k < 4; ++k, x = std::nextafter(x, 10.0)) ASSERT_EQ(NormalizeAngle(x), reference(x)) << x;
    for (double x = edge, k = 0; k < 4; ++k, x = std::nextafter(x, -10.0)) ASSERT_EQ(NormalizeAngle(x), reference(x)) << x;
  }
}

}  // namespace nomo
