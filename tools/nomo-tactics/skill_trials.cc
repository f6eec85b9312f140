#include "skill_trials.h"

#include <cmath>
#include <memory>

#include <Eigen/Geometry>

#include "nomo/agent/skills.h"
#include "nomo/core/angles.h"
#include "nomo/core/attitude.h"
#include "nomo/core/sim_clock.h"
#include "nomo/locomotion/motion_controller.h"
#include "nomo/simserver/lockstep_world.h"

namespace nomo::tactics {
namespace {

constexpr double kFallenTorsoM = 0.25;  // the torso this low is on the ground
constexpr double kKickTimeoutS = 30.0;
constexpr double kBallRestMS = 0.02;
constexpr double kGetUpTimeoutS = 8.0;
constexpr double kStandingForS = 0.5;

// What the agent would believe with perfect perception: its pose, the ball, PlayOn.
WorldState Truth(sim::LockstepWorld& world, const Attitude& attitude) {
  WorldState w;
  w.server_time_s = world.time_s();
  w.game.play_mode = PlayMode::kPlayOn;
  const Pose3 torso = world.robot().TorsoPose();
  w.self.pose_in_team = torso.ToPose2(Eigen::Vector3d::UnitY());
  w.self.torso_height_m = torso.translation().z();
  w.self.tilt_rad = attitude.tilt_rad;
  w.self.localized = true;
  w.self.fallen = attitude.fallen;
  const Eigen::Vector3d ball = world.simulation().ball().Position();
  w.ball.known = true;
  w.ball.age_s = 0.0;
  w.ball.position_in_team_m = ball.head<2>();
  w.ball.velocity_in_team_m_s = world.simulation().ball().Velocity().head<2>();
  w.ball.distance_m = (ball - torso.translation()).head<2>().norm();
  return w;
}

struct Rig {
  std::unique_ptr<loco::MotionController> motion;
  AttitudeFilter imu;
  PerJoint<double> velocities;
  void Step(sim::LockstepWorld& world, const LocomotionRequest& request) {
    const Perception& p = world.perception();
    motion->Step(request, p, imu.Update(p, kCycleSeconds), kCycleSeconds, velocities);
    world.Act(velocities);
    world.Step();
  }
};

Result<Rig> MakeRig(const std::string& config_dir, const RobotModel& model) {
  auto motion = loco::MotionController::Create(model, config_dir);
  if (!motion) return motion.error();
  auto imu = LoadAttitudeConfig(config_dir + "/imu.toml");
  if (!imu) return imu.error();
  Rig r;
  r.motion = std::move(motion).value();
  r.imu = AttitudeFilter(*imu);
  return r;
}

}  // namespace

Result<KickTrial> RunKickTrial(const std::string& config_dir, const RobotModel& model, double bearing_rad, double distance_m) {
  auto made = MakeRig(config_dir, model);
  if (!made) return made.error();
  Rig rig = std::move(made).value();
  auto skill_config = agent::LoadSkillConfig(config_dir + "/skills.toml");
  if (!skill_config) return skill_config.error();
  agent::Skills skills(rig.motion->Limits(), *skill_config);
  const Eigen::Vector2d ball(0.0, 0.0);
  const double from = kPi + bearing_rad;  // straight behind the ball, turned by the bearing
  const Eigen::Vector2d start = ball + distance_m * Eigen::Vector2d(std::cos(from), std::sin(from));
  sim::LockstepWorld world(model, start.x(), start.y(), std::atan2(ball.y() - start.y(), ball.x() - start.x()));
  world.simulation().ball().SetPosition(Eigen::Vector3d(ball.x(), ball.y(), world.simulation().physics().constants().ball_radius_m));
  world.simulation().ball().SetVelocity(Eigen::Vector3d::Zero());
  for (int n = 0; n < 50; ++n) rig.Step(world, LocomotionRequest{});  // settle standing
  Intent kick;
  kick.kind = Intent::Kind::kKick;
  kick.ball_target_in_team_m = ball + Eigen::Vector2d(5.0, 0.0);
  KickTrial t;
  const double t0 = world.time_s();
  Eigen::Vector2d ball_at_kick = ball;
  double kick_start = -1.0, kick_end = -1.0;
  while (world.time_s() - t0 < kKickTimeoutS) {
    const WorldState w = Truth(world, rig.imu.attitude());
    const LocomotionRequest request = kick_start < 0 ? skills.Execute(kick, w, world.time_s()) : LocomotionRequest{};
    rig.Step(world, request);
    t.fell |= world.robot().TorsoPose().translation().z() < kFallenTorsoM;
    if (kick_start < 0 && rig.motion->kicking()) {
      kick_start = world.time_s();
      ball_at_kick = world.simulation().ball().Position().head<2>();
    }
    if (kick_start >= 0 && kick_end < 0 && !rig.motion->kicking()) kick_end = world.time_s();
    if (kick_end >= 0 && world.simulation().ball().Velocity().head<2>().norm() < kBallRestMS) break;
  }
  if (kick_start < 0) return t;
  t.kicked = true;
  t.lineup_s = kick_start - t0;
  t.motion_s = (kick_end >= 0 ? kick_end : world.time_s()) - kick_start;
  const Eigen::Vector2d moved = world.simulation().ball().Position().head<2>() - ball_at_kick;
  t.distance_m = moved.norm();
  t.direction_error_rad = moved.norm() > 1e-6 ? std::atan2(moved.y(), moved.x()) : 0.0;
  return t;
}

Result<WalkTrial> RunWalkTrial(const std::string& config_dir, const RobotModel& model) {
  constexpr double kLimitS = 60.0;
  WalkTrial t;
  {
    auto made = MakeRig(config_dir, model);
    if (!made) return made.error();
    Rig rig = std::move(made).value();
    sim::LockstepWorld world(model, -8.0, 0.0, 0.0);
    for (int n = 0; n < 50; ++n) rig.Step(world, LocomotionRequest{});
    const Eigen::Vector2d start = world.robot().TorsoPose().translation().head<2>();
    LocomotionRequest walk;
    walk.motion = LocomotionRequest::Motion::kWalk;
    walk.forward_m_s = rig.motion->Limits().max_forward_m_s;
    for (int n = 0; n < static_cast<int>(kLimitS / kCycleSeconds); ++n) {
      rig.Step(world, walk);
      if ((world.robot().TorsoPose().translation().head<2>() - start).norm() >= 5.0) {
        t.walk_5m_s = (n + 1) * kCycleSeconds;
        break;
      }
    }
  }
  auto made = MakeRig(config_dir, model);
  if (!made) return made.error();
  Rig rig = std::move(made).value();
  sim::LockstepWorld world(model, 0.0, 0.0, 0.0);
  for (int n = 0; n < 50; ++n) rig.Step(world, LocomotionRequest{});
  LocomotionRequest turn;
  turn.motion = LocomotionRequest::Motion::kWalk;
  turn.turn_rad_s = rig.motion->Limits().max_turn_rad_s;
  const auto heading = [&] { return world.robot().TorsoPose().ToPose2(Eigen::Vector3d::UnitY()).heading(); };
  double turned = 0.0, previous = heading();
  for (int n = 0; n < static_cast<int>(kLimitS / kCycleSeconds); ++n) {
    rig.Step(world, turn);
    turned += AngleDifference(heading(), previous);
    previous = heading();
    if (turned >= kPi) {
      t.turn_180_s = (n + 1) * kCycleSeconds;
      break;
    }
  }
  return t;
}

Result<GetUpTrial> RunGetUpTrial(const std::string& config_dir, const RobotModel& model, bool front, int k) {
  auto made = MakeRig(config_dir, model);
  if (!made) return made.error();
  Rig rig = std::move(made).value();
  sim::LockstepWorld world(model, 0.0, 0.0, 0.0);
  world.robot().Place(sim::LyingPose(front, k));
  for (int n = 0; n < 50; ++n) rig.Step(world, LocomotionRequest{});  // drop and settle
  LocomotionRequest getup;
  getup.motion = LocomotionRequest::Motion::kGetUp;
  const double stand_z = rig.motion->StanceHeightM();
  const int needed = static_cast<int>(std::lround(kStandingForS / kCycleSeconds));
  int standing = 0;
  GetUpTrial t;
  for (int n = 0; n < static_cast<int>(kGetUpTimeoutS / kCycleSeconds); ++n) {
    rig.Step(world, getup);
    standing = loco::StoodUp(world.robot().TorsoPose(), stand_z) && !rig.motion->busy() ? standing + 1 : 0;
    if (standing >= needed) {
      t.up = true;
      t.seconds = (n + 1) * kCycleSeconds;
      break;
    }
  }
  return t;
}

}  // namespace nomo::tactics
