// Skills: from an Intent and a world state to the one LocomotionRequest of the cycle.
#include "nomo/agent/skills.h"

#include <cmath>

#include <gtest/gtest.h>

#include "nomo/core/angles.h"

namespace nomo::agent {
namespace {

LocomotionLimits Limits() {
  LocomotionLimits l;
  l.max_forward_m_s = 0.3;
  l.max_backward_m_s = 0.15;
  l.max_side_m_s = 0.1;
  l.max_turn_rad_s = 0.5;
  l.kick_spot_forward_m = 0.17;
  l.kick_spot_left_m = -0.055;
  return l;
}

WorldState World(const Pose2& me, const Eigen::Vector2d& ball) {
  WorldState w;
  w.self.pose_in_team = me;
  w.self.torso_height_m = 0.4;
  w.ball.known = true;
  w.ball.age_s = 0.0;
  w.ball.position_in_team_m = ball;
  w.ball.distance_m = (ball - me.translation()).norm();
  return w;
}

Intent GoTo(double x, double y, double h) {
  Intent i;
  i.kind = Intent::Kind::kGoTo;
  i.target_in_team = Pose2(x, y, h);
  return i;
}

TEST(Skills, GoToWalksTowardsTheTargetAndTurnsTheShortWay) {
  Skills s(Limits());
  const LocomotionRequest ahead = s.Execute(GoTo(5, 0, 0), World(Pose2(0, 0, 0), {9, 9}), 0.0);
  EXPECT_EQ(ahead.motion, LocomotionRequest::Motion::kWalk);
  EXPECT_GT(ahead.forward_m_s, 0.25);
  EXPECT_NEAR(ahead.turn_rad_s, 0.0, 1e-9);
  const LocomotionRequest left = s.Execute(GoTo(0, 5, 0), World(Pose2(0, 0, 0), {9, 9}), 0.0);
  EXPECT_GT(left.turn_rad_s, 0.0);
  EXPECT_LT(left.forward_m_s, 0.05);  // turn first when the target is abeam
  const LocomotionRequest right = s.Execute(GoTo(0, -5, 0), World(Pose2(0, 0, 0), {9, 9}), 0.0);
  EXPECT_LT(right.turn_rad_s, 0.0);
}

TEST(Skills, GoToArrivesAndStands) {
  Skills s(Limits());
  EXPECT_EQ(s.Execute(GoTo(1.0, 1.0, 0.5), World(Pose2(1.02, 0.99, 0.45), {9, 9}), 0.0).motion, LocomotionRequest::Motion::kStand);
  // Close but facing the wrong way: turns on the spot.
  const LocomotionRequest r = s.Execute(GoTo(1.0, 1.0, 1.5), World(Pose2(1.02, 0.99, 0.0), {9, 9}), 0.0);
  EXPECT_EQ(r.motion, LocomotionRequest::Motion::kWalk);
  EXPECT_GT(r.turn_rad_s, 0.3);
}

LocomotionLimits SprintLimits() {
  LocomotionLimits l = Limits();
  l.has_sprint = true;
  l.sprint_max_turn_rad_s = 0.05;
  l.sprint_stop_m = 0.8;
  return l;
}

// A long go-to on a robot with a sprint gear runs straight at full speed, steering only within what the
// gear allows, with hysteresis on the bearing, and hands back to the usual steering before the target.
TEST(Skills, ALongRunHoldsStraightForTheSprintGearUntilItMustSlowDown) {
  const WorldState at_origin = World(Pose2(0, 0, 0), {9, 9});
  {
    Skills plain(Limits());  // no gear: steers on the bearing as always
    const LocomotionRequest r = plain.Execute(GoTo(6, 0.3, 0), at_origin, 0.0);
    EXPECT_NEAR(r.turn_rad_s, 1.5 * std::atan2(0.3, 6.0), 1e-9);
  }
  Skills s(SprintLimits());
  LocomotionRequest r = s.Execute(GoTo(6, 0.3, 0), at_origin, 0.0);  // bearing 0.05 rad, 6 m
  EXPECT_EQ(r.motion, LocomotionRequest::Motion::kWalk);
  EXPECT_DOUBLE_EQ(r.forward_m_s, 0.3);
  EXPECT_NEAR(r.turn_rad_s, 0.05, 1e-12);  // 1.5 x 0.05 rad, clamped to the gear's limit
  EXPECT_EQ(r.side_m_s, 0.0);
  // Once running, a bearing of 0.25 rad keeps it (it would not have started it) ...
  r = s.Execute(GoTo(6, 6 * std::tan(0.25), 0), at_origin, 0.1);
  EXPECT_NEAR(r.turn_rad_s, 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(r.forward_m_s, 0.3);
  // ... 0.4 rad ends it: the usual turn, and slower.
  r = s.Execute(GoTo(6, 6 * std::tan(0.4), 0), at_origin, 0.2);
  EXPECT_NEAR(r.turn_rad_s, 0.5, 1e-12);
  EXPECT_LT(r.forward_m_s, 0.3);
  // And 0.25 rad does not start it again.
  r = s.Execute(GoTo(6, 6 * std::tan(0.25), 0), at_origin, 0.3);
  EXPECT_NEAR(r.turn_rad_s, 0.375, 1e-9);
  // A target nearer than sprint_run_min_m does not start it ...
  Skills near(SprintLimits());
  r = near.Execute(GoTo(3, 0.1, 0), at_origin, 0.0);
  EXPECT_NEAR(r.turn_rad_s, 1.5 * std::atan2(0.1, 3.0), 1e-9);
  // ... and a started run hands back within far_m + the gear's stopping distance (0.6 + 0.8 m).
  Skills run(SprintLimits());
  run.Execute(GoTo(6, 0.3, 0), at_origin, 0.0);
  r = run.Execute(GoTo(1.5, 0.3, 0), at_origin, 0.1);
  EXPECT_NEAR(r.turn_rad_s, 0.05, 1e-12);  // 1.53 m: still running
  r = run.Execute(GoTo(1.3, 0.3, 0), at_origin, 0.2);
  EXPECT_NEAR(r.turn_rad_s, 1.5 * std::atan2(0.3, 1.3), 1e-9);
  // Less than full speed never runs for the gear.
  Skills slow(SprintLimits());
  Intent i = GoTo(6, 0.3, 0);
  i.speed_fraction = 0.8;
  r = slow.Execute(i, at_origin, 0.0);
  EXPECT_NEAR(r.turn_rad_s, 1.5 * std::atan2(0.3, 6.0), 1e-9);
}

TEST(Skills, DribbleGoesAroundTheBallBeforePushingIt) {
  Skills s(Limits());
  Intent d;
  d.kind = Intent::Kind::kDribble;
  d.ball_target_in_team_m = {15, 0};
  // Behind the ball, facing the goal: straight through it.
  const LocomotionRequest push = s.Execute(d, World(Pose2(-0.3, 0, 0), {0, 0}), 0.0);
  EXPECT_GT(push.forward_m_s, 0.1);
  EXPECT_LT(std::abs(push.turn_rad_s), 0.3);
  // In front of the ball facing our own goal: do not walk into it backwards towards our goal; the
  // target is beside the ball (turn away, not straight on).
  const LocomotionRequest around = s.Execute(d, World(Pose2(0.5, 0.05, kPi), {0, 0}), 0.0);
  EXPECT_GT(std::abs(around.turn_rad_s), 0.2);
}

TEST(Skills, KickStartsOnlyOnTheSpot) {
  const LocomotionLimits l = Limits();
  Skills s(l);
  Intent k;
  k.kind = Intent::Kind::kKick;
  k.ball_target_in_team_m = {15, 0};
  // The ball exactly on the right foot's spot: stand still for the settling time, then kick.
  const SkillConfig c;
  const Pose2 me(-l.kick_spot_forward_m - 0.01, -l.kick_spot_left_m, 0.0);
  EXPECT_EQ(s.Execute(k, World(me, {0, 0}), 0.0).motion, LocomotionRequest::Motion::kStand);
  EXPECT_EQ(s.Execute(k, World(me, {0, 0}), 0.5 * c.kick_settle_s).motion, LocomotionRequest::Motion::kStand);
  EXPECT_EQ(s.Execute(k, World(me, {0, 0}), c.kick_settle_s + 0.02).motion, LocomotionRequest::Motion::kKickRight);
  // Mirrored: the left foot.
  Skills s2(l);
  const Pose2 me_left(-l.kick_spot_forward_m - 0.01, l.kick_spot_left_m, 0.0);
  EXPECT_EQ(s2.Execute(k, World(me_left, {0, 0}), 0.0).motion, LocomotionRequest::Motion::kStand);
  EXPECT_EQ(s2.Execute(k, World(me_left, {0, 0}), c.kick_settle_s + 0.02).motion, LocomotionRequest::Motion::kKickLeft);
  // Off the spot during the settling (the ball rolled 10 cm): no kick, stepping again.
  Skills moved(l);
  EXPECT_EQ(moved.Execute(k, World(me, {0, 0}), 0.0).motion, LocomotionRequest::Motion::kStand);
  EXPECT_EQ(moved.Execute(k, World(me, {0.1, 0}), c.kick_settle_s + 0.02).motion, LocomotionRequest::Motion::kWalk);
  // 10 cm short: step closer (at least the least effective step speed), no kick.
  Skills s3(l);
  const LocomotionRequest r = s3.Execute(k, World(Pose2(-l.kick_spot_forward_m - 0.10, -l.kick_spot_left_m, 0.0), {0, 0}), 0.0);
  EXPECT_EQ(r.motion, LocomotionRequest::Motion::kWalk);
  EXPECT_GT(r.forward_m_s, 0.0);
  // Facing 30 deg off: no kick.
  Skills s4(l);
  EXPECT_EQ(s4.Execute(k, World(Pose2(me.translation(), 0.5), {0, 0}), 0.0).motion, LocomotionRequest::Motion::kWalk);
}

TEST(Skills, FallenRobotsGetUpWhenTheyCanAndTheHeadTracksTheBall) {
  LocomotionLimits l = Limits();
  l.can_get_up = true;
  Skills s(l);
  WorldState w = World(Pose2(0, 0, 0), {1.0, 1.0});
  w.self.fallen = true;
  EXPECT_EQ(s.Execute(GoTo(5, 0, 0), w, 0.0).motion, LocomotionRequest::Motion::kGetUp);
  w.self.fallen = false;
  const LocomotionRequest r = s.Execute(GoTo(5, 0, 0), w, 0.0);
  EXPECT_NEAR(r.head_yaw_rad, kPi / 4.0, 1e-6);  // the ball is 45 deg to the left
  // The ball (0.5 m below the camera, 1.41 m away) stays inside the +-60 deg vertical view cone.
  EXPECT_LT(std::abs(-std::atan2(0.5, std::sqrt(2.0)) - r.head_pitch_rad), DegToRad(45.0));
  // Ball unknown: the head scans.
  w.ball.known = false;
  const double a = s.Execute(GoTo(5, 0, 0), w, 1.0).head_yaw_rad, b = s.Execute(GoTo(5, 0, 0), w, 2.5).head_yaw_rad;
  EXPECT_NE(a, b);
}

}  // namespace
}  // namespace nomo::agent

namespace nomo::agent {
namespace {

TEST(SkillConfig, TheShippedFileLoadsAndBadValuesNameThePlace) {
  auto c = LoadSkillConfig(std::string(NOMO_CONFIG_DIR) + "/skills.toml");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_NEAR(c->kick_heading_tolerance_rad, 0.14, 1e-3);
  const std::string path = ::testing::TempDir() + "/bad_skills.toml";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fputs("[skills]\nfar_m = -1\nfast = true\n", f);
    std::fclose(f);
  }
  auto bad = LoadSkillConfig(path);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("bad_skills.toml:2"), std::string::npos) << bad.error().message;
  EXPECT_NE(bad.error().message.find("fast"), std::string::npos) << bad.error().message;
}

// A robot standing on the straight line to a go-to's target: the go-to turns off the line to pass it
// (to the side with more room), and back towards the target once past; with path planning off it
// walks straight at it.
TEST(SkillsTest, AGoToWalksRoundAnOpponentInTheWay) {
  WorldState w = World(Pose2(0.0, 0.0, 0.0), Eigen::Vector2d(20.0, 0.0));
  PlayerState o;
  o.position_in_team_m = Eigen::Vector2d(1.5, 0.05);
  o.age_s = 0.0;
  w.opponents.push_back(o);
  const Intent go = GoTo(4.0, 0.0, 0.0);
  Skills planned(Limits());
  const LocomotionRequest a = planned.Execute(go, w, 0.0);
  EXPECT_LT(a.turn_rad_s, -0.05);  // to the right: the opponent stands a little to the left
  SkillConfig straight_config;
  straight_config.path.enabled = false;
  Skills straight(Limits(), straight_config);
  const LocomotionRequest b = straight.Execute(go, w, 0.0);
  EXPECT_NEAR(b.turn_rad_s, 0.0, 1e-9);
  // Level with it and past it, on the right: heading back to the target (a left turn).
  w.self.pose_in_team = Pose2(2.2, -0.7, 0.0);
  const LocomotionRequest c = planned.Execute(go, w, 0.1);
  EXPECT_GT(c.turn_rad_s, 0.05);
  // The shipped skills file turns it on.
  auto shipped = LoadSkillConfig(std::string(NOMO_CONFIG_DIR) + "/skills.toml");
  ASSERT_TRUE(shipped) << shipped.error().message;
  EXPECT_TRUE(shipped->path.enabled);
}

}  // namespace
}  // namespace nomo::agent
