// Locomotion acceptance in the embedded simulator (sync-mode timing, wire rounding): the configured
// walk of every robot type, curve walking and turning on the spot.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "nomo/core/angles.h"
#include "nomo/locomotion/cpg_walk.h"
#include "nomo/simserver/lockstep_world.h"

namespace nomo {
namespace {

struct WalkRun {
  Eigen::Vector2d start, end;
  double turned_rad = 0.0;  // accumulated heading change
  double max_distance_from_start_m = 0.0;
  bool fell = false;
  int self_collisions = 0;  // the referee's fouls (each freezes the colliding limbs for 1 s)
};

// Stands for 1 s, then walks `cycles` cycles with the request, through the lockstep world.
WalkRun Walk(int type, const loco::WalkRequest& request, int cycles) {
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, type);
  auto params = loco::LoadWalkParameters(NOMO_CONFIG_DIR, type, model);
  EXPECT_TRUE(params.ok()) << params.error().message;
  sim::LockstepWorld world(model, -5.0, 0.0, 0.0);
  const auto steering = loco::LoadWalkSteering(std::string(NOMO_CONFIG_DIR) + "/locomotion.toml");
  EXPECT_TRUE(steering.ok()) << steering.error().message;
  loco::CpgWalk walk(model, *params, steering.ok() ? *steering : loco::WalkSteering{});
  auto pd = loco::PdController::ForWalk(model, *params);
  AttitudeFilter imu;
  PerJoint<double> targets, velocities;
  WalkRun r;
  auto heading = [&] { return world.robot().TorsoPose().ToPose2(Eigen::Vector3d::UnitY()).heading(); };
  for (int n = 0; n < 50 + cycles; ++n) {
    if (n == 50) {
      r.start = world.robot().TorsoPose().translation().head<2>();
    }
    const double before = heading();
    walk.Sense(imu.Update(world.perception(), kCycleSeconds));
    walk.Step(n < 50 ? loco::WalkRequest{} : request, kCycleSeconds, targets);
    pd.Command(targets, world.perception().joint_angle_rad, kCycleSeconds, velocities);
    world.Act(velocities);
    world.Step();
    const Eigen::Vector3d torso = world.robot().TorsoPose().translation();
    if (torso.z() < 0.25) r.fell = true;
    if (n >= 50) {
      r.turned_rad += NormalizeAngle(heading() - before);
      r.max_distance_from_start_m = std::max(r.max_distance_from_start_m, (torso.head<2>() - r.start).norm());
    }
  }
  r.end = world.robot().TorsoPose().translation().head<2>();
  r.self_collisions = world.self_collision_fouls();
  return r;
}

class StraightWalkTest : public ::testing::TestWithParam<int> {};

TEST_P(StraightWalkTest, ThreeMetresInTenSecondsWithoutFalling) {
  const int type = GetParam();
  const WalkRun r = Walk(type, loco::WalkRequest{0.4, 0.0, 0.0}, 500);  // 10 s from standstill
  const Eigen::Vector2d d = r.end - r.start;
  std::printf("type %d: %.2f m forward, %.2f m lateral in 10 s\n", type, d.x(), d.y());
  EXPECT_FALSE(r.fell);
  EXPECT_EQ(r.self_collisions, 0);
  EXPECT_GE(d.x(), 3.0);  // started facing +x
  EXPECT_LE(std::abs(d.y()), 0.5);
}

INSTANTIATE_TEST_SUITE_P(EveryType, StraightWalkTest, ::testing::Values(0, 1, 2, 3, 4));

TEST(CurveWalkTest, ACircleOfRadiusUnderOneAndAHalfMetres) {
  // Slow forward with the full turn rate: a full circle within 30 s, staying within 3 m (diameter).
  const WalkRun r = Walk(0, loco::WalkRequest{0.15, 0.0, 0.8}, 1500);
  std::printf("circle: turned %.0f deg, farthest %.2f m from the start\n", RadToDeg(r.turned_rad), r.max_distance_from_start_m);
  EXPECT_FALSE(r.fell);
  EXPECT_EQ(r.self_collisions, 0);
  EXPECT_GE(r.turned_rad, kTwoPi);
  EXPECT_LE(r.max_distance_from_start_m, 3.0);
}

TEST(CurveWalkTest, NinetyDegreesOnTheSpot) {
  const WalkRun r = Walk(0, loco::WalkRequest{0.0, 0.0, 0.8}, 300);
  std::printf("turn on the spot: %.0f deg in 6 s, moved %.2f m\n", RadToDeg(r.turned_rad), (r.end - r.start).norm());
  EXPECT_FALSE(r.fell);
  EXPECT_EQ(r.self_collisions, 0);
  EXPECT_GE(r.turned_rad, DegToRad(90.0));
  EXPECT_LE((r.end - r.start).norm(), 0.3);
  const WalkRun right = Walk(0, loco::WalkRequest{0.0, 0.0, -0.8}, 300);
  EXPECT_LE(right.turned_rad, DegToRad(-90.0));
}

TEST(CurveWalkTest, StopsFromFullSpeedAndStands) {
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  const auto params = *loco::LoadWalkParameters(NOMO_CONFIG_DIR, 0, model);
  sim::LockstepWorld world(model, -5.0, 0.0, 0.0);
  loco::CpgWalk walk(model, params);
  auto pd = loco::PdController::ForWalk(model, params);
  AttitudeFilter imu;
  PerJoint<double> targets, velocities;
  bool fell = false;
  for (int n = 0; n < 700; ++n) {
    const loco::WalkRequest request = n < 300 ? loco::WalkRequest{0.4, 0, 0} : loco::WalkRequest{};
    walk.Sense(imu.Update(world.perception(), kCycleSeconds));
    walk.Step(request, kCycleSeconds, targets);
    pd.Command(targets, world.perception().joint_angle_rad, kCycleSeconds, velocities);
    world.Act(velocities);
    world.Step();
    fell |= world.robot().TorsoPose().translation().z() < 0.25;
  }
  EXPECT_FALSE(fell);
  EXPECT_FALSE(walk.state().walking);
}

TEST(CurveWalkTest, SidestepsToTheLeft) {
  const WalkRun r = Walk(0, loco::WalkRequest{0.0, 0.1, 0.0}, 500);
  EXPECT_FALSE(r.fell);
  EXPECT_EQ(r.self_collisions, 0);
  EXPECT_GE(r.end.y() - r.start.y(), 0.5);  // facing +x, left is +y
}

}  // namespace
}  // namespace nomo
