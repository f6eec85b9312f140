#include "nomo/simserver_client/replay_channel.h"

#include <gtest/gtest.h>

#include "nomo/simserver_client/agent_link.h"

namespace nomo::wire {
namespace {

TEST(ReplayChannelTest, AgentRunsOfflineOnTheRecordedTrace) {
  auto channel = ReplayChannel::FromFile(std::string(NOMO_SHARED_DIR) + "/traces/agent_trace.txt");
  ASSERT_TRUE(channel.ok()) << channel.error().message;
  ASSERT_EQ((*channel)->size(), 300u);
  ReplayChannel* raw = channel.value().get();
  auto model = LoadRobotModel(NOMO_CONFIG_DIR, 0);
  ASSERT_TRUE(model.ok());
  AgentLink link(std::move(channel).value(), *model, ServerMode::kSync);
  int cycles = 0;
  while (true) {
    auto p = link.ReceivePerception(std::chrono::milliseconds(0));
    if (!p.ok()) {
      EXPECT_NE(p.error().message.find("end of trace"), std::string::npos);
      break;
    }
    Actions a;
    a.joint_velocity_rad_s.Set(JointId::kHeadYaw, -(*p)->joint_angle_rad[JointId::kHeadYaw]);
    ASSERT_TRUE(link.SendActions(a).ok());
    ++cycles;
  }
  EXPECT_EQ(cycles, 300);
  ASSERT_EQ(raw->sent().size(), 300u);
  for (const auto& s : raw->sent()) EXPECT_EQ(s.substr(s.size() - 5), "(syn)");
}

TEST(ReplayChannelTest, CreateRobotSendsSceneAloneThenInitInTheReplyToTheFirstPerception) {
  // The real server's bytes: its first perception, then one without a uniform, then the GS that
  // carries (unum 1) (team left) once the init sent in the reply to the first perception took effect.
  auto channel = ReplayChannel::FromFile(std::string(NOMO_SHARED_DIR) + "/traces/agent_trace.txt");
  ASSERT_TRUE(channel.ok()) << channel.error().message;
  ReplayChannel* raw = channel.value().get();
  auto model = LoadRobotModel(NOMO_CONFIG_DIR, 0);
  ASSERT_TRUE(model.ok());
  AgentLink link(std::move(channel).value(), *model, ServerMode::kSync);
  ASSERT_TRUE(link.CreateRobot(1, "NomoFC", std::chrono::milliseconds(0)).ok());
  ASSERT_EQ(raw->sent().size(), 2u);
  // An init in the scene's own message is ignored by rcssserver3d (traces/init_order.txt).
  EXPECT_EQ(raw->sent()[0], "(scene rsg/agent/nao/nao_hetero.rsg 0)");
  EXPECT_EQ(raw->sent()[1], "(init (unum 1)(teamname NomoFC))(syn)");
  auto p1 = link.ReceivePerception(std::chrono::milliseconds(0));
  ASSERT_TRUE(p1.ok()) << p1.error().message;
  EXPECT_FALSE((*p1)->game.unum.has_value());
  ASSERT_TRUE(link.SendActions({}).ok());
  auto p2 = link.ReceivePerception(std::chrono::milliseconds(0));
  ASSERT_TRUE(p2.ok()) << p2.error().message;
  EXPECT_EQ((*p2)->game.unum, 1);
  EXPECT_EQ((*p2)->game.side, Side::kLeft);
  EXPECT_EQ(raw->sent()[2], "(syn)");
}

TEST(ReplayChannelTest, CreateRobotWithoutAFirstPerceptionIsAnError) {
  auto model = LoadRobotModel(NOMO_CONFIG_DIR, 0);
  ASSERT_TRUE(model.ok());
  auto channel = std::make_unique<ReplayChannel>(std::vector<std::string>{});
  ReplayChannel* raw = channel.get();
  AgentLink link(std::move(channel), *model, ServerMode::kSync);
  const Status s = link.CreateRobot(1, "NomoFC", std::chrono::milliseconds(0));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("no first perception after (scene ...)"), std::string::npos) << s.error().message;
  ASSERT_EQ(raw->sent().size(), 1u);  // the scene, and no init into the void
}

TEST(ReplayChannelTest, MissingFileIsAnError) {
  auto channel = ReplayChannel::FromFile("/no/such/trace.txt");
  ASSERT_FALSE(channel.ok());
  EXPECT_EQ(channel.error().message, "/no/such/trace.txt: cannot open trace");
}

TEST(ReplayChannelTest, ABadPerceptionIsReportedWithTheWireTextRoundItsFault) {
  const std::string good = "(time (now 10.00))(GS (t 0.00) (pm BeforeKickOff))";
  const std::string bad = "(time (now 10.02))(GS (t 0.00) (pm BeforeKickOff))(hear Opp zero self hi)";
  auto model = LoadRobotModel(NOMO_CONFIG_DIR, 0);
  ASSERT_TRUE(model.ok());
  AgentLink link(std::make_unique<ReplayChannel>(std::vector<std::string>{good, bad, good}), *model, ServerMode::kSync);
  EXPECT_EQ(link.Receive(std::chrono::milliseconds(0)).event, AgentLink::Event::kPerception);
  const AgentLink::Received r = link.Receive(std::chrono::milliseconds(0));
  ASSERT_EQ(r.event, AgentLink::Event::kBadMessage);
  EXPECT_NE(r.error.find("time must be a number"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("(hear Opp zero self hi)"), std::string::npos) << r.error;  // the text, to find out why
  EXPECT_EQ(link.Receive(std::chrono::milliseconds(0)).event, AgentLink::Event::kPerception);  // and the next is read
}

}  // namespace
}  // namespace nomo::wire
