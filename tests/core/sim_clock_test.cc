#include "nomo/core/sim_clock.h"

#include <gtest/gtest.h>

namespace nomo {
namespace {

TEST(SimClockTest, CountsCyclesWithoutDrift) {
  SimClock clock;
  for (int i = 0; i < 30000; ++i) clock.Advance();  // 10 minutes of cycles
  EXPECT_EQ(clock.cycle(), 30000);
  EXPECT_DOUBLE_EQ(clock.seconds(), 600.0);
}

TEST(SimClockTest, FromServerTimestamp) {
  EXPECT_EQ(SimClock::FromSeconds(312.66).cycle(), 15633);  // printed with 2 decimals: nearest cycle
  EXPECT_EQ(SimClock::FromSeconds(0.0).cycle(), 0);
  const SimClock a(100), b(250);
  EXPECT_DOUBLE_EQ(b.SecondsSince(a), 3.0);
  EXPECT_LT(a, b);
}

}  // namespace
}  // namespace nomo
