// The world model hears its team: team-mates' positions and the ball from their messages, garbled or
// foreign messages counted and ignored.
#include <gtest/gtest.h>

#include "nomo/agent/world_model.h"
#include "nomo/strategy/team_message.h"

namespace nomo::agent {
namespace {

struct Config {
  FieldGeometry field = *LoadFieldGeometry(std::string(NOMO_CONFIG_DIR) + "/field.toml");
  RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  WorldModelConfig config = *LoadWorldModelConfig(std::string(NOMO_CONFIG_DIR) + "/worldmodel.toml");
};

Perception Standing(double t) {
  Perception p;
  p.server_time_s = t;
  p.game.side = Side::kLeft;
  p.game.unum = 2;
  p.game.play_mode = PlayMode::kPlayOn;
  p.accel_in_torso_m_s2 = Eigen::Vector3d(0, 0, 9.81);
  p.gyro_in_torso_rad_s = Eigen::Vector3d::Zero();
  return p;
}

HeardMessage From(const std::string& team, const std::string& text) {
  HeardMessage h;
  h.team = team;
  h.message = text;
  return h;
}

TEST(TeamHearing, TeamMatesAndTheBallFromTheirMessages) {
  const Config s;
  WorldModel wm(s.field, s.model, s.config, "NomoFC");
  wm.OnBeam(Pose2(-5.0, 0.0, 0.0));
  AttitudeFilter imu;
  strategy::TeamMessage m;
  m.unum = 9;
  m.position_in_team_m = Eigen::Vector2d(3.0, -2.0);
  m.heading_in_team_rad = 0.5;
  m.ball_known = true;
  m.ball_in_team_m = Eigen::Vector2d(4.0, -1.0);
  m.ball_age_s = 0.2;
  Perception p = Standing(10.0);
  p.heard = {From("NomoFC", strategy::EncodeTeamMessage(m)), From("NomoFC", "garbled(msg"), From("NomoFC", "hello"),
             From("Others", strategy::EncodeTeamMessage(m))};
  const WorldState& w = wm.Update(p, imu.Update(p, 0.02), {});
  ASSERT_EQ(w.teammates.size(), 1u);
  EXPECT_EQ(w.teammates[0].unum, 9);
  EXPECT_LT((w.teammates[0].position_in_team_m - m.position_in_team_m).norm(), 0.01);
  EXPECT_NEAR(*w.teammates[0].heading_in_team_rad, 0.5, 0.04);
  // We have never seen the ball: the team's is believed.
  EXPECT_TRUE(w.ball.known);
  EXPECT_LT((w.ball.position_in_team_m - m.ball_in_team_m).norm(), 0.01);
  EXPECT_NEAR(w.ball.age_s, 0.2 + 0.02, 1e-6);
  EXPECT_EQ(wm.bad_team_messages(), 2);  // two of ours that were not team messages; the other team's are not ours to count
  // Old news is forgotten.
  Perception later = Standing(10.0 + s.config.team.max_age_s + 0.1);
  const WorldState& w2 = wm.Update(later, imu.Update(later, 0.02), {});
  EXPECT_TRUE(w2.teammates.empty());
}

}  // namespace
}  // namespace nomo::agent
