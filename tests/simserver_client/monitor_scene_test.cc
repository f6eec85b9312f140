#include "nomo/simserver_client/monitor_scene.h"

#include <gtest/gtest.h>

#include "nomo/core/angles.h"
#include "nomo/core/rng.h"
#include "nomo/simserver_client/monitor_client.h"
#include "nomo/simserver_client/replay_channel.h"
#include "trace_util.h"

namespace nomo::wire {
namespace {

TEST(MonitorSceneTest, FirstMessageIsAFullSceneWithThePlayModeList) {
  const auto msgs = testing::ReadTrace("monitor_trace.txt");
  ASSERT_EQ(msgs.size(), 50u);
  MonitorScene scene;
  const Status s = scene.Apply(msgs[0]);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(scene.full_states(), 1);
  ASSERT_EQ(scene.header().play_modes.size(), kPlayModeCount);
  for (std::size_t i = 0; i < kPlayModeCount; ++i) {
    EXPECT_EQ(scene.header().play_modes[i], ToWireString(static_cast<PlayMode>(i)));
  }
  EXPECT_DOUBLE_EQ(scene.header().constants.at("FieldLength"), 30.0);
  EXPECT_DOUBLE_EQ(scene.header().constants.at("BallRadius"), 0.042);
  EXPECT_EQ(scene.header().play_mode, PlayMode::kBeforeKickOff);
  const GroundTruth truth = scene.Truth();
  ASSERT_TRUE(truth.ball_in_world_m.has_value());
  EXPECT_LT((*truth.ball_in_world_m - Eigen::Vector3d(0, 0, 0.042)).norm(), 0.01);
  EXPECT_TRUE(truth.robots.empty());
}

TEST(MonitorSceneTest, WholeTraceAppliesAndTracksRobots) {
  const auto msgs = testing::ReadTrace("monitor_trace.txt");
  MonitorScene scene;
  for (std::size_t i = 0; i < msgs.size(); ++i) {
    const Status s = scene.Apply(msgs[i]);
    ASSERT_TRUE(s.ok()) << "message " << i + 1 << ": " << s.error().message;
    EXPECT_FALSE(scene.needs_full_state()) << "message " << i + 1;
  }
  EXPECT_EQ(scene.full_states(), 5);  // messages 1 and 9-12
  EXPECT_EQ(scene.partial_updates(), 45);
  EXPECT_EQ(scene.header().team_left, "Probe");
  EXPECT_EQ(scene.header().play_mode, PlayMode::kPlayOn);  // playMode PlayOn at message 31
  EXPECT_NEAR(scene.header().game_time_s, 0.8, 1e-9);
  const GroundTruth truth = scene.Truth();
  ASSERT_EQ(truth.robots.size(), 2u);
  const RobotTruth* probe = truth.Find(Side::kLeft, 1);
  ASSERT_NE(probe, nullptr);
  EXPECT_EQ(probe->robot_type, 0);
  std::string names;
  for (const auto& [k, v] : probe->parts) names += k + " ";
  EXPECT_EQ(probe->parts.size(), 12u) << names;  // torso, head, 2 x (upper arm, lower arm, thigh, shank, foot)
  const Pose3& torso = probe->parts.at("torso");
  // Beamed to (-2, 0) with noise <= 0.05 m; standing height about 0.385 m.
  EXPECT_NEAR(torso.translation().x(), -2.0, 0.06);
  EXPECT_NEAR(torso.translation().y(), 0.0, 0.06);
  EXPECT_NEAR(torso.translation().z(), 0.385, 0.03);
  // The feet are below the torso and on either side of it.
  EXPECT_LT(probe->parts.at("lfoot").translation().z(), 0.05);
  const Eigen::Vector3d l = torso.Inverse() * probe->parts.at("lfoot").translation();
  const Eigen::Vector3d r = torso.Inverse() * probe->parts.at("rfoot").translation();
  EXPECT_NEAR(l.x(), -0.055, 0.01);  // model frame: x = right
  EXPECT_NEAR(r.x(), 0.055, 0.01);
  // The second robot has the toe model and no uniform yet in these first messages.
  const RobotTruth& other = truth.robots[1].side == Side::kLeft ? truth.robots[0] : truth.robots[1];
  EXPECT_EQ(other.robot_type, 4);
  EXPECT_TRUE(other.parts.count("ltoe"));
  EXPECT_TRUE(other.parts.count("rtoe"));
}

TEST(MonitorSceneTest, PartialBeforeFullAsksForAFullState) {
  const auto msgs = testing::ReadTrace("monitor_trace.txt");
  MonitorScene scene;
  ASSERT_TRUE(scene.Apply(msgs[1]).ok());
  EXPECT_TRUE(scene.needs_full_state());
  ASSERT_TRUE(scene.Apply(msgs[0]).ok());
  EXPECT_FALSE(scene.needs_full_state());
  // A partial update of another scene's shape (2 robots) does not fit the empty field.
  EXPECT_FALSE(scene.Apply(msgs[20]).ok());
  EXPECT_TRUE(scene.needs_full_state());
}

TEST(MonitorSceneTest, MalformedMessagesAreErrors) {
  MonitorScene scene;
  for (const std::string m : {"", "(", "((time abc))", "((play_mode 99))", "((time 1))(RSG 0 1)((nd TRF (SLT 1 2 3)))",
                              "((time 1))(XYZ 0 1)(())", "((foul 1 2))", "(time 1)"}) {
    EXPECT_FALSE(scene.Apply(m).ok()) << m;
  }
  Rng rng(3);
  const auto msgs = testing::ReadTrace("monitor_trace.txt");
  for (int i = 0; i < 500; ++i) {  // truncations and byte flips of real messages
    std::string m = msgs[static_cast<std::size_t>(i) % msgs.size()];
    m.resize(static_cast<std::size_t>(rng.Uniform(0, static_cast<double>(m.size()))));
    if (!m.empty()) m[static_cast<std::size_t>(rng.Uniform(0, static_cast<double>(m.size())))] ^= 0x5a;
    (void)scene.Apply(m);
  }
}

TEST(MonitorClientTest, ReplaysTheMonitorTrace) {
  auto channel = ReplayChannel::FromFile(std::string(NOMO_SHARED_DIR) + "/traces/monitor_trace.txt");
  ASSERT_TRUE(channel.ok());
  ReplayChannel* raw = channel.value().get();
  MonitorClient client(std::move(channel).value());
  int n = 0;
  while (client.Poll(std::chrono::milliseconds(0)).ok()) ++n;
  EXPECT_EQ(n, 50);
  EXPECT_TRUE(raw->sent().empty());  // never needed a full state
  ASSERT_TRUE(client.SendTrainerCommand(trainer::DropBall()).ok());
  EXPECT_EQ(raw->sent().back(), "(dropBall)");
}

TEST(TrainerTest, CommandsInTheServerSyntax) {
  using namespace trainer;
  EXPECT_EQ(AgentPos(Side::kLeft, 1, {-3, 0, 0.5}), "(agent (unum 1) (team Left) (pos -3 0 0.5))");
  EXPECT_EQ(AgentMove(Side::kRight, 7, {1, 2, 0.4}, DegToRad(-90)), "(agent (unum 7) (team Right) (move 1 2 0.4 -90))");
  EXPECT_EQ(AgentBattery(Side::kLeft, 2, 80), "(agent (unum 2) (team Left) (battery 80))");
  EXPECT_EQ(BallPos({1, 0, 0.04}), "(ball (pos 1 0 0.04))");
  EXPECT_EQ(BallPosVel({14.7, 0, 0.1}, {3, 0, 0}), "(ball (pos 14.7 0 0.1) (vel 3 0 0))");
  EXPECT_EQ(SetPlayMode(PlayMode::kPlayOn), "(playMode PlayOn)");
  EXPECT_EQ(SetPlayMode(PlayMode::kCornerKickLeft), "(playMode corner_kick_left)");
  EXPECT_EQ(KickOff(Side::kLeft), "(kickOff Left)");
  EXPECT_EQ(KickOff(std::nullopt), "(kickOff None)");
  EXPECT_EQ(SetTime(100), "(time 100)");
  EXPECT_EQ(SetScore(2, 1), "(score (left 2) (right 1))");
  EXPECT_EQ(Kill(Side::kRight, 3), "(kill (unum 3) (team Right))");
  EXPECT_EQ(Repos(Side::kRight, 1), "(repos (unum 1) (team Right))");
  EXPECT_EQ(Select(Side::kLeft, 1), "(select (unum 1) (team Left))");
  EXPECT_EQ(SelectNext(), "(select)");
  EXPECT_EQ(RequestFullState(), "(reqfullstate)");
  EXPECT_EQ(KillSim(), "(killsim)");
  EXPECT_EQ(GetAck(), "(getAck)");
  EXPECT_EQ(DropBall(), "(dropBall)");
}

}  // namespace
}  // namespace nomo::wire
