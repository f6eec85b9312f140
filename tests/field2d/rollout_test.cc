#include "nomo/field2d/rollout.h"

#include <gtest/gtest.h>

#include "nomo/core/angles.h"

namespace nomo::field2d {
namespace {

class RolloutTest : public ::testing::Test {
 protected:
  RolloutTest()
      : field_(*LoadFieldGeometry(std::string(NOMO_CONFIG_DIR) + "/field.toml")),
        model_(*LoadField2dModel(std::string(NOMO_CONFIG_DIR) + "/field2d.toml")) {}
  FieldGeometry field_;
  Field2dModel model_;
};

TEST_F(RolloutTest, AFreeBallEndsWhereTheModelAndTheWorldSay) {
  State2d s;
  s.ball.position_m = Eigen::Vector2d(-10.0, -5.0);
  const RolloutResult r = Rollout(field_, model_, s, Eigen::Vector2d(6.0, 0.0), 20.0);
  EXPECT_NEAR((r.ball_end_m - s.ball.position_m).norm(), RollDistance(model_.ball, 6.0), 0.01);
  EXPECT_FALSE(r.goal_for);
  EXPECT_FALSE(r.out);
  EXPECT_FALSE(r.first_robot);
  // The stepped world agrees.
  World2d world(field_, model_);
  s.ball.velocity_m_s = Eigen::Vector2d(6.0, 0.0);
  world.Reset(s);
  for (int n = 0; n < 1000; ++n) ASSERT_TRUE(world.Step(0.02, {}).ok());
  EXPECT_NEAR((world.state().ball.position_m - r.ball_end_m).norm(), 0.0, 0.02 * RollDistance(model_.ball, 6.0));
}

TEST_F(RolloutTest, WhoReachesTheBallFirst) {
  State2d s;
  s.ball.position_m = Eigen::Vector2d(0.0, 0.0);
  s.robots.push_back(Robot2d{Side::kLeft, 7, 0, Pose2(3.0, 0.5, kPi)});   // a team-mate ahead, facing the ball
  s.robots.push_back(Robot2d{Side::kRight, 4, 0, Pose2(4.0, 4.0, 0.0)});  // an opponent off to the side
  const RolloutResult pass = Rollout(field_, model_, s, Eigen::Vector2d(4.0, 0.0), 20.0);
  ASSERT_TRUE(pass.first_robot);
  EXPECT_EQ(*pass.first_robot, 0);
  ASSERT_TRUE(pass.first_right);
  EXPECT_EQ(*pass.first_right, 1);
  // An opponent right in the ball's path gets there first.
  s.robots.push_back(Robot2d{Side::kRight, 5, 0, Pose2(1.0, 0.0, kPi)});
  const RolloutResult cut = Rollout(field_, model_, s, Eigen::Vector2d(4.0, 0.0), 20.0);
  ASSERT_TRUE(cut.first_robot);
  EXPECT_EQ(*cut.first_robot, 2);
  EXPECT_LT(cut.first_robot_s, pass.first_robot_s);
}

TEST_F(RolloutTest, AShotIsAGoalBetweenThePostsAndOutWideOfThem) {
  State2d s;
  s.ball.position_m = Eigen::Vector2d(12.0, 0.0);
  const RolloutResult in = Rollout(field_, model_, s, Eigen::Vector2d(8.0, 0.5), 5.0);
  EXPECT_EQ(in.goal_for, Side::kLeft);
  EXPECT_FALSE(in.out);
  const RolloutResult wide = Rollout(field_, model_, s, Eigen::Vector2d(8.0, 3.0), 5.0);
  EXPECT_FALSE(wide.goal_for);
  EXPECT_TRUE(wide.out);
}

}  // namespace
}  // namespace nomo::field2d
