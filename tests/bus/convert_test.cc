#include "nomo/bus/convert.h"

#include <gtest/gtest.h>

namespace nomo::bus {
namespace {

TEST(ConvertTest, ABeliefComesBackAsTheWorldItWasMadeFrom) {
  WorldState w;
  w.server_time_s = 0;  // the header's, filled by the publisher
  w.unum = 7;
  w.side = Side::kRight;
  w.game.play_mode = PlayMode::kPlayOn;
  w.game.game_time_s = 123.5;
  w.game.score_left = 2;
  w.game.score_right = 1;
  w.self.pose_in_team = Pose2(Eigen::Vector2d(-4.0, 1.5), 0.3);
  w.self.covariance = Eigen::Vector3d(0.01, 0.02, 0.003).asDiagonal();
  w.self.localized = true;
  w.self.fallen = true;
  w.self.tilt_rad = 1.2;
  w.ball.known = true;
  w.ball.position_in_team_m = {1.0, -2.0};
  w.ball.velocity_in_team_m_s = {0.5, 0.0};
  w.ball.position_covariance = Eigen::Vector2d(0.04, 0.09).asDiagonal();
  w.ball.age_s = 0.3;
  PlayerState mate;
  mate.unum = 9;
  mate.teammate = true;
  mate.position_in_team_m = {2.0, 2.0};
  mate.age_s = 0.1;
  PlayerState opp;
  opp.unum = 4;
  opp.position_in_team_m = {3.0, -1.0};
  opp.heading_in_team_rad = 3.0;
  opp.fallen = true;
  w.teammates = {mate};
  w.opponents = {opp};
  Intent i;
  i.kind = Intent::Kind::kKick;
  i.plays_ball = true;
  i.ball_target_in_team_m = {15.0, 0.0};
  AgentBelief b = MakeBelief(w, i, "NomoFC", 4, "ball", true);
  EXPECT_EQ(b.intent(), "kick");
  EXPECT_EQ(b.role(), "ball");
  EXPECT_EQ(b.score_ours(), 1u);  // the right side's
  EXPECT_TRUE(b.follows_plan());
  b.mutable_header()->set_sim_time_s(50.0);
  const WorldState back = BeliefToWorld(AgentBelief(b));
  EXPECT_DOUBLE_EQ(back.server_time_s, 50.0);
  EXPECT_EQ(back.unum, 7);
  EXPECT_EQ(back.side, Side::kRight);
  EXPECT_EQ(back.game.play_mode, PlayMode::kPlayOn);
  EXPECT_EQ(back.game.score_left, 2);
  EXPECT_EQ(back.game.score_right, 1);
  EXPECT_TRUE(back.self.pose_in_team.translation().isApprox(w.self.pose_in_team.translation()));
  EXPECT_DOUBLE_EQ(back.self.pose_in_team.heading(), 0.3);
  EXPECT_TRUE(back.self.covariance.isApprox(w.self.covariance));
  EXPECT_TRUE(back.self.fallen);
  EXPECT_TRUE(back.ball.known);
  EXPECT_TRUE(back.ball.position_covariance.isApprox(w.ball.position_covariance));
  ASSERT_EQ(back.teammates.size(), 1u);
  ASSERT_EQ(back.opponents.size(), 1u);
  EXPECT_EQ(back.opponents[0].unum, 4);
  EXPECT_TRUE(back.opponents[0].heading_in_team_rad.has_value());
  EXPECT_FALSE(back.teammates[0].heading_in_team_rad.has_value());
  EXPECT_TRUE(back.opponents[0].fallen);
}

TEST(ConvertTest, APlanRoundTripsAndIgnoresRolesOfNoPlayer) {
  CoachPlan p;
  p.situation = "attack";
  p.ball_player = 9;
  p.pass_target_m = Eigen::Vector2d(5.0, 1.0);
  p.role[9] = "ball";
  p.target_m[9] = Eigen::Vector2d(1.0, 1.0);
  p.role[4] = "marker";
  p.target_m[4] = Eigen::Vector2d(-6.0, 2.0);
  bus::TeamPlan m = PlanToMessage(p, "NomoFC");
  m.mutable_header()->set_sim_time_s(7.5);
  PlanRole* stray = m.add_roles();
  stray->set_unum(40);
  stray->set_role("spot");
  const CoachPlan back = PlanFromMessage(m);
  EXPECT_DOUBLE_EQ(back.time_s, 7.5);
  EXPECT_EQ(back.situation, "attack");
  EXPECT_EQ(back.ball_player, 9);
  ASSERT_TRUE(back.pass_target_m);
  EXPECT_TRUE(back.pass_target_m->isApprox(Eigen::Vector2d(5.0, 1.0)));
  EXPECT_EQ(back.role[4], "marker");
  ASSERT_TRUE(back.target_m[4]);
  EXPECT_FALSE(back.target_m[5]);
  bus::TeamPlan bad;
  bad.set_ball_player(99);
  EXPECT_EQ(PlanFromMessage(bad).ball_player, 0);
}

}  // namespace
}  // namespace nomo::bus
