#include "nomo/field2d/model.h"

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

}  // namespace
}  // namespace nomo::field2d
