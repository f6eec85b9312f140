#include "nomo/simserver_client/tcp_connection.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "nomo/simserver_client/agent_link.h"
#include "nomo/simserver_client/framing.h"
#include "test_server.h"

namespace nomo::wire {
namespace {

using namespace std::chrono_literals;
using testing::TestServer;

std::unique_ptr<TcpConnection> ConnectTo(int port) {
  ConnectOptions o;
  o.port = port;
  o.attempts = 3;
  auto c = TcpConnection::Connect(o);
  if (!c) ADD_FAILURE() << c.error().message;
  return c ? std::move(c).value() : nullptr;
}

TEST(TcpConnectionTest, FramesAcrossPartialReads) {
  TestServer server([](int fd) {
    std::string bytes;
    AppendFrame("(time (now 1.00))", bytes);
    AppendFrame("(time (now 1.02))", bytes);
    for (char c : bytes) {  // one byte per write
      TestServer::SendAll(fd, std::string(1, c));
      std::this_thread::sleep_for(200us);
    }
    std::this_thread::sleep_for(100ms);
  });
  auto c = ConnectTo(server.port());
  ASSERT_TRUE(c);
  Received r = c->Receive(2000ms);
  ASSERT_EQ(r.status, ReceiveStatus::kMessage) << r.error;
  EXPECT_EQ(r.payload, "(time (now 1.00))");
  r = c->Receive(2000ms);
  ASSERT_EQ(r.status, ReceiveStatus::kMessage) << r.error;
  EXPECT_EQ(r.payload, "(time (now 1.02))");
}

TEST(TcpConnectionTest, EofIsReported) {
  TestServer server([](int) {});
  auto c = ConnectTo(server.port());
  ASSERT_TRUE(c);
  const Received r = c->Receive(2000ms);
  EXPECT_EQ(r.status, ReceiveStatus::kClosed);
  EXPECT_FALSE(c->is_open());
  EXPECT_FALSE(c->Send("(syn)").ok());
}

TEST(TcpConnectionTest, TimeoutWhenServerIsSilent) {
  TestServer server([](int fd) { TestServer::ReadFrame(fd); });
  auto c = ConnectTo(server.port());
  ASSERT_TRUE(c);
  const auto start = std::chrono::steady_clock::now();
  const Received r = c->Receive(100ms);
  EXPECT_EQ(r.status, ReceiveStatus::kTimeout);
  EXPECT_GE(std::chrono::steady_clock::now() - start, 90ms);
  EXPECT_TRUE(c->is_open());  // a timeout does not close the connection
  ASSERT_TRUE(c->Send("(bye)").ok());
}

TEST(TcpConnectionTest, OversizedFrameClosesWithAClearError) {
  TestServer server([](int fd) {
    TestServer::SendAll(fd, std::string("\x00\xa0\x00\x00", 4));  // announces 10 MB
    std::this_thread::sleep_for(200ms);
  });
  auto c = ConnectTo(server.port());
  ASSERT_TRUE(c);
  const Received r = c->Receive(2000ms);
  EXPECT_EQ(r.status, ReceiveStatus::kError);
  EXPECT_NE(r.error.find("10485760"), std::string::npos) << r.error;
  EXPECT_FALSE(c->is_open());
}

TEST(TcpConnectionTest, RefusedConnectionGivesUpWithReason) {
  int port = 0;
  { TestServer probe([](int) {}); port = probe.port(); ConnectTo(port); }  // port now closed
  ConnectOptions o;
  o.port = port;
  o.attempts = 3;
  o.initial_backoff = 10ms;
  auto c = TcpConnection::Connect(o);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find("cannot connect after 3 attempt(s)"), std::string::npos) << c.error().message;
  o.port = 70000;
  EXPECT_FALSE(TcpConnection::Connect(o).ok());
}

TEST(TcpConnectionTest, SyncModeLockStep) {
  // The server sends perception k, waits for the reply, which must end with (syn), then steps.
  constexpr int kCycles = 50;
  std::vector<std::string> replies;
  TestServer server([&replies](int fd) {
    replies.push_back(TestServer::ReadFrame(fd));  // scene alone
    for (int k = 0; k < kCycles; ++k) {
      std::string frame;
      char msg[128];
      std::snprintf(msg, sizeof msg, "(time (now %.2f))(GS (sl 0) (sr 0) (t 0.00) (pm BeforeKickOff))(HJ (n hj1) (ax %d.00))",
                    1.0 + 0.02 * k, k);
      AppendFrame(msg, frame);
      TestServer::SendAll(fd, frame);
      const std::string reply = TestServer::ReadFrame(fd);
      if (reply.empty()) return;
      replies.push_back(reply);
    }
  });
  auto model = LoadRobotModel(NOMO_CONFIG_DIR, 0);
  ASSERT_TRUE(model.ok());
  AgentLink link(ConnectTo(server.port()), *model, ServerMode::kSync);
  ASSERT_TRUE(link.CreateRobot(0, "NomoFC", 2000ms).ok());  // consumes perception 0, replies with init
  for (int k = 1; k < kCycles; ++k) {
    auto p = link.ReceivePerception(2000ms);
    ASSERT_TRUE(p.ok()) << p.error().message;
    EXPECT_NEAR((*p)->joint_angle_rad[JointId::kHeadYaw], k * 3.14159265358979 / 180.0, 1e-9);
    Actions a;
    a.joint_velocity_rad_s.Set(JointId::kHeadYaw, 0.5);
    ASSERT_TRUE(link.SendActions(a).ok());
  }
  EXPECT_FALSE(link.ReceivePerception(500ms).ok());  // the server is done and closed
  ASSERT_EQ(replies.size(), kCycles + 1u);
  EXPECT_EQ(replies[0], "(scene rsg/agent/nao/nao_hetero.rsg 0)");
  EXPECT_EQ(replies[1], "(init (unum 0)(teamname NomoFC))(syn)");
  for (int k = 2; k <= kCycles; ++k) EXPECT_EQ(replies[k], "(he1 0.50000)(syn)");
}

}  // namespace
}  // namespace nomo::wire
