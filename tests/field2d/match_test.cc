#include "nomo/field2d/match.h"

#include <gtest/gtest.h>

#include <cmath>

#include "nomo/core/angles.h"

namespace nomo::field2d {
namespace {

// Every robot of the team walks at the ball and, within reach, kicks it at the opponent goal.
Policy Chase(Side side, double kick_m_s = 5.0) {
  return [side, kick_m_s](const State2d& s, const GameState&, std::vector<Command2d>& out) {
    const Eigen::Vector2d goal(side == Side::kLeft ? 15.0 : -15.0, 0.0);
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      const Robot2d& r = s.robots[i];
      if (r.side != side) continue;
      const Eigen::Vector2d d = s.ball.position_m - r.pose.translation();
      Command2d& c = out[i];
      c.turn_rad_s = 3.0 * AngleDifference(std::atan2(d.y(), d.x()), r.pose.heading());
      c.forward_m_s = 1.0;
      if (d.norm() < 0.3) c.kick_velocity_m_s = (goal - s.ball.position_m).normalized() * kick_m_s;
    }
  };
}

class Match2dTest : public ::testing::Test {
 protected:
  Match2dTest()
      : field_(*LoadFieldGeometry(std::string(NOMO_CONFIG_DIR) + "/field.toml")),
        model_(*LoadField2dModel(std::string(NOMO_CONFIG_DIR) + "/field2d.toml")),
        rules_(*LoadRules(std::string(NOMO_CONFIG_DIR) + "/rules.toml")) {
    for (int k = 0; k < 3; ++k) {
      kick_off_.robots.push_back(Robot2d{Side::kLeft, k + 1, k, Pose2(-2.0 - 3.0 * k, 1.0 - k, 0.0)});
      kick_off_.robots.push_back(Robot2d{Side::kRight, k + 1, k, Pose2(2.0 + 3.0 * k, -1.0 + k, kPi)});
    }
  }
  FieldGeometry field_;
  Field2dModel model_;
  Rules rules_;
  State2d kick_off_;
};

TEST_F(Match2dTest, AWholeGameOfTheChaseBaselinePlaysToGameOverTheSameEachTime) {
  Match2d a(field_, model_, rules_, kick_off_);
  auto ra = a.Play(Chase(Side::kLeft), Chase(Side::kRight));
  ASSERT_TRUE(ra.ok()) << ra.error().message;
  EXPECT_EQ(a.game().play_mode, PlayMode::kGameOver);
  EXPECT_NEAR(ra->game_time_s, 2.0 * rules_.half_time_s, 0.03);
  EXPECT_GT(ra->score_left + ra->score_right + ra->kick_ins + ra->corners + ra->goal_kicks, 0);  // the ball went somewhere
  Match2d b(field_, model_, rules_, kick_off_);
  auto rb = b.Play(Chase(Side::kLeft), Chase(Side::kRight));
  ASSERT_TRUE(rb.ok());
  EXPECT_EQ(ra->score_left, rb->score_left);
  EXPECT_EQ(ra->score_right, rb->score_right);
  EXPECT_EQ(ra->kick_ins, rb->kick_ins);
}

TEST_F(Match2dTest, AGoalScoresPausesAndTheTeamThatConcededKicksOff) {
  Match2d m(field_, model_, rules_, kick_off_);
  State2d s = kick_off_;
  s.ball = Ball2d{Eigen::Vector2d(13.0, 0.2), Eigen::Vector2d(5.0, 0.0)};
  m.SetState(s, PlayMode::kPlayOn);
  int steps = 0;
  while (m.game().play_mode == PlayMode::kPlayOn && steps++ < 200) ASSERT_TRUE(m.Step({}, {}).ok());
  EXPECT_EQ(m.game().play_mode, PlayMode::kGoalLeft);
  EXPECT_EQ(m.game().score_left, 1);
  for (int n = 0; n < static_cast<int>(rules_.goal_pause_s / 0.02) + 2; ++n) ASSERT_TRUE(m.Step({}, {}).ok());
  EXPECT_EQ(m.game().play_mode, PlayMode::kKickOffRight);
  EXPECT_LT(m.state().ball.position_m.norm(), 1e-9);
  EXPECT_LT((m.state().robots[0].pose.translation() - kick_off_.robots[0].pose.translation()).norm(), 1e-6);
  EXPECT_EQ(m.game().score_left, 1);  // counted once
}

TEST_F(Match2dTest, OverTheTouchLineIsAKickInForTheOtherTeamWithItsOpponentsKeptOff) {
  Match2d m(field_, model_, rules_, kick_off_);
  State2d s = kick_off_;
  // Left 1 kicks the ball out over the touch line; right 1 stands near where it goes out.
  s.robots[0].pose = Pose2(0.0, 9.7 - 0.195, kPi / 2);  // the ball just within its kick reach
  s.robots[1].pose = Pose2(0.5, 9.8, 0.0);
  s.ball = Ball2d{Eigen::Vector2d(0.0, 9.7), Eigen::Vector2d::Zero()};
  m.SetState(s, PlayMode::kPlayOn);
  const Policy kick_up = [](const State2d&, const GameState&, std::vector<Command2d>& c) { c[0].kick_velocity_m_s = Eigen::Vector2d(0.0, 3.0); };
  int steps = 0;
  while (m.game().play_mode == PlayMode::kPlayOn && steps++ < 200) ASSERT_TRUE(m.Step(kick_up, {}).ok());
  EXPECT_EQ(m.game().play_mode, PlayMode::kKickInRight);
  const State2d after = m.state();
  EXPECT_NEAR(after.ball.position_m.y(), field_.HalfWidth() - model_.ball.radius_m, 1e-6);
  // The right team takes it: left 1, next to the spot, was moved off it.
  EXPECT_GE((after.robots[0].pose.translation() - after.ball.position_m).norm(), rules_.free_kick_distance_m - 1e-6);
  EXPECT_EQ(m.result().kick_ins, 1);
}

TEST_F(Match2dTest, AThirdRobotJoiningATouchGroupIsMovedAwayFromIt) {
  // Two robots of the right team in contact, in play; a left robot walks into them.
  State2d s;
  s.ball.position_m = Eigen::Vector2d(5.0, 5.0);
  s.robots.push_back(Robot2d{Side::kRight, 5, 0, Pose2(0.0, 0.0, kPi)});
  s.robots.push_back(Robot2d{Side::kRight, 6, 0, Pose2(0.0, 0.299, kPi)});
  s.robots.push_back(Robot2d{Side::kLeft, 7, 0, Pose2(-0.6, 0.15, 0.0)});
  Match2d m(field_, model_, rules_, s);
  m.SetState(s, PlayMode::kPlayOn);
  const Policy walk_in = [](const State2d& st, const GameState&, std::vector<Command2d>& out) {
    for (std::size_t i = 0; i < st.robots.size(); ++i) {
      if (st.robots[i].side == Side::kLeft) out[i].forward_m_s = 0.5;
    }
  };
  const Policy hold = [](const State2d&, const GameState&, std::vector<Command2d>&) {};
  State2d before = m.state();
  for (int k = 0; k < 100 && m.result().touching_fouls[0] + m.result().touching_fouls[1] == 0; ++k) {
    before = m.state();
    ASSERT_TRUE(m.Step(walk_in, hold).ok());
  }
  // The newcomer's team has a third of the group: the last opponent in it (a right robot) is moved,
  // agent_radius_m (0.4 m) in one step, the newcomer and the other not.
  EXPECT_EQ(m.result().touching_fouls[1], 1);
  EXPECT_EQ(m.result().touching_fouls[0], 0);
  const State2d after = m.state();
  int moved = 0;
  for (std::size_t i = 0; i < after.robots.size(); ++i) {
    const double step = (after.robots[i].pose.translation() - before.robots[i].pose.translation()).norm();
    if (step > 0.3) {
      ++moved;
      EXPECT_EQ(after.robots[i].side, Side::kRight);
      EXPECT_NEAR(step, rules_.agent_radius_m, 0.05);
    }
  }
  EXPECT_EQ(moved, 1);
}

TEST_F(Match2dTest, AFourthDefenderInTheOwnPenaltyAreaIsPutOutsideIt) {
  State2d s;
  s.ball.position_m = Eigen::Vector2d(0.0, 5.0);
  // The goalie and two more inside the left team's area (x <= -13.2, |y| <= 3), a fourth walks in.
  s.robots.push_back(Robot2d{Side::kLeft, 1, 0, Pose2(-14.5, 0.0, 0.0)});
  s.robots.push_back(Robot2d{Side::kLeft, 2, 0, Pose2(-14.0, 2.0, 0.0)});
  s.robots.push_back(Robot2d{Side::kLeft, 3, 0, Pose2(-14.0, -2.0, 0.0)});
  s.robots.push_back(Robot2d{Side::kLeft, 4, 0, Pose2(-13.0, 0.5, kPi)});
  s.robots.push_back(Robot2d{Side::kRight, 9, 0, Pose2(5.0, 0.0, kPi)});
  Match2d m(field_, model_, rules_, s);
  m.SetState(s, PlayMode::kPlayOn);
  const Policy walk_in = [](const State2d& st, const GameState&, std::vector<Command2d>& out) {
    for (std::size_t i = 0; i < st.robots.size(); ++i) {
      if (st.robots[i].unum == 4 && st.robots[i].side == Side::kLeft) out[i].forward_m_s = 0.4;
    }
  };
  const Policy hold = [](const State2d&, const GameState&, std::vector<Command2d>&) {};
  for (int k = 0; k < 100 && m.result().illegal_defence[0] == 0; ++k) ASSERT_TRUE(m.Step(walk_in, hold).ok());
  ASSERT_EQ(m.result().illegal_defence[0], 1);
  EXPECT_EQ(m.result().illegal_defence[1], 0);
  // Number 4 (the latest in) stands 0.4 m in front of the area's edge; the others are where they were.
  const State2d after = m.state();
  EXPECT_NEAR(after.robots[3].pose.translation().x(), -13.2 + 0.4, 1e-3);
  EXPECT_NEAR(after.robots[1].pose.translation().x(), -14.0, 1e-3);
  EXPECT_NEAR(after.robots[0].pose.translation().x(), -14.5, 1e-3);
}

}  // namespace
}  // namespace nomo::field2d
