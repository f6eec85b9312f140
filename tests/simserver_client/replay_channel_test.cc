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

TEST(ReplayChannelTest, MissingFileIsAnError) {
  auto channel = ReplayChannel::FromFile("/no/such/trace.txt");
  ASSERT_FALSE(channel.ok());
  EXPECT_EQ(channel.error().message, "/no/such/trace.txt: cannot open trace");
}

}  // namespace
}  // namespace nomo::wire
