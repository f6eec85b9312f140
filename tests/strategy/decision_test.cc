// Decisions as a pure function of the world state: formation spots, the goalie, play modes.
#include "nomo/strategy/decision.h"

#include <cmath>

#include <gtest/gtest.h>

#include "strategy_fixture.h"

#include "nomo/core/angles.h"

namespace nomo::strategy {
namespace {

class DecisionTest : public testing::StrategyFixture {
 protected:

  WorldState World(int unum, const Pose2& me, const Eigen::Vector2d& ball, PlayMode mode = PlayMode::kPlayOn) const {
    WorldState w;
    w.unum = unum;
    w.side = Side::kLeft;
    w.game.play_mode = mode;
    w.self.pose_in_team = me;
    w.self.localized = true;
    w.ball.known = true;
    w.ball.age_s = 0.0;
    w.ball.position_in_team_m = ball;
    return w;
  }

  DecisionContext Context(StrategyKind kind = StrategyKind::kSimple) const { return {field_, team_, limits_, kind}; }

};

TEST_F(DecisionTest, TeamFileIsLegal) {
  // At most 7 of a type, at most 9 in two types, at least 3 types (the server's composition rules).
  std::array<int, 5> count{};
  for (int u = 1; u <= kMaxUniformNumber; ++u) ++count[static_cast<std::size_t>(team_.players[static_cast<std::size_t>(u)].robot_type)];
  int types = 0;
  for (int c : count) {
    EXPECT_LE(c, 7);
    types += c > 0 ? 1 : 0;
  }
  for (std::size_t a = 0; a < 5; ++a) {
    for (std::size_t b = a + 1; b < 5; ++b) EXPECT_LE(count[a] + count[b], 9);
  }
  EXPECT_GE(types, 3);
  for (int u = 1; u <= kMaxUniformNumber; ++u) {
    const Eigen::Vector2d k = team_.players[static_cast<std::size_t>(u)].kickoff_m;
    EXPECT_LT(k.x(), -0.4) << u;  // own half, clear of the halfway line's push-back
  }
}

TEST_F(DecisionTest, FormationSpotsStayOutOfTheOwnPenaltyAreaWhereverTheBallIs) {
  for (int u = 2; u <= kMaxUniformNumber; ++u) {
    for (double bx = -15; bx <= 15; bx += 1.5) {
      for (double by = -10; by <= 10; by += 2.5) {
        const Eigen::Vector2d s = FormationSpot(team_, field_, u, {bx, by});
        EXPECT_FALSE(field_.InPenaltyArea(Side::kLeft, s)) << u << " ball " << bx << "," << by;
        EXPECT_FALSE(field_.InPenaltyArea(Side::kRight, s)) << u;
        EXPECT_TRUE(field_.InsideField(s)) << u;
      }
    }
  }
  // The formation follows the ball.
  EXPECT_GT(FormationSpot(team_, field_, 7, {8, 0}).x(), FormationSpot(team_, field_, 7, {-8, 0}).x() + 4.0);
}

TEST_F(DecisionTest, TheNearestPlayerAttacksTheBallTheOthersHoldTheFormation) {
  WorldState near = World(9, Pose2(1.0, 0.0, 0.0), {2.0, 0.0});
  PlayerState far;
  far.unum = 7;
  far.teammate = true;
  far.position_in_team_m = {-6.0, 0.0};
  far.age_s = 0.5;
  near.teammates.push_back(far);
  EXPECT_EQ(Decide(near, Context()).kind, Intent::Kind::kDribble);

  WorldState behind = World(7, Pose2(-6.0, 0.0, 0.0), {2.0, 0.0});
  PlayerState closer;
  closer.unum = 9;
  closer.teammate = true;
  closer.position_in_team_m = {1.0, 0.0};
  closer.heading_in_team_rad = 0.0;
  closer.age_s = 0.5;
  behind.teammates.push_back(closer);
  const Intent hold = Decide(behind, Context());
  EXPECT_EQ(hold.kind, Intent::Kind::kGoTo);
  EXPECT_TRUE(hold.target_in_team.translation().isApprox(FormationSpot(team_, field_, 7, {2.0, 0.0})));
}

TEST_F(DecisionTest, CloseToTheGoalItKicksAtIt) {
  const Intent i = Decide(World(9, Pose2(10.0, 1.0, 0.0), {11.5, 1.0}), Context());
  EXPECT_EQ(i.kind, Intent::Kind::kKick);
  EXPECT_DOUBLE_EQ(i.ball_target_in_team_m.x(), field_.HalfLength());
  EXPECT_LT(std::abs(i.ball_target_in_team_m.y()), field_.goal_width_m / 2.0);
}

TEST_F(DecisionTest, TheGoalieGuardsAndClears) {
  const Intent guard = Decide(World(1, Pose2(-14.2, 0.0, 0.0), {0.0, 5.0}), Context());
  EXPECT_EQ(guard.kind, Intent::Kind::kGoTo);
  EXPECT_LT(guard.target_in_team.x(), -13.5);
  EXPECT_GT(guard.target_in_team.y(), 0.0);  // towards the ball's side
  EXPECT_LT(guard.target_in_team.y(), field_.goal_width_m / 2.0);
  const Intent clear = Decide(World(1, Pose2(-14.0, 0.0, 0.0), {-13.6, -0.5}), Context());
  EXPECT_EQ(clear.kind, Intent::Kind::kKick);
  EXPECT_GT(clear.ball_target_in_team_m.x(), -5.0);  // away from the goal
}

TEST_F(DecisionTest, KickOffTargetHoldLineAndTouchLineMarginComeFromTheTeamFile) {
  team_.kickoff_kick_target_m = Eigen::Vector2d(6.0, 2.0);
  team_.kickoff_max_x_m = -1.5;
  team_.touch_line_margin_m = 2.0;
  const Intent taker = Decide(World(team_.kickoff_taker, Pose2(-0.5, 0.0, 0.0), {0.0, 0.0}, PlayMode::kKickOffLeft), Context());
  ASSERT_EQ(taker.kind, Intent::Kind::kKick);
  EXPECT_DOUBLE_EQ(taker.ball_target_in_team_m.x(), 6.0);
  EXPECT_DOUBLE_EQ(taker.ball_target_in_team_m.y(), 2.0);
  for (int unum = 2; unum <= 11; ++unum) {
    if (unum == team_.kickoff_taker) continue;
    const Intent i = Decide(World(unum, Pose2(-3.0, 0.0, 0.0), {0.0, 0.0}, PlayMode::kKickOffLeft), Context());
    ASSERT_EQ(i.kind, Intent::Kind::kGoTo);
    EXPECT_LE(i.target_in_team.x(), -1.5) << unum;
  }
  for (double y : {-9.9, 9.9}) {
    const Eigen::Vector2d spot = FormationSpot(team_, field_, 7, Eigen::Vector2d(0.0, y * 3.0));
    EXPECT_LE(std::abs(spot.y()), field_.HalfWidth() - 2.0 + 1e-9);
  }
}

TEST_F(DecisionTest, TheGoalieAsksForPassModeToClearUnderPressureOnly) {
  // A still ball at the goalie's feet in its area, an opponent 1.8 m from the ball: pass mode.
  WorldState w = World(1, Pose2(Eigen::Vector2d(-13.8, 0.5), 0.0), Eigen::Vector2d(-13.5, 0.6));
  PlayerState opp;
  opp.position_in_team_m = Eigen::Vector2d(-11.8, 1.2);
  opp.age_s = 0.1;
  w.opponents.push_back(opp);
  Intent i = Decide(w, Context());
  EXPECT_EQ(i.kind, Intent::Kind::kKick);
  EXPECT_TRUE(i.request_pass_mode);
  // Nobody near: just the clearance.
  w.opponents[0].position_in_team_m = Eigen::Vector2d(-8.0, 1.2);
  EXPECT_FALSE(Decide(w, Context()).request_pass_mode);
  // Already within the rule's 1 m: the referee would refuse, so it is not asked.
  w.opponents[0].position_in_team_m = Eigen::Vector2d(-13.0, 1.0);
  EXPECT_FALSE(Decide(w, Context()).request_pass_mode);
  // A rolling ball, or switched off in the team file: no.
  w.opponents[0].position_in_team_m = Eigen::Vector2d(-11.8, 1.2);
  w.ball.velocity_in_team_m_s = Eigen::Vector2d(0.3, 0.0);
  EXPECT_FALSE(Decide(w, Context()).request_pass_mode);
  w.ball.velocity_in_team_m_s = Eigen::Vector2d::Zero();
  team_.pass_mode = false;
  EXPECT_FALSE(Decide(w, Context()).request_pass_mode);
}

TEST_F(DecisionTest, TheirPassModeIsKeptClearOfLikeASetPiece) {
  const Eigen::Vector2d ball(3.0, 1.0);
  const WorldState w = World(9, Pose2(Eigen::Vector2d(2.5, 1.0), 0.0), ball, PlayMode::kPassRight);
  const Intent i = Decide(w, Context());
  ASSERT_EQ(i.kind, Intent::Kind::kGoTo);
  EXPECT_GE((i.target_in_team.translation() - ball).norm(), team_.set_piece_distance_m - 1e-9);
}

TEST_F(DecisionTest, TheGoaliesSpotAndClearanceComeFromTheTeamFile) {
  // The shipped numbers, then changed ones: the decision follows [strategy] of team.toml.
  const Intent guard = Decide(World(1, Pose2(-14.2, 0.0, 0.0), {0.0, 2.0}), Context());
  EXPECT_NEAR(guard.target_in_team.x(), -field_.HalfLength() + team_.goalie_line_offset_m, 1e-9);
  EXPECT_NEAR(guard.target_in_team.y(), 2.0 * team_.goalie_follow_fraction, 1e-9);
  team_.goalie_line_offset_m = 1.5;
  team_.goalie_follow_fraction = 0.1;
  team_.goalie_clear_y_m = 3.0;
  const Intent moved = Decide(World(1, Pose2(-14.2, 0.0, 0.0), {0.0, 2.0}), Context());
  EXPECT_NEAR(moved.target_in_team.x(), -field_.HalfLength() + 1.5, 1e-9);
  EXPECT_NEAR(moved.target_in_team.y(), 0.2, 1e-9);
  const Intent clear = Decide(World(1, Pose2(-14.0, 0.0, 0.0), {-13.6, -0.5}), Context());
  EXPECT_NEAR(clear.ball_target_in_team_m.y(), -3.0, 1e-9);
}

TEST_F(DecisionTest, ATeamMateMustBeClearlyFasterToTakeTheBallOver) {
  // Two players at the same distance from the ball: within the hysteresis, the one deciding keeps it.
  WorldState w = World(9, Pose2(-2.0, 0.0, 0.0), {0.0, 0.0});
  PlayerState mate;
  mate.unum = 7;
  mate.position_in_team_m = Eigen::Vector2d(-1.9, 0.0);  // 0.1 m closer: 0.33 s at 0.3 m/s
  mate.heading_in_team_rad = 0.0;
  mate.age_s = 0.0;
  w.teammates.push_back(mate);
  auto goes_for_ball = [&] {
    const Intent::Kind k = Decide(w, Context()).kind;
    return k == Intent::Kind::kKick || k == Intent::Kind::kDribble;
  };
  team_.chase_hysteresis_s = 1.0;
  EXPECT_TRUE(goes_for_ball());
  team_.chase_hysteresis_s = 0.0;
  EXPECT_FALSE(goes_for_ball());  // leaves it to the faster team-mate
}

TEST_F(DecisionTest, PlayModesAreRespected) {
  // Before the kick-off and in goal pauses: stand (the agent beams).
  EXPECT_EQ(Decide(World(9, Pose2(-3, 0, 0), {0, 0}, PlayMode::kBeforeKickOff), Context()).kind, Intent::Kind::kStand);
  EXPECT_EQ(Decide(World(9, Pose2(-3, 0, 0), {0, 0}, PlayMode::kGoalRight), Context()).kind, Intent::Kind::kStand);
  // Our kick-off: the taker kicks, the others stay in the own half.
  EXPECT_EQ(Decide(World(team_.kickoff_taker, Pose2(-0.5, 0, 0), {0, 0}, PlayMode::kKickOffLeft), Context()).kind, Intent::Kind::kKick);
  const Intent other = Decide(World(9, Pose2(-3, 4, 0), {0, 0}, PlayMode::kKickOffLeft), Context());
  EXPECT_EQ(other.kind, Intent::Kind::kGoTo);
  EXPECT_LE(other.target_in_team.x(), -0.3);
  // Their set pieces, for both strategies: keep the distance.
  for (StrategyKind k : {StrategyKind::kSimple, StrategyKind::kChase}) {
    for (PlayMode m : {PlayMode::kKickInRight, PlayMode::kCornerKickRight, PlayMode::kFreeKickRight, PlayMode::kKickOffRight}) {
      const Intent i = Decide(World(9, Pose2(4.5, 1.0, 0.0), {5.0, 1.0}, m), Context(k));
      ASSERT_EQ(i.kind, Intent::Kind::kGoTo) << static_cast<int>(m);
      EXPECT_GE((i.target_in_team.translation() - Eigen::Vector2d(5.0, 1.0)).norm(), team_.set_piece_distance_m - 1e-9);
    }
  }
  // Our set piece: the nearest goes to the ball.
  EXPECT_NE(Decide(World(9, Pose2(4.0, 1.0, 0.0), {5.0, 1.0}, PlayMode::kKickInLeft), Context()).kind, Intent::Kind::kGoTo);
  // The right team's modes mirror.
  WorldState right = World(9, Pose2(-0.5, 0, 0), {0, 0}, PlayMode::kKickOffRight);
  right.side = Side::kRight;
  right.unum = team_.kickoff_taker;
  EXPECT_EQ(Decide(right, Context()).kind, Intent::Kind::kKick);
}

TEST_F(DecisionTest, LostOrBlindItStandsAndLooksAround) {
  WorldState w = World(9, Pose2(0, 0, 0), {2, 0});
  w.self.lost = true;
  const Intent i = Decide(w, Context());
  EXPECT_EQ(i.kind, Intent::Kind::kStand);
  EXPECT_FALSE(i.watch_ball);
}

TEST_F(DecisionTest, TheChaseBaselineAlwaysGoesForTheBall) {
  for (int u : {1, 4, 11}) {
    const Intent i = Decide(World(u, Pose2(-10, 0, 0), {6, -3}), Context(StrategyKind::kChase));
    EXPECT_EQ(i.kind, Intent::Kind::kDribble) << u;
  }
}

TEST_F(DecisionTest, TimeToReachCountsTurning) {
  EXPECT_NEAR(TimeToReach(Pose2(0, 0, 0), {3, 0}, 0.3, 0.5), 10.0, 1e-9);
  EXPECT_NEAR(TimeToReach(Pose2(0, 0, kPi), {3, 0}, 0.3, 0.5), 10.0 + kPi / 0.5, 1e-9);
}

TEST(TeamConfig, TheShippedTeamLoadsItsKickOffAndBeamSettings) {
  auto t = LoadTeamConfig(std::string(NOMO_CONFIG_DIR) + "/team.toml");
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_EQ(t->kickoff_taker, 10);
  EXPECT_DOUBLE_EQ(t->taker_behind_ball_m, 0.5);
  EXPECT_DOUBLE_EQ(t->taker_hands_off_s, 20.0);
  EXPECT_DOUBLE_EQ(t->hands_off_release_m, 0.4);
  EXPECT_DOUBLE_EQ(t->rebeam_interval_s, 2.0);
}

TEST(TeamConfig, ABeamIntervalOfZeroIsRefusedByName) {
  const std::string path = ::testing::TempDir() + "/bad_beam_team.toml";
  std::string text;
  {
    std::FILE* in = std::fopen((std::string(NOMO_CONFIG_DIR) + "/team.toml").c_str(), "r");
    ASSERT_NE(in, nullptr);
    for (int c; (c = std::fgetc(in)) != EOF;) text.push_back(static_cast<char>(c));
    std::fclose(in);
  }
  const std::string key = "rebeam_interval_s = 2.0";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "rebeam_interval_s = 0");
  std::FILE* out = std::fopen(path.c_str(), "w");
  std::fputs(text.c_str(), out);
  std::fclose(out);
  auto t = LoadTeamConfig(path);
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("rebeam_interval_s"), std::string::npos) << t.error().message;
}

TEST(TeamConfig, BadFilesNameThePlace) {
  const std::string path = ::testing::TempDir() + "/bad_team.toml";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fputs("name = \"X\"\n[shift]\nshift_x = 3\nshift_y = 0.1\nmin_x = -13\npenalty_area_margin_m = 0.3\n"
               "[strategy]\nkick_range_m = 4\ngoalie_clear_distance_m = 2\nset_piece_distance_m = 2\nkickoff_taker = 10\n"
               "[[player]]\nunum = 1\ntype = 9\nhome = [0, 0]\nkickoff = [1, 0]\n", f);
    std::fclose(f);
  }
  auto t = LoadTeamConfig(path);
  ASSERT_FALSE(t);
  const std::string& m = t.error().message;
  EXPECT_NE(m.find("bad_team.toml:3"), std::string::npos) << m;     // shift_x out of range
  EXPECT_NE(m.find("type"), std::string::npos) << m;
  EXPECT_NE(m.find("own half"), std::string::npos) << m;
  EXPECT_NE(m.find("unum = 2"), std::string::npos) << m;            // missing players
}

}  // namespace
}  // namespace nomo::strategy
