#include "getup_search/motion_encoding.h"

#include <gtest/gtest.h>

#include "nomo/core/rng.h"

namespace nomo::getup {
namespace {

PerJoint<double> Stance(const RobotModel& model) {
  PerJoint<double> s;
  for (const auto& j : model.joints) s.Set(j.id, 0.0);
  return s;
}

TEST(GetUpEncodingTest, AGetUpAndItsUnitPointRoundTripWithinTheJointLimits) {
  Rng rng(5);
  for (int type = 0; type < kRobotTypeCount; ++type) {
    const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, type);
    for (int trial = 0; trial < 5; ++trial) {
      Eigen::VectorXd u(kParams);
      for (Eigen::Index i = 0; i < u.size(); ++i) u[i] = rng.Uniform01();
      const loco::KeyframeMotion m = BuildGetUp(model, u, "getup_front", Stance(model));
      ASSERT_EQ(m.frames.size(), static_cast<std::size_t>(kFrames + 2));
      for (const loco::Keyframe& k : m.frames) {
        EXPECT_GE(k.duration_s, kMinFrameS);
        for (const auto& j : model.joints) {
          if (!k.target_rad.Has(j.id)) continue;
          EXPECT_GE(k.target_rad[j.id], j.min_rad - 1e-12) << EffectorName(j.id);
          EXPECT_LE(k.target_rad[j.id], j.max_rad + 1e-12) << EffectorName(j.id);
        }
      }
      // Symmetric: the right hip roll is the left one mirrored, the knees the same.
      const loco::Keyframe& k1 = m.frames[1];
      EXPECT_DOUBLE_EQ(k1.target_rad[JointId::kRKneePitch], k1.target_rad[JointId::kLKneePitch]);
      const auto back = EncodeGetUp(model, m);
      ASSERT_TRUE(back.ok()) << back.error().message;
      EXPECT_LT((*back - u).cwiseAbs().maxCoeff(), 1e-12) << "type " << type;
    }
  }
}

TEST(GetUpEncodingTest, ARollRoundTripsAndWrongShapesAreRefusedByName) {
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(kRollParams, 0.05, 0.95);
  const loco::KeyframeMotion roll = BuildRoll(model, u, Stance(model));
  const auto back = EncodeRoll(model, roll);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_LT((*back - u).cwiseAbs().maxCoeff(), 1e-12);
  const auto not_a_getup = EncodeGetUp(model, roll);
  ASSERT_FALSE(not_a_getup.ok());
  EXPECT_NE(not_a_getup.error().message.find("frames, not 4"), std::string::npos) << not_a_getup.error().message;
}

TEST(GetUpEncodingTest, TheSeedsLoadForEveryTypeAndStayOffTheBoxFaces) {
  for (int type = 0; type < kRobotTypeCount; ++type) {
    const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, type);
    for (const char* side : {"getup_front", "getup_back"}) {
      auto m = loco::LoadKeyframeMotion(std::string(NOMO_CONFIG_DIR) + "/motions/seeds/" + side + ".toml", model);
      ASSERT_TRUE(m.ok()) << m.error().message;
      const auto u = EncodeGetUp(model, *m, 0.02, 0.98);
      ASSERT_TRUE(u.ok()) << u.error().message;
      EXPECT_GE(u->minCoeff(), 0.02);
      EXPECT_LE(u->maxCoeff(), 0.98);
      EXPECT_NEAR((*u)[kParams - 1], 0.4, 1e-9);  // the stand's duration, 0.78 s
    }
  }
}

}  // namespace
}  // namespace nomo::getup
