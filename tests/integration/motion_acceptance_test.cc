// Motions in the embedded simulator: the kick (right, and mirrored left) from its declared ball spot.

#include <gtest/gtest.h>

#include <cstdio>

#include "nomo/locomotion/cpg_walk.h"
#include "nomo/locomotion/keyframe_motion.h"
#include "nomo/simserver/lockstep_world.h"

namespace nomo {
namespace {

struct KickResult {
  double distance_m = 0.0;
  bool fell = false;
};

KickResult Kick(int type, bool left, double spot_error_m = 0.0) {
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, type);
  auto loaded = loco::LoadKeyframeMotion(std::string(NOMO_CONFIG_DIR) + "/motions/kick_right.toml", model);
  EXPECT_TRUE(loaded.ok()) << loaded.error().message;
  const loco::KeyframeMotion motion = left ? loco::Mirrored(*loaded) : *loaded;
  EXPECT_TRUE(motion.ball_in_foot_m.has_value());
  sim::LockstepWorld world(model, -5.0, 0.0, 0.0);  // facing +x: forward = +x, left = +y
  loco::PdController pd(model, motion.p_gain, 0.0);
  PerJoint<double> targets, velocities;
  for (const auto& j : model.joints) targets.Set(j.id, 0.0);
  for (int n = 0; n < 50; ++n) {
    pd.Command(targets, world.perception().joint_angle_rad, kCycleSeconds, velocities);
    world.Act(velocities);
    world.Step();
  }
  const Eigen::Vector3d foot = world.robot().BodyPose(model.BodyIndex(left ? "lfoot" : "rfoot")).translation();
  const Eigen::Vector3d ball(foot.x() + motion.ball_in_foot_m->x() + spot_error_m, foot.y() + motion.ball_in_foot_m->y(), 0.042);
  world.simulation().ball().SetPosition(ball);
  world.simulation().ball().SetVelocity(Eigen::Vector3d::Zero());
  loco::MotionPlayer player;
  player.Start(motion, world.perception().joint_angle_rad);
  KickResult r;
  for (int n = 0; n < 500; ++n) {
    player.Step(kCycleSeconds, targets);
    pd.Command(targets, world.perception().joint_angle_rad, kCycleSeconds, velocities);
    world.Act(velocities);
    world.Step();
    r.fell |= world.robot().TorsoPose().translation().z() < 0.25;
  }
  r.distance_m = (world.simulation().ball().Position() - ball).head<2>().norm();
  return r;
}

class KickTest : public ::testing::TestWithParam<int> {};

TEST_P(KickTest, SendsTheBallThreeMetresAndStaysUp) {
  for (bool left : {false, true}) {
    const KickResult r = Kick(GetParam(), left);
    std::printf("type %d %s kick: %.2f m\n", GetParam(), left ? "left" : "right", r.distance_m);
    EXPECT_GE(r.distance_m, 3.0);
    EXPECT_FALSE(r.fell);
  }
}

INSTANTIATE_TEST_SUITE_P(EveryType, KickTest, ::testing::Values(0, 1, 2, 3, 4));

TEST(KickTest, TheUsableWindowIsBehindTheBallNotUnderIt) {
  // Up to 3 cm farther than the spot still kicks well; closer, the lifting foot meets the ball early
  // and merely pushes it (the approach must err on the far side).
  EXPECT_GE(Kick(0, false, 0.03).distance_m, 2.5);
  EXPECT_LT(Kick(0, false, -0.02).distance_m, 1.0);
}

}  // namespace
}  // namespace nomo
