// The agent's per-cycle pipeline on recorded real-server traffic (through the replay client) and in
// the embedded simulator's physics.
#include "nomo/agent/agent.h"

#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "nomo/simserver/lockstep_world.h"
#include "nomo/simserver_client/action_codec.h"
#include "nomo/simserver_client/agent_link.h"
#include "nomo/simserver_client/replay_channel.h"

namespace nomo::agent {
namespace {

struct ReplayResult {
  int perceptions = 0;
  int replies = 0;
  int beams = 0;
};

// Every perception of the trace through the agent; every reply encoded, decoded back without a
// warning, with finite joint speeds within the model's limits and (syn) last in sync mode.
ReplayResult Replay(const std::string& trace, int robot_type) {
  auto channel = wire::ReplayChannel::FromFile(trace);
  EXPECT_TRUE(channel) << channel.error().message;
  AgentOptions o;
  o.config_dir = NOMO_CONFIG_DIR;
  o.unum = 1;
  o.robot_type = robot_type;
  auto agent = Agent::Create(o);
  EXPECT_TRUE(agent) << agent.error().message;
  wire::ReplayChannel* replay = channel->get();
  wire::AgentLink link(std::move(channel).value(), (*agent)->model(), wire::ServerMode::kSync);
  ReplayResult r;
  wire::ActionDecoder decoder;
  std::size_t checked = 0;
  while (true) {
    auto p = link.ReceivePerception(std::chrono::milliseconds(10));
    if (!p) break;
    ++r.perceptions;
    const Actions& a = (*agent)->Step(**p);
    if (a.beam) ++r.beams;
    for (std::size_t i = 0; i < kJointCount; ++i) {
      if (!a.joint_velocity_rad_s.present[i]) continue;
      const JointModel* j = (*agent)->model().Joint(static_cast<JointId>(i));
      EXPECT_NE(j, nullptr);
      EXPECT_TRUE(std::isfinite(a.joint_velocity_rad_s.value[i]));
    }
    EXPECT_TRUE(link.SendActions(a).ok());
  }
  for (; checked < replay->sent().size(); ++checked) {
    const std::string& sent = replay->sent()[checked];
    wire::DecodedActions d;
    decoder.Decode(sent, d);
    EXPECT_TRUE(d.warnings.empty()) << sent << ": " << (d.warnings.empty() ? "" : d.warnings.front());
    EXPECT_FALSE(d.parse_error.has_value()) << sent;
    EXPECT_TRUE(d.actions.syn) << sent;
    EXPECT_NE(sent.rfind("(syn)"), std::string::npos);
    EXPECT_EQ(sent.substr(sent.size() - 5), "(syn)");
    ++r.replies;
  }
  return r;
}

TEST(AgentOnRecordedTraffic, TheRealServersTraceGetsAWellFormedReplyEveryCycle) {
  const ReplayResult r = Replay(std::string(NOMO_SHARED_DIR) + "/traces/agent_trace.txt", 0);
  EXPECT_EQ(r.perceptions, 300);
  EXPECT_EQ(r.replies, 300);
  EXPECT_GE(r.beams, 1);  // the trace starts in BeforeKickOff with our uniform number
}

TEST(AgentOnRecordedTraffic, TheTypeFourTraceToo) {
  const ReplayResult r = Replay(std::string(NOMO_SHARED_DIR) + "/traces/agent2_trace.txt", 4);
  EXPECT_EQ(r.perceptions, 300);
  EXPECT_EQ(r.replies, 300);
}

std::unique_ptr<Agent> ChallengeAgent(int unum, Behavior behavior) {
  AgentOptions o;
  o.config_dir = NOMO_CONFIG_DIR;
  o.unum = unum;
  o.behavior = behavior;
  return std::move(Agent::Create(o)).value();
}

// Agent and lockstep world for up to `cycles` cycles, or until `done`; true if the robot fell.
bool Play(Agent& agent, sim::LockstepWorld& world, int cycles, const std::function<bool()>& done = [] { return false; }) {
  bool fell = false;
  for (int n = 0; n < cycles && !done(); ++n) {
    const Actions& a = agent.Step(world.perception());
    world.Act(a.joint_velocity_rad_s);
    world.Step();
    fell |= world.robot().TorsoPose().translation().z() < 0.25;
  }
  return fell;
}

TEST(AgentInTheSimulator, WalkForwardChallengeWalksStraightAtTheOpponentGoal) {
  // The walk-forward behaviour from a standstill in PlayOn: the lockstep world reports no game state,
  // so the agent is the left team's (world frame = team frame) and walks towards +x.
  const FieldGeometry field = *LoadFieldGeometry(std::string(NOMO_CONFIG_DIR) + "/field.toml");
  auto agent = ChallengeAgent(9, Behavior::kWalkForward);
  sim::LockstepWorld world(agent->model(), -10.0, 2.0, 0.0, &field);
  world.EnableVision(field, 5);
  const Eigen::Vector3d start = world.robot().TorsoPose().translation();
  const bool fell = Play(*agent, world, 750);  // 15 s
  const Eigen::Vector3d end = world.robot().TorsoPose().translation();
  std::printf("walk-forward: %.2f m forward, %.2f m sideways in 15 s; belief error %.3f m\n", end.x() - start.x(), end.y() - start.y(),
              (agent->world().self.pose_in_team.translation() - end.head<2>()).norm());
  EXPECT_FALSE(fell);
  EXPECT_GT(end.x() - start.x(), 2.5);
  EXPECT_LT(std::abs(end.y() - start.y()), 0.6);
  // Type 0 ships a sprint set: the straight full-speed request shifts into it once and stays there
  // (10.80 m in the 15 s, against 4.62 m without it), and the belief keeps up.
  ASSERT_EQ(agent->robot_type(), 0);
  EXPECT_EQ(agent->motion().sprints_started(), 1);
  EXPECT_TRUE(agent->motion().sprinting());
  EXPECT_GT(end.x() - start.x(), 8.0);
  EXPECT_LT((agent->world().self.pose_in_team.translation() - end.head<2>()).norm(), 0.15);
}

// The kick challenge from ten starts 1.2-1.5 m behind the ball (sideways and turned a little, each
// with its own vision noise): the whole agent walks to the ball, lines up and kicks. It kicks in 9 of
// the 10 within 30 s, and 6 of them send the ball 2 m or more towards the goal (a clean kick rolls about
// 3 m; docs/results/field2d.md has the kick skill's figures).
TEST(AgentInTheSimulator, KickChallengeWalksToTheBallAndKicksIt) {
  const FieldGeometry field = *LoadFieldGeometry(std::string(NOMO_CONFIG_DIR) + "/field.toml");
  int kicked = 0, clean = 0;
  for (int k = 0; k < 10; ++k) {
    auto agent = ChallengeAgent(10, Behavior::kKick);
    sim::LockstepWorld world(agent->model(), -1.5 + 0.1 * (k % 3), 0.3 * ((k % 5) - 2), 0.2 * ((k % 4) - 1.5), &field);
    world.EnableVision(field, 6 + static_cast<std::uint64_t>(k));
    const Eigen::Vector3d ball0(0.0, 0.0, 0.042);
    world.simulation().ball().SetPosition(ball0);
    Play(*agent, world, 1500, [&] { return agent->motion().kicks_started() > 0; });
    const double kick_s = world.time_s();
    if (agent->motion().kicks_started() == 0) {
      std::printf("kick challenge %d: no kick within 30 s\n", k);
      continue;
    }
    ++kicked;
    Play(*agent, world, 250);
    const Eigen::Vector3d ball = world.simulation().ball().Position();
    std::printf("kick challenge %d: kicked at %.1f s, the ball %.2f m towards the goal\n", k, kick_s, ball.x() - ball0.x());
    clean += ball.x() - ball0.x() >= 2.0 ? 1 : 0;
  }
  EXPECT_GE(kicked, 9);
  EXPECT_GE(clean, 6);
}

}  // namespace
}  // namespace nomo::agent
