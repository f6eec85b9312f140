// The motion controller's sprint gear in the embedded simulator: a type with a walk/sprint_typeT.toml
// shifts into that set on a straight full-speed request, goes farther for it, and shifts back on the
// first turn without falling.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "nomo/core/angles.h"
#include "nomo/locomotion/motion_controller.h"
#include "nomo/simserver/lockstep_world.h"

namespace nomo {
namespace {

namespace fs = std::filesystem;

// A copy of config/ for this test, with or without the shipped sprint set of `type`.
std::string ConfigCopy(const std::string& name, int type, bool with_sprint) {
  const fs::path dir = fs::path(::testing::TempDir()) / name;
  fs::remove_all(dir);
  fs::copy(NOMO_CONFIG_DIR, dir, fs::copy_options::recursive);
  if (!with_sprint) fs::remove(dir / "walk" / ("sprint_type" + std::to_string(type) + ".toml"));
  return dir.string();
}

struct SprintRun {
  double straight_m = 0.0;      // forward in the straight part
  bool fell = false;            // in the straight part
  bool fell_turning = false;    // in the turn after it
  int sprints = 0;
  bool sprinting_while_straight = false;
  double seconds_to_leave = -1.0;  // after the turn request, until the controller left the sprint
  double turned_rad = 0.0;
};

// Stands 1 s, asks for the top speed straight on for `straight_s`, then for half of it with the walking
// turn rate for `turn_s`.
SprintRun RunSprint(int type, const std::string& config_dir, double straight_s, double turn_s, int variant) {
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, type);
  auto created = loco::MotionController::Create(model, config_dir);
  EXPECT_TRUE(created.ok()) << created.error().message;
  auto& mc = *created;
  // Variants: the start heading and the standing time differ, so the gait meets the shift in
  // another state each time (the walk is chaotic: one run says little).
  sim::LockstepWorld world(model, -8.0, 0.0, 0.02 * (variant % 5 - 2));  // facing about +x
  AttitudeFilter imu;
  PerJoint<double> v;
  SprintRun r;
  bool turning = false;
  auto step = [&](const LocomotionRequest& q) {
    mc->Step(q, world.perception(), imu.Update(world.perception(), kCycleSeconds), kCycleSeconds, v);
    world.Act(v);
    world.Step();
    (turning ? r.fell_turning : r.fell) |= world.robot().TorsoPose().translation().z() < 0.25;
  };
  LocomotionRequest q;
  for (int n = 0; n < 50 + 7 * variant; ++n) step(q);
  const Eigen::Vector2d p0 = world.robot().TorsoPose().translation().head<2>();
  const Eigen::Vector2d ahead = Eigen::Rotation2Dd(0.02 * (variant % 5 - 2)) * Eigen::Vector2d::UnitX();
  q.motion = LocomotionRequest::Motion::kWalk;
  q.forward_m_s = mc->Limits().max_forward_m_s;
  for (int n = 0; n < static_cast<int>(straight_s / kCycleSeconds); ++n) {
    step(q);
    r.sprinting_while_straight |= mc->sprinting();
  }
  r.straight_m = (world.robot().TorsoPose().translation().head<2>() - p0).dot(ahead);
  turning = !r.fell;
  q.forward_m_s *= 0.5;
  q.turn_rad_s = mc->Limits().max_turn_rad_s;
  auto heading = [&] { return world.robot().TorsoPose().ToPose2(Eigen::Vector3d::UnitY()).heading(); };
  for (int n = 0; n < static_cast<int>(turn_s / kCycleSeconds); ++n) {
    const double before = heading();
    step(q);
    r.turned_rad += NormalizeAngle(heading() - before);
    if (r.seconds_to_leave < 0 && !mc->sprinting()) r.seconds_to_leave = (n + 1) * kCycleSeconds;
  }
  r.sprints = mc->sprints_started();
  return r;
}

class SprintGearTest : public ::testing::TestWithParam<int> {};

TEST_P(SprintGearTest, ShiftsUpOnAStraightRunGoesFartherAndShiftsBackOnTheTurn) {
  const int type = GetParam();
  const std::string with = ConfigCopy("sprint_with_type" + std::to_string(type), type, true);
  const std::string without = ConfigCopy("sprint_without_type" + std::to_string(type), type, false);
  ASSERT_TRUE(fs::exists(fs::path(with) / "walk" / ("sprint_type" + std::to_string(type) + ".toml"))) << "type " << type << " ships a sprint set";
  // NOMO_SPRINT_VARIANTS=30 reproduces the measurements below; the thresholds are for the default 10.
  const char* variants = std::getenv("NOMO_SPRINT_VARIANTS");
  const int kVariants = variants ? std::max(1, std::atoi(variants)) : 10;
  int falls_with = 0, falls_without = 0, turn_falls = 0;
  double with_m = 0.0, without_m = 0.0;
  for (int k = 0; k < kVariants; ++k) {
    const SprintRun s = RunSprint(type, with, 10.0, 4.0, k);
    const SprintRun n = RunSprint(type, without, 10.0, 4.0, k);
    std::printf("variant %d: %.2f m with the sprint gear%s, %.2f m without%s; left it %.2f s after the turn request, "
                "turned %.0f deg in 4 s%s (without: %s)\n", k, s.straight_m, s.fell ? " (fell)" : "", n.straight_m,
                n.fell ? " (fell)" : "", s.seconds_to_leave, RadToDeg(s.turned_rad), s.fell_turning ? ", fell" : "",
                n.fell_turning ? "fell" : "up");
    falls_with += s.fell ? 1 : 0;
    falls_without += n.fell ? 1 : 0;
    with_m += s.straight_m;
    without_m += n.straight_m;
    EXPECT_TRUE(s.sprinting_while_straight) << k;
    EXPECT_FALSE(n.sprinting_while_straight) << k;
    EXPECT_EQ(s.sprints, 1) << k;
    EXPECT_GE(s.seconds_to_leave, 0.0) << k;
    EXPECT_LE(s.seconds_to_leave, 0.05) << k;  // the first turn request leaves it (the blend back follows)
    if (!s.fell && !s.fell_turning) {
      EXPECT_GT(s.turned_rad, DegToRad(10.0)) << k;  // standing, it does turn afterwards (slowing down first)
    }
    turn_falls += s.fell_turning ? 1 : 0;
  }
  std::printf("type %d over %d variants: %.2f m with the sprint gear (%d falls), %.2f m without (%d falls)\n", type, kVariants,
              with_m / kVariants, falls_with, without_m / kVariants, falls_without);
  // Measured over 30 variants (10 s straight; falls straight, then in the 4 s turn), with the gear and
  // without: type 0 6.71 m (0, 0) against 2.95 m (0, 0); type 1 6.72 m (1, 2) against 3.42 m (1, 4);
  // type 4 7.01 m (0, 0) against 2.92 m (0, 0); type 2 5.52 m (0, 0) against 2.68 m (1, 2).
  EXPECT_LE(falls_with, 1);
  EXPECT_LE(turn_falls, 1);
  EXPECT_GT(with_m, 1.6 * without_m);
}

// The types that ship a sprint set.
INSTANTIATE_TEST_SUITE_P(Shipped, SprintGearTest, ::testing::Values(0, 1, 2, 4));

}  // namespace
}  // namespace nomo
