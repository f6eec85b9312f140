#include "nomo/simserver/referee.h"

#include <gtest/gtest.h>

#include "nomo/core/angles.h"

namespace nomo::sim {
namespace {

// A simulation with the field objects, a referee and upright robots placed by hand.
class RefereeTest : public ::testing::Test {
 protected:
  RefereeTest()
      : field_(*LoadFieldGeometry(std::string(NOMO_CONFIG_DIR) + "/field.toml")),
        rules_(*LoadRules(std::string(NOMO_CONFIG_DIR) + "/rules.toml")),
        referee_(field_, rules_),
        model_(*LoadRobotModel(NOMO_CONFIG_DIR, 0)) {
    sim_.AddFieldObjects(field_);
  }

  // Adds a standing robot at (x, y) facing `heading_rad` in world coordinates.
  Player& Add(Side side, int unum, double x, double y, double heading_rad = 0.0) {
    SimRobot& r = sim_.AddRobot(model_);
    r.Place(Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(heading_rad - kPi / 2.0, Eigen::Vector3d::UnitZ())),
                  Eigen::Vector3d(x, y, 0.4)));
    players_.push_back(Player{r.id(), side, unum, 0});
    return players_.back();
  }
  void Run(int cycles) {
    for (int i = 0; i < cycles; ++i) {
      sim_.Step();
      referee_.Update(sim_, players_);
    }
  }
  // Rolls the ball into the feet of robot `p` from 0.4 m in front of it, until the referee saw a touch.
  void TouchBall(const Player& p) {
    const Pose3 torso = sim_.Robot(p.robot_id)->TorsoPose();
    const Eigen::Vector3d forward = torso.Rotate(Eigen::Vector3d::UnitY());
    const Eigen::Vector3d start = torso.translation() + 0.4 * forward;
    sim_.ball().SetPosition(Eigen::Vector3d(start.x(), start.y(), 0.042));
    sim_.ball().SetVelocity(-2.0 * Eigen::Vector3d(forward.x(), forward.y(), 0.0));
    for (int i = 0; i < 30; ++i) {
      sim_.Step();
      const bool touched = !sim_.physics().ball_touches().empty();
      referee_.Update(sim_, players_);
      if (touched) return;
    }
    ADD_FAILURE() << "the ball never touched robot " << p.unum;
  }
  void PlaceBall(double x, double y) {
    sim_.ball().SetPosition(Eigen::Vector3d(x, y, 0.042));
    sim_.ball().SetVelocity(Eigen::Vector3d::Zero());
  }
  Eigen::Vector3d Ball() { return sim_.ball().Position(); }
  Eigen::Vector2d Where(const Player& p) { return sim_.Robot(p.robot_id)->TorsoPose().translation().head<2>(); }

  FieldGeometry field_;
  Rules rules_;
  Simulation sim_;
  Referee referee_;
  RobotModel model_;
  std::vector<Player> players_;
};

TEST_F(RefereeTest, BeforeKickOffHoldsTheBallAndAllowsBeams) {
  Add(Side::kLeft, 1, -5, 0);
  PlaceBall(3, 3);
  Run(2);
  EXPECT_EQ(referee_.state().play_mode, PlayMode::kBeforeKickOff);
  EXPECT_LT((Ball() - Eigen::Vector3d(0, 0, 0.042)).head<2>().norm(), 1e-6);
  EXPECT_TRUE(referee_.BeamAllowed());
  EXPECT_DOUBLE_EQ(referee_.state().game_time_s, 0.0);  // time does not run before kick-off
}

TEST_F(RefereeTest, PlayersInTheOpponentHalfArePushedBackBeforeKickOff) {
  const Player l = Add(Side::kLeft, 2, 3.0, 1.0);
  const Player r = Add(Side::kRight, 2, -1.0, -1.0);
  Run(1);
  EXPECT_NEAR(Where(l).x(), -2.5, 1e-6);
  EXPECT_NEAR(Where(r).x(), 2.5, 1e-6);
}

TEST_F(RefereeTest, KickOffBecomesPlayOnAtTheFirstTouch) {
  const Player taker = Add(Side::kLeft, 9, -1.0, 0.0, 0.0);
  Add(Side::kRight, 9, 6.0, 0.0, kPi);
  referee_.KickOff(Side::kLeft, sim_);
  EXPECT_EQ(referee_.state().play_mode, PlayMode::kKickOffLeft);
  Run(5);
  EXPECT_EQ(referee_.state().play_mode, PlayMode::kKickOffLeft);
  EXPECT_FALSE(referee_.BeamAllowed());
  TouchBall(taker);
  EXPECT_EQ(referee_.state().play_mode, PlayMode::kPlayOn);
  EXPECT_GT(referee_.state().game_time_s, 0.0);
}

TEST_F(RefereeTest, KickOffKeepsOpponentsOutOfTheCircleAndTheirHalf) {
  Add(Side::kLeft, 9, -1.0, 0.0);
  const Player intruder = Add(Side::kRight, 9, -0.5, 0.5, kPi);
  referee_.KickOff(Side::kLeft, sim_);
  Run(1);
  EXPECT_GE(Where(intruder).x(), 0.4 - 1e-9);
  EXPECT_GE(Where(intruder).norm(), 2.0);
}

TEST_F(RefereeTest, BallOverEachLineGivesTheRightSetPiece) {
  const Player left = Add(Side::kLeft, 5, -8.0, 0.0, kPi);
  const Player right = Add(Side::kRight, 5, 8.0, 0.0, 0.0);
  referee_.SetPlayMode(PlayMode::kPlayOn, sim_);
  // Right touched last, out over the touch line: kick-in for Left at the line.
  TouchBall(right);
  PlaceBall(3.0, 10.3);
  Run(1);
  EXPECT_EQ(referee_.state().play_mode, PlayMode::kKickInLeft);
  EXPECT_NEAR(Ball().y(), 10.0 - 0.042, 1e-6);
  EXPECT_NEAR(Ball().x(), 3.0, 1e-6);
  // Left defender touched last, out over its own goal line: corner kick for Right.
  referee_.SetPlayMode(PlayMode::kPlayOn, sim_);
  TouchBall(left);
  PlaceBall(-15.3, 4.0);
  Run(1);
  EXPECT_EQ(referee_.state().play_mode, PlayMode::kCornerKickRight);
  EXPECT_NEAR(Ball().x(), -(15.0 - 0.042), 1e-6);
  EXPECT_NEAR(Ball().y(), 5.483, 1e-6);
  // Right attacker touched last, out over the left goal line: goal kick for Left.
  referee_.SetPlayMode(PlayMode::kPlayOn, sim_);
  TouchBall(right);
  PlaceBall(-15.3, -4.0);
  Run(1);
  EXPECT_EQ(referee_.state().play_mode, PlayMode::kGoalKickLeft);
  EXPECT_NEAR(Ball().x(), -14.0, 1e-6);
  EXPECT_NEAR(Ball().y(), 0.0, 1e-6);
}

TEST_F(RefereeTest, SetPieceBecomesPlayOnAtATouchAfterOneSecond) {
  const Player left = Add(Side::kLeft, 5, 2.0, 9.0, kPi / 2.0);
  referee_.SetPlayMode(PlayMode::kPlayOn, sim_);
  PlaceBall(2.0, 10.3);
  Run(1);
  ASSERT_EQ(referee_.state().play_mode, PlayMode::kKickInLeft);  // nobody touched: the team attacking that half
  Run(60);
  TouchBall(left);
  EXPECT_EQ(referee_.state().play_mode, PlayMode::kPlayOn);
}

TEST_F(RefereeTest, SetPieceWithoutTouchEndsInADropBall) {
  Add(Side::kLeft, 5, -8.0, 0.0);
  referee_.SetPlayMode(PlayMode::kPlayOn, sim_);
  PlaceBall(-3.0, -10.3);
  Run(1);
  ASSERT_EQ(referee_.state().play_mode, PlayMode::kKickInRight);
  Run(static_cast<int>(15.1 / 0.02));
  EXPECT_EQ(referee_.state().play_mode, PlayMode::kPlayOn);
}

TEST_F(RefereeTest, GoalScoresPausesAndGivesTheKickOffToTheConcedingTeam) {
  Add(Side::kLeft, 2, -5, 0);
  referee_.SetPlayMode(PlayMode::kPlayOn, sim_);
  sim_.ball().SetPosition(Eigen::Vector3d(14.7, 0, 0.1));
  sim_.ball().SetVelocity(Eigen::Vector3d(3, 0, 0));
  Run(20);
  EXPECT_EQ(referee_.state().play_mode, PlayMode::kGoalLeft);
  EXPECT_EQ(referee_.state().score_left, 1);
  EXPECT_TRUE(referee_.BeamAllowed());
  Run(static_cast<int>(3.0 / 0.02));
  EXPECT_EQ(referee_.state().play_mode, PlayMode::kKickOffRight);
  EXPECT_LT(Ball().head<2>().norm(), 1e-6);
}

TEST_F(RefereeTest, BeamOnlyBeforeKickOffAndInGoalPauses) {
  EXPECT_TRUE(referee_.BeamAllowed());
  for (PlayMode m : {PlayMode::kPlayOn, PlayMode::kKickOffLeft, PlayMode::kKickInRight, PlayMode::kGameOver}) {
    referee_.SetPlayMode(m, sim_);
    EXPECT_FALSE(referee_.BeamAllowed()) << ToWireString(m);
  }
  referee_.SetPlayMode(PlayMode::kGoalRight, sim_);
  EXPECT_TRUE(referee_.BeamAllowed());
}

TEST_F(RefereeTest, HalfTimeAndGameOver) {
  Add(Side::kLeft, 2, -5, 0);
  referee_.KickOff(std::nullopt, sim_);  // the first half starts with Left
  EXPECT_EQ(referee_.state().play_mode, PlayMode::kKickOffLeft);
  referee_.SetPlayMode(PlayMode::kPlayOn, sim_);
  referee_.SetGameTime(299.9);
  Run(10);
  EXPECT_EQ(referee_.state().play_mode, PlayMode::kBeforeKickOff);
  EXPECT_EQ(referee_.half(), 2);
  EXPECT_DOUBLE_EQ(referee_.state().game_time_s, 300.0);
  referee_.KickOff(std::nullopt, sim_);  // the second half starts with the other team
  EXPECT_EQ(referee_.state().play_mode, PlayMode::kKickOffRight);
  referee_.SetPlayMode(PlayMode::kPlayOn, sim_);
  referee_.SetGameTime(599.95);
  Run(5);
  EXPECT_EQ(referee_.state().play_mode, PlayMode::kGameOver);
  EXPECT_DOUBLE_EQ(referee_.state().game_time_s, 600.0);
}

TEST_F(RefereeTest, IllegalDefenceMovesTheLastEntrant) {
  referee_.SetPlayMode(PlayMode::kPlayOn, sim_);
  PlaceBall(5, 5);
  std::vector<Player> defenders;
  const double xs[] = {-14.5, -14.0, -13.6, -14.2};
  const double ys[] = {0.0, 1.5, -1.5, -2.5};
  for (int i = 0; i < 4; ++i) {
    defenders.push_back(Add(Side::kLeft, i + 1, xs[i], ys[i]));
    Run(2);
  }
  // Goalie (1) and numbers 2, 3 may stay; number 4 came last and is moved just outside the area.
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(field_.InPenaltyArea(Side::kLeft, Where(defenders[static_cast<std::size_t>(i)]))) << i;
  EXPECT_FALSE(field_.InPenaltyArea(Side::kLeft, Where(defenders[3])));
  ASSERT_FALSE(referee_.fouls().empty());
  EXPECT_EQ(referee_.fouls().back().type, static_cast<int>(FoulType::kIllegalDefence));
  EXPECT_EQ(referee_.fouls().back().unum, 4);
}

TEST_F(RefereeTest, IncapableRobotIsTakenOffTheField) {
  referee_.SetPlayMode(PlayMode::kPlayOn, sim_);
  SimRobot& r = sim_.AddRobot(model_);
  r.Place(Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX())), Eigen::Vector3d(-3, 2, 0.1)));
  players_.push_back(Player{r.id(), Side::kLeft, 4, 0});
  Run(static_cast<int>(15.5 / 0.02));  // on the ground (torso below 0.15 m) for more than 15 s
  const Eigen::Vector3d p = r.TorsoPose().translation();
  EXPECT_GT(std::abs(p.y()), 10.0);
  ASSERT_FALSE(referee_.fouls().empty());
  EXPECT_EQ(referee_.fouls().back().type, static_cast<int>(FoulType::kIncapable));
}

// The reference's off-field spot, x = +-0.6 (7 - unum), is the same spot for a left and a right player
// whose numbers add up to 14 (left 7 and right 7 both at x = 0). Taken off together, they must not be
// put into each other: ODE would push two interpenetrating robots apart with a blow that drives their
// bodies deep into the ground (the soak saw a shank 0.59 m under the plane).
TEST_F(RefereeTest, TwoIncapableRobotsSentToTheSameOffFieldSpotAreNotPutIntoEachOther) {
  referee_.SetPlayMode(PlayMode::kPlayOn, sim_);
  for (auto [side, x] : {std::pair{Side::kLeft, -3.0}, std::pair{Side::kRight, 3.0}}) {
    SimRobot& r = sim_.AddRobot(model_);
    r.Place(Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX())), Eigen::Vector3d(x, 2, 0.1)));
    players_.push_back(Player{r.id(), side, 7, 0});
  }
  PlaceBall(0, 3);
  double deepest = 0.0;
  int fouls = 0;
  for (int i = 0; i < static_cast<int>(18.0 / 0.02); ++i) {
    sim_.Step();
    referee_.Update(sim_, players_);
    for (const auto& [id, robot] : sim_.robots()) {
      for (std::size_t b = 0; b < robot->model().bodies.size(); ++b) deepest = std::min(deepest, robot->BodyPose(static_cast<int>(b)).translation().z());
    }
  }
  for (const auto& f : referee_.fouls()) fouls += f.type == static_cast<int>(FoulType::kIncapable) ? 1 : 0;
  EXPECT_EQ(fouls, 2);
  const Eigen::Vector2d a = Where(players_[0]), b = Where(players_[1]);
  std::printf("off-field: left 7 at (%.2f, %.2f), right 7 at (%.2f, %.2f), deepest body %.3f m\n", a.x(), a.y(), b.x(), b.y(), deepest);
  EXPECT_GT(std::abs(a.y()), 10.0);
  EXPECT_GT(std::abs(b.y()), 10.0);
  EXPECT_GT((a - b).norm(), 2.0 * rules_.agent_radius_m - 0.05);  // a row apart (they settle a little)
  EXPECT_GT(deepest, -0.05);
}

// Crossing legs (hip rolls driven towards each other): a self-collision foul, and the leg's joints take
// no commands for 1 s (the arm's do).
TEST_F(RefereeTest, SelfCollisionIsAFoulAndFreezesTheCollidingLimbs) {
  referee_.SetPlayMode(PlayMode::kPlayOn, sim_);
  const Player p = Add(Side::kLeft, 5, -4, 2);
  SimRobot& r = *sim_.Robot(p.robot_id);
  bool fouled = false;
  for (int n = 0; n < 60 && !fouled; ++n) {
    for (auto [j, v] : {std::pair{JointId::kLHipRoll, -2.0}, std::pair{JointId::kRHipRoll, 2.0}}) {
      r.SetJointVelocity(j, referee_.JointFrozen(p.robot_id, j) ? 0.0 : v);
    }
    Run(1);
    fouled = !referee_.fouls().empty();
  }
  ASSERT_TRUE(fouled);
  EXPECT_EQ(referee_.fouls().back().type, static_cast<int>(FoulType::kSelfCollision));
  EXPECT_EQ(referee_.fouls().back().unum, 5);
  EXPECT_TRUE(referee_.JointFrozen(p.robot_id, JointId::kLHipRoll));
  EXPECT_TRUE(referee_.JointFrozen(p.robot_id, JointId::kRAnklePitch));
  EXPECT_FALSE(referee_.JointFrozen(p.robot_id, JointId::kLShoulderPitch));
  Run(static_cast<int>(1.1 / 0.02));
  EXPECT_FALSE(referee_.JointFrozen(p.robot_id, JointId::kLHipRoll));
}

TEST_F(RefereeTest, TeamCompositionRules) {
  EXPECT_TRUE(referee_.CheckComposition({}, 0).ok());
  EXPECT_FALSE(referee_.CheckComposition({0, 0, 0, 0, 0, 0, 0}, 0).ok());  // an 8th of one type
  EXPECT_FALSE(referee_.CheckComposition({0, 0, 0, 0, 0, 1, 1, 1, 1}, 1).ok());  // 10 in two types
  // Nine robots of types 0 and 1: the last two must be of two more types.
  EXPECT_FALSE(referee_.CheckComposition({0, 0, 0, 0, 0, 1, 1, 1, 1}, 0).ok());
  EXPECT_TRUE(referee_.CheckComposition({0, 0, 0, 0, 0, 1, 1, 1, 1}, 2).ok());
  EXPECT_TRUE(referee_.CheckComposition({0, 0, 0, 0, 0, 1, 1, 1, 1, 2}, 2).ok());
  EXPECT_FALSE(referee_.CheckComposition({0, 0, 0, 0, 0, 0, 1, 1, 1, 1}, 0).ok());  // 7 of type 0 + 1 more
  EXPECT_FALSE(referee_.CheckComposition({0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 3}, 4).ok());  // a 12th player
}

}  // namespace
}  // namespace nomo::sim
