#include "nomo/simserver/agent_server.h"

#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <sstream>
#include <functional>
#include <mutex>
#include <thread>

#include "nomo/core/angles.h"
#include "nomo/simserver_client/agent_link.h"
#include "nomo/simserver_client/framing.h"
#include "nomo/simserver_client/tcp_connection.h"
#include "cycle_server.h"
#include "server_thread.h"

namespace nomo::sim {
namespace {

using namespace std::chrono_literals;

using testing::Connect;
using testing::ServerThread;

RobotModel Model(int type) { return *LoadRobotModel(NOMO_CONFIG_DIR, type); }

AgentServerOptions SyncOptions() {
  AgentServerOptions o;
  o.sync_mode = true;
  o.real_time = false;
  o.sync_timeout = 300ms;
  return o;
}

TEST(AgentServerTest, LifeCycleSceneInitPerceptionsDisconnect) {
  ServerThread st(SyncOptions());
  {
    wire::AgentLink link(Connect(st.port()), Model(4), wire::ServerMode::kSync);
    // Scene alone, init in the reply to the first perception (consumed by CreateRobot).
    ASSERT_TRUE(link.CreateRobot(0, "NomoFC", 2000ms).ok());
    // The perception built before the init was read: no uniform yet.
    auto p1 = link.ReceivePerception(2000ms);
    ASSERT_TRUE(p1.ok()) << p1.error().message;
    EXPECT_FALSE((*p1)->game.unum.has_value());
    ASSERT_TRUE(link.SendActions({}).ok());
    auto p = link.ReceivePerception(2000ms);
    ASSERT_TRUE(p.ok()) << p.error().message;
    EXPECT_EQ((*p)->game.unum, 1);  // the first GS after init carries unum and team (perception 2)
    EXPECT_EQ((*p)->game.side, Side::kLeft);
    EXPECT_EQ((*p)->joint_angle_rad.Count(), 24u);  // type 4 has toes
    EXPECT_EQ((*p)->game.play_mode, PlayMode::kBeforeKickOff);
    const double first_time = (*p)->server_time_s;
    ASSERT_TRUE(link.SendActions({}).ok());
    auto q = link.ReceivePerception(2000ms);
    ASSERT_TRUE(q.ok());
    EXPECT_FALSE((*q)->game.unum.has_value());  // only once
    EXPECT_NEAR((*q)->server_time_s - first_time, 0.02, 1e-9);
    for (int i = 0; i < 30; ++i) {
      ASSERT_TRUE(link.SendActions({}).ok());
      ASSERT_TRUE(link.ReceivePerception(2000ms).ok());
    }
    EXPECT_TRUE(st.LogContains("is NomoFC (left) number 1"));
  }
  st.Stop();
  st.server().RunCycle();  // in this thread now: the cycle that reads the EOF
  EXPECT_EQ(st.server().agent_count(), 0u);
  EXPECT_TRUE(st.server().simulation().robots().empty());  // robot removed on disconnect
}

// Runs one lock-step agent loop per thread: in sync mode every agent must answer every perception.
void RunAgents(int count, const std::function<void(int)>& agent) {
  std::vector<std::thread> threads;
  for (int i = 0; i < count; ++i) threads.emplace_back(agent, i);
  for (auto& t : threads) t.join();
}

TEST(AgentServerTest, InitPositionsAndTeams) {
  testing::CycleServer server;
  // Alpha's scene first: its robot is built first, its init read first, so Alpha is the first team
  // seen: Left. Beta asks for number 0: the first free one.
  testing::SteppedAgent alpha(server, 3, "Alpha", 0), beta(server, 0, "Beta", 1);
  ASSERT_TRUE(testing::JoinAll(server, {&alpha, &beta}));
  std::array<std::optional<int>, 2> unum;
  std::array<std::optional<Side>, 2> side;
  ASSERT_TRUE(testing::RunCycles(server, {&alpha, &beta}, 15, [&](std::size_t i, int, const Perception& p, Actions&) {
    if (p.game.unum) {
      unum[i] = p.game.unum;
      side[i] = p.game.side;
    }
  }));
  EXPECT_EQ(unum[0], 3);
  EXPECT_EQ(side[0], Side::kLeft);
  EXPECT_EQ(unum[1], 1);
  EXPECT_EQ(side[1], Side::kRight);
}

TEST(AgentServerTest, InitMovesToTheTeamsPosition) {
  ServerThread st(SyncOptions());
  wire::AgentLink a(Connect(st.port()), Model(0), wire::ServerMode::kSync);
  ASSERT_TRUE(a.CreateRobot(3, "Alpha", 2000ms).ok());
  for (int n = 0; n < 3; ++n) {
    ASSERT_TRUE(a.ReceivePerception(2000ms).ok());
    ASSERT_TRUE(a.SendActions({}).ok());
  }
  st.Stop();
  const Eigen::Vector3d torso = st.server().simulation().robots().begin()->second->TorsoPose().translation();
  // Left number 3 at (-14.2, 9.2 - 2 * 1.2).
  EXPECT_NEAR(torso.x(), -14.2, 0.02);
  EXPECT_NEAR(torso.y(), 6.8, 0.02);
}

TEST(AgentServerTest, CommandsActWithTheRealServersLatency) {
  ServerThread st(SyncOptions());
  wire::AgentLink link(Connect(st.port()), Model(0), wire::ServerMode::kSync);
  ASSERT_TRUE(link.CreateRobot(1, "NomoFC", 2000ms).ok());
  std::vector<double> head_deg;
  for (int n = 0; n < 8; ++n) {
    auto p = link.ReceivePerception(2000ms);
    ASSERT_TRUE(p.ok());
    head_deg.push_back(RadToDeg((*p)->joint_angle_rad[JointId::kHeadYaw]));
    Actions a;
    a.joint_velocity_rad_s.Set(JointId::kHeadYaw, n == 3 ? 1.0 : 0.0);  // one cycle of 1 rad/s
    ASSERT_TRUE(link.SendActions(a).ok());
  }
  // Sent after perception 3: perception 4 unchanged, perception 5 shows 1 rad/s x 0.02 s = 1.146 deg.
  EXPECT_NEAR(head_deg[4], 0.0, 1e-9);
  EXPECT_NEAR(head_deg[5], 1.15, 0.006);
  EXPECT_NEAR(head_deg[6], 1.15, 0.006);  // the zero command after it holds the joint
}

std::vector<std::string> RecordRun(std::uint64_t seed, int physics_threads = 1) {
  AgentServerOptions o = SyncOptions();
  o.seed = seed;
  o.physics_threads = physics_threads;
  ServerThread st(o);
  auto conn = Connect(st.port());
  wire::TcpConnection* raw = conn.get();
  wire::AgentLink link(std::move(conn), Model(0), wire::ServerMode::kSync);
  (void)raw;
  EXPECT_TRUE(link.CreateRobot(1, "NomoFC", 2000ms).ok());
  std::vector<std::string> messages;
  wire::PerceptionDecoder unused;
  for (int n = 0; n < 120; ++n) {
    const wire::Received r = link.channel().Receive(2000ms);
    EXPECT_EQ(r.status, wire::ReceiveStatus::kMessage);
    if (r.status != wire::ReceiveStatus::kMessage) break;
    messages.emplace_back(r.payload);
    Actions a;
    if (n == 1) a.beam = BeamRequest{-3.0, 2.0, 0.5};
    a.joint_velocity_rad_s.Set(JointId::kLHipPitch, n < 40 ? 1.5 : -0.5);
    a.joint_velocity_rad_s.Set(JointId::kRShoulderPitch, std::sin(n * 0.2));
    EXPECT_TRUE(link.SendActions(a).ok());
  }
  return messages;
}

TEST(AgentServerTest, SameSeedSameInputsSamePerceptionBytes) {
  const auto a = RecordRun(7);
  const auto b = RecordRun(7);
  ASSERT_EQ(a.size(), 120u);
  ASSERT_EQ(b.size(), 120u);
  int differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differ += a[i] != b[i];
  EXPECT_EQ(differ, 0);
  // No free-running: the robot is built in the first cycle; CreateRobot consumed perception 0.02.
  EXPECT_NE(a[0].find("(time (now 0.04))"), std::string::npos) << a[0].substr(0, 40);
  const auto c = RecordRun(8);  // another beam noise draw
  ASSERT_EQ(c.size(), 120u);
  differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differ += a[i] != c[i];
  EXPECT_GT(differ, 20);
}

TEST(AgentServerTest, BeamWithNoiseOnlyBeforeKickOff) {
  ServerThread st(SyncOptions());
  wire::AgentLink link(Connect(st.port()), Model(0), wire::ServerMode::kSync);
  ASSERT_TRUE(link.CreateRobot(2, "NomoFC", 2000ms).ok());
  for (int n = 0; n < 5; ++n) {
    ASSERT_TRUE(link.ReceivePerception(2000ms).ok());
    Actions a;
    if (n == 1) a.beam = BeamRequest{-5.0, 1.0, DegToRad(30.0)};  // after perception 2, which names the side
    ASSERT_TRUE(link.SendActions(a).ok());
  }
  st.Stop();
  const Pose3 torso = st.server().simulation().robots().begin()->second->TorsoPose();
  EXPECT_NEAR(torso.translation().x(), -5.0, 0.05 + 0.01);
  EXPECT_NEAR(torso.translation().y(), 1.0, 0.05 + 0.01);
  // Facing 30 deg left of the opponent goal: the model's forward axis (+y) points that way.
  const Eigen::Vector3d forward = torso.Rotate(Eigen::Vector3d::UnitY());
  EXPECT_NEAR(RadToDeg(std::atan2(forward.y(), forward.x())), 30.0, 10.0 + 0.5);
}

TEST(AgentServerTest, SilentAgentIsWarnedThenDroppedOthersGoOn) {
  // Cycle-driven: the one wait is the server's own sync timeout (a busy machine only lengthens it).
  testing::CycleServer server(SyncOptions());
  testing::SteppedAgent talker(server, 1, "NomoFC", 0), silent(server, 2, "NomoFC", 0);
  ASSERT_TRUE(testing::JoinAll(server, {&talker, &silent}));
  server.Cycle();
  ASSERT_TRUE(talker.Receive().ok());
  ASSERT_TRUE(talker.Send({}).ok());
  ASSERT_TRUE(silent.Receive().ok());  // and never answers
  EXPECT_EQ(server.get().agent_count(), 2u);
  int got = 0;
  for (int n = 0; n < 40; ++n) {
    server.Cycle();  // the first one waits for the silent agent: warned at 300 ms, dropped at 600 ms
    auto p = talker.Receive();
    ASSERT_TRUE(p.ok()) << p.error().message;
    ++got;
    ASSERT_TRUE(talker.Send({}).ok());
  }
  EXPECT_EQ(got, 40);
  EXPECT_TRUE(server.LogContains("no (syn) for 300 ms"));
  EXPECT_TRUE(server.LogContains("no (syn) within 600 ms; dropped"));
  EXPECT_EQ(server.get().agent_count(), 1u);
  EXPECT_GE(server.get().sync_stalls(), 1);  // the soak test counts on it
}

TEST(AgentServerTest, BogusLengthPrefixClosesOnlyThatConnection) {
  ServerThread st(SyncOptions());
  // What the real server waits on forever: a message without its length prefix, on a raw socket.
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(static_cast<std::uint16_t>(st.port()));
  ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
  const std::string raw = "(scene rsg/agent/nao/nao.rsg)";
  ASSERT_EQ(::send(fd, raw.data(), raw.size(), MSG_NOSIGNAL), static_cast<ssize_t>(raw.size()));
  wire::AgentLink good(Connect(st.port()), Model(0), wire::ServerMode::kSync);
  ASSERT_TRUE(good.CreateRobot(1, "NomoFC", 2000ms).ok());
  for (int n = 0; n < 20; ++n) {
    ASSERT_TRUE(good.ReceivePerception(2000ms).ok());
    ASSERT_TRUE(good.SendActions({}).ok());
  }
  char c;
  EXPECT_EQ(::recv(fd, &c, 1, 0), 0);  // closed by the server
  ::close(fd);
  EXPECT_TRUE(st.LogContains("frame header announces 678650725 bytes"));
}

TEST(AgentServerTest, NonNumericJointArgumentIsReadAsAtofDoesWithAWarning) {
  // rcssserver3d reads joint arguments with atof: (he1 abc) is (he1 0), (he1 1.5x) is (he1 1.5).
  ServerThread st(SyncOptions());
  auto conn = Connect(st.port());
  ASSERT_TRUE(conn->Send("(scene rsg/agent/nao/nao_hetero.rsg 0)").ok());
  std::vector<double> head_deg;
  for (int n = 0; n < 16; ++n) {
    const wire::Received r = conn->Receive(2000ms);
    ASSERT_EQ(r.status, wire::ReceiveStatus::kMessage);
    wire::PerceptionDecoder d;
    Perception p;
    ASSERT_TRUE(d.Decode(r.payload, p).ok());
    head_deg.push_back(RadToDeg(p.joint_angle_rad[JointId::kHeadYaw]));
    const char* reply = n == 0 ? "(init (unum 1)(teamname NomoFC))(he1 2.0)(syn)" : n == 5 ? "(he1 abc)(syn)" : n == 10 ? "(he1 -1.0x)(syn)" : "(syn)";
    ASSERT_TRUE(conn->Send(reply).ok());
  }
  // Moving at 2 rad/s until the "abc" (sent after perception 5) stops it: still from perception 7 on.
  EXPECT_GT(head_deg[6] - head_deg[5], 1.0);
  EXPECT_NEAR(head_deg[9], head_deg[7], 0.05);
  // "-1.0x" is -1 rad/s.
  EXPECT_LT(head_deg[14] - head_deg[13], -0.5);
  EXPECT_TRUE(st.LogContains("he1: velocity must be one number; read as 0.000000"));
  EXPECT_TRUE(st.LogContains("read as -1.000000"));
}

// The two openings recorded on rcssserver3d in traces/init_order.txt: what the agent sent, and the
// index of the first perception whose GS names the uniform (-1: none of the eight did).
struct RecordedOpening {
  std::string first_message;
  std::string init_reply;  // sent after perception 0; empty when init came with the scene
  int uniform_at = -1;
};

std::vector<RecordedOpening> ReadInitOrderTrace() {
  std::ifstream in(std::string(NOMO_SHARED_DIR) + "/traces/init_order.txt");
  std::vector<RecordedOpening> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("== sent: \"", 0) == 0) {
      RecordedOpening o;
      const std::size_t q = line.find('"', 10);
      o.first_message = line.substr(10, q - 10);
      const std::string reply_tag = "after perception 0: \"";
      const std::size_t after = line.find(reply_tag);
      if (after != std::string::npos) {
        const std::size_t b = after + reply_tag.size();
        o.init_reply = line.substr(b, line.find('"', b) - b);
      }
      out.push_back(o);
    } else if (!out.empty() && !line.empty() && std::isdigit(static_cast<unsigned char>(line[0]))) {
      std::istringstream ls(line);
      int index = -1;
      ls >> index;
      if (line.find("(unum ") != std::string::npos && out.back().uniform_at < 0) out.back().uniform_at = index;
    }
  }
  return out;
}

TEST(AgentServerTest, InitOrderAsRecordedOnTheRealServer) {
  const auto openings = ReadInitOrderTrace();
  ASSERT_EQ(openings.size(), 2u);
  EXPECT_EQ(openings[0].uniform_at, -1);  // scene and init in one message: never registered
  EXPECT_EQ(openings[1].uniform_at, 2);   // init in the reply to perception 0: named in perception 2
  for (const RecordedOpening& o : openings) {
    SCOPED_TRACE(o.first_message);
    ServerThread st(SyncOptions());
    auto conn = Connect(st.port());
    ASSERT_TRUE(conn->Send(o.first_message).ok());
    int uniform_at = -1;
    for (int n = 0; n < 8; ++n) {
      const wire::Received r = conn->Receive(2000ms);
      ASSERT_EQ(r.status, wire::ReceiveStatus::kMessage) << r.error;
      wire::PerceptionDecoder d;
      Perception p;
      ASSERT_TRUE(d.Decode(r.payload, p).ok());
      if (p.game.unum && uniform_at < 0) uniform_at = n;
      const std::string reply = n == 0 && !o.init_reply.empty() ? o.init_reply : "(syn)";
      // A beam as well: refused while the robot has no team.
      ASSERT_TRUE(conn->Send(n == 4 ? "(beam -3 2 0)" + reply : reply).ok());
    }
    EXPECT_EQ(uniform_at, o.uniform_at);
    st.Stop();
    const Eigen::Vector3d torso = st.server().simulation().robots().begin()->second->TorsoPose().translation();
    if (o.uniform_at < 0) {
      EXPECT_TRUE(st.LogContains("(init ...) before the robot exists ignored, as on rcssserver3d"));
      EXPECT_TRUE(st.LogContains("(beam ...) before (init ...) took effect ignored"));
      EXPECT_GT(std::abs(torso.x() + 3.0), 1.0);  // not beamed
      EXPECT_FALSE(st.LogContains("number 9"));
    } else {
      EXPECT_FALSE(st.LogContains("before the robot exists"));
      EXPECT_TRUE(st.LogContains("is NomoFC (left) number 9"));
      EXPECT_NEAR(torso.x(), -3.0, 0.06);
    }
  }
}

TEST(AgentServerTest, InitBeforeSceneIsIgnored) {
  ServerThread st(SyncOptions());
  auto conn = Connect(st.port());
  ASSERT_TRUE(conn->Send("(init (unum 2)(teamname NomoFC))").ok());
  ASSERT_TRUE(conn->Send("(scene rsg/agent/nao/nao_hetero.rsg 1)").ok());
  for (int n = 0; n < 5; ++n) {
    const wire::Received r = conn->Receive(2000ms);
    ASSERT_EQ(r.status, wire::ReceiveStatus::kMessage) << r.error;
    EXPECT_EQ(r.payload.find("(unum "), std::string::npos);
    ASSERT_TRUE(conn->Send("(syn)").ok());
  }
  st.Stop();
  EXPECT_TRUE(st.LogContains("(init ...) before the robot exists ignored"));
}

TEST(AgentServerTest, SimultaneousConnectsDoNotHangTheWorld) {
  ServerThread st(SyncOptions());
  std::atomic<int> finished{0};
  // Eight agents at the same moment, scene only: their robots stay unregistered, in the air.
  RunAgents(8, [&](int) {
    auto c = Connect(st.port());
    ASSERT_TRUE(c->Send("(scene rsg/agent/nao/nao_hetero.rsg 0)(syn)").ok());
    for (int n = 0; n < 30; ++n) {
      const wire::Received r = c->Receive(3000ms);
      ASSERT_EQ(r.status, wire::ReceiveStatus::kMessage) << "cycle " << n << ": " << r.error;
      ASSERT_TRUE(c->Send("(syn)").ok());
    }
    ++finished;
  });
  EXPECT_EQ(finished.load(), 8);
  st.Stop();
}

}  // namespace
}  // namespace nomo::sim
