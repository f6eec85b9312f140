#include "nomo/bus/bus.h"

#include <chrono>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

namespace nomo::bus {
namespace {

std::string Endpoint(const char* name) { return std::string("inproc://bus-test-") + name; }

// Subscriptions reach a publisher a moment after connecting: probe until one arrives.
void Settle(Publisher& pub, Subscriber& sub, const std::string& topic) {
  for (int i = 0; i < 200; ++i) {
    TeamPlan probe;
    pub.Publish(topic, probe, 0.0);
    if (sub.Receive(10)) {
      while (sub.Receive(20)) {
      }
      return;
    }
  }
  FAIL() << "the subscription never reached the publisher";
}

TEST(BusTest, EndpointsAreDerivedAndBadOnesNamed) {
  auto tcp = ParseEndpoint("tcp://127.0.0.1:5560");
  ASSERT_TRUE(tcp) << tcp.error().message;
  EXPECT_EQ(tcp->publish, "tcp://127.0.0.1:5560");
  EXPECT_EQ(tcp->subscribe, "tcp://127.0.0.1:5561");
  auto ipc = ParseEndpoint("ipc:///tmp/nomo");
  ASSERT_TRUE(ipc);
  EXPECT_EQ(ipc->publish, "ipc:///tmp/nomo.pub");
  EXPECT_EQ(ipc->subscribe, "ipc:///tmp/nomo.sub");
  for (const char* bad : {"", "tcp://127.0.0.1", "tcp://127.0.0.1:x", "tcp://127.0.0.1:65535", "tcp://:5560", "udp://a:1", "ipc://"}) {
    auto e = ParseEndpoint(bad);
    ASSERT_FALSE(e) << bad;
    EXPECT_NE(e.error().message.find(std::string("\"") + bad + "\""), std::string::npos) << e.error().message;
  }
}

TEST(BusTest, TopicsNameTheirType) {
  EXPECT_EQ(KindOfTopic(BeliefTopic("NomoFC", 7)), Kind::kBelief);
  EXPECT_EQ(KindOfTopic(PlanTopic("NomoFC")), Kind::kPlan);
  EXPECT_EQ(KindOfTopic(TruthTopic()), Kind::kTruth);
  for (const char* bad : {"", "/", "//plan", "/NomoFC/belief/", "/NomoFC/belief/12", "/NomoFC/belief/7x", "/NomoFC/plans", "NomoFC/plan"}) {
    EXPECT_FALSE(KindOfTopic(bad)) << bad;
  }
}

TEST(BusTest, AMessageArrivesWithItsHeader) {
  auto proxy = Proxy::Start(Endpoint("header"));
  ASSERT_TRUE(proxy) << proxy.error().message;
  auto pub = Publisher::Connect(Endpoint("header"), "NomoFC/7");
  auto sub = Subscriber::Connect(Endpoint("header"), {.prefixes = {BeliefPrefix("NomoFC"), PlanTopic("NomoFC")}});
  ASSERT_TRUE(pub && sub);
  Settle(**pub, **sub, PlanTopic("NomoFC"));
  AgentBelief b;
  b.set_unum(7);
  b.set_x_m(-3.25);
  ASSERT_TRUE((*pub)->Publish(BeliefTopic("NomoFC", 7), b, 12.34));
  auto r = (*sub)->Receive(1000, 12.3);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->topic, "/NomoFC/belief/7");
  EXPECT_EQ(r->kind, Kind::kBelief);
  EXPECT_EQ(r->header.schema_version(), kSchemaVersion);
  EXPECT_EQ(r->header.sender(), "NomoFC/7");
  EXPECT_DOUBLE_EQ(r->header.sim_time_s(), 12.34);
  EXPECT_GT(r->header.sequence(), 1u);  // after the probes
  EXPECT_DOUBLE_EQ(static_cast<const AgentBelief&>(*r->message).x_m(), -3.25);
  // Another team's topics are not subscribed.
  AgentBelief other;
  (*pub)->Publish(BeliefTopic("Other", 7), other, 12.34);
  EXPECT_FALSE((*sub)->Receive(100, 12.3));
}

TEST(BusTest, GarbageIsDroppedAndCountedAndTheNextGoodMessageArrives) {
  auto proxy = Proxy::Start(Endpoint("garbage"));
  ASSERT_TRUE(proxy);
  auto pub = Publisher::Connect(Endpoint("garbage"), "test");
  auto sub = Subscriber::Connect(Endpoint("garbage"), {.prefixes = {""}, .max_time_skew_s = 5.0});
  ASSERT_TRUE(pub && sub);
  Settle(**pub, **sub, PlanTopic("NomoFC"));
  const Counters before = (*sub)->counters();
  // Two topics of no known type, bytes that are no TeamPlan.
  (*pub)->PublishRaw("/NomoFC/plan-without-payload", "");
  (*pub)->PublishRaw("/NomoFC/nonsense", "");
  (*pub)->PublishRaw(PlanTopic("NomoFC"), std::string("\xff\xff\xff\xff\x0f", 5));
  // Another schema version, and a time far from the reader's.
  TeamPlan future;
  future.mutable_header()->set_schema_version(kSchemaVersion + 1);
  future.mutable_header()->set_sim_time_s(10.0);
  (*pub)->PublishRaw(PlanTopic("NomoFC"), future.SerializeAsString());
  TeamPlan late;
  (*pub)->Publish(PlanTopic("NomoFC"), late, 100.0);
  TeamPlan good;
  good.set_ball_player(9);
  (*pub)->Publish(PlanTopic("NomoFC"), good, 10.0);
  auto r = (*sub)->Receive(1000, 10.0);
  ASSERT_TRUE(r);
  EXPECT_EQ(static_cast<const TeamPlan&>(*r->message).ball_player(), 9u);
  const Counters& c = (*sub)->counters();
  EXPECT_EQ(c.dropped_malformed - before.dropped_malformed, 2u);
  EXPECT_EQ(c.dropped_unparsable - before.dropped_unparsable, 1u);
  EXPECT_EQ(c.dropped_version - before.dropped_version, 1u);
  EXPECT_EQ(c.dropped_time - before.dropped_time, 1u);
  EXPECT_EQ(c.dropped() - before.dropped(), 5u);
}

TEST(BusTest, AFrameWithoutATopicIsMalformed) {
  auto proxy = Proxy::Start(Endpoint("notopic"));
  ASSERT_TRUE(proxy);
  auto sub = Subscriber::Connect(Endpoint("notopic"));
  ASSERT_TRUE(sub);
  zmq::socket_t raw(Context(), zmq::socket_type::pub);
  raw.connect(proxy.value()->endpoints().publish);
  // Until the subscription has gone through, frames vanish: send until one is counted.
  for (int i = 0; i < 200 && (*sub)->counters().dropped_malformed == 0; ++i) {
    raw.send(zmq::str_buffer("no zero byte in here"), zmq::send_flags::none);
    EXPECT_FALSE((*sub)->Receive(10));
  }
  EXPECT_GT((*sub)->counters().dropped_malformed, 0u);
  EXPECT_EQ((*sub)->counters().received, 0u);
}

TEST(BusTest, ConflateKeepsOnlyTheLatestPlan) {
  auto proxy = Proxy::Start(Endpoint("conflate"));
  ASSERT_TRUE(proxy);
  auto pub = Publisher::Connect(Endpoint("conflate"), "NomoFC/coach");
  auto sub = Subscriber::Connect(Endpoint("conflate"), {.prefixes = {PlanTopic("NomoFC")}, .conflate = true});
  ASSERT_TRUE(pub && sub);
  Settle(**pub, **sub, PlanTopic("NomoFC"));
  for (int i = 1; i <= 100; ++i) {
    TeamPlan p;
    p.set_ball_player(static_cast<std::uint32_t>(i % 11 + 1));
    p.set_agents_heard(static_cast<std::uint32_t>(i));
    (*pub)->Publish(PlanTopic("NomoFC"), p, 0.02 * i);
  }
  // What arrives is one of the newest, and only a few: the old ones were replaced, not queued.
  // (ZeroMQ 4.3.4's conflate once lost the very last one here under load: an agent takes the next
  // plan 0.1 s later, so a recent one, not the last, is what is asserted.)
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the plans on their way first
  std::uint32_t newest = 0;
  int got = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (std::chrono::steady_clock::now() < deadline) {
    auto r = (*sub)->Receive(got == 0 ? 100 : 500);
    if (!r) {
      if (got > 0) break;
      continue;
    }
    ++got;
    newest = std::max(newest, static_cast<const TeamPlan&>(*r->message).agents_heard());
  }
  EXPECT_GE(newest, 90u);
  EXPECT_GE(got, 1);
  EXPECT_LE(got, 20);  // of 100 (on a loaded machine a few may still have been on their way)
}

// A reader that does not read: the publisher goes on at once, and the reader finds a bounded queue,
// not everything.
TEST(BusTest, ASlowReaderNeverBlocksAPublisherNorGrowsTheQueue) {
  auto proxy = Proxy::Start(Endpoint("slow"));
  ASSERT_TRUE(proxy);
  auto pub = Publisher::Connect(Endpoint("slow"), "NomoFC/3", 100);
  auto sub = Subscriber::Connect(Endpoint("slow"), {.prefixes = {""}, .high_water_mark = 100});
  ASSERT_TRUE(pub && sub);
  Settle(**pub, **sub, PlanTopic("NomoFC"));
  AgentBelief b;
  for (int i = 0; i < 20; ++i) b.add_players()->set_unum(static_cast<std::uint32_t>(i % 11 + 1));
  const int sent = 200000;
  const Counters before = (*pub)->counters();  // the probes'
  for (int i = 0; i < sent; ++i) (*pub)->Publish(BeliefTopic("NomoFC", 3), b, 1.0);
  const Counters& pc = (*pub)->counters();
  EXPECT_EQ(pc.published + pc.publish_dropped - before.published - before.publish_dropped, static_cast<std::uint64_t>(sent));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  int got = 0;
  while ((*sub)->Receive(50, 1.0)) ++got;
  EXPECT_GT(got, 0);
  EXPECT_LT(got, 2 * kProxyHighWaterMark + 1000);  // the queues on the way, not 200000
}

// Nobody takes messages in (a proxy that hangs): the publisher's queue fills, and every message past
// its high-water mark is dropped at once and counted.
TEST(BusTest, APublisherCountsWhatItCannotHandOn) {
  const std::string e = Endpoint("stuck");
  auto endpoints = ParseEndpoint(e);
  ASSERT_TRUE(endpoints);
  zmq::socket_t stuck(Context(), zmq::socket_type::xsub);
  stuck.set(zmq::sockopt::linger, 0);
  stuck.set(zmq::sockopt::rcvhwm, 10);
  stuck.bind(endpoints->publish);
  auto pub = Publisher::Connect(e, "NomoFC/3", 100);
  ASSERT_TRUE(pub);
  const unsigned char subscribe_all[] = {1};
  stuck.send(zmq::const_buffer(subscribe_all, 1), zmq::send_flags::none);  // then never reads
  ASSERT_TRUE((*pub)->WaitForSubscriber(5000));
  AgentBelief b;
  for (int i = 0; i < 10000; ++i) (*pub)->Publish(BeliefTopic("NomoFC", 3), b, 1.0);
  const Counters& c = (*pub)->counters();
  EXPECT_EQ(c.published + c.publish_dropped, 10000u);
  EXPECT_GT(c.publish_dropped, 9000u);  // about 100 + 10 (and the pipe's) went, the rest was dropped
}

TEST(BusTest, ASecondProxyOnAnIpcPathInUseIsRefused) {
  const std::string e = "ipc://" + ::testing::TempDir() + "/bus-test-in-use";
  auto first = Proxy::Start(e);
  ASSERT_TRUE(first) << first.error().message;
  auto second = Proxy::Start(e);
  ASSERT_FALSE(second);
  EXPECT_NE(second.error().message.find("in use"), std::string::npos) << second.error().message;
}

TEST(BusTest, AProxyOnATakenEndpointIsAnErrorNamingIt) {
  auto first = Proxy::Start(Endpoint("taken"));
  ASSERT_TRUE(first);
  auto second = Proxy::Start(Endpoint("taken"));
  ASSERT_FALSE(second);
  EXPECT_NE(second.error().message.find("inproc://bus-test-taken"), std::string::npos) << second.error().message;
}

}  // namespace
}  // namespace nomo::bus

namespace nomo::bus {
namespace {

TEST(BusTest, ATeamsEndpointComesFromTheConfig) {
  auto own = TeamEndpoint(std::string(NOMO_CONFIG_DIR) + "/bus.toml", "NomoFC");
  ASSERT_TRUE(own) << own.error().message;
  EXPECT_EQ(*own, "ipc:///tmp/nomo-bus-NomoFC");
  auto other = TeamEndpoint(std::string(NOMO_CONFIG_DIR) + "/bus.toml", "Guests");
  ASSERT_TRUE(other);
  EXPECT_EQ(*other, "ipc:///tmp/nomo-bus-Guests");
  const std::string bad = ::testing::TempDir() + "/bad_bus.toml";
  std::ofstream(bad) << "default = \"ipc:///tmp/x\"\n[teams]\nNomoFC = \"udp://nowhere\"\n";
  auto e = TeamEndpoint(bad, "NomoFC");
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("bad_bus.toml"), std::string::npos) << e.error().message;
  EXPECT_NE(e.error().message.find("udp://nowhere"), std::string::npos) << e.error().message;
}

}  // namespace
}  // namespace nomo::bus
