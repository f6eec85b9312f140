// The long-kick search's parts: the kick's encoding both ways, its joint limits, and one trial in
// nomo-sim's physics (repeatable, and the ball kicked by the configured kick's shape).
#include "kick_search/kick_encoding.h"

#include <gtest/gtest.h>

#include "nomo/core/angles.h"

namespace nomo::kick {
namespace {

RobotModel Model(int type) { return *LoadRobotModel(NOMO_CONFIG_DIR, type); }

TEST(KickEncoding, APointComesBackFromItsMotion) {
  const RobotModel model = Model(0);
  Eigen::VectorXd u(kParamCount);
  for (int i = 0; i < kParamCount; ++i) u(i) = 0.1 + 0.8 * i / (kParamCount - 1.0);
  const loco::KeyframeMotion m = BuildKick(model, u, "k");
  ASSERT_EQ(m.frames.size(), 5u);
  ASSERT_TRUE(m.ball_in_foot_m.has_value());
  auto back = EncodeKick(m);
  ASSERT_TRUE(back.ok()) << back.error().message;
  // Joint targets clamped to a joint's limits do not come back; the rest does.
  int same = 0;
  for (int i = 0; i < kParamCount; ++i) same += std::abs((*back)(i) - u(i)) < 1e-9;
  EXPECT_GE(same, kParamCount - 3);
  EXPECT_NEAR((*back)(0), u(0), 1e-12);    // a duration
  EXPECT_NEAR((*back)(14), u(14), 1e-12);  // the ball's spot
  EXPECT_NEAR((*back)(16), u(16), 1e-12);  // the gain
}

TEST(KickEncoding, TargetsStayWithinTheJointLimits) {
  for (int type = 0; type < kRobotTypeCount; ++type) {
    const RobotModel model = Model(type);
    for (double corner : {0.0, 1.0}) {
      const loco::KeyframeMotion m = BuildKick(model, Eigen::VectorXd::Constant(kParamCount, corner), "k");
      for (const loco::Keyframe& f : m.frames) {
        for (const JointModel& j : model.joints) {
          if (!f.target_rad.Has(j.id)) continue;
          EXPECT_GE(f.target_rad[j.id], j.min_rad - 1e-12) << type << " " << PerceptorName(j.id);
          EXPECT_LE(f.target_rad[j.id], j.max_rad + 1e-12) << type << " " << PerceptorName(j.id);
        }
      }
    }
  }
}

TEST(KickEncoding, AMotionOfAnotherShapeIsRefusedByName) {
  loco::KeyframeMotion m;
  m.name = "getup";
  m.frames.resize(3);
  auto u = EncodeKick(m);
  ASSERT_FALSE(u.ok());
  EXPECT_EQ(u.error().message, "getup: not a kick of nomo-kick-search's shape (5 frames and a ball spot)");
}

TEST(KickTrial, RepeatsExactlyAndKicksTheBall) {
  const RobotModel model = Model(0);
  const loco::KeyframeMotion m = BuildKick(model, StartPoint(), "start");
  const Trial a = RunTrial(model, m, false, 0, 1);
  const Trial b = RunTrial(model, m, false, 0, 1);
  EXPECT_DOUBLE_EQ(a.forward_m, b.forward_m);
  EXPECT_DOUBLE_EQ(a.lateral_m, b.lateral_m);
  EXPECT_GT(a.forward_m, 1.0);
  EXPECT_GT(a.contact_s, 0.0);
  EXPECT_FALSE(a.fell);
  EXPECT_TRUE(a.standing);
  // The mirrored kick sends it forward too, from the left foot.
  const Trial left = RunTrial(model, m, true, 0, 1);
  EXPECT_GT(left.forward_m, 1.0);
  // A perturbed trial is another trial.
  EXPECT_NE(RunTrial(model, m, false, 3, 1).forward_m, a.forward_m);
}

}  // namespace
}  // namespace nomo::kick
