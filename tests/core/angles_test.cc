#include "nomo/core/angles.h"

#include <gtest/gtest.h>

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
}  // namespace nomo
