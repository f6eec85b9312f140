#include "kick_search/kick_encoding.h"

#include <algorithm>
#include <cmath>

#include "nomo/core/angles.h"
#include "nomo/core/attitude.h"
#include "nomo/core/rng.h"
#include "nomo/core/sim_clock.h"
#include "nomo/locomotion/cpg_walk.h"
#include "nomo/locomotion/kinematics.h"
#include "nomo/simserver/lockstep_world.h"

namespace nomo::kick {

const std::array<Param, kParamCount> kParams = {{
    {"shift_s", 0.10, 0.60},        // 0  weight shift: duration
    {"shift_roll_deg", 4.0, 20.0},  // 1  both hips -a, both ankles +a
    {"windup_s", 0.08, 0.40},       // 2  wind-up: duration
    {"windup_hip_deg", -40.0, 40.0},
    {"windup_knee_deg", -120.0, -20.0},
    {"windup_ankle_deg", -45.0, 60.0},
    {"support_hip_deg", -25.0, 25.0},    // 6  the support leg's lean during the kick
    {"support_ankle_deg", -25.0, 25.0},
    {"swing_s", 0.02, 0.20},        // 8  swing: duration
    {"swing_hip_deg", 20.0, 100.0},
    {"swing_knee_deg", -60.0, 0.0},
    {"swing_ankle_deg", -45.0, 45.0},
    {"follow_s", 0.02, 0.30},       // 12 follow-through: duration, then held 0.3 s
    {"follow_knee_deg", -30.0, 0.0},
    {"ball_forward_m", 0.04, 0.24},  // 14 the ball's spot ahead of the kicking foot's centre
    {"ball_left_m", -0.08, 0.06},    // 15 and to its left
    {"p_gain", 0.6, 2.0},            // 16 the motion's tracking gain
    {"support_knee_deg", -40.0, 0.0},  // 17 the support knee, bent from the wind-up to the follow-through
    {"balance_pitch_gain", -1.5, 1.5},      // 18 MotionBalance: rad of ankle per rad of pitch error
    {"balance_pitch_rate_gain", -0.15, 0.15},  // 19 ... per rad/s of pitch rate
    {"balance_roll_gain", -1.5, 1.5},       // 20 ... per rad of roll error
    {"balance_roll_rate_gain", -0.15, 0.15},   // 21 ... per rad/s of roll rate
}};

namespace {

constexpr double kBackS = 0.6, kBackHoldS = 0.5, kFollowHoldS = 0.3;

double Value(const Eigen::VectorXd& u, int i) {
  const Param& p = kParams[static_cast<std::size_t>(i)];
  return p.lo + std::clamp(u(i), 0.0, 1.0) * (p.hi - p.lo);
}
double Unit(double v, int i) {
  const Param& p = kParams[static_cast<std::size_t>(i)];
  return std::clamp((v - p.lo) / (p.hi - p.lo), 0.0, 1.0);
}

void Set(const RobotModel& model, loco::Keyframe& f, JointId j, double deg) {
  const JointModel* jm = model.Joint(j);
  if (!jm) return;
  f.target_rad.Set(j, std::clamp(DegToRad(deg), jm->min_rad, jm->max_rad));
}

}  // namespace

loco::KeyframeMotion BuildKick(const RobotModel& model, const Eigen::VectorXd& u, const std::string& name) {
  using J = JointId;
  loco::KeyframeMotion m;
  m.name = name;
  m.p_gain = Value(u, 16);
  m.ball_in_foot_m = Eigen::Vector2d(Value(u, 14), Value(u, 15));
  loco::Keyframe shift;
  shift.duration_s = Value(u, 0);
  const double roll = Value(u, 1);
  Set(model, shift, J::kRHipRoll, -roll);
  Set(model, shift, J::kLHipRoll, -roll);
  Set(model, shift, J::kRAnkleRoll, roll);
  Set(model, shift, J::kLAnkleRoll, roll);
  loco::Keyframe windup;
  windup.duration_s = Value(u, 2);
  Set(model, windup, J::kRHipPitch, Value(u, 3));
  Set(model, windup, J::kRKneePitch, Value(u, 4));
  Set(model, windup, J::kRAnklePitch, Value(u, 5));
  Set(model, windup, J::kLHipPitch, Value(u, 6));
  Set(model, windup, J::kLAnklePitch, Value(u, 7));
  Set(model, windup, J::kLKneePitch, Value(u, 17));
  loco::Keyframe swing;
  swing.duration_s = Value(u, 8);
  Set(model, swing, J::kRHipPitch, Value(u, 9));
  Set(model, swing, J::kRKneePitch, Value(u, 10));
  Set(model, swing, J::kRAnklePitch, Value(u, 11));
  loco::Keyframe follow;
  follow.duration_s = Value(u, 12);
  follow.hold_s = kFollowHoldS;
  Set(model, follow, J::kRKneePitch, Value(u, 13));
  loco::Keyframe back;
  back.duration_s = kBackS;
  back.hold_s = kBackHoldS;
  for (J j : {J::kRHipRoll, J::kLHipRoll, J::kRAnkleRoll, J::kLAnkleRoll, J::kRHipPitch, J::kRKneePitch, J::kRAnklePitch,
              J::kLHipPitch, J::kLKneePitch, J::kLAnklePitch}) {
    Set(model, back, j, 0.0);
  }
  m.frames = {shift, windup, swing, follow, back};
  loco::MotionBalance b;
  b.pitch_gain = Value(u, 18);
  b.pitch_rate_gain = Value(u, 19);
  b.roll_gain = Value(u, 20);
  b.roll_rate_gain = Value(u, 21);
  m.balance = b;
  return m;
}

Result<Eigen::VectorXd> EncodeKick(const loco::KeyframeMotion& m) {
  using J = JointId;
  if (m.frames.size() != 5 || !m.ball_in_foot_m) return Error{m.name + ": not a kick of nomo-kick-search's shape (5 frames and a ball spot)"};
  const auto deg = [&](std::size_t f, J j) -> Result<double> {
    if (!m.frames[f].target_rad.Has(j)) return Error{m.name + ": frame " + std::to_string(f + 1) + " has no " + std::string(PerceptorName(j))};
    return RadToDeg(m.frames[f].target_rad[j]);
  };
  Eigen::VectorXd u(kParamCount);
  u(0) = Unit(m.frames[0].duration_s, 0);
  const auto roll = deg(0, J::kLAnkleRoll);
  if (!roll) return roll.error();
  u(1) = Unit(*roll, 1);
  u(2) = Unit(m.frames[1].duration_s, 2);
  const auto support_knee = deg(1, J::kLKneePitch);
  if (!support_knee) return support_knee.error();
  u(17) = Unit(*support_knee, 17);
  const std::array<std::pair<std::size_t, J>, 5> windup = {{{1, J::kRHipPitch}, {1, J::kRKneePitch}, {1, J::kRAnklePitch}, {1, J::kLHipPitch}, {1, J::kLAnklePitch}}};
  for (std::size_t i = 0; i < windup.size(); ++i) {
    const auto v = deg(windup[i].first, windup[i].second);
    if (!v) return v.error();
    u(static_cast<int>(3 + i)) = Unit(*v, static_cast<int>(3 + i));
  }
  u(8) = Unit(m.frames[2].duration_s, 8);
  const std::array<J, 3> swing = {J::kRHipPitch, J::kRKneePitch, J::kRAnklePitch};
  for (std::size_t i = 0; i < swing.size(); ++i) {
    const auto v = deg(2, swing[i]);
    if (!v) return v.error();
    u(static_cast<int>(9 + i)) = Unit(*v, static_cast<int>(9 + i));
  }
  u(12) = Unit(m.frames[3].duration_s, 12);
  const auto knee = deg(3, J::kRKneePitch);
  if (!knee) return knee.error();
  u(13) = Unit(*knee, 13);
  u(14) = Unit(m.ball_in_foot_m->x(), 14);
  u(15) = Unit(m.ball_in_foot_m->y(), 15);
  u(16) = Unit(m.p_gain, 16);
  const loco::MotionBalance b = m.balance.value_or(loco::MotionBalance{});
  u(18) = Unit(b.pitch_gain, 18);
  u(19) = Unit(b.pitch_rate_gain, 19);
  u(20) = Unit(b.roll_gain, 20);
  u(21) = Unit(b.roll_rate_gain, 21);
  return u;
}

Eigen::VectorXd StartPoint() {
  // The configured kick (config/motions/kick_right.toml) in this shape, its weight shift as fast as
  // the range allows.
  const std::array<double, kParamCount> v = {0.6, 12.0, 0.3, 25.0, -50.0, 25.0, 0.0, 0.0, 0.1, 53.0, -22.0, 25.0, 0.04, -8.0, 0.12, 0.0, 0.9, 0.0, 0.0, 0.0, 0.0, 0.0};
  Eigen::VectorXd u(kParamCount);
  for (int i = 0; i < kParamCount; ++i) u(i) = Unit(v[static_cast<std::size_t>(i)], i);
  return u;
}

double Trial::DirectionRad() const { return std::atan2(lateral_m, forward_m); }

Trial RunTrial(const RobotModel& model, const loco::KeyframeMotion& right_kick, bool left, int k, std::uint64_t seed,
               const TrialSettings& s) {
  const loco::KeyframeMotion motion = left ? loco::Mirrored(right_kick) : right_kick;
  Rng rng(seed * 1000003ULL + static_cast<std::uint64_t>(k) * 7919ULL + (left ? 1 : 0));
  const auto off = [&](double range) { return k == 0 ? 0.0 : rng.Uniform(-range, range); };
  sim::LockstepWorld world(model, -5.0, 0.0, 0.0);  // facing +x: forward = +x, left = +y
  loco::PdController pd(model, motion.p_gain, 0.0);
  PerJoint<double> targets, velocities;
  for (const auto& j : model.joints) targets.Set(j.id, off(s.joint_error_rad));
  AttitudeFilter imu;  // as the agent estimates its attitude, for the kick's balance
  for (int n = 0; n < 50; ++n) {
    pd.Command(targets, world.perception().joint_angle_rad, kCycleSeconds, velocities);
    world.Act(velocities);
    world.Step();
    imu.Update(world.perception(), kCycleSeconds);
  }
  const Eigen::Vector3d foot = world.robot().BodyPose(model.BodyIndex(left ? "lfoot" : "rfoot")).translation();
  const Eigen::Vector3d ball(foot.x() + motion.ball_in_foot_m->x() + off(s.ball_spot_error_m),
                             foot.y() + motion.ball_in_foot_m->y() + off(s.ball_spot_error_m), 0.042);
  world.simulation().ball().SetPosition(ball);
  world.simulation().ball().SetVelocity(Eigen::Vector3d::Zero());
  loco::MotionPlayer player;
  player.Start(motion, world.perception().joint_angle_rad);
  const Attitude start = imu.attitude();
  Trial t;
  t.swing_start_s = motion.frames[0].duration_s + motion.frames[0].hold_s + motion.frames[1].duration_s + motion.frames[1].hold_s;
  const int cycles = static_cast<int>(std::lround(s.window_s / kCycleSeconds));
  const double stand_z = world.robot().TorsoPose().translation().z();
  for (int n = 0; n < cycles; ++n) {
    // Once the motion is over its last targets are held (the robot stands).
    if (player.Step(kCycleSeconds, targets) && motion.balance) loco::AddBalance(*motion.balance, imu.attitude(), start, model, targets);
    pd.Command(targets, world.perception().joint_angle_rad, kCycleSeconds, velocities);
    world.Act(velocities);
    world.Step();
    imu.Update(world.perception(), kCycleSeconds);
    t.fell |= world.robot().TorsoPose().translation().z() < s.fallen_torso_m;
    if (t.contact_s < 0 && (world.simulation().ball().Position() - ball).head<2>().norm() > 0.01) t.contact_s = (n + 1) * kCycleSeconds;
  }
  const Eigen::Vector3d d = world.simulation().ball().Position() - ball;
  t.forward_m = d.x();
  t.lateral_m = d.y();
  t.standing = loco::StoodUp(world.robot().TorsoPose(), 0.9 * stand_z);
  t.self_collisions = world.self_collision_fouls();
  return t;
}

}  // namespace nomo::kick
