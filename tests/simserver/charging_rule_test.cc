#include "nomo/simserver/charging_rule.h"

#include <gtest/gtest.h>

namespace nomo::sim {
namespace {

// Hand-made collisions, one for each branch of the rule (reference 4h.2). Player 0 is the left one.
class ChargingRuleTest : public ::testing::Test {
 protected:
  ChargingRuleTest() {
    // Two robots 0.3 m apart on the x axis, touching in the middle; timers long past every limit.
    for (auto& p : in_) {
      p.charging_cycles = 100;
      p.since_ball_touch_cycles = 100;
    }
    in_[0].torso_m = {0.0, 0.0};
    in_[1].torso_m = {0.3, 0.0};
  }
  ChargingVerdict Judge() const { return JudgeCollision(in_, ball_, contact_, settings_); }

  std::array<ChargingPlayer, 2> in_;
  Eigen::Vector2d ball_{5.0, 5.0};  // far from both
  Eigen::Vector2d contact_{0.15, 0.0};
  ChargingSettings settings_ = ChargingSettingsOf(Rules{});  // the server's
};

TEST_F(ChargingRuleTest, AwayFromTheBallTheOneRunningIntoAStandingOpponentCharges) {
  in_[0].velocity_m_s = {0.6, 0.0};
  const ChargingVerdict v = Judge();
  EXPECT_TRUE(v.foul[0]);
  EXPECT_FALSE(v.foul[1]);
  EXPECT_FALSE(v.neutral);
  // The charger hands the victim its charging timer (and no immunity: it touched no ball lately).
  ASSERT_TRUE(v.victim_charging_cycles[0].has_value());
  EXPECT_EQ(*v.victim_charging_cycles[0], 100);
  EXPECT_FALSE(v.victim_since_ball_touch[0].has_value());
}

TEST_F(ChargingRuleTest, TooSlowOrPassingBesideIsNoCharge) {
  in_[0].velocity_m_s = {0.39, 0.0};  // below ChargingMinSpeed
  EXPECT_FALSE(Judge().foul[0]);
  EXPECT_TRUE(Judge().neutral);
  // Fast, but along the opponent: speed towards the contact below 0.2 m/s.
  in_[0].velocity_m_s = {0.1, 0.6};
  EXPECT_FALSE(Judge().foul[0]);
}

TEST_F(ChargingRuleTest, BothRunningIntoEachOtherCancels) {
  in_[0].velocity_m_s = {0.6, 0.0};
  in_[1].velocity_m_s = {-0.6, 0.0};
  const ChargingVerdict v = Judge();
  EXPECT_FALSE(v.foul[0]);
  EXPECT_FALSE(v.foul[1]);
  EXPECT_TRUE(v.neutral);
  // Both were provisional chargers, so both handed their timers over before the cancel.
  EXPECT_TRUE(v.victim_charging_cycles[0].has_value());
  EXPECT_TRUE(v.victim_charging_cycles[1].has_value());
}

TEST_F(ChargingRuleTest, NearTheBallRunningAtTheOpponentChargesRunningAtTheBallDoesNot) {
  // The ball 0.5 m away from player 0, straight up; player 0 runs at the opponent (angle to the
  // ball 59 deg, to the opponent 0 deg): charging.
  ball_ = {0.0, 0.5};
  in_[0].velocity_m_s = {0.6, 0.0};
  EXPECT_TRUE(Judge().foul[0]);
  // Player 0 runs at the ball (0.9 m ahead) and player 1 runs into its side: angle to the ball 0
  // against 70 to the opponent for player 0 (no charge), 71 against 20 for player 1 (charge).
  ball_ = {0.0, 0.9};
  in_[0].velocity_m_s = {0.0, 0.6};
  in_[1].torso_m = {0.28, 0.1};
  in_[1].velocity_m_s = {-0.5, 0.0};
  contact_ = {0.14, 0.05};
  const ChargingVerdict v = Judge();
  EXPECT_FALSE(v.foul[0]);
  EXPECT_TRUE(v.foul[1]);
}

TEST_F(ChargingRuleTest, BothForTheBallTheFartherChargesWhenTheirHeadingsDiffer) {
  // Both run at the ball, one behind the other: neither passes the angle test, and player 0 is
  // farther from the ball by more than 5 cm.
  ball_ = {0.8, 0.0};
  in_[0].velocity_m_s = {0.6, 0.0};   // at the ball and at the opponent: aVB = aVO = 0 < 30
  in_[1].velocity_m_s = {0.6, 0.05};  // at the ball as well, away from player 0: aVO about 175
  const ChargingVerdict v = Judge();
  EXPECT_TRUE(v.foul[0]);   // |aVO0 - aVO1| > 15
  EXPECT_FALSE(v.foul[1]);  // the nearer one, and its speed is away from the contact
  // Head-on for a ball just beside the nearer one (its contact 0.11 m from the ball): the angles to
  // each other are the same and the nearer one moves, so nobody charges ...
  ball_ = {0.26, 0.0};
  in_[0].velocity_m_s = {0.6, 0.0};
  in_[1].velocity_m_s = {-0.6, 0.0};
  const ChargingVerdict w = Judge();
  EXPECT_FALSE(w.foul[0]);
  EXPECT_FALSE(w.foul[1]);
  EXPECT_TRUE(w.neutral);
  // ... but when the nearer one stands still, the farther one charges it.
  in_[1].velocity_m_s = {0.0, 0.0};
  EXPECT_TRUE(Judge().foul[0]);
}

TEST_F(ChargingRuleTest, AContactAtTheBallIsNoFoul) {
  in_[0].velocity_m_s = {0.6, 0.0};
  ball_ = {0.17, 0.05};  // 0.054 m from the contact point
  const ChargingVerdict v = Judge();
  EXPECT_FALSE(v.foul[0]);
  EXPECT_TRUE(v.neutral);
}

TEST_F(ChargingRuleTest, ImmunityAfterABallTouchAndItsHandingOn) {
  in_[0].velocity_m_s = {0.6, 0.0};
  in_[0].since_ball_touch_cycles = 49;  // touched the ball 49 cycles ago: immune for 50
  ChargingVerdict v = Judge();
  EXPECT_FALSE(v.foul[0]);
  ASSERT_TRUE(v.victim_since_ball_touch[0].has_value());
  EXPECT_EQ(*v.victim_since_ball_touch[0], 49);  // the victim shares it
  in_[0].since_ball_touch_cycles = 50;
  v = Judge();
  EXPECT_TRUE(v.foul[0]);
  EXPECT_FALSE(v.victim_since_ball_touch[0].has_value());
}

TEST_F(ChargingRuleTest, NoCallWithinElevenCyclesOfANeutralContact) {
  in_[0].velocity_m_s = {0.6, 0.0};
  // ChargingCollisionMinTime is the float 0.2f: 0.2f / 0.02 = 10.0000001, so 10 cycles are not enough.
  in_[0].charging_cycles = 10;
  EXPECT_FALSE(Judge().foul[0]);
  in_[0].charging_cycles = 11;
  EXPECT_TRUE(Judge().foul[0]);
}

TEST_F(ChargingRuleTest, AProtectedGoalieIsNeverCalledAndGivesItsVictimImmunity) {
  in_[0].velocity_m_s = {0.6, 0.0};
  in_[0].protected_goalie = true;
  const ChargingVerdict v = Judge();
  EXPECT_FALSE(v.foul[0]);
  ASSERT_TRUE(v.victim_since_ball_touch[0].has_value());
  EXPECT_EQ(*v.victim_since_ball_touch[0], 0);
}

TEST_F(ChargingRuleTest, SettingsFromTheRulesKeepTheServersUnits) {
  const ChargingSettings s = ChargingSettingsOf(Rules{});
  EXPECT_DOUBLE_EQ(s.immunity_cycles, 50.0);
  EXPECT_GT(s.collision_min_cycles, 10.0);
  EXPECT_LT(s.collision_min_cycles, 10.001);
  EXPECT_DOUBLE_EQ(s.min_speed_m_s, 0.4);
}

}  // namespace
}  // namespace nomo::sim
