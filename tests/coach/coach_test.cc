#include "nomo/coach/coach.h"

#include "nomo/bus/bus.h"

#include <cmath>

#include <gtest/gtest.h>

namespace nomo::coach {
namespace {

std::unique_ptr<Coach> MakeCoach() {
  auto c = Coach::Create(NOMO_CONFIG_DIR, "NomoFC");
  EXPECT_TRUE(c) << c.error().message;
  return std::move(c).value();
}

bus::AgentBelief Belief(int unum, double t, double x, double y) {
  bus::AgentBelief b;
  b.mutable_header()->set_sim_time_s(t);
  b.mutable_header()->set_schema_version(bus::kSchemaVersion);
  b.set_team("NomoFC");
  b.set_unum(static_cast<std::uint32_t>(unum));
  b.set_side("left");
  b.set_play_mode("PlayOn");
  b.set_x_m(x);
  b.set_y_m(y);
  b.set_localized(true);
  for (int i = 0; i < 9; ++i) b.add_pose_covariance(i % 4 == 0 ? 0.01 : 0.0);
  return b;
}

void SeeBall(bus::AgentBelief& b, double x, double y, double variance, double age_s = 0.0) {
  b.set_ball_known(true);
  b.mutable_ball_m()->set_x(x);
  b.mutable_ball_m()->set_y(y);
  for (double v : {variance, 0.0, 0.0, variance}) b.add_ball_covariance(v);
  b.set_ball_age_s(age_s);
}

void SeeOpponent(bus::AgentBelief& b, int unum, double x, double y) {
  bus::SeenPlayer* p = b.add_players();
  p->set_unum(static_cast<std::uint32_t>(unum));
  p->mutable_position_m()->set_x(x);
  p->mutable_position_m()->set_y(y);
  p->set_age_s(0.0);
}

TEST(CoachTest, TheBallIsTheSightingsWeightedByTheirUncertainty) {
  auto coach = MakeCoach();
  bus::AgentBelief a = Belief(7, 10.0, 0.0, 0.0), b = Belief(9, 10.0, 2.0, 0.0);
  SeeBall(a, 1.0, 0.0, 0.01);  // sure
  SeeBall(b, 2.0, 0.0, 0.09);  // nine times less
  coach->OnBelief(a);
  coach->OnBelief(b);
  const auto fused = coach->Fuse(10.0);
  ASSERT_TRUE(fused);
  EXPECT_EQ(fused->agents, 2);
  EXPECT_NEAR(fused->world.ball.position_in_team_m.x(), 1.1, 1e-9);  // (1 * 100 + 2 * 11.1) / 111.1
  // An agent whose belief is old no longer counts.
  bus::AgentBelief late = Belief(7, 10.8, 0.0, 0.0);
  coach->OnBelief(late);
  const auto later = coach->Fuse(10.8);
  ASSERT_TRUE(later);
  EXPECT_EQ(later->agents, 1);
  EXPECT_FALSE(later->world.ball.known);  // 9's ball is too old, 7 sees none now
}

TEST(CoachTest, SightingsOfOneOpponentAreOneRobot) {
  auto coach = MakeCoach();
  bus::AgentBelief a = Belief(7, 5.0, 0.0, 0.0), b = Belief(9, 5.0, 4.0, 0.0);
  SeeOpponent(a, 5, 2.0, 1.0);
  SeeOpponent(b, 5, 2.2, 1.1);   // the same number
  SeeOpponent(a, 0, -3.0, 2.0);
  SeeOpponent(b, 0, -3.2, 2.1);  // no number, but next to it
  SeeOpponent(b, 6, 2.1, 1.0);   // near 5, but another number
  coach->OnBelief(a);
  coach->OnBelief(b);
  const auto fused = coach->Fuse(5.0);
  ASSERT_TRUE(fused);
  ASSERT_EQ(fused->world.opponents.size(), 3u);
  int with_five = 0;
  for (const PlayerState& p : fused->world.opponents) {
    if (p.unum == 5) {
      ++with_five;
      EXPECT_GT(p.position_in_team_m.x(), 2.0);
      EXPECT_LT(p.position_in_team_m.x(), 2.2);
    }
  }
  EXPECT_EQ(with_five, 1);
}

// The whole team on the field: every field player has a target, one plays the ball (the nearest),
// and when it is gone another takes the ball and nobody is planned for it.
TEST(CoachTest, ThePlanGivesEveryoneATargetAndAGonePlayersRoleToAnother) {
  auto coach = MakeCoach();
  const auto send_all = [&](double t, int skip) {
    for (int u = 1; u <= 11; ++u) {
      if (u == skip) continue;
      bus::AgentBelief b = Belief(u, t, -12.0 + 1.2 * u, u % 2 == 0 ? 2.0 : -2.0);
      SeeBall(b, 1.0, 2.0, 0.01);
      coach->OnBelief(b);
    }
  };
  send_all(20.0, 0);
  auto plan = coach->Plan(20.0);
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->agents_heard(), 11u);
  EXPECT_EQ(plan->roles_size(), 10);  // the goalie keeps its own
  EXPECT_EQ(plan->situation(), "attack");
  const int ball_player = static_cast<int>(plan->ball_player());
  EXPECT_EQ(ball_player, 10);  // at (0, 2), the nearest to (1, 2)
  // Its best action, from its place with the team's view: somewhere to send the ball.
  EXPECT_TRUE(plan->ball_action() == "shot" || plan->ball_action() == "pass" || plan->ball_action() == "dribble" ||
              plan->ball_action() == "clear")
      << plan->ball_action();
  EXPECT_TRUE(plan->has_pass_target());
  if (plan->ball_action() == "pass") {
    EXPECT_NE(plan->pass_receiver(), 0u);
  }
  // Ten minus the one gone: its role (the ball) goes to another, it gets no target.
  for (double t = 20.1; t < 21.0; t += 0.1) send_all(t, ball_player);
  plan = coach->Plan(20.9);
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->agents_heard(), 10u);
  EXPECT_EQ(plan->roles_size(), 9);
  EXPECT_NE(static_cast<int>(plan->ball_player()), ball_player);
  EXPECT_NE(plan->ball_player(), 0u);
  for (const bus::PlanRole& r : plan->roles()) EXPECT_NE(static_cast<int>(r.unum()), ball_player);
}

TEST(CoachTest, NobodyFreshIsNoPlan) {
  auto coach = MakeCoach();
  EXPECT_FALSE(coach->Plan(1.0));
  bus::AgentBelief b = Belief(5, 1.0, 0.0, 0.0);
  SeeBall(b, 1.0, 0.0, 0.01);
  coach->OnBelief(b);
  EXPECT_TRUE(coach->Plan(1.0));
  EXPECT_FALSE(coach->Plan(5.0));  // it went quiet
  bus::AgentBelief other = Belief(5, 5.0, 0.0, 0.0);
  SeeBall(other, 1.0, 0.0, 0.01);
  other.set_team("Other");
  coach->OnBelief(other);  // not our team: ignored
  EXPECT_FALSE(coach->Plan(5.0));
}

TEST(CoachTest, ABeliefWithNumbersThatAreNoneIsDropped) {
  auto coach = MakeCoach();
  bus::AgentBelief good = Belief(5, 1.0, 0.0, 0.0);
  SeeBall(good, 1.0, 0.0, 0.01);
  coach->OnBelief(good);
  bus::AgentBelief nan_ball = Belief(6, 1.0, 0.0, 0.0);
  SeeBall(nan_ball, std::nan(""), 0.0, 0.01);
  coach->OnBelief(nan_ball);
  bus::AgentBelief negative_age = Belief(7, 1.0, 0.0, 0.0);
  SeeOpponent(negative_age, 3, 1.0, 1.0);
  negative_age.mutable_players(0)->set_age_s(-1.0);
  coach->OnBelief(negative_age);
  EXPECT_EQ(coach->unusable_beliefs(), 2u);
  const auto fused = coach->Fuse(1.0);
  ASSERT_TRUE(fused);
  EXPECT_EQ(fused->agents, 1);
  EXPECT_TRUE(fused->world.ball.position_in_team_m.allFinite());
  // One agent far ahead does not move the coach's clock past the others'.
  for (int u = 2; u <= 4; ++u) coach->OnBelief(Belief(u, 1.0, 0.0, 0.0));
  coach->OnBelief(Belief(8, 4.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(coach->latest_time_s(), 1.0);
}

TEST(CoachTest, ABadConfigFolderIsAnError) {
  auto c = Coach::Create("/nonexistent", "NomoFC");
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("/nonexistent"), std::string::npos) << c.error().message;
}

}  // namespace
}  // namespace nomo::coach
