#include "match/match_recorder.h"

#include <gtest/gtest.h>

#include <fstream>
#include <optional>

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
  // The two probes stand far apart: no contact, no fall.
  EXPECT_EQ(e["contacts"]["robot_contacts"], 0);
  EXPECT_EQ(e["contacts"]["falls"], 0);
}

// Passes: a touch followed by a team-mate's next touch at least 1 m on, in play; a touch by the other
// team is none, nor the same player touching again, nor a team-mate's touch in a scrum, nor anything
// outside play.
TEST(MatchRecorderTest, CountsAPassWhenATeamMateTouchesTheBallNext) {
  MatchRecorder recorder;
  const auto truth = [](Side side, int unum, double ball_x) {
    wire::GroundTruth g;
    g.ball_in_world_m = Eigen::Vector3d(ball_x, 0.0, 0.042);
    wire::RobotTruth r;
    r.side = side;
    r.unum = unum;
    r.parts["rfoot"] = Pose3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(ball_x - 0.1, 0.0, 0.02));
    g.robots.push_back(r);
    return g;
  };
  recorder.ObserveBall(truth(Side::kLeft, 7, 0.0), PlayMode::kPlayOn, 0.02);
  recorder.ObserveBall(truth(Side::kLeft, 7, 0.1), PlayMode::kPlayOn, 0.04);   // the same player again
  recorder.ObserveBall(truth(Side::kLeft, 9, 3.0), PlayMode::kPlayOn, 0.06);   // a pass to 9
  recorder.ObserveBall(truth(Side::kRight, 4, 4.0), PlayMode::kPlayOn, 0.08);  // lost to the other team
  recorder.ObserveBall(truth(Side::kRight, 5, 2.0), PlayMode::kKickInLeft, 0.10);  // not in play
  recorder.ObserveBall(truth(Side::kRight, 6, 1.0), PlayMode::kPlayOn, 0.12);  // the right team's pass
  recorder.ObserveBall(truth(Side::kRight, 7, 1.3), PlayMode::kPlayOn, 0.14);  // a scrum: 0.3 m on
  const nlohmann::json e = recorder.Events({"A", "B"});
  EXPECT_EQ(e["passes"]["left"], 1);
  EXPECT_EQ(e["passes"]["right"], 1);
  EXPECT_EQ(e["ball"]["touches"], 6);
}

// A shot: after a touch near the other goal the ball rolls into the goal mouth at speed, counted once;
// not a ball still at the foot, nor one rolling wide, nor one too slow.
TEST(MatchRecorderTest, CountsAShotOncePerTouch) {
  auto settings = LoadRecorderSettings(std::string(NOMO_CONFIG_DIR) + "/match.toml");
  ASSERT_TRUE(settings.ok()) << settings.error().message;
  MatchRecorder recorder(*settings);
  const auto truth = [](std::optional<Side> side, double x, double y) {
    wire::GroundTruth g;
    g.ball_in_world_m = Eigen::Vector3d(x, y, 0.042);
    if (side) {
      wire::RobotTruth r;
      r.side = *side;
      r.unum = 9;
      r.parts["rfoot"] = Pose3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x - 0.1, y, 0.02));
      g.robots.push_back(r);
    }
    return g;
  };
  const PlayMode on = PlayMode::kPlayOn;
  recorder.ObserveBall(truth(Side::kLeft, 12.0, 0.2), on, 0.0);   // the left team's kick
  recorder.ObserveBall(truth(std::nullopt, 12.2, 0.2), on, 0.1);  // still at the foot
  recorder.ObserveBall(truth(std::nullopt, 12.6, 0.2), on, 0.5);  // free, 1 m/s at the goal: a shot
  recorder.ObserveBall(truth(std::nullopt, 13.0, 0.2), on, 0.9);  // the same shot
  recorder.ObserveBall(truth(Side::kRight, -12.0, 0.0), on, 1.0); // the right team's kick ...
  recorder.ObserveBall(truth(std::nullopt, -12.6, 1.5), on, 1.4); // ... wide of the posts
  recorder.ObserveBall(truth(Side::kRight, -12.0, 0.0), on, 2.0); // again, at the goal, but slowly:
  for (int i = 1; i <= 8; ++i) recorder.ObserveBall(truth(std::nullopt, -12.0 - 0.1 * i, 0.0), on, 2.0 + 0.4 * i);  // 0.25 m/s
  const nlohmann::json e = recorder.Events({"A", "B"});
  EXPECT_EQ(e["shots"]["left"], 1);
  EXPECT_EQ(e["shots"]["right"], 0);
}

// Two robots in play come within the contact distance; one of them is on the ground a second later
// (a fall after the contact), the other falls much later (not the contact's); a contact that goes on
// is one contact.
TEST(MatchRecorderTest, CountsContactsAndTheFallsAfterThem) {
  MatchRecorder recorder;
  const auto truth = [](double x2, double z1, double z2) {
    wire::GroundTruth g;
    for (int k = 0; k < 2; ++k) {
      wire::RobotTruth r;
      r.side = k == 0 ? Side::kLeft : Side::kRight;
      r.unum = 1;
      r.parts["torso"] = Pose3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(k == 0 ? 0.0 : x2, 0.0, k == 0 ? z1 : z2));
      g.robots.push_back(r);
    }
    return g;
  };
  recorder.ObserveContacts(truth(2.0, 0.35, 0.35), 10.0);  // apart
  recorder.ObserveContacts(truth(0.25, 0.35, 0.35), 10.1);  // in contact
  recorder.ObserveContacts(truth(0.2, 0.35, 0.35), 10.2);   // still: the same contact
  recorder.ObserveContacts(truth(0.2, 0.1, 0.35), 11.1);    // the left one is down: after the contact
  recorder.ObserveContacts(truth(1.5, 0.1, 0.35), 12.0);
  recorder.ObserveContacts(truth(1.5, 0.1, 0.1), 20.0);     // the right one falls alone
  const nlohmann::json e = recorder.Events({"A", "B"});
  EXPECT_EQ(e["contacts"]["robot_contacts"], 2);
  EXPECT_EQ(e["contacts"]["falls"], 2);
  EXPECT_EQ(e["contacts"]["falls_after_contact"], 1);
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
