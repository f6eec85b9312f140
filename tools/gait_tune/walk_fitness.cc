#include "walk_fitness.h"

#include <algorithm>
#include <cmath>

#include "nomo/core/angles.h"
#include "nomo/core/rng.h"
#include "nomo/locomotion/cpg_walk.h"
#include "nomo/simserver/lockstep_world.h"

namespace nomo::tune {

namespace {

// Robust trials start a little off: position U(+-5 cm), heading U(+-0.2 rad); deterministic otherwise.
sim::LockstepWorld StartWorld(const RobotModel& model, const WalkTrialOptions& o, Rng& rng, double* heading) {
  *heading = o.noisy ? rng.Uniform(-0.2, 0.2) : 0.0;
  const double x = -10.0 + (o.noisy ? rng.Uniform(-0.05, 0.05) : 0.0);
  const double y = o.noisy ? rng.Uniform(-0.05, 0.05) : 0.0;
  return sim::LockstepWorld(model, x, y, *heading);
}

// This cycle's perception as the walk sees it (robust trials: joint-angle noise of 0.2 deg and gyro noise
// of 0.02 rad/s); its attitude feeds the walk's heading hold and feedback.
Perception Sense(const sim::LockstepWorld& world, loco::CpgWalk& walk, AttitudeFilter& imu, Rng& rng, bool noisy) {
  Perception p = world.perception();
  if (noisy) {
    for (std::size_t i = 0; i < kJointCount; ++i) {
      if (p.joint_angle_rad.present[i]) p.joint_angle_rad.value[i] += rng.Normal(0.0, DegToRad(0.2));
    }
  }
  if (noisy && p.gyro_in_torso_rad_s) p.gyro_in_torso_rad_s->z() += rng.Normal(0.0, 0.02);
  walk.Sense(imu.Update(p, kCycleSeconds));
  return p;
}

WalkTrial EvaluateCircle(const RobotModel& model, const loco::WalkParameters& params, const WalkTrialOptions& o) {
  Rng rng(o.seed);
  double heading = 0.0;
  sim::LockstepWorld world = StartWorld(model, o, rng, &heading);
  world.SetSelfCollisionRule(o.self_collision_rule);
  loco::CpgWalk walk(model, params, o.steering);
  AttitudeFilter imu(o.attitude);
  auto pd = loco::PdController::ForWalk(model, params);
  const LocomotionLimits limits = walk.Limits();
  // As fast as both limits allow on this radius.
  const double v = std::min(o.speed_m_s >= 0 ? o.speed_m_s : limits.max_forward_m_s, limits.max_turn_rad_s * o.circle_radius_m);
  const double w = v / o.circle_radius_m;
  PerJoint<double> targets, velocities;
  const int stand_cycles = static_cast<int>(std::lround(o.stand_s / kCycleSeconds));
  const int walk_cycles = static_cast<int>(std::lround(o.window_s / kCycleSeconds));
  WalkTrial t;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double angle = 0.0, previous = 0.0, radial_sum = 0.0;
  int walked = 0;
  for (int n = 0; n < stand_cycles + walk_cycles; ++n) {
    if (n == stand_cycles) {
      const Pose2 start = world.robot().TorsoPose().ToPose2(Eigen::Vector3d::UnitY());
      centre = start.translation() + o.circle_radius_m * Eigen::Vector2d(-std::sin(start.heading()), std::cos(start.heading()));
      const Eigen::Vector2d r = start.translation() - centre;
      previous = std::atan2(r.y(), r.x());
    }
    const Perception p = Sense(world, walk, imu, rng, o.noisy);
    loco::WalkRequest request;
    if (n >= stand_cycles) request = {v, 0.0, w};
    walk.Step(request, kCycleSeconds, targets);
    pd.Command(targets, p.joint_angle_rad, kCycleSeconds, velocities);
    world.Act(velocities);
    world.Step();
    if (n >= stand_cycles) {
      ++walked;
      const Eigen::Vector2d r = world.robot().TorsoPose().translation().head<2>() - centre;
      const double a = std::atan2(r.y(), r.x());
      angle += AngleDifference(a, previous);
      previous = a;
      radial_sum += std::abs(r.norm() - o.circle_radius_m);
    }
    if (world.robot().TorsoPose().translation().z() < 0.25) {
      t.fell = true;
      t.fall_time_s = walked * kCycleSeconds;
      break;
    }
  }
  t.arc_m = angle * o.circle_radius_m;
  t.radial_error_m = walked > 0 ? radial_sum / walked : 0.0;
  t.laps = angle / kTwoPi;
  t.fitness = t.arc_m - t.radial_error_m - (t.fell ? o.window_fall_penalty_m : 0.0);
  t.speed_m_s = walked > 0 ? t.arc_m / (walked * kCycleSeconds) : 0.0;
  t.distance_m = t.arc_m;
  t.self_collision_fouls = world.self_collision_fouls();
  return t;
}

void TraceHeader(std::FILE* out) {
  std::fprintf(out, "t_s torso_x torso_y torso_z pitch_deg roll_deg lfoot_x lfoot_y lfoot_z lfoot_pitch_deg rfoot_x rfoot_y rfoot_z "
                   "rfoot_pitch_deg alpha_m\n");
}

void TraceLine(std::FILE* out, double t, sim::LockstepWorld& world, const loco::CpgWalk& walk, int lfoot, int rfoot) {
  const Pose3 torso = world.robot().TorsoPose();
  // The torso's forward axis is its y, its right axis x: pitch = forward axis above the horizon.
  const Eigen::Vector3d right = torso.rotation() * Eigen::Vector3d::UnitX();
  auto pitch_deg = [](const Pose3& p) {  // of the body's forward axis above the horizon (toes up > 0)
    return RadToDeg(std::asin(std::clamp((p.rotation() * Eigen::Vector3d::UnitY()).z(), -1.0, 1.0)));
  };
  const Pose3 l = lfoot >= 0 ? world.robot().BodyPose(lfoot) : Pose3();
  const Pose3 r = rfoot >= 0 ? world.robot().BodyPose(rfoot) : Pose3();
  std::fprintf(out, "%.2f %.3f %.3f %.3f %.1f %.1f %.3f %.3f %.3f %.1f %.3f %.3f %.3f %.1f %.4f\n", t, torso.translation().x(),
               torso.translation().y(), torso.translation().z(), pitch_deg(torso),
               RadToDeg(std::asin(std::clamp(-right.z(), -1.0, 1.0))), l.translation().x(), l.translation().y(),
               l.translation().z(), pitch_deg(l), r.translation().x(), r.translation().y(), r.translation().z(), pitch_deg(r),
               walk.state().alpha_m);
}

// A self-collision foul in the trace, as a comment line: the overlapping bodies and how deep.
void TraceSelfCollision(std::FILE* out, double t, sim::LockstepWorld& world) {
  std::vector<sim::SimRobot::SelfContact> pairs;
  world.robot().SelfCollisionJoints(0.0, &pairs);  // every overlap, not only those past the tolerance
  std::fprintf(out, "# %.2f s: self-collision foul:", t);
  for (const auto& c : pairs) std::fprintf(out, " %s-%s %.3f m", c.body_a.c_str(), c.body_b.c_str(), c.depth_m);
  std::fprintf(out, "\n");
}

}  // namespace

WalkTrial EvaluateWalk(const RobotModel& model, const loco::WalkParameters& params, const WalkTrialOptions& o) {
  if (o.circle) return EvaluateCircle(model, params, o);
  Rng rng(o.seed);
  double heading = 0.0;
  sim::LockstepWorld world = StartWorld(model, o, rng, &heading);
  world.SetSelfCollisionRule(o.self_collision_rule);
  // The full speed is asked for at once and the gait's own step-length ramp (St, the design's eq. 7)
  // is the acceleration: the play-time request smoothing of config/locomotion.toml does not apply.
  constexpr double kUnlimitedAccelM_S2 = 100.0;  // reaches any walk speed within one cycle
  loco::WalkSteering steering = o.steering;
  steering.forward_accel_m_s2 = kUnlimitedAccelM_S2;
  loco::CpgWalk walk(model, params, steering);
  AttitudeFilter imu(o.attitude);
  auto pd = loco::PdController::ForWalk(model, params);
  const double speed = o.speed_m_s >= 0 ? o.speed_m_s : walk.Limits().max_forward_m_s;
  PerJoint<double> targets, velocities;
  const int stand_cycles = static_cast<int>(std::lround(o.stand_s / kCycleSeconds));
  const int walk_cycles = static_cast<int>(std::lround(o.window_s / kCycleSeconds));
  Eigen::Vector2d start = world.robot().TorsoPose().translation().head<2>();
  double start_heading = heading;
  WalkTrial t;
  int walked = 0;
  const int lfoot = model.BodyIndex("lfoot"), rfoot = model.BodyIndex("rfoot");
  if (o.trace) TraceHeader(o.trace);
  for (int n = 0; n < stand_cycles + walk_cycles; ++n) {
    if (o.trace && n % std::max(o.trace_every_cycles, 1) == 0) TraceLine(o.trace, n * kCycleSeconds, world, walk, lfoot, rfoot);
    if (n == stand_cycles) {
      const Pose3 torso = world.robot().TorsoPose();
      start = torso.translation().head<2>();
      start_heading = torso.ToPose2(Eigen::Vector3d::UnitY()).heading();
    }
    const Perception p = Sense(world, walk, imu, rng, o.noisy);
    loco::WalkRequest request;
    if (n >= stand_cycles) request.forward_m_s = speed;
    walk.Step(request, kCycleSeconds, targets);
    pd.Command(targets, p.joint_angle_rad, kCycleSeconds, velocities);
    world.Act(velocities);
    const int fouls_before = world.self_collision_fouls();
    world.Step();
    if (o.trace && world.self_collision_fouls() > fouls_before) TraceSelfCollision(o.trace, (n + 1) * kCycleSeconds, world);
    if (n >= stand_cycles) ++walked;
    if (world.robot().TorsoPose().translation().z() < 0.25) {
      t.fell = true;
      t.fall_time_s = walked * kCycleSeconds;
      break;
    }
  }
  const Eigen::Vector2d d = world.robot().TorsoPose().translation().head<2>() - start;
  if (o.combined && !t.fell) {
    // Stop and stand, then turn on the spot: what a match asks of the same gait.
    const int stop_cycles = static_cast<int>(std::lround(3.0 / kCycleSeconds));
    const int turn_cycles = static_cast<int>(std::lround(4.0 / kCycleSeconds));
    for (int n = 0; n < stop_cycles + turn_cycles; ++n) {
      const Perception& p = world.perception();
      walk.Sense(imu.Update(p, kCycleSeconds));
      loco::WalkRequest request;
      if (n >= stop_cycles) request.turn_rad_s = walk.Limits().max_turn_rad_s;
      walk.Step(request, kCycleSeconds, targets);
      pd.Command(targets, p.joint_angle_rad, kCycleSeconds, velocities);
      world.Act(velocities);
      world.Step();
      if (world.robot().TorsoPose().translation().z() < 0.25) {
        (n < stop_cycles ? t.fell_stopping : t.fell_turning) = true;
        break;
      }
    }
  }
  const Eigen::Vector2d forward_axis(std::cos(start_heading), std::sin(start_heading));
  t.distance_m = d.norm();
  t.forward_m = d.dot(forward_axis);
  t.lateral_m = forward_axis.x() * d.y() - forward_axis.y() * d.x();
  // D counts backwards as negative: a gait that walks backwards must not score.
  t.fitness = (t.forward_m >= 0 ? t.distance_m : -t.distance_m) - std::abs(t.lateral_m);
  if (t.fell) t.fitness -= o.window_fall_penalty_m;
  if (t.fell_stopping || t.fell_turning) t.fitness -= o.fall_penalty_m;
  t.speed_m_s = walked > 0 ? t.forward_m / (walked * kCycleSeconds) : 0.0;
  t.stride_hz = walked > 0 ? walk.state().left_phase_travel_rad / kTwoPi / (walked * kCycleSeconds) : 0.0;
  t.self_collision_fouls = world.self_collision_fouls();
  return t;
}

}  // namespace nomo::tune
