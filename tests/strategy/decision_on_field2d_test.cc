// The strategy runs unchanged on the 2D field: each robot of a 2D state decides from the WorldState
// the 2D state gives it.
#include <gtest/gtest.h>

#include "nomo/core/angles.h"
#include "nomo/field2d/world_state.h"
#include "nomo/strategy/decision.h"

namespace nomo::strategy {
namespace {

TEST(DecisionOnField2dTest, TheNearestOfEachTeamGoesForTheBallTheOthersHoldTheirSpots) {
  const FieldGeometry field = *LoadFieldGeometry(std::string(NOMO_CONFIG_DIR) + "/field.toml");
  const TeamConfig team = *LoadTeamConfig(std::string(NOMO_CONFIG_DIR) + "/team.toml");
  LocomotionLimits limits;
  limits.max_forward_m_s = 0.4;
  limits.max_turn_rad_s = 0.8;
  field2d::State2d s;
  s.ball.position_m = Eigen::Vector2d(2.0, 1.0);
  s.robots.push_back({Side::kLeft, 9, 0, Pose2(1.0, 1.0, 0.0)});    // next to the ball
  s.robots.push_back({Side::kLeft, 4, 0, Pose2(-8.0, -3.0, 0.0)});  // far away
  s.robots.push_back({Side::kRight, 9, 0, Pose2(3.0, 1.2, kPi)});  // next to it, on the other side
  s.robots.push_back({Side::kRight, 1, 0, Pose2(14.2, 0.0, kPi)});  // the right goalie
  GameState game;
  game.play_mode = PlayMode::kPlayOn;
  std::vector<Intent::Kind> kinds;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const WorldState w = field2d::ToWorldState(s, i, game);
    kinds.push_back(Decide(w, DecisionContext{field, team, limits, StrategyKind::kSimple}).kind);
  }
  EXPECT_TRUE(kinds[0] == Intent::Kind::kDribble || kinds[0] == Intent::Kind::kKick);
  EXPECT_EQ(kinds[1], Intent::Kind::kGoTo);
  EXPECT_TRUE(kinds[2] == Intent::Kind::kDribble || kinds[2] == Intent::Kind::kKick);
  EXPECT_EQ(kinds[3], Intent::Kind::kGoTo);  // the goalie guards its goal
}

}  // namespace
}  // namespace nomo::strategy
