#include "match/match_recorder.h"

#include <gtest/gtest.h>

#include <fstream>

namespace nomo::match {
namespace {

// The real server's monitor stream (traces/monitor_trace.txt: two probe robots, the trainer's
// PlayOn), through the recorder.
TEST(MatchRecorderTest, RecordsTheRealServersMonitorTrace) {
  std::ifstream in(std::string(NOMO_SHARED_DIR) + "/traces/monitor_trace.txt");
  ASSERT_TRUE(in);
  wire::MonitorScene scene;
  MatchRecorder recorder;
  std::string line;
  int messages = 0;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    ASSERT_TRUE(scene.Apply(line).ok()) << messages;
    recorder.Observe(scene);
    ++messages;
  }
  ASSERT_EQ(messages, 50);
  const nlohmann::json e = recorder.Events({scene.header().team_left, scene.header().team_right});
  ASSERT_EQ(e["play_modes"].size(), 2u);
  EXPECT_EQ(e["play_modes"][0]["mode"], "BeforeKickOff");
  EXPECT_EQ(e["play_modes"][1]["mode"], "PlayOn");
  // Both robots are tracked from the kick-off on, one a side.
  ASSERT_EQ(e["robots"].size(), 2u);
  EXPECT_NE(e["robots"][0]["side"], e["robots"][1]["side"]);
  EXPECT_EQ(e["fouls"].size(), 0u);
  EXPECT_EQ(recorder.play_mode(), PlayMode::kPlayOn);
}

TEST(MatchRecorderTest, SettingsLoadAndBadOnesNameTheKey) {
  auto s = LoadRecorderSettings(std::string(NOMO_CONFIG_DIR) + "/match.toml");
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_GT(s->touch_radius_m, 0.0);
  EXPECT_FALSE(s->touch_parts.empty());
  const std::string bad = ::testing::TempDir() + "/match_bad.toml";
  std::ofstream(bad) << "[recorder]\ntouch_radius_m = -1\ntouch_parts = []\n";
  auto b = LoadRecorderSettings(bad);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("recorder.touch_radius_m"), std::string::npos) << b.error().message;
}

}  // namespace
}  // namespace nomo::match
