// The world model on a walking robot in the embedded simulator (lockstep timing, wire rounding, vision
// every third cycle with the real noise), against the simulator's ground truth.
#include "nomo/agent/world_model.h"

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "nomo/core/angles.h"
#include "nomo/locomotion/cpg_walk.h"
#include "nomo/simserver/lockstep_world.h"

namespace nomo::agent {
namespace {

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

struct CourseResult {
  std::vector<double> position_errors, heading_errors, ball_errors;
  bool fell = false;
  bool ever_lost_after_start = false;
  double walked_m = 0.0;
};

// Walks a snaking 60 s course from (-8, -3), looking ahead and a little down, a ball rolled across its path.
CourseResult WalkCourse(int type, std::uint64_t seed) {
  const FieldGeometry field = *LoadFieldGeometry(std::string(NOMO_CONFIG_DIR) + "/field.toml");
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, type);
  const auto params = *loco::LoadWalkParameters(NOMO_CONFIG_DIR, type, model);
  const auto steering = *loco::LoadWalkSteering(std::string(NOMO_CONFIG_DIR) + "/locomotion.toml");
  const auto config = LoadWorldModelConfig(std::string(NOMO_CONFIG_DIR) + "/worldmodel.toml");
  EXPECT_TRUE(config) << config.error().message;

  sim::LockstepWorld world(model, -8.0, -3.0, 0.0, &field);
  world.EnableVision(field, seed);
  world.simulation().ball().SetPosition(Eigen::Vector3d(-3.0, -1.0, 0.042));
  loco::CpgWalk walk(model, params, steering);
  auto pd = loco::PdController::ForWalk(model, params);
  WorldModel wm(field, model, *config, "NomoFC");
  wm.OnBeam(Pose2(-8.0, -3.0, 0.0));
  AttitudeFilter imu;

  CourseResult r;
  PerJoint<double> targets, velocities;
  Eigen::Vector2d previous = world.robot().TorsoPose().translation().head<2>();
  for (int n = 0; n < 3000; ++n) {
    const double t = n * kCycleSeconds;
    const Perception& p = world.perception();
    const loco::WalkRequest odo = walk.Odometry();
    const Attitude& attitude = imu.Update(p, kCycleSeconds);
    const WorldState& ws = wm.Update(p, attitude, Odometry{odo.forward_m_s, odo.side_m_s});

    const Pose2 truth = world.robot().TorsoPose().ToPose2(Eigen::Vector3d::UnitY());
    if (t > 2.0) {
      r.position_errors.push_back((ws.self.pose_in_team.translation() - truth.translation()).norm());
      r.heading_errors.push_back(std::abs(AngleDifference(ws.self.pose_in_team.heading(), truth.heading())));
      r.ever_lost_after_start |= ws.self.lost;
      const Eigen::Vector2d ball = world.simulation().ball().Position().head<2>();
      if (ws.ball.known && ws.ball.age_s < 0.5 && (ball - truth.translation()).norm() < 5.0) {
        r.ball_errors.push_back((ws.ball.position_in_team_m - ball).norm());
      }
    }
    if (n == 1000) world.simulation().ball().SetVelocity(Eigen::Vector3d(0.3, 1.2, 0.0));  // roll it across

    const loco::WalkRequest request{t < 1.0 ? 0.0 : 0.2, 0.0, t < 1.0 ? 0.0 : 0.25 * std::sin(kTwoPi * t / 30.0)};
    walk.Sense(attitude);
    walk.Step(request, kCycleSeconds, targets);
    targets.Set(JointId::kHeadYaw, 0.0);
    targets.Set(JointId::kHeadPitch, DegToRad(-15.0));
    pd.Command(targets, p.joint_angle_rad, kCycleSeconds, velocities);
    world.Act(velocities);
    world.Step();
    const Eigen::Vector2d now = world.robot().TorsoPose().translation().head<2>();
    r.walked_m += (now - previous).norm();
    previous = now;
    if (!r.fell && world.robot().TorsoPose().translation().z() < 0.25) {
      std::printf("fell at %.2f s at (%.2f, %.2f)\n", t, now.x(), now.y());
      r.fell = true;
    }
  }
  return r;
}

TEST(WorldModelInSimulator, WalkingASixtySecondCourseStaysWithinTenCentimetres) {
  const CourseResult r = WalkCourse(0, 17);
  const double p95 = Percentile(r.position_errors, 0.95);
  const double p95_heading = Percentile(r.heading_errors, 0.95);
  const double ball_p95 = Percentile(r.ball_errors, 0.95);
  std::printf("walked %.1f m; position error p50 %.3f p95 %.3f max %.3f m; heading p95 %.2f deg; ball p95 %.3f m over %zu cycles\n",
              r.walked_m, Percentile(r.position_errors, 0.5), p95, Percentile(r.position_errors, 1.0), RadToDeg(p95_heading),
              ball_p95, r.ball_errors.size());
  EXPECT_FALSE(r.fell);
  EXPECT_GE(r.walked_m, 10.0);
  EXPECT_LE(p95, 0.10);
  EXPECT_LE(RadToDeg(p95_heading), 3.0);
  EXPECT_FALSE(r.ever_lost_after_start);
  ASSERT_GE(r.ball_errors.size(), 200u);
  EXPECT_LE(ball_p95, 0.10);
}

}  // namespace
}  // namespace nomo::agent

namespace nomo::agent {
namespace {

TEST(WorldModelMirroredFrames, TheRightTeamSeesTheSameFieldInItsOwnFrame) {
  // Beamed to its own half (team frame x < 0), the right team's robot stands at world x > 0 facing -x.
  const FieldGeometry field = *LoadFieldGeometry(std::string(NOMO_CONFIG_DIR) + "/field.toml");
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  const auto config = *LoadWorldModelConfig(std::string(NOMO_CONFIG_DIR) + "/worldmodel.toml");
  sim::LockstepWorld world(model, 6.0, 2.0, kPi, &field);  // world pose of team pose (-6, -2, 0)
  world.EnableVision(field, 3);
  WorldModel wm(field, model, config, "NomoFC");
  AttitudeFilter imu;
  Perception first = world.perception();
  first.game.side = Side::kRight;
  first.game.unum = 7;
  wm.Update(first, imu.Update(first, kCycleSeconds), {});
  wm.OnBeam(Pose2(-5.8, -2.1, 0.05));  // the beam target differs from the truth by the beam noise
  for (int n = 0; n < 30; ++n) {
    world.Step();
    wm.Update(world.perception(), imu.Update(world.perception(), kCycleSeconds), {});
  }
  const WorldState& ws = wm.state();
  EXPECT_EQ(ws.side, Side::kRight);
  EXPECT_EQ(ws.unum, 7);
  EXPECT_LT((ws.self.pose_in_team.translation() - Eigen::Vector2d(-6.0, -2.0)).norm(), 0.05);
  EXPECT_LT(std::abs(AngleDifference(ws.self.pose_in_team.heading(), 0.0)), DegToRad(1.0));
  EXPECT_TRUE(ws.self.localized);
  EXPECT_FALSE(ws.self.lost);
}

TEST(WorldModelLost, WithoutABeamOrAViewTheRobotSaysItIsLost) {
  const FieldGeometry field = *LoadFieldGeometry(std::string(NOMO_CONFIG_DIR) + "/field.toml");
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  const auto config = *LoadWorldModelConfig(std::string(NOMO_CONFIG_DIR) + "/worldmodel.toml");
  sim::LockstepWorld world(model, 0.0, 0.0, 0.0, &field);
  WorldModel wm(field, model, config, "NomoFC");
  AttitudeFilter imu;
  for (int n = 0; n < 10; ++n) {
    world.Step();
    wm.Update(world.perception(), imu.Update(world.perception(), kCycleSeconds), {});
  }
  EXPECT_TRUE(wm.state().self.lost);  // no vision at all in this world
  // Now with vision: it relocalises globally and stops being lost.
  world.EnableVision(field, 1);
  for (int n = 0; n < 10; ++n) {
    world.Step();
    wm.Update(world.perception(), imu.Update(world.perception(), kCycleSeconds), {});
  }
  EXPECT_FALSE(wm.state().self.lost);
  EXPECT_GE(wm.relocalisations(), 1);
  EXPECT_LT(wm.state().self.pose_in_team.translation().norm(), 0.05);
}

}  // namespace
}  // namespace nomo::agent

namespace nomo::agent {
namespace {

TEST(WorldModelAfterAFall, KeepsItsPositionWhileFallingAndLying) {
  // The robot stands, looks around, then collapses (legs folded, head still scanning) and lies there.
  const FieldGeometry field = *LoadFieldGeometry(std::string(NOMO_CONFIG_DIR) + "/field.toml");
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  const auto config = *LoadWorldModelConfig(std::string(NOMO_CONFIG_DIR) + "/worldmodel.toml");
  for (int trial = 0; trial < 3; ++trial) {
    const Pose2 start(-6.0 + 2.0 * trial, 2.0 - trial, 0.8 * trial);
    sim::LockstepWorld world(model, start.x(), start.y(), start.heading(), &field);
    world.EnableVision(field, 11 + static_cast<std::uint64_t>(trial));
    WorldModel wm(field, model, config, "NomoFC");
    AttitudeFilter imu;
    wm.OnBeam(start);
    loco::PdController pd(model, 0.8, 0.0);
    PerJoint<double> targets, v;
    for (const auto& j : model.joints) targets.Set(j.id, 0.0);
    bool fell = false;
    double worst_lying = 0.0;
    int lying_cycles = 0;
    for (int n = 0; n < 750; ++n) {
      const WorldState& ws = wm.Update(world.perception(), imu.Update(world.perception(), kCycleSeconds), {});
      const double t = n * kCycleSeconds;
      targets.Set(JointId::kHeadYaw, 1.2 * std::sin(t * 1.5));
      if (t > 2.0) {  // collapse
        for (JointId j : {JointId::kLKneePitch, JointId::kRKneePitch}) targets.Set(j, -2.0);
        for (JointId j : {JointId::kLHipPitch, JointId::kRHipPitch}) targets.Set(j, 1.2);
      }
      pd.Command(targets, world.perception().joint_angle_rad, kCycleSeconds, v);
      world.Act(v);
      world.Step();
      const Pose3 T = world.robot().TorsoPose();
      fell |= T.translation().z() < 0.25;
      if (fell && t > 6.0) {
        worst_lying = std::max(worst_lying, (ws.self.pose_in_team.translation() - T.translation().head<2>()).norm());
        ++lying_cycles;
        EXPECT_TRUE(ws.self.fallen);
      }
    }
    std::printf("after a fall (trial %d): worst position error while lying %.3f m\n", trial, worst_lying);
    EXPECT_TRUE(fell) << trial;
    EXPECT_GT(lying_cycles, 100) << trial;
    EXPECT_LT(worst_lying, 0.25) << trial;
  }
}

}  // namespace
}  // namespace nomo::agent
