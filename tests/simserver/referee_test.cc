#include "nomo/simserver/referee.h"

#include <gtest/gtest.h>

#include <functional>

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
  // Drives every body of robot `p` at (vx, vy) for one cycle: a robot carried into a collision.
  void Push(const Player& p, double vx, double vy) {
    SimRobot* r = sim_.Robot(p.robot_id);
    for (std::size_t b = 0; b < r->model().bodies.size(); ++b) {
      const dReal* v = dBodyGetLinearVel(r->body(static_cast<int>(b)));
      dBodyEnable(r->body(static_cast<int>(b)));
      dBodySetLinearVel(r->body(static_cast<int>(b)), vx, vy, v[2]);
    }
  }
  int Records(FoulType type, Side side, int unum) const {
    int n = 0;
    for (const auto& f : referee_.fouls()) n += f.type == static_cast<int>(type) && f.side == side && f.unum == unum;
    return n;
  }
  // Pushes `p` at (vx, vy) for `cycles` cycles, or until the first foul record with `until_foul`.
  void PushFor(const Player& p, double vx, double vy, int cycles, bool until_foul = false) {
    for (int i = 0; i < cycles && !(until_foul && !referee_.fouls().empty()); ++i) {
      Push(p, vx, vy);
      sim_.Step();
      referee_.Update(sim_, players_);
    }
  }
  // Two left players side by side, arms touching, facing the halfway line, and right 9 facing them
  // 0.5 m away in front of left 5; all settled. Returns left 5 and right 9.
  std::pair<Player, Player> PairAndNewcomer() {
    referee_.SetPlayMode(PlayMode::kPlayOn, sim_);
    PlaceBall(8, 6);
    const Player l5 = Add(Side::kLeft, 5, 0.0, -0.14, 0.0);
    Add(Side::kLeft, 6, 0.0, 0.14, 0.0);
    const Player r9 = Add(Side::kRight, 9, 0.5, -0.14, kPi);
    Run(60);
    return {l5, r9};
  }
  // Cycles until a robot contact between `a` and `b` is seen, pushing `mover` at (vx, vy); -1 if none.
  int PushUntilContact(const Player& mover, double vx, double vy, const Player& other, int max_cycles = 150) {
    for (int i = 0; i < max_cycles; ++i) {
      Push(mover, vx, vy);
      sim_.Step();
      bool touching = false;
      for (const RobotContact& c : sim_.physics().robot_contacts()) {
        touching |= (c.robot_a == mover.robot_id && c.robot_b == other.robot_id) ||
                    (c.robot_b == mover.robot_id && c.robot_a == other.robot_id);
      }
      referee_.Update(sim_, players_);
      if (touching) return i;
    }
    return -1;
  }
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

TEST_F(RefereeTest, IncapableRobotIsLiftedThenTakenOffTheFieldWithARecordEveryCycle) {
  referee_.SetPlayMode(PlayMode::kPlayOn, sim_);
  SimRobot& r = sim_.AddRobot(model_);
  r.Place(Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX())), Eigen::Vector3d(-3, 2, 0.1)));
  players_.push_back(Player{r.id(), Side::kLeft, 4, 0});
  // On the ground (torso below 0.15 m): the foul is called on count 751, the 751st cycle.
  Run(750);
  EXPECT_TRUE(referee_.fouls().empty());
  EXPECT_EQ(referee_.Counters(r.id())->ground, 750);
  Run(1);
  ASSERT_EQ(referee_.fouls().size(), 1u);
  // 25 cycles held in the air at 1.0 + 0.01 k, still beside its spot, then the move outside.
  for (int k = 2; k <= 26; ++k) {
    const Eigen::Vector3d held = r.TorsoPose().translation();
    EXPECT_NEAR(held.z(), 1.0 + 0.01 * k, 0.02) << k;  // placed, then one physics step of falling
    EXPECT_NEAR(held.x(), -3.0, 0.2);
    Run(1);
  }
  const Eigen::Vector3d p = r.TorsoPose().translation();
  EXPECT_GT(std::abs(p.y()), 10.0);
  EXPECT_NEAR(p.x(), -0.6 * (7 - 4), 0.01);
  // One incident, 26 identical records, numbered from 1 as the server's.
  ASSERT_EQ(referee_.fouls().size(), 26u);
  for (std::size_t i = 0; i < 26; ++i) {
    EXPECT_EQ(referee_.fouls()[i].index, static_cast<int>(i) + 1);
    EXPECT_EQ(referee_.fouls()[i].type, static_cast<int>(FoulType::kIncapable));
    EXPECT_EQ(referee_.fouls()[i].unum, 4);
  }
  Run(50);
  EXPECT_EQ(referee_.fouls().size(), 26u);  // the counters were reset: no second call
}

// The 0.25 m rule counts cycles in the field below it cumulatively: short stands do not clear it,
// only more than 25 cycles in a row at or above 0.25 m do (reference 4h.4).
TEST_F(RefereeTest, NotStandingCountsCumulativelyUntilAStandOfMoreThanHalfASecond) {
  referee_.SetPlayMode(PlayMode::kPlayOn, sim_);
  SimRobot& r = sim_.AddRobot(model_);
  players_.push_back(Player{r.id(), Side::kLeft, 5, 0});
  const auto sit = [&] {  // torso at 0.2 m: not standing, not on the ground
    r.Place(Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX())), Eigen::Vector3d(-3, 2, 0.2)));
  };
  const auto stand = [&] { r.Place(Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitZ())), Eigen::Vector3d(-3, 2, 0.4))); };
  const auto step = [&](const std::function<void()>& pose, int cycles) {
    for (int i = 0; i < cycles; ++i) {
      pose();
      sim_.Step();
      pose();  // the referee sees the posture held
      referee_.Update(sim_, players_);
    }
  };
  step(sit, 100);
  EXPECT_EQ(referee_.Counters(r.id())->not_standing, 100);
  EXPECT_EQ(referee_.Counters(r.id())->ground, 0);
  step(stand, 25);  // 25 cycles up: not more than 25, the count stays
  EXPECT_EQ(referee_.Counters(r.id())->not_standing, 100);
  step(sit, 50);
  EXPECT_EQ(referee_.Counters(r.id())->not_standing, 150);
  step(stand, 26);  // the 26th cycle up clears it
  EXPECT_EQ(referee_.Counters(r.id())->not_standing, 0);
  // Beside the field (|y| >= 10.1) sitting neither counts nor resets.
  step([&] { r.Place(Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX())), Eigen::Vector3d(-3, 10.3, 0.2))); }, 30);
  EXPECT_EQ(referee_.Counters(r.id())->not_standing, 0);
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
  EXPECT_EQ(fouls, 2 * 26);  // two removals, 26 records each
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

// A charging foul from a collision in the simulator (reference 4h): a robot carried at 0.7 m/s
// into a standing opponent, far from the ball. The charger is called on the contact, held in the
// air for 25 cycles and moved off the field: 26 identical records; the victim is not called.
TEST_F(RefereeTest, RunningIntoAStandingOpponentIsChargingAndRemovesTheCharger) {
  referee_.SetPlayMode(PlayMode::kPlayOn, sim_);
  PlaceBall(8, 6);
  const Player victim = Add(Side::kLeft, 6, 0.0, 0.0, 0.0);
  const Player charger = Add(Side::kRight, 9, 0.5, 0.0, kPi);
  Run(60);  // both settle; the placement by hand is not a referee move
  ASSERT_GE(PushUntilContact(charger, -0.7, 0.0, victim), 0);
  ASSERT_EQ(Records(FoulType::kCharging, Side::kRight, 9), 1);
  const Referee::FoulCounters called = *referee_.Counters(charger.robot_id);
  EXPECT_EQ(called.foul, FoulType::kCharging);
  Run(1);
  EXPECT_GT(sim_.Robot(charger.robot_id)->TorsoPose().translation().z(), 1.0);  // lifted
  Run(30);
  EXPECT_EQ(Records(FoulType::kCharging, Side::kRight, 9), 26);
  EXPECT_EQ(Records(FoulType::kCharging, Side::kLeft, 6), 0);
  EXPECT_GT(std::abs(Where(charger).y()), 10.0);
  EXPECT_NEAR(Where(charger).x(), 0.6 * (7 - 9), 0.01);  // the right team's spot: x = +0.6 (7 - unum)
}

// Both carried into each other: both charge, which cancels: nobody is called.
TEST_F(RefereeTest, BothRunningIntoEachOtherIsNoFoul) {
  referee_.SetPlayMode(PlayMode::kPlayOn, sim_);
  PlaceBall(8, 6);
  const Player a = Add(Side::kLeft, 6, 0.0, 0.0, 0.0);
  const Player b = Add(Side::kRight, 9, 0.6, 0.0, kPi);
  Run(60);
  for (int i = 0; i < 40; ++i) {
    Push(a, 0.7, 0.0);
    Push(b, -0.7, 0.0);
    sim_.Step();
    referee_.Update(sim_, players_);
  }
  EXPECT_EQ(Records(FoulType::kCharging, Side::kLeft, 6), 0);
  EXPECT_EQ(Records(FoulType::kCharging, Side::kRight, 9), 0);
}

// Within the immunity after a ball touch a fast contact is no charge, and a slow walk into the same
// robot (0.3 m/s, below ChargingMinSpeed) is not either.
TEST_F(RefereeTest, ABallTouchGivesASecondOfImmunityFromCharging) {
  referee_.SetPlayMode(PlayMode::kPlayOn, sim_);
  const Player charger = Add(Side::kRight, 9, 0.9, 0.0, kPi);
  Run(60);
  TouchBall(charger);  // from 0.4 m in front of it
  ASSERT_EQ(referee_.Counters(charger.robot_id)->since_ball_touch, 0);
  const Player victim = Add(Side::kLeft, 6, 0.4, 0.0, 0.0);  // then a victim 0.5 m ahead
  PlaceBall(8, 6);  // out of the way: the contact is not at the ball
  const int cycles = PushUntilContact(charger, -0.7, 0.0, victim);
  ASSERT_GE(cycles, 0);
  ASSERT_LT(cycles, 45);  // within the 50 cycles of immunity
  PushFor(charger, -0.7, 0.0, 3);
  EXPECT_EQ(Records(FoulType::kCharging, Side::kRight, 9), 0);
}

TEST_F(RefereeTest, SlowContactIsNoCharging) {
  referee_.SetPlayMode(PlayMode::kPlayOn, sim_);
  PlaceBall(8, 6);
  const Player victim = Add(Side::kLeft, 6, 0.0, 0.0, 0.0);
  const Player walker = Add(Side::kRight, 9, 0.5, 0.0, kPi);
  Run(60);
  ASSERT_GE(PushUntilContact(walker, -0.3, 0.0, victim, 300), 0);
  PushFor(walker, -0.3, 0.0, 10);
  EXPECT_TRUE(referee_.fouls().empty());
}

// Charging is judged before touch groups: a robot that charges into a pair of touching robots is
// removed for charging and no longer counts for the group, so nobody is called for touching.
TEST_F(RefereeTest, ChargingIsJudgedBeforeTouching) {
  const auto [l5, r9] = PairAndNewcomer();
  ASSERT_GE(PushUntilContact(r9, -0.7, 0.0, l5), 0);
  Run(40);
  EXPECT_EQ(Records(FoulType::kCharging, Side::kRight, 9), 26);
  for (const auto& f : referee_.fouls()) EXPECT_NE(f.type, static_cast<int>(FoulType::kTouching));
}

// The same newcomer arriving slowly makes a group of three: one touching record and a push of one
// agent radius away from the group, without a lift. The newcomer's team is the minority in the
// group, so a player of the other team is the one moved.
TEST_F(RefereeTest, ANewcomerMakingAGroupOfThreeIsOneTouchingRecordAndAPush) {
  const auto [l5, r9] = PairAndNewcomer();
  ASSERT_GE(PushUntilContact(r9, -0.25, 0.0, l5, 400), 0);
  PushFor(r9, -0.25, 0.0, 60, true);
  ASSERT_EQ(referee_.fouls().size(), 1u);
  EXPECT_EQ(referee_.fouls()[0].type, static_cast<int>(FoulType::kTouching));
  EXPECT_EQ(referee_.fouls()[0].side, Side::kLeft);
  const Player& moved = referee_.fouls()[0].unum == 5 ? players_[0] : players_[1];
  EXPECT_LT(sim_.Robot(moved.robot_id)->TorsoPose().translation().z(), 0.6);  // pushed, not lifted
  Run(30);
  EXPECT_EQ(referee_.fouls().size(), 1u);  // one record for the incident
}

// (pass), reference 4e: each condition refuses on its own; granted, pass_left lasts 4 s (or until
// a touch), keeps opponents 1 m from the ball, and the team may ask again only 3 s after.
TEST_F(RefereeTest, PassModeConditionsDurationAndRepel) {
  const Player me = Add(Side::kLeft, 8, 3.0, 2.0, 0.0);
  const Player mate = Add(Side::kLeft, 9, 6.0, -3.0, 0.0);
  const Player opp = Add(Side::kRight, 4, 6.0, 2.0, kPi);
  (void)mate;
  EXPECT_EQ(referee_.RequestPassMode(me, sim_, players_), PassModeAnswer::kNotPlayOn);  // BeforeKickOff
  referee_.SetPlayMode(PlayMode::kPlayOn, sim_);
  Run(2);
  PlaceBall(3.6, 2.0);  // 0.6 m from the torso: too far
  EXPECT_EQ(referee_.RequestPassMode(me, sim_, players_), PassModeAnswer::kTooFar);
  PlaceBall(3.3, 2.0);
  sim_.ball().SetVelocity(Eigen::Vector3d(0.2, 0.0, 0.0));
  EXPECT_EQ(referee_.RequestPassMode(me, sim_, players_), PassModeAnswer::kBallMoving);
  PlaceBall(3.3, 2.0);
  sim_.Robot(opp.robot_id)->Place(Pose3(sim_.Robot(opp.robot_id)->TorsoPose().rotation(), Eigen::Vector3d(4.0, 2.0, 0.4)));
  EXPECT_EQ(referee_.RequestPassMode(me, sim_, players_), PassModeAnswer::kOpponentNear);  // 0.7 m from the ball
  sim_.Robot(opp.robot_id)->Place(Pose3(sim_.Robot(opp.robot_id)->TorsoPose().rotation(), Eigen::Vector3d(4.5, 2.0, 0.4)));
  EXPECT_EQ(referee_.RequestPassMode(me, sim_, players_), PassModeAnswer::kStarted);
  EXPECT_EQ(referee_.state().play_mode, PlayMode::kPassLeft);
  // The opponent walks in: it is kept just past 1 m.
  sim_.Robot(opp.robot_id)->Place(Pose3(sim_.Robot(opp.robot_id)->TorsoPose().rotation(), Eigen::Vector3d(3.9, 2.0, 0.4)));
  Run(1);
  EXPECT_NEAR((Where(opp) - Ball().head<2>()).norm(), 1.1, 0.02);
  EXPECT_EQ(referee_.state().play_mode, PlayMode::kPassLeft);
  Run(static_cast<int>(4.0 / 0.02));
  EXPECT_EQ(referee_.state().play_mode, PlayMode::kPlayOn);
  EXPECT_EQ(referee_.RequestPassMode(me, sim_, players_), PassModeAnswer::kTooSoon);
  EXPECT_GT(referee_.PassModeScoreWait(Side::kLeft), 9.0);  // 10 s to wait, from the end of the mode
  EXPECT_EQ(referee_.PassModeScoreWait(Side::kRight), 0.0);
  Run(static_cast<int>(3.0 / 0.02) + 1);
  EXPECT_EQ(referee_.RequestPassMode(me, sim_, players_), PassModeAnswer::kStarted);
}

TEST_F(RefereeTest, PassModeEndsAtTheFirstTouch) {
  const Player me = Add(Side::kLeft, 8, 3.0, 2.0, 0.0);
  referee_.SetPlayMode(PlayMode::kPlayOn, sim_);
  Run(2);
  PlaceBall(3.3, 2.0);
  ASSERT_EQ(referee_.RequestPassMode(me, sim_, players_), PassModeAnswer::kStarted);
  Run(10);
  ASSERT_EQ(referee_.state().play_mode, PlayMode::kPassLeft);
  TouchBall(me);
  EXPECT_EQ(referee_.state().play_mode, PlayMode::kPlayOn);
}

// After its pass mode a team cannot score for 10 s unless two different teammates touched the
// ball, one after it left the 1 m circle: otherwise the goal is a goal kick.
TEST_F(RefereeTest, AGoalStraightOutOfPassModeIsAGoalKick) {
  const Player me = Add(Side::kLeft, 8, 3.0, 2.0, 0.0);
  const Player mate = Add(Side::kLeft, 9, 10.0, -3.0, 0.0);
  for (const bool passed : {false, true}) {
    SCOPED_TRACE(passed);
    referee_.SetPlayMode(PlayMode::kPlayOn, sim_);
    referee_.SetScore(0, 0);
    Run(200);  // past the retry wait of the previous round
    PlaceBall(3.3, 2.0);
    ASSERT_EQ(referee_.RequestPassMode(me, sim_, players_), PassModeAnswer::kStarted);
    TouchBall(me);  // ends pass mode: the first teammate's touch
    ASSERT_EQ(referee_.state().play_mode, PlayMode::kPlayOn);
    if (passed) TouchBall(mate);  // far outside the circle: a second teammate, cleared to score
    EXPECT_EQ(referee_.PassModeScoreWait(Side::kLeft) > 0.0, !passed);
    PlaceBall(14.9, 0.0);
    sim_.ball().SetVelocity(Eigen::Vector3d(2.0, 0.0, 0.0));
    for (int i = 0; i < 20 && referee_.state().play_mode == PlayMode::kPlayOn; ++i) Run(1);
    if (passed) {
      EXPECT_EQ(referee_.state().play_mode, PlayMode::kGoalLeft);
      EXPECT_EQ(referee_.state().score_left, 1);
    } else {
      EXPECT_EQ(referee_.state().play_mode, PlayMode::kGoalKickRight);
      EXPECT_EQ(referee_.state().score_left, 0);
    }
  }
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
