#include "match/match_recorder.h"
#include "match/match_report.h"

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
  // The logs a report draws from: each new player on the ball, each pass with both ends, and the ball
  // in play every ball_sample_s (0.2 s: all of this is within 0.2 s of the first sample).
  ASSERT_EQ(e["touch_log"].size(), 6u);
  EXPECT_EQ(e["touch_log"][1], nlohmann::json({0.06, "left", 9, 3.0, 0.0}));
  ASSERT_EQ(e["pass_log"].size(), 2u);
  EXPECT_EQ(e["pass_log"][0], nlohmann::json({0.06, "left", 7, 9, 0.1, 0.0, 3.0, 0.0}));
  EXPECT_EQ(e["pass_log"][1][1], "right");
  EXPECT_EQ(e["ball_track"].size(), 1u);  // 0.02 only: the others are closer than 0.2 s to it
}

TEST(MatchRecorderTest, ReportsEveryPlayersWalkAndFalls) {
  MatchRecorder recorder;
  const auto truth = [](double x, double z) {
    wire::GroundTruth g;
    wire::RobotTruth r;
    r.side = Side::kRight;
    r.unum = 4;
    r.robot_type = 2;
    r.parts["torso"] = Pose3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, 0.0, z));
    g.robots.push_back(r);
    return g;
  };
  recorder.ObserveContacts(truth(0.0, 0.35), 1.0);
  recorder.ObserveContacts(truth(0.0, 0.1), 2.0);
  recorder.ObserveContacts(truth(0.0, 0.35), 4.0);
  recorder.ObserveContacts(truth(0.0, 0.1), 6.0);
  const nlohmann::json e = recorder.Events({"A", "B"});
  ASSERT_EQ(e["players"].size(), 1u);
  EXPECT_EQ(e["players"][0]["side"], "right");
  EXPECT_EQ(e["players"][0]["falls"], 2);
  EXPECT_EQ(e["players"][0]["falls_after_contact"], 0);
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
  ASSERT_EQ(e["shot_log"].size(), 1u);
  EXPECT_EQ(e["shot_log"][0], nlohmann::json({0.5, "left", 9, 12.0, 0.2}));  // when it was seen, where the shooter touched it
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
  ASSERT_EQ(e["players"].size(), 2u);
  EXPECT_EQ(e["players"][0]["falls_after_contact"], 1);  // left 1
  EXPECT_EQ(e["players"][1]["falls"], 1);
  EXPECT_EQ(e["players"][1]["falls_after_contact"], 0);
}

// The report: one page, every section, the names escaped, goals with their scorer, and no outside
// resource (a CI artefact opens offline).
TEST(MatchReportTest, OnePageWithEverySection) {
  nlohmann::json record = {
      {"teams", {{"left", "Nomo<FC>"}, {"right", "Chase"}}},
      {"score", {{"left", 1}, {"right", 0}}},
      {"game_time_s", 600.0},
      {"complete", true},
      {"goals", {{{"time", 125.5}, {"side", "left"}, {"team", "Nomo<FC>"}, {"last_touch", {{"side", "left"}, {"unum", 9}}}, {"own_goal", false}}}},
      {"touch_log", {{10.0, "left", 9, 1.0, 2.0}, {20.0, "left", 7, 5.0, 2.0}, {30.0, "right", 3, -4.0, 0.0}}},
      {"pass_log", {{20.0, "left", 9, 7, 1.0, 2.0, 5.0, 2.0}}},
      {"shot_log", {{125.0, "left", 9, 12.0, 0.5}}},
      {"ball_track", {{10.0, 1.0, 2.0}, {15.0, 3.0, 2.0}, {25.0, 5.0, 2.0}, {35.0, -4.0, 0.0}}},
      {"players", {{{"side", "left"}, {"unum", 9}, {"type", 0}, {"walked_m", 123.4}, {"falls", 2}, {"falls_after_contact", 1}}}},
      {"fouls", {{{"time", 50.0}, {"type", "charging"}, {"side", "left"}, {"unum", 9}}}},
      {"agents", {{{"side", "left"}, {"unum", 9}, {"stats", {{"think_ms", {{"p50", 0.1}, {"p99", 0.9}, {"max", 3.0}}}}}}}}};
  const std::string html = MatchReportHtml(record);
  for (const char* id : {"id=\"score\"", "id=\"goals\"", "id=\"possession\"", "id=\"heatmap\"", "id=\"passes\"", "id=\"shots\"",
                         "id=\"players\"", "id=\"fouls\""}) {
    EXPECT_NE(html.find(id), std::string::npos) << id;
  }
  EXPECT_NE(html.find("Nomo&lt;FC&gt;"), std::string::npos);
  EXPECT_EQ(html.find("Nomo<FC>"), std::string::npos);
  EXPECT_NE(html.find("<td>2:05.5</td>"), std::string::npos);  // the goal's time
  EXPECT_NE(html.find("#9"), std::string::npos);               // its scorer
  EXPECT_NE(html.find("75 %"), std::string::npos);             // 3 of 4 samples: the left team's ball
  EXPECT_NE(html.find("1 pass<"), std::string::npos);
  EXPECT_NE(html.find("<td>123.4</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>0.900</td>"), std::string::npos);   // think p99
  EXPECT_EQ(html.find("http"), std::string::npos);             // nothing fetched
  EXPECT_EQ(html.find("<script"), std::string::npos);
  // 59.96 s is a minute, not "0:60.0".
  record["goals"][0]["time"] = 59.96;
  EXPECT_NE(MatchReportHtml(record).find("<td>1:00.0</td>"), std::string::npos);
  // An empty record still makes a page, and so does one with rows cut short or of the wrong kind.
  const std::string empty = MatchReportHtml(nlohmann::json::object());
  EXPECT_NE(empty.find("No goal."), std::string::npos);
  const nlohmann::json broken = {{"teams", "x"}, {"goals", {5, {{"time", "soon"}}}}, {"ball_track", {{1.0}, "x"}},
                                 {"touch_log", {{1.0}}}, {"pass_log", {{}}}, {"shot_log", {{2.0, "left"}}},
                                 {"players", {{{"unum", 3}}, 7}}, {"fouls", {{{"side", 4}}}}, {"agents", {1, {{"stats", 2}}}}};
  const std::string page = MatchReportHtml(broken);
  EXPECT_NE(page.find("id=\"players\""), std::string::npos);
  EXPECT_NE(MatchReportHtml(nlohmann::json::array()).find("No goal."), std::string::npos);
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
