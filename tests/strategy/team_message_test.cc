// The say codec: round trip within its steps, the server's limits, and garbage refused.
#include "nomo/strategy/team_message.h"

#include <gtest/gtest.h>

#include "nomo/core/angles.h"
#include "nomo/core/rng.h"

namespace nomo::strategy {
namespace {

TEST(TeamMessageTest, RoundTripWithinItsSteps) {
  Rng rng(3);
  for (int i = 0; i < 2000; ++i) {
    TeamMessage m;
    m.unum = 1 + i % 11;
    m.position_in_team_m = Eigen::Vector2d(rng.Uniform(-15.9, 15.9), rng.Uniform(-10.9, 10.9));
    m.heading_in_team_rad = rng.Uniform(-kPi, kPi);
    m.fallen = i % 3 == 0;
    m.plays_ball = i % 5 == 1;
    m.ball_known = i % 2 == 0;
    m.ball_in_team_m = Eigen::Vector2d(rng.Uniform(-15.9, 15.9), rng.Uniform(-10.9, 10.9));
    m.ball_age_s = rng.Uniform(0.0, 8.6);
    const std::string text = EncodeTeamMessage(m);
    ASSERT_EQ(text.size(), kTeamMessageLength);
    for (char c : text) {
      // What rcssserver3d's S-expression parser keeps whole inside an atom; no ';' (a comment at the start).
      const bool atom = c == '!' || (c >= '#' && c <= '&') || (c >= '*' && c <= '~' && c != '\\');
      ASSERT_TRUE(atom && c != ';') << "'" << c << "' in " << text;
    }
    const auto d = DecodeTeamMessage(text);
    ASSERT_TRUE(d.has_value()) << text;
    EXPECT_EQ(d->unum, m.unum);
    EXPECT_LE((d->position_in_team_m - m.position_in_team_m).cwiseAbs().maxCoeff(), 0.005 + 1e-9);
    EXPECT_LE(std::abs(AngleDifference(d->heading_in_team_rad, m.heading_in_team_rad)), kPi / 88 + 1e-9);
    EXPECT_EQ(d->fallen, m.fallen);
    EXPECT_EQ(d->plays_ball, m.plays_ball);
    EXPECT_EQ(d->ball_known, m.ball_known);
    EXPECT_LE((d->ball_in_team_m - m.ball_in_team_m).cwiseAbs().maxCoeff(), 0.005 + 1e-9);
    EXPECT_NEAR(d->ball_age_s, m.ball_age_s, 0.05 + 1e-9);
  }
}

TEST(TeamMessageTest, ValuesBeyondTheRangesAreClampedNotWrapped) {
  TeamMessage m;
  m.position_in_team_m = Eigen::Vector2d(40.0, -40.0);
  m.ball_age_s = 1000.0;
  m.unum = 99;
  const auto d = DecodeTeamMessage(EncodeTeamMessage(m));
  ASSERT_TRUE(d.has_value());
  EXPECT_DOUBLE_EQ(d->position_in_team_m.x(), 16.0);
  EXPECT_DOUBLE_EQ(d->position_in_team_m.y(), -11.0);
  EXPECT_NEAR(d->ball_age_s, 8.7, 1e-9);
  EXPECT_EQ(d->unum, 11);
}

TEST(TeamMessageTest, GarbageAndForeignMessagesAreRefused) {
  TeamMessage m;
  m.unum = 4;
  const std::string good = EncodeTeamMessage(m);
  EXPECT_FALSE(DecodeTeamMessage("").has_value());
  EXPECT_FALSE(DecodeTeamMessage("hello_from_1").has_value());          // another team's chatter
  EXPECT_FALSE(DecodeTeamMessage(good.substr(0, 12)).has_value());      // truncated
  EXPECT_FALSE(DecodeTeamMessage(good + "x").has_value());              // too long
  std::string flipped = good;
  flipped[3] = flipped[3] == 'a' ? 'b' : 'a';
  EXPECT_FALSE(DecodeTeamMessage(flipped).has_value());                 // the check fails
  std::string bad_char = good;
  bad_char[2] = ' ';
  EXPECT_FALSE(DecodeTeamMessage(bad_char).has_value());
  Rng rng(9);
  int accepted = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string s(kTeamMessageLength, '!');
    for (char& c : s) c = static_cast<char>(rng.Uniform(33.0, 127.0));
    accepted += DecodeTeamMessage(s).has_value() ? 1 : 0;
  }
  EXPECT_LT(accepted, 20000 / 92 * 2);  // about one in 92 random strings passes the check (and the ranges)
}

TEST(TeamMessageTest, TheTeamTakesTurnsOneSpeakerEveryTwoCycles) {
  for (int cycle = 0; cycle < 200; ++cycle) {
    int speakers = 0;
    for (int u = 1; u <= 11; ++u) speakers += SpeaksThisCycle(u, cycle * 0.02) ? 1 : 0;
    EXPECT_EQ(speakers, cycle % 2 == 0 ? 1 : 0) << cycle;
  }
  EXPECT_TRUE(SpeaksThisCycle(1, 0.0));
  EXPECT_TRUE(SpeaksThisCycle(2, 0.04));
  EXPECT_TRUE(SpeaksThisCycle(1, 22 * 0.04));
}

}  // namespace
}  // namespace nomo::strategy
