#include "nomo/core/field.h"

#include <gtest/gtest.h>

#include <set>
#include <tuple>

#include "nomo/core/angles.h"

namespace nomo {
namespace {

FieldGeometry LoadDefault() {
  auto field = LoadFieldGeometry(std::string(NOMO_CONFIG_DIR) + "/field.toml");
  if (!field) ADD_FAILURE() << field.error().message;
  return field ? *field : FieldGeometry{};
}

TEST(FieldTest, DimensionsFromConfig) {
  const FieldGeometry f = LoadDefault();
  EXPECT_DOUBLE_EQ(f.length_m, 30.0);
  EXPECT_DOUBLE_EQ(f.width_m, 20.0);
  EXPECT_DOUBLE_EQ(f.goal_width_m, 2.1);
  EXPECT_DOUBLE_EQ(f.goal_depth_m, 0.6);
  EXPECT_DOUBLE_EQ(f.goal_height_m, 0.8);
  EXPECT_DOUBLE_EQ(f.PenaltyAreaHalfWidth(), 3.0);
  EXPECT_DOUBLE_EQ(f.centre_circle_radius_m, 2.0);
}

TEST(FieldTest, LandmarksAsInTheReference) {
  const FieldGeometry f = LoadDefault();
  const std::array<std::tuple<const char*, double, double, double>, 8> expected = {{
      {"F1L", -15, 10, 0}, {"F2L", -15, -10, 0}, {"F1R", 15, 10, 0}, {"F2R", 15, -10, 0},
      {"G1L", -15, 1.05, 0.8}, {"G2L", -15, -1.05, 0.8}, {"G1R", 15, 1.05, 0.8}, {"G2R", 15, -1.05, 0.8}}};
  for (std::size_t i = 0; i < 8; ++i) {
    const auto& [name, x, y, z] = expected[i];
    EXPECT_STREQ(f.landmarks[i].name, name);
    EXPECT_LT((f.landmarks[i].position_in_world_m - Eigen::Vector3d(x, y, z)).norm(), 1e-12) << name;
  }
}

// A segment as an unordered pair of rounded end points, so direction does not matter.
std::pair<std::pair<long, long>, std::pair<long, long>> Key(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  auto r = [](const Eigen::Vector2d& p) { return std::make_pair(std::lround(p.x() * 1e6), std::lround(p.y() * 1e6)); };
  auto ka = r(a), kb = r(b);
  return ka < kb ? std::make_pair(ka, kb) : std::make_pair(kb, ka);
}

TEST(FieldTest, TwentyOneLinesAsInTheReference) {
  const FieldGeometry f = LoadDefault();
  ASSERT_EQ(f.lines.size(), 21u);
  std::set<decltype(Key({}, {}))> got;
  for (const auto& l : f.lines) got.insert(Key(l.begin_in_world_m, l.end_in_world_m));
  using V = Eigen::Vector2d;
  std::vector<std::pair<V, V>> expected = {
      {V(0, -10), V(0, 10)},      {V(-15, -10), V(-15, 10)},  {V(15, -10), V(15, 10)},
      {V(15, 10), V(-15, 10)},    {V(15, -10), V(-15, -10)},  {V(13.2, 3), V(13.2, -3)},
      {V(13.2, 3), V(15, 3)},     {V(13.2, -3), V(15, -3)},   {V(-13.2, 3), V(-13.2, -3)},
      {V(-13.2, 3), V(-15, 3)},   {V(-13.2, -3), V(-15, -3)}};
  for (int i = 0; i < 10; ++i) {  // chords between 0, 36, ..., 324 degrees on radius 2
    const double a0 = DegToRad(36.0 * i), a1 = DegToRad(36.0 * (i + 1));
    expected.push_back({2.0 * V(std::cos(a0), std::sin(a0)), 2.0 * V(std::cos(a1), std::sin(a1))});
  }
  for (const auto& [a, b] : expected) {
    EXPECT_TRUE(got.count(Key(a, b))) << "missing line (" << a.transpose() << ")-(" << b.transpose() << ")";
  }
  EXPECT_EQ(got.size(), 21u);
}

TEST(FieldTest, TeamFramesMirrorTheRightTeam) {
  const Eigen::Vector2d own_goal_in_team(-15.0, 0.0);
  EXPECT_LT((TeamToWorld(Side::kLeft, own_goal_in_team) - Eigen::Vector2d(-15, 0)).norm(), 1e-12);
  EXPECT_LT((TeamToWorld(Side::kRight, own_goal_in_team) - Eigen::Vector2d(15, 0)).norm(), 1e-12);
  // The server flips both x and y for the right team (init positions, beams, hear directions).
  EXPECT_LT((TeamToWorld(Side::kRight, Eigen::Vector2d(-14.2, 9.2)) - Eigen::Vector2d(14.2, -9.2)).norm(), 1e-12);
  const Eigen::Vector2d p(3.5, -2.25);
  EXPECT_LT((WorldToTeam(Side::kRight, TeamToWorld(Side::kRight, p)) - p).norm(), 1e-12);
  EXPECT_LT((WorldFromTeam(Side::kRight) * p - TeamToWorld(Side::kRight, p)).norm(), 1e-12);
}

TEST(FieldTest, PenaltyAreas) {
  const FieldGeometry f = LoadDefault();
  EXPECT_TRUE(f.InPenaltyArea(Side::kLeft, {-14.0, 2.9}));
  EXPECT_FALSE(f.InPenaltyArea(Side::kLeft, {14.0, 0.0}));
  EXPECT_TRUE(f.InPenaltyArea(Side::kRight, {13.3, -2.0}));
  EXPECT_FALSE(f.InPenaltyArea(Side::kRight, {13.1, 0.0}));
  EXPECT_FALSE(f.InPenaltyArea(Side::kLeft, {-14.0, 3.1}));
}

TEST(FieldTest, BadConfigNamesThePlace) {
  const std::string dir = ::testing::TempDir();
  const std::string file = dir + "/bad_field.toml";
  {
    std::FILE* fh = std::fopen(file.c_str(), "w");
    ASSERT_NE(fh, nullptr);
    std::fputs("[field]\nlength_m = -30.0\nwidth_m = 20.0\ncolour = \"green\"\n", fh);
    std::fclose(fh);
  }
  auto f = LoadFieldGeometry(file);
  ASSERT_FALSE(f.ok());
  const std::string& msg = f.error().message;
  EXPECT_NE(msg.find(file + ":2:12: field.length_m = -30 is out of range"), std::string::npos) << msg;
  EXPECT_NE(msg.find(file + ":4:1: unknown key \"field.colour\""), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing table [goal]"), std::string::npos) << msg;
}

}  // namespace
}  // namespace nomo
