#include "nomo/locomotion/gait_kinematics.h"

#include <gtest/gtest.h>

#include "nomo/core/angles.h"

namespace nomo::loco {
namespace {

RobotModel Model(int type) { return *LoadRobotModel(NOMO_CONFIG_DIR, type); }

// A short, slow, reachable stride of the standard robot.
WalkParameters Slow() {
  WalkParameters p;
  p.omega_rad_s = 4.0;
  p.alpha_max_m = 0.03;
  p.h_m = 0.02;
  p.H_m = 0.19;
  p.r_rad = DegToRad(5.0);
  p.roll_max_rad = DegToRad(3.0);
  return p;
}

TEST(GaitKinematicsTest, AReachableStrideSweepsTheBodyAtTheCommandedSpeed) {
  const RobotModel model = Model(0);
  const GaitKinematics g = AnalyseGaitKinematics(model, Slow());
  EXPECT_NEAR(g.commanded_speed_m_s, 4.0 * 0.03 * 4.0 / kTwoPi, 1e-12);
  // Sampled at 20 ms, the support foot's sweep over one stride is 4 alpha (up to the sampling).
  EXPECT_NEAR(g.sweep_speed_m_s, g.commanded_speed_m_s, 0.03 * g.commanded_speed_m_s);
  EXPECT_LT(g.max_ankle_error_m, 1e-3);
  EXPECT_LT(g.peak_joint_rate_rad_s, g.peak_joint_limit_rad_s);
  EXPECT_DOUBLE_EQ(g.trackable_speed_m_s, g.sweep_speed_m_s);
  // One stride at 4 rad/s: 2 pi / 4 s of 20-ms cycles.
  EXPECT_NEAR(g.cycles, kTwoPi / 4.0 / 0.02, 2.0);
}

TEST(GaitKinematicsTest, TwiceTheFrequencyDoublesSpeedAndJointRates) {
  const RobotModel model = Model(0);
  WalkParameters fast = Slow();
  fast.omega_rad_s = 8.0;
  const GaitKinematics a = AnalyseGaitKinematics(model, Slow());
  const GaitKinematics b = AnalyseGaitKinematics(model, fast);
  EXPECT_NEAR(b.sweep_speed_m_s / a.sweep_speed_m_s, 2.0, 0.06);
  EXPECT_NEAR(b.peak_joint_rate_rad_s / a.peak_joint_rate_rad_s, 2.0, 0.1);
}

TEST(GaitKinematicsTest, ThePeakRateOfASmallStrideIsTheHipsSweepRate) {
  // Small steps, no lift or sway: the hip pitch turns at about alpha omega / H at mid-stance, and the
  // ankle (keeping the sole level) as fast; nothing else comes close.
  const RobotModel model = Model(0);
  WalkParameters p = Slow();
  p.h_m = 0.0;
  p.roll_max_rad = 0.0;
  p.r_rad = 0.0;
  p.alpha_max_m = 0.01;
  p.omega_rad_s = 10.0;
  const GaitKinematics g = AnalyseGaitKinematics(model, p);
  const double expected = p.alpha_max_m * p.omega_rad_s / p.H_m;
  EXPECT_NEAR(g.peak_joint_rate_rad_s, expected, 0.15 * expected);
  // With no lift both soles stay at -H: the support leg is told by its phase, not its height.
  EXPECT_NEAR(g.sweep_speed_m_s, g.commanded_speed_m_s, 0.03 * g.commanded_speed_m_s);
}

TEST(GaitKinematicsTest, JointRatesBeyondTheLimitSlowTheTrackableSpeedByTheirRatio) {
  const RobotModel model = Model(0);
  WalkParameters p = Slow();
  p.omega_rad_s = 10.0;
  p.alpha_max_m = 0.12;
  p.H_m = 0.17;
  const GaitKinematics g = AnalyseGaitKinematics(model, p);
  ASSERT_GT(g.peak_joint_rate_rad_s, g.peak_joint_limit_rad_s);
  EXPECT_NEAR(g.trackable_speed_m_s, g.sweep_speed_m_s * g.peak_joint_limit_rad_s / g.peak_joint_rate_rad_s, 1e-9);
  EXPECT_LT(g.trackable_speed_m_s, g.sweep_speed_m_s);
}

TEST(GaitKinematicsTest, AStepBeyondReachSweepsLessThanCommanded) {
  // The design lets alpha_max go to twice the leg's reach; the IK stops at the reach.
  const RobotModel model = Model(0);
  const WalkParameterRanges ranges(model.Legs());
  WalkParameters p = Slow();
  p.alpha_max_m = ranges.Upper(p)[3];
  const GaitKinematics g = AnalyseGaitKinematics(model, p);
  EXPECT_GT(g.max_ankle_error_m, 0.01);
  EXPECT_LT(g.sweep_speed_m_s, 0.7 * g.commanded_speed_m_s);
}

TEST(GaitKinematicsTest, LongerLegsSweepFartherForTheSameStride) {
  // Type 3's longer legs reach where type 0's cannot.
  WalkParameters p = Slow();
  p.alpha_max_m = 0.15;
  p.H_m = 0.2;
  const GaitKinematics short_legs = AnalyseGaitKinematics(Model(0), p);
  const GaitKinematics long_legs = AnalyseGaitKinematics(Model(3), p);
  EXPECT_GT(short_legs.max_ankle_error_m, long_legs.max_ankle_error_m);
  EXPECT_GT(long_legs.sweep_speed_m_s, short_legs.sweep_speed_m_s);
}

}  // namespace
}  // namespace nomo::loco
