#include "nomo/core/robot_model.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "nomo/core/angles.h"

namespace nomo {
namespace {

RobotModel Load(int type) {
  auto model = LoadRobotModel(NOMO_CONFIG_DIR, type);
  if (!model) ADD_FAILURE() << model.error().message;
  return model ? *model : RobotModel{};
}

TEST(RobotModelTest, EveryTypeWeighsTheSame) {
  for (int t = 0; t < kRobotTypeCount; ++t) EXPECT_NEAR(Load(t).TotalMassKg(), 4.6071, 1e-9) << "type " << t;
}

TEST(RobotModelTest, LowestFootPointBelowTorso) {
  const double expected[] = {0.385, 0.4216, 0.385, 0.4407, 0.385};  // reference section 4b, 4 decimals
  for (int t = 0; t < kRobotTypeCount; ++t) {
    EXPECT_NEAR(Load(t).LowestPointBelowTorsoM(), expected[t], 5e-5) << "type " << t;
  }
}

TEST(RobotModelTest, JointNamesAndCounts) {
  for (int t = 0; t < kRobotTypeCount; ++t) {
    const RobotModel m = Load(t);
    EXPECT_EQ(m.joints.size(), t == 4 ? 24u : 22u) << "type " << t;
    EXPECT_EQ(m.bodies.size(), t == 4 ? 25u : 23u) << "type " << t;
    EXPECT_EQ(m.HasToes(), t == 4);
    for (const auto& j : m.joints) {
      EXPECT_LT(j.min_rad, j.max_rad);
      EXPECT_NEAR(j.axis.norm(), 1.0, 1e-12);
      EXPECT_GE(j.child, 1);
      EXPECT_GE(j.parent, 0);
    }
  }
  const RobotModel m0 = Load(0);
  const JointModel* hip = m0.Joint(JointId::kLHipYawPitch);
  ASSERT_NE(hip, nullptr);
  EXPECT_EQ(m0.bodies[hip->child].name, "lhip1");
  EXPECT_EQ(m0.bodies[hip->parent].name, "torso");
  EXPECT_NEAR(hip->min_rad, DegToRad(-90), 1e-12);
  EXPECT_NEAR(hip->max_rad, DegToRad(1), 1e-12);
  EXPECT_LT((hip->axis - Eigen::Vector3d(-1, 0, -1).normalized()).norm(), 1e-4);
}

TEST(RobotModelTest, TypeSpecificFacts) {
  const RobotModel t2 = Load(2);
  EXPECT_DOUBLE_EQ(t2.Joint(JointId::kLAnklePitch)->max_speed_rad_s, 8.80667);
  EXPECT_DOUBLE_EQ(t2.Joint(JointId::kRAnkleRoll)->max_speed_rad_s, 3.47234);
  EXPECT_DOUBLE_EQ(Load(0).Joint(JointId::kRAnkleRoll)->max_speed_rad_s, 6.1395);
  const RobotModel t3 = Load(3);
  EXPECT_NEAR(t3.Joint(JointId::kRHipRoll)->anchor_in_torso_m.x(), 0.072954143, 1e-12);
  const RobotModel t4 = Load(4);
  const int toe = t4.BodyIndex("ltoe");
  ASSERT_GE(toe, 0);
  EXPECT_EQ(t4.bodies[toe].force_resistance, FootSensorId::kLeftToe);
  EXPECT_NEAR(t4.bodies[toe].mass_kg, 0.022199, 1e-12);
  EXPECT_NEAR(t4.Joint(JointId::kLToePitch)->max_rad, DegToRad(70), 1e-12);
  // Leg lengths come from the anchors: type 0 thigh 0.12 m, shank 0.10 m; type 1 longer.
  EXPECT_NEAR(Load(0).Legs().thigh_m, 0.12, 1e-9);
  EXPECT_NEAR(Load(0).Legs().shank_m, 0.10, 1e-9);
  EXPECT_NEAR(Load(1).Legs().thigh_m, 0.12 + 0.01832, 1e-9);
}

TEST(RobotModelTest, RejectsBrokenModelsWithThePlace) {
  std::ifstream in(std::string(NOMO_CONFIG_DIR) + "/robots/type0.toml");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::string needle = "child = \"lthigh\"";
  ASSERT_NE(s.find(needle), std::string::npos);
  s.replace(s.find(needle), needle.size(), "child = \"lthigh_typo\"\nstiffness = 3");
  const std::string file = ::testing::TempDir() + "/type0_broken.toml";
  std::ofstream(file) << s;
  auto model = LoadRobotModel(file);
  ASSERT_FALSE(model.ok());
  const std::string& msg = model.error().message;
  EXPECT_NE(msg.find(file + ":"), std::string::npos);
  EXPECT_NE(msg.find("unknown body \"lthigh_typo\""), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key \"joint[18].stiffness\""), std::string::npos) << msg;
  EXPECT_NE(msg.find("body \"lthigh\" must be the child of exactly one joint"), std::string::npos) << msg;
  EXPECT_FALSE(LoadRobotModel(NOMO_CONFIG_DIR, 5).ok());
}

}  // namespace
}  // namespace nomo
