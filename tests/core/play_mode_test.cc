#include "nomo/core/play_mode.h"

#include <gtest/gtest.h>

#include <string>

namespace nomo {
namespace {

TEST(PlayModeTest, AllWireStringsRoundTrip) {
  for (std::size_t i = 0; i < kPlayModeCount; ++i) {
    const auto mode = static_cast<PlayMode>(i);
    const auto parsed = ParsePlayMode(ToWireString(mode));
    ASSERT_TRUE(parsed.has_value()) << ToWireString(mode);
    EXPECT_EQ(*parsed, mode);
    EXPECT_EQ(PlayModeFromIndex(static_cast<long>(i)), mode);
  }
}

TEST(PlayModeTest, MixedCaseAsOnTheWire) {
  EXPECT_EQ(ParsePlayMode("corner_kick_left"), PlayMode::kCornerKickLeft);
  EXPECT_EQ(ParsePlayMode("KickOff_Right"), PlayMode::kKickOffRight);
  EXPECT_EQ(ParsePlayMode("direct_free_kick_right"), PlayMode::kDirectFreeKickRight);
  EXPECT_FALSE(ParsePlayMode("CORNER_KICK_LEFT").has_value());  // the manual's spelling is wrong
  EXPECT_FALSE(ParsePlayMode("playon").has_value());
  EXPECT_FALSE(PlayModeFromIndex(21).has_value());
  EXPECT_FALSE(PlayModeFromIndex(-1).has_value());
}

TEST(PlayModeTest, MatchesTheMonitorPlayModeList) {
  // The list the real server sends to monitors (../shared/traces/monitor_trace.txt, first message).
  const std::string list =
      "BeforeKickOff KickOff_Left KickOff_Right PlayOn KickIn_Left KickIn_Right corner_kick_left "
      "corner_kick_right goal_kick_left goal_kick_right offside_left offside_right GameOver Goal_Left "
      "Goal_Right free_kick_left free_kick_right direct_free_kick_left direct_free_kick_right pass_left pass_right";
  std::string joined;
  for (std::size_t i = 0; i < kPlayModeCount; ++i) {
    if (i) joined += ' ';
    joined += ToWireString(static_cast<PlayMode>(i));
  }
  EXPECT_EQ(joined, list);
}

}  // namespace
}  // namespace nomo
