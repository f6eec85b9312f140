#include "nomo/bus/recording.h"

#include <filesystem>
#include <fstream>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>
#include <google/protobuf/dynamic_message.h>
#include <gtest/gtest.h>

namespace nomo::bus {
namespace {

std::string TempPath(const char* name) { return (std::filesystem::path(::testing::TempDir()) / name).string(); }

TEST(RecordingTest, EveryMessageComesBackWithItsTopicAndTime) {
  const std::string path = TempPath("recording_round_trip.mcap");
  {
    auto rec = Recorder::Open(path);
    ASSERT_TRUE(rec) << rec.error().message;
    for (int i = 0; i < 500; ++i) {
      AgentBelief b;
      b.set_unum(static_cast<std::uint32_t>(i % 11 + 1));
      b.set_x_m(0.01 * i);
      b.mutable_header()->set_sim_time_s(0.02 * i);
      ASSERT_TRUE((*rec)->Record(BeliefTopic("NomoFC", i % 11 + 1), Kind::kBelief, b.SerializeAsString(), 0.02 * i));
      if (i % 5 == 0) {
        TeamPlan p;
        p.set_ball_player(static_cast<std::uint32_t>(i % 10 + 2));
        ASSERT_TRUE((*rec)->Record(PlanTopic("NomoFC"), Kind::kPlan, p.SerializeAsString(), 0.02 * i));
      }
    }
    EXPECT_EQ((*rec)->messages(), 600u);
    ASSERT_TRUE((*rec)->Close());
  }
  auto play = Playback::Open(path);
  ASSERT_TRUE(play) << play.error().message;
  int beliefs = 0, plans = 0;
  for (;;) {
    auto m = (*play)->Next();
    ASSERT_TRUE(m) << m.error().message;
    if (!*m) break;
    if ((*m)->kind == Kind::kBelief) {
      AgentBelief b;
      ASSERT_TRUE(b.ParseFromString((*m)->payload));
      EXPECT_EQ((*m)->topic, BeliefTopic("NomoFC", beliefs % 11 + 1));
      EXPECT_NEAR((*m)->sim_time_s, 0.02 * beliefs, 1e-9);
      EXPECT_DOUBLE_EQ(b.x_m(), 0.01 * beliefs);
      ++beliefs;
    } else {
      ++plans;
    }
  }
  EXPECT_EQ(beliefs, 500);
  EXPECT_EQ(plans, 100);
}

// The embedded schema is enough to read a message with no generated code (what Foxglove does).
TEST(RecordingTest, TheEmbeddedSchemaAloneDecodesTheMessages) {
  const std::string path = TempPath("recording_schema.mcap");
  {
    auto rec = Recorder::Open(path);
    ASSERT_TRUE(rec);
    GroundTruth t;
    t.set_play_mode("PlayOn");
    t.mutable_ball_m()->set_x(3.5);
    RobotTruth* r = t.add_robots();
    r->set_team("NomoFC");
    r->set_unum(10);
    ASSERT_TRUE((*rec)->Record(TruthTopic(), Kind::kTruth, t.SerializeAsString(), 1.0));
    ASSERT_TRUE((*rec)->Close());
  }
  std::map<std::uint16_t, mcap::Schema> schemas;
  std::map<std::uint16_t, mcap::Channel> channels;
  auto all = mcap::ReadAll(path, &schemas, &channels);
  ASSERT_TRUE(all) << all.error().message;
  ASSERT_EQ(all->size(), 1u);
  ASSERT_EQ(channels.size(), 1u);
  const mcap::Channel& ch = channels.begin()->second;
  EXPECT_EQ(ch.topic, "/truth");
  EXPECT_EQ(ch.message_encoding, "protobuf");
  const mcap::Schema& schema = schemas.at(ch.schema_id);
  EXPECT_EQ(schema.name, "nomo.bus.GroundTruth");
  EXPECT_EQ(schema.encoding, "protobuf");
  google::protobuf::FileDescriptorSet set;
  ASSERT_TRUE(set.ParseFromString(schema.data));
  google::protobuf::DescriptorPool pool;
  for (const auto& f : set.file()) ASSERT_NE(pool.BuildFile(f), nullptr);
  const google::protobuf::Descriptor* d = pool.FindMessageTypeByName(schema.name);
  ASSERT_NE(d, nullptr);
  google::protobuf::DynamicMessageFactory factory(&pool);
  std::unique_ptr<google::protobuf::Message> m(factory.GetPrototype(d)->New());
  ASSERT_TRUE(m->ParseFromString((*all)[0].data));
  const google::protobuf::Reflection* r = m->GetReflection();
  EXPECT_EQ(r->GetString(*m, d->FindFieldByName("play_mode")), "PlayOn");
  const google::protobuf::Message& ball = r->GetMessage(*m, d->FindFieldByName("ball_m"));
  EXPECT_DOUBLE_EQ(ball.GetReflection()->GetDouble(ball, ball.GetDescriptor()->FindFieldByName("x")), 3.5);
}

TEST(RecordingTest, AFileThatIsNoRecordingIsAnErrorNamingIt) {
  const std::string path = TempPath("not_a_recording.mcap");
  std::ofstream(path) << "hello";
  auto play = Playback::Open(path);
  if (play) {
    auto m = (*play)->Next();
    ASSERT_FALSE(m);
    EXPECT_NE(m.error().message.find(path), std::string::npos) << m.error().message;
  } else {
    EXPECT_NE(play.error().message.find(path), std::string::npos) << play.error().message;
  }
}

}  // namespace
}  // namespace nomo::bus
