#include "nomo/simserver/hearing.h"

#include <gtest/gtest.h>

#include "nomo/core/angles.h"

namespace nomo::sim {
namespace {

TEST(HearingTest, OneMessagePerTeamEveryTwoCyclesTheSpeakerAlwaysHearsItself) {
  const std::vector<Speaker> speakers = {{1, Side::kLeft, "A", {0.0, 1.0}, "first"},
                                         {2, Side::kLeft, "A", {0.0, -1.0}, "second"},
                                         {3, Side::kRight, "B", {2.0, 0.0}, "theirs"}};
  HearingCapacity cap;
  std::vector<HeardMessage> heard;
  Hear(1, Side::kLeft, {0.0, 1.0}, speakers, 10.0, 50.0, cap, heard);
  // Its own message, then one of its team (the other teammate's) and one of the opponents'.
  ASSERT_EQ(heard.size(), 3u);
  EXPECT_TRUE(heard[0].self);
  EXPECT_EQ(heard[1].message, "second");
  EXPECT_EQ(heard[2].message, "theirs");
  // Next cycle the capacity is 1 a team: nothing but itself.
  heard.clear();
  Hear(1, Side::kLeft, {0.0, 1.0}, speakers, 10.02, 50.0, cap, heard);
  ASSERT_EQ(heard.size(), 1u);
  EXPECT_TRUE(heard[0].self);
  // The cycle after, again one a team.
  heard.clear();
  Hear(1, Side::kLeft, {0.0, 1.0}, speakers, 10.04, 50.0, cap, heard);
  EXPECT_EQ(heard.size(), 3u);
}

TEST(HearingTest, DirectionIsInTheListenersTeamFrameAndFarSpeakersAreNotHeard) {
  const std::vector<Speaker> speakers = {{7, Side::kLeft, "A", {3.0, 0.0}, "hello"}, {8, Side::kLeft, "A", {60.0, 0.0}, "far"}};
  HearingCapacity left, right;
  std::vector<HeardMessage> a, b;
  Hear(1, Side::kLeft, {0.0, 0.0}, speakers, 0.0, 50.0, left, a);
  ASSERT_EQ(a.size(), 1u);  // the one 60 m away is past the cut distance
  EXPECT_NEAR(a[0].direction_rad, 0.0, 1e-12);
  // The right team's frame is turned by 180 degrees: the same speaker is straight behind.
  Hear(2, Side::kRight, {0.0, 0.0}, speakers, 0.0, 50.0, right, b);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_NEAR(std::abs(b[0].direction_rad), kPi, 1e-12);
}

}  // namespace
}  // namespace nomo::sim
