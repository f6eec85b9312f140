#include "nomo/field2d/model.h"

#include <cmath>

#include <gtest/gtest.h>

#include <fstream>

namespace nomo::field2d {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(Field2dModelTest, TheShippedModelLoadsAndWritesBackExactly) {
  auto m = LoadField2dModel(std::string(NOMO_CONFIG_DIR) + "/field2d.toml");
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_GE(m->ball.measured_stop_m.size(), 10u);
  for (const RobotTypeModel& t : m->types) {
    EXPECT_GT(t.max_forward_m_s, 0.1);
    EXPECT_GT(t.radius_m, 0.05);
  }
  auto again = LoadField2dModel(Write("again.toml", FormatField2dModel(*m, "# again\n")));
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(again->ball.drag_per_s, m->ball.drag_per_s);
  EXPECT_EQ(again->types[3].max_turn_rad_s, m->types[3].max_turn_rad_s);
}

TEST(Field2dModelTest, TheFittedRollMatchesTheSimulatorsLaunchesWithinFivePercent) {
  auto m = LoadField2dModel(std::string(NOMO_CONFIG_DIR) + "/field2d.toml");
  ASSERT_TRUE(m.ok()) << m.error().message;
  for (const auto& [v, d] : m->ball.measured_stop_m) EXPECT_NEAR(RollDistance(m->ball, v), d, 0.05 * d) << v << " m/s";
}

TEST(Field2dModelTest, BadFilesNameTheKey) {
  auto bad = LoadField2dModel(Write("bad.toml", "[ball]\ndecel_m_s2 = 0\ndrag_per_s = 0\nradius_m = 0.042\nmass_kg = 0.026\n"
                                                  "stop_speed_m_s = 0.01\nrestitution = 0.5\n"));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("bad.toml:2:"), std::string::npos) << bad.error().message;  // the line of the key
  EXPECT_NE(bad.error().message.find("decel_m_s2"), std::string::npos) << bad.error().message;
  EXPECT_NE(bad.error().message.find("no [[robot]] with type = 0"), std::string::npos) << bad.error().message;
  EXPECT_FALSE(LoadField2dModel("/no/such/field2d.toml").ok());
}

TEST(Field2dModelTest, RollDistanceClosedForms) {
  BallModel b;
  b.stop_speed_m_s = 0.0;
  b.drag_per_s = 2.0;
  EXPECT_NEAR(RollDistance(b, 4.0), 2.0, 1e-12);  // pure drag: v0 / b
  b.drag_per_s = 0.0;
  b.decel_m_s2 = 2.0;
  EXPECT_NEAR(RollDistance(b, 4.0), 4.0, 1e-12);  // pure deceleration: v0^2 / 2a
}

TEST(Field2dModelTest, LaunchSpeedIsTheInverseOfTheRoll) {
  auto m = LoadField2dModel(std::string(NOMO_CONFIG_DIR) + "/field2d.toml");
  ASSERT_TRUE(m.ok()) << m.error().message;
  for (double d : {0.1, 0.7, 2.031, 5.0, 12.0}) EXPECT_NEAR(RollDistance(m->ball, LaunchSpeedFor(m->ball, d)), d, 1e-6 * d) << d;
  EXPECT_EQ(LaunchSpeedFor(m->ball, 0.0), 0.0);
  EXPECT_NEAR(LaunchSpeedFor(m->ball, 2.031), 3.0, 0.03);  // the physics traces' 3 m/s roll (the fit: within 1 %)
}

// A drawn 2D kick rolls as the simulator's kicks did: the mean and the spread of the distance, and the
// direction's spread about the aim, within 10 % over many draws; the same seed draws the same kicks.
TEST(Field2dModelTest, DrawnKicksRollAsTheSimulatorsKicksWithinTenPercent) {
  auto m = LoadField2dModel(std::string(NOMO_CONFIG_DIR) + "/field2d.toml");
  ASSERT_TRUE(m.ok()) << m.error().message;
  for (int type = 0; type < kRobotTypeCount; ++type) {
    const RobotTypeModel& t = TypeOf(*m, type);
    if (type == 0 || type == 2 || type == 4) {
      EXPECT_FALSE(t.kicks.empty()) << "the default team's type " << type << " kicks";
    }
    if (t.kicks.empty()) continue;  // a type that never kicked in the trials: its 2D robot cannot either
    double measured_mean = 0.0;
    for (const KickSample& k : t.kicks) measured_mean += k.distance_m;
    measured_mean /= static_cast<double>(t.kicks.size());
    Rng rng(7 + static_cast<std::uint64_t>(type));
    const double aim = 0.4;
    double sum = 0.0, sum_sq = 0.0, dir_sq = 0.0;
    constexpr int kDraws = 4000;
    for (int i = 0; i < kDraws; ++i) {
      const Eigen::Vector2d v = KickVelocity(*m, type, aim, &rng);
      const double d = RollDistance(m->ball, v.norm());
      sum += d;
      sum_sq += d * d;
      if (v.norm() > 0) dir_sq += std::pow(std::remainder(std::atan2(v.y(), v.x()) - aim, 2 * M_PI), 2);
    }
    const double mean = sum / kDraws, sd = std::sqrt(std::max(0.0, sum_sq / kDraws - mean * mean));
    EXPECT_NEAR(mean, measured_mean, 0.1 * measured_mean) << "type " << type;
    EXPECT_NEAR(mean, t.kick_distance_m, 0.1 * t.kick_distance_m) << "type " << type;
    EXPECT_NEAR(sd, t.kick_distance_sd_m, 0.1 * t.kick_distance_sd_m + 0.01) << "type " << type;
    EXPECT_NEAR(std::sqrt(dir_sq / kDraws), t.kick_direction_sd_rad, 0.1 * t.kick_direction_sd_rad + 1e-3) << "type " << type;
    // Without a generator: the mean distance straight along the aim.
    const Eigen::Vector2d exact = KickVelocity(*m, type, aim, nullptr);
    EXPECT_NEAR(RollDistance(m->ball, exact.norm()), t.kick_distance_m, 1e-6);
    EXPECT_NEAR(std::atan2(exact.y(), exact.x()), aim, 1e-12);
    Rng a(3), b(3);
    EXPECT_EQ(KickVelocity(*m, type, aim, &a), KickVelocity(*m, type, aim, &b));
  }
  // The get-ups were measured too: each type stood up from most falls, in a few seconds.
  for (int type = 0; type < kRobotTypeCount; ++type) {
    EXPECT_GT(TypeOf(*m, type).getup_success, 0.5) << type;
    EXPECT_GT(TypeOf(*m, type).getup_s, 2.0) << type;
    if (!TypeOf(*m, type).kicks.empty()) {
      EXPECT_GT(TypeOf(*m, type).kick_lineup_s, 0.0) << type;
    }
  }
}

}  // namespace
}  // namespace nomo::field2d
