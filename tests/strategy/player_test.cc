// The per-player rules that carry memory between cycles: beams, the kick-off taker's hands-off and
// the challenge behaviours.
#include "nomo/strategy/player.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "nomo/strategy/team_message.h"
#include "strategy_fixture.h"

namespace nomo::strategy {
namespace {

class PlayerTest : public testing::StrategyFixture {
 protected:
  void SetUp() override {
    StrategyFixture::SetUp();
    limits_.kick_spot_left_m = -0.05;
  }
  WorldState World(int unum, PlayMode mode, double t_s) const {
    WorldState w;
    w.server_time_s = t_s;
    w.unum = unum;
    w.side = Side::kLeft;
    w.game.play_mode = mode;
    w.self.pose_in_team = Pose2(-5.0, 0.0, 0.0);
    w.self.localized = true;
    w.ball.known = true;
    w.ball.age_s = 0.0;
    return w;
  }
  PlayerContext Context(Behavior b = Behavior::kPlay, MotionStatus motion = {}) const {
    return {{field_, team_, limits_, StrategyKind::kSimple}, b, motion};
  }

  PlayerMemory memory_;
};

TEST_F(PlayerTest, BeamsOnEnteringBeforeKickOffThenEveryRebeamInterval) {
  // No side yet (the server has not named our uniform): no beam.
  EXPECT_FALSE(PlayerIntent(World(0, PlayMode::kBeforeKickOff, 1.0), Context(), memory_).beam_in_team);
  const Intent first = PlayerIntent(World(4, PlayMode::kBeforeKickOff, 1.02), Context(), memory_);
  ASSERT_TRUE(first.beam_in_team);
  EXPECT_LT((first.beam_in_team->translation() - KickOffPose(team_, 4).translation()).norm(), 1e-12);
  EXPECT_FALSE(PlayerIntent(World(4, PlayMode::kBeforeKickOff, 1.04), Context(), memory_).beam_in_team);
  EXPECT_FALSE(PlayerIntent(World(4, PlayMode::kBeforeKickOff, 1.02 + team_.rebeam_interval_s - 0.02), Context(), memory_).beam_in_team);
  EXPECT_TRUE(PlayerIntent(World(4, PlayMode::kBeforeKickOff, 1.02 + team_.rebeam_interval_s), Context(), memory_).beam_in_team);
  // Never in play; at once on entering a goal pause.
  EXPECT_FALSE(PlayerIntent(World(4, PlayMode::kPlayOn, 5.0), Context(), memory_).beam_in_team);
  EXPECT_TRUE(PlayerIntent(World(4, PlayMode::kGoalRight, 5.02), Context(), memory_).beam_in_team);
  EXPECT_EQ(memory_.beams, 3);
}

TEST_F(PlayerTest, TheKickOffTakerIsBeamedBehindTheBall) {
  const Intent i = PlayerIntent(World(team_.kickoff_taker, PlayMode::kBeforeKickOff, 1.0), Context(), memory_);
  ASSERT_TRUE(i.beam_in_team);
  EXPECT_DOUBLE_EQ(i.beam_in_team->x(), std::min(-team_.taker_behind_ball_m, team_.kickoff_beam_max_x_m));
  EXPECT_DOUBLE_EQ(i.beam_in_team->y(), -limits_.kick_spot_left_m);
  // The kick challenge lines up the same way whatever its number.
  PlayerMemory m;
  const Intent k = PlayerIntent(World(3, PlayMode::kBeforeKickOff, 1.0), Context(Behavior::kKick), m);
  ASSERT_TRUE(k.beam_in_team);
  EXPECT_DOUBLE_EQ(k.beam_in_team->x(), std::min(-team_.taker_behind_ball_m, team_.kickoff_beam_max_x_m));
}

TEST_F(PlayerTest, AfterItsKickOffKickTheTakerKeepsOffTheBallUntilSomeoneElseWasThere) {
  WorldState w = World(team_.kickoff_taker, PlayMode::kKickOffLeft, 10.0);
  w.self.pose_in_team = Pose2(-0.5, 0.0, 0.0);
  MotionStatus kicking;
  kicking.kicking = true;
  (void)PlayerIntent(w, Context(Behavior::kPlay, kicking), memory_);  // the kick runs in our kick-off
  w.game.play_mode = PlayMode::kPlayOn;
  w.server_time_s = 11.0;
  w.ball.position_in_team_m = Eigen::Vector2d(2.0, 0.0);
  // The taker is the nearest to the ball, but keeps off it.
  const Intent off = PlayerIntent(w, Context(), memory_);
  EXPECT_NE(off.kind, Intent::Kind::kKick);
  EXPECT_NE(off.kind, Intent::Kind::kDribble);
  // An opponent seen at the ball releases it.
  PlayerState opp;
  opp.position_in_team_m = Eigen::Vector2d(2.2, 0.1);
  opp.age_s = 0.1;
  w.opponents.push_back(opp);
  w.server_time_s = 11.02;
  const Intent on = PlayerIntent(w, Context(), memory_);
  EXPECT_TRUE(on.kind == Intent::Kind::kKick || on.kind == Intent::Kind::kDribble) << static_cast<int>(on.kind);
  // Without anyone there, the hands-off ends after taker_hands_off_s.
  PlayerMemory m;
  w.opponents.clear();
  w.game.play_mode = PlayMode::kKickOffLeft;
  w.server_time_s = 20.0;
  (void)PlayerIntent(w, Context(Behavior::kPlay, kicking), m);
  w.game.play_mode = PlayMode::kPlayOn;
  w.server_time_s = 20.0 + team_.taker_hands_off_s - 0.1;
  EXPECT_NE(PlayerIntent(w, Context(), m).kind, Intent::Kind::kDribble);
  w.server_time_s = 20.0 + team_.taker_hands_off_s + 0.1;
  const Intent later = PlayerIntent(w, Context(), m);
  EXPECT_TRUE(later.kind == Intent::Kind::kKick || later.kind == Intent::Kind::kDribble);
}

TEST_F(PlayerTest, ChallengeBehaviours) {
  // Walk-forward: only once the game runs.
  EXPECT_EQ(PlayerIntent(World(9, PlayMode::kBeforeKickOff, 1.0), Context(Behavior::kWalkForward), memory_).kind, Intent::Kind::kStand);
  EXPECT_EQ(PlayerIntent(World(9, PlayMode::kKickOffLeft, 2.0), Context(Behavior::kWalkForward), memory_).kind, Intent::Kind::kWalkForward);
  EXPECT_EQ(PlayerIntent(World(9, PlayMode::kGameOver, 3.0), Context(Behavior::kWalkForward), memory_).kind, Intent::Kind::kStand);
  // Kick: one kick at the goal, then stand.
  MotionStatus none, during, after;
  during.kicking = true;
  during.kicks_started = after.kicks_started = 1;
  const Intent kick = PlayerIntent(World(3, PlayMode::kKickOffLeft, 2.0), Context(Behavior::kKick, none), memory_);
  EXPECT_EQ(kick.kind, Intent::Kind::kKick);
  EXPECT_DOUBLE_EQ(kick.ball_target_in_team_m.x(), field_.HalfLength());
  EXPECT_EQ(PlayerIntent(World(3, PlayMode::kPlayOn, 2.5), Context(Behavior::kKick, during), memory_).kind, Intent::Kind::kKick);
  EXPECT_EQ(PlayerIntent(World(3, PlayMode::kPlayOn, 3.5), Context(Behavior::kKick, after), memory_).kind, Intent::Kind::kStand);
  // Stand: always.
  EXPECT_EQ(PlayerIntent(World(3, PlayMode::kPlayOn, 4.0), Context(Behavior::kStand), memory_).kind, Intent::Kind::kStand);
}

// In its turn (number u in the even cycles c with (c / 2) mod 11 = u - 1) a localised player says
// where it and the ball are; out of turn, lost, or on the chase baseline it keeps quiet.
TEST_F(PlayerTest, SaysItsTeamMessageInItsTurn) {
  const double turn_of_4 = 2 * 3 * 0.02;  // cycle 6
  WorldState w = World(4, PlayMode::kPlayOn, turn_of_4);
  w.ball.position_in_team_m = Eigen::Vector2d(1.0, 2.0);
  const Intent said = PlayerIntent(w, Context(), memory_);
  ASSERT_TRUE(said.say.has_value());
  const auto m = DecodeTeamMessage(*said.say);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->unum, 4);
  EXPECT_LT((m->position_in_team_m - Eigen::Vector2d(-5.0, 0.0)).norm(), 0.01);
  EXPECT_LT((m->ball_in_team_m - Eigen::Vector2d(1.0, 2.0)).norm(), 0.01);
  EXPECT_FALSE(PlayerIntent(World(4, PlayMode::kPlayOn, turn_of_4 + 0.02), Context(), memory_).say);  // odd cycle
  EXPECT_FALSE(PlayerIntent(World(5, PlayMode::kPlayOn, turn_of_4), Context(), memory_).say);         // not its turn
  w.self.lost = true;
  EXPECT_FALSE(PlayerIntent(w, Context(), memory_).say);
  w.self.lost = false;
  PlayerContext chase = Context();
  chase.decision.kind = StrategyKind::kChase;
  EXPECT_FALSE(PlayerIntent(w, chase, memory_).say);
}

TEST(PlayerNames, BehavioursAndStrategiesParseOrNameTheChoices) {
  EXPECT_EQ(*ParseBehavior("walk-forward"), Behavior::kWalkForward);
  EXPECT_EQ(*ParseStrategy("chase"), StrategyKind::kChase);
  const auto bad = ParseBehavior("dance");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("play, stand, walk-forward, kick"), std::string::npos);
}

}  // namespace
}  // namespace nomo::strategy
