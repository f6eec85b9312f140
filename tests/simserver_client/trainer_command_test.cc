#include "nomo/simserver_client/trainer_command.h"

#include <gtest/gtest.h>

#include "nomo/simserver_client/monitor_scene.h"

namespace nomo::wire {
namespace {

TEST(TrainerCommandTest, DecodesWhatTheToolsSend) {
  const auto d = DecodeTrainerCommands(std::string(trainer::KickOff(Side::kLeft)) + "(agent (unum 3) (team Right) (move 1 2 0.4 90))" +
                                       "(ball (pos 1 2 0.042) (vel 3 0 0))(playMode PlayOn)(score (left 2) (right 1))(kill (unum 4) (team Left))");
  ASSERT_TRUE(d.errors.empty()) << d.errors[0];
  ASSERT_EQ(d.commands.size(), 6u);
  EXPECT_EQ(std::get<TrainerKickOff>(d.commands[0]).side, Side::kLeft);
  const auto& a = std::get<TrainerAgent>(d.commands[1]);
  EXPECT_EQ(a.action, TrainerAgent::Action::kPlace);
  EXPECT_EQ(a.unum, 3);
  EXPECT_EQ(a.side, Side::kRight);
  ASSERT_TRUE(a.move.has_value());
  EXPECT_DOUBLE_EQ((*a.move)[3], 90.0);
  const auto& b = std::get<TrainerBall>(d.commands[2]);
  EXPECT_DOUBLE_EQ(b.vel_m_s->x(), 3.0);
  EXPECT_EQ(std::get<TrainerPlayMode>(d.commands[3]).mode, PlayMode::kPlayOn);
  EXPECT_EQ(std::get<TrainerScore>(d.commands[4]).left, 2);
  EXPECT_EQ(std::get<TrainerAgent>(d.commands[5]).action, TrainerAgent::Action::kKill);
}

TEST(TrainerCommandTest, ABadPredicateIsSkippedWithItsReasonTheOthersKept) {
  const auto d = DecodeTrainerCommands("(time -5)(dropBall)(ball (pos 1 2))(agent (unum 1))(bogus)");
  ASSERT_EQ(d.commands.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<TrainerDropBall>(d.commands[0]));
  ASSERT_EQ(d.errors.size(), 4u);
  EXPECT_NE(d.errors[0].find("(time ...): expected a non-negative time"), std::string::npos);
  EXPECT_NE(d.errors[1].find("(ball ...)"), std::string::npos);
  EXPECT_NE(d.errors[2].find("needs (unum N) and (team Left|Right)"), std::string::npos);
  EXPECT_NE(d.errors[3].find("unknown trainer command"), std::string::npos);
  // An unbalanced parenthesis loses the tail, and says so.
  const auto u = DecodeTrainerCommands("(dropBall)(playMode (((");
  EXPECT_EQ(u.commands.size(), 1u);
  ASSERT_FALSE(u.errors.empty());
}

}  // namespace
}  // namespace nomo::wire
