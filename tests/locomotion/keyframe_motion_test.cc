#include "nomo/locomotion/keyframe_motion.h"

#include <gtest/gtest.h>

#include <fstream>

#include "nomo/core/angles.h"

namespace nomo::loco {
namespace {

RobotModel Model(int type) { return *LoadRobotModel(NOMO_CONFIG_DIR, type); }

std::string Write(const std::string& name, const std::string& text) {
  const std::string file = ::testing::TempDir() + "/" + name;
  std::ofstream(file) << text;
  return file;
}

TEST(KeyframeMotionTest, LoadsAndPlaysWithCosineInterpolation) {
  const std::string file = Write("m.toml",
                                 "name = \"wave\"\np_gain = 0.6\n"
                                 "[[frame]]\nduration_s = 0.2\nhold_s = 0.1\n[frame.joints_deg]\nraj1 = 90\nhj1 = -30\n"
                                 "[[frame]]\nduration_s = 0.4\n[frame.joints_deg]\nraj1 = 0\nllj7 = 10\n");
  auto m = LoadKeyframeMotion(file, Model(0));  // llj7: a toe joint, ignored on type 0
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->name, "wave");
  EXPECT_DOUBLE_EQ(m->p_gain, 0.6);
  ASSERT_EQ(m->frames.size(), 2u);
  EXPECT_NEAR(m->Duration(), 0.7, 1e-12);
  EXPECT_FALSE(m->frames[1].target_rad.Has(JointId::kLToePitch));
  EXPECT_TRUE(LoadKeyframeMotion(file, Model(4))->frames[1].target_rad.Has(JointId::kLToePitch));

  MotionPlayer player;
  PerJoint<double> measured, t;
  measured.Set(JointId::kRShoulderPitch, 0.0);
  measured.Set(JointId::kHeadYaw, 0.0);
  player.Start(*m, measured);
  ASSERT_TRUE(player.Step(0.1, t));  // halfway through frame 1: cosine gives exactly half
  EXPECT_NEAR(t[JointId::kRShoulderPitch], DegToRad(45.0), 1e-9);
  for (int i = 0; i < 2; ++i) ASSERT_TRUE(player.Step(0.1, t));  // reached, then held
  EXPECT_NEAR(t[JointId::kRShoulderPitch], DegToRad(90.0), 1e-9);
  EXPECT_NEAR(t[JointId::kHeadYaw], DegToRad(-30.0), 1e-9);
  int steps = 0;
  while (player.Step(0.02, t)) ++steps;
  EXPECT_NEAR(steps, 19, 1);
  EXPECT_NEAR(t[JointId::kRShoulderPitch], 0.0, 1e-9);
  EXPECT_NEAR(t[JointId::kHeadYaw], DegToRad(-30.0), 1e-9);  // kept from frame 1
  EXPECT_FALSE(player.active());
}

TEST(KeyframeMotionTest, BadFilesNameThePlace) {
  auto m = LoadKeyframeMotion(Write("bad1.toml", "name = \"x\"\n[[frame]]\nduration_s = 0.2\n[frame.joints_deg]\nxyz9 = 3\n"),
                              Model(0));
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().message.find("unknown joint \"xyz9\""), std::string::npos) << m.error().message;
  m = LoadKeyframeMotion(Write("bad2.toml", "name = \"x\"\n[[frame]]\nduration_s = 0.2\n[frame.joints_deg]\nraj2 = 50\n"), Model(0));
  ASSERT_FALSE(m.ok());  // raj2 stops at +1 deg
  EXPECT_NE(m.error().message.find("bad2.toml:5:"), std::string::npos) << m.error().message;
  EXPECT_FALSE(LoadKeyframeMotion(Write("bad3.toml", "name = \"x\"\n"), Model(0)).ok());
}

TEST(KeyframeMotionTest, MirroringSwapsSidesAndRolls) {
  KeyframeMotion m;
  Keyframe f;
  f.target_rad.Set(JointId::kRShoulderPitch, 0.5);
  f.target_rad.Set(JointId::kRHipRoll, -0.2);
  f.target_rad.Set(JointId::kHeadYaw, 0.3);
  m.frames.push_back(f);
  const KeyframeMotion mm = Mirrored(m);
  EXPECT_DOUBLE_EQ(mm.frames[0].target_rad[JointId::kLShoulderPitch], 0.5);
  EXPECT_DOUBLE_EQ(mm.frames[0].target_rad[JointId::kLHipRoll], 0.2);
  EXPECT_DOUBLE_EQ(mm.frames[0].target_rad[JointId::kHeadYaw], -0.3);
  EXPECT_FALSE(mm.frames[0].target_rad.Has(JointId::kRShoulderPitch));
}

TEST(KeyframeMotionTest, TakeoverEasesIntoTheStanceAfterTheLastFrame) {
  KeyframeMotion getup;
  getup.frames.resize(2);
  getup.frames[1].target_rad.Set(JointId::kLKneePitch, 0.0);
  PerJoint<double> stance;
  stance.Set(JointId::kLKneePitch, -1.0);
  const KeyframeMotion eased = WithTakeover(getup, stance, 0.4);
  ASSERT_EQ(eased.frames.size(), 3u);
  EXPECT_DOUBLE_EQ(eased.frames[2].target_rad[JointId::kLKneePitch], -1.0);
  EXPECT_DOUBLE_EQ(eased.frames[2].duration_s, 0.4);
  EXPECT_DOUBLE_EQ(eased.frames[2].hold_s, kTakeoverHoldS);
  EXPECT_NEAR(eased.Duration(), getup.Duration() + 0.4 + kTakeoverHoldS, 1e-12);
  EXPECT_EQ(WithTakeover(getup, stance, 0.0).frames.size(), 2u);
}

}  // namespace
}  // namespace nomo::loco

namespace nomo::loco {
namespace {

// A kick's [balance]: loaded and checked, swapped to the other foot by the mirror, and its ankle
// corrections proportional to the attitude error and rate, within the joint limits.
TEST(MotionBalanceTest, LoadsMirrorsAndCorrectsTheSupportAnkle) {
  const std::string text =
      "name = \"k\"\n[ball]\nforward_m = 0.1\nleft_m = 0.0\nkick_distance_m = 5\n[balance]\npitch_gain = 2.0\npitch_rate_gain = 0.1\n"
      "roll_gain = -1.0\nroll_rate_gain = 0.0\nsupport = \"left\"\n[[frame]]\nduration_s = 0.2\n[frame.joints_deg]\nllj5 = 0\nllj6 = 0\n";
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  auto m = LoadKeyframeMotion(Write("balance.toml", text), model);
  ASSERT_TRUE(m.ok()) << m.error().message;
  ASSERT_TRUE(m->balance.has_value());
  EXPECT_TRUE(m->balance->support_left);
  EXPECT_DOUBLE_EQ(m->balance->pitch_gain, 2.0);
  EXPECT_FALSE(Mirrored(*m).balance->support_left);
  EXPECT_DOUBLE_EQ(Mirrored(*m).balance->roll_gain, -1.0);

  Attitude start, now;
  start.valid = now.valid = true;
  start.pitch_rad = 0.01;
  now.pitch_rad = 0.06;  // 0.05 rad nose-up since the start
  now.roll_rad = 0.02;
  now.rate_rad_s = Eigen::Vector3d(0.5, 0.0, 0.0);
  PerJoint<double> targets;
  targets.Set(JointId::kLAnklePitch, 0.1);
  targets.Set(JointId::kLAnkleRoll, 0.0);
  targets.Set(JointId::kRAnklePitch, 0.0);
  AddBalance(*m->balance, now, start, model, targets);
  EXPECT_NEAR(targets[JointId::kLAnklePitch], 0.1 + 2.0 * 0.05 + 0.1 * 0.5, 1e-12);
  EXPECT_NEAR(targets[JointId::kLAnkleRoll], -1.0 * 0.02, 1e-12);
  EXPECT_DOUBLE_EQ(targets[JointId::kRAnklePitch], 0.0);  // the kicking foot is left alone
  // Far past the joint's range: clamped to it.
  now.pitch_rad = 5.0;
  AddBalance(*m->balance, now, start, model, targets);
  EXPECT_DOUBLE_EQ(targets[JointId::kLAnklePitch], model.Joint(JointId::kLAnklePitch)->max_rad);
  // Without an IMU reading nothing changes.
  now.valid = false;
  const double before = targets[JointId::kLAnkleRoll];
  AddBalance(*m->balance, now, start, model, targets);
  EXPECT_DOUBLE_EQ(targets[JointId::kLAnkleRoll], before);

  auto bad = LoadKeyframeMotion(Write("balance_bad.toml", "name = \"k\"\n[balance]\nsupport = \"middle\"\n[[frame]]\nduration_s = 0.2\n[frame.joints_deg]\nllj5 = 0\n"), model);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("support must be \"left\" or \"right\""), std::string::npos);
}

}  // namespace
}  // namespace nomo::loco
