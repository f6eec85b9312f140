#include "nomo/field2d/world_state.h"

#include <cmath>

#include <gtest/gtest.h>

#include "nomo/core/angles.h"

namespace nomo::field2d {
namespace {

State2d Example() {
  State2d s;
  s.time_s = 12.5;
  s.ball.position_m = Eigen::Vector2d(3.0, -2.0);
  s.ball.velocity_m_s = Eigen::Vector2d(1.0, 0.5);
  s.robots.push_back(Robot2d{Side::kLeft, 9, 2, Pose2(1.0, 1.0, 0.3)});
  s.robots.push_back(Robot2d{Side::kLeft, 4, 0, Pose2(-5.0, 2.0, -1.0)});
  s.robots.push_back(Robot2d{Side::kRight, 9, 4, Pose2(6.0, 0.0, kPi)});
  return s;
}

TEST(Field2dWorldStateTest, TheRightTeamSeesTheFieldTurnedByHalfATurn) {
  const State2d s = Example();
  const WorldState right = ToWorldState(s, 2, GameState{});
  EXPECT_EQ(right.side, Side::kRight);
  EXPECT_EQ(right.unum, 9);
  // Facing -x in the world is facing the opponent goal (+x) in its team frame.
  EXPECT_NEAR(right.self.pose_in_team.heading(), 0.0, 1e-12);
  EXPECT_NEAR(right.self.pose_in_team.x(), -6.0, 1e-12);
  EXPECT_NEAR(right.ball.position_in_team_m.x(), -3.0, 1e-12);
  EXPECT_NEAR(right.ball.velocity_in_team_m_s.x(), -1.0, 1e-12);
  EXPECT_EQ(right.opponents.size(), 2u);
  EXPECT_TRUE(right.teammates.empty());
  const WorldState left = ToWorldState(s, 0, GameState{});
  EXPECT_EQ(left.teammates.size(), 1u);
  EXPECT_EQ(left.opponents.size(), 1u);
  EXPECT_NEAR(left.ball.distance_m, (s.ball.position_m - s.robots[0].pose.translation()).norm(), 1e-12);
}

TEST(Field2dWorldStateTest, ToWorldStateAndBackIsTheSameState) {
  const State2d s = Example();
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const State2d back = FromWorldState(ToWorldState(s, i, GameState{}), s.robots[i].type);
    ASSERT_EQ(back.robots.size(), s.robots.size());
    EXPECT_LT((back.ball.position_m - s.ball.position_m).norm(), 1e-12);
    EXPECT_LT((back.ball.velocity_m_s - s.ball.velocity_m_s).norm(), 1e-12);
    EXPECT_LT((back.robots[0].pose.translation() - s.robots[i].pose.translation()).norm(), 1e-12);
    EXPECT_NEAR(AngleDifference(back.robots[0].pose.heading(), s.robots[i].pose.heading()), 0.0, 1e-12);
    EXPECT_EQ(back.robots[0].type, s.robots[i].type);
    // Every other robot is there, at its place, on its side.
    for (const Robot2d& r : s.robots) {
      bool found = false;
      for (const Robot2d& b : back.robots) {
        found |= b.side == r.side && b.unum == r.unum && (b.pose.translation() - r.pose.translation()).norm() < 1e-12;
      }
      EXPECT_TRUE(found) << r.unum;
    }
  }
}

// With the observation model: errors of about its sigmas, the same for the same seed.
TEST(Field2dWorldStateTest, ObservedWithNoiseTheErrorsHaveTheModelsSpread) {
  const State2d s = Example();
  ObservationModel noise;
  noise.self_sigma_m = 0.02;
  noise.ball_sigma_m = 0.01;
  noise.ball_sigma_per_m = 0.01;
  const WorldState exact = ToWorldState(s, 0, GameState{});
  const double ball_range = (exact.ball.position_in_team_m - exact.self.pose_in_team.translation()).norm();
  double self_sq = 0.0, ball_sq = 0.0, opp_sq = 0.0;
  constexpr int kDraws = 3000;
  Rng rng(11);
  for (int i = 0; i < kDraws; ++i) {
    const WorldState w = ToWorldState(s, 0, GameState{}, noise, rng);
    self_sq += (w.self.pose_in_team.translation() - exact.self.pose_in_team.translation()).squaredNorm();
    ball_sq += (w.ball.position_in_team_m - exact.ball.position_in_team_m).squaredNorm();
    opp_sq += (w.opponents.at(0).position_in_team_m - exact.opponents.at(0).position_in_team_m).squaredNorm();
  }
  // Per axis: the squared error of both axes over 2.
  EXPECT_NEAR(std::sqrt(self_sq / kDraws / 2), 0.02, 0.002);
  EXPECT_NEAR(std::sqrt(ball_sq / kDraws / 2), 0.01 + 0.01 * ball_range, 0.1 * (0.01 + 0.01 * ball_range));
  const double opp_range = (exact.opponents.at(0).position_in_team_m - exact.self.pose_in_team.translation()).norm();
  EXPECT_NEAR(std::sqrt(opp_sq / kDraws / 2), noise.player_sigma_m + noise.player_sigma_per_m * opp_range,
              0.1 * (noise.player_sigma_m + noise.player_sigma_per_m * opp_range));
  Rng a(5), b(5);
  EXPECT_EQ(ToWorldState(s, 0, GameState{}, noise, a).ball.position_in_team_m, ToWorldState(s, 0, GameState{}, noise, b).ball.position_in_team_m);
}

}  // namespace
}  // namespace nomo::field2d
