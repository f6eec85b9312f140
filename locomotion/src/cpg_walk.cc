#include "nomo/locomotion/cpg_walk.h"

#include "nomo/locomotion/keyframe_motion.h"

#include <algorithm>
#include <cmath>

#include "nomo/core/angles.h"
#include "nomo/core/config.h"
#include "nomo/core/sim_clock.h"
#include "nomo/locomotion/kinematics.h"

namespace nomo::loco {
namespace {


double Approach(double current, double target, double max_delta) {
  return current + std::clamp(target - current, -max_delta, max_delta);
}

}  // namespace

Result<WalkSteering> LoadWalkSteering(const std::string& file, WalkEnvelope* envelope, WalkSprint* sprint) {
  auto doc = ConfigDocument::Load(file);
  if (!doc) return doc.error();
  ConfigTable s = (*doc)->Root().Table("steering");
  WalkSteering w;
  w.forward_accel_m_s2 = s.Double("forward_accel_m_s2", 0.01, 100.0, w.forward_accel_m_s2);
  w.side_accel_m_s2 = s.Double("side_accel_m_s2", 0.01, 100.0, w.side_accel_m_s2);
  w.turn_accel_rad_s2 = s.Double("turn_accel_rad_s2", 0.01, 100.0, w.turn_accel_rad_s2);
  w.start_ramp_s = s.Double("start_ramp_s", 0.02, 10.0, w.start_ramp_s);
  w.max_side_fraction = s.Double("max_side_fraction", 0.0, 2.0, w.max_side_fraction);
  w.max_turn_step_rad = DegToRad(s.Double("max_turn_step_deg", 0.0, 45.0, RadToDeg(w.max_turn_step_rad)));
  w.heading_gain_per_s = s.Double("heading_gain_per_s", 0.0, 20.0, w.heading_gain_per_s);
  w.max_heading_error_rad = DegToRad(s.Double("max_heading_error_deg", 0.0, 180.0, RadToDeg(w.max_heading_error_rad)));
  w.arms_down_rad = DegToRad(s.Double("arms_down_deg", -120.0, 120.0, RadToDeg(w.arms_down_rad)));
  w.takeover_s = s.Double("takeover_s", 0.0, 5.0, w.takeover_s);
  w.head_speed_rad_s = (*doc)->Root().Table("head").Double("speed_rad_s", 0.1, 6.1395, w.head_speed_rad_s);
  ConfigTable e = (*doc)->Root().Table("envelope");
  WalkEnvelope env;
  env.max_forward_fraction = e.Double("max_forward_fraction", 0.05, 1.0, env.max_forward_fraction);
  env.turning_forward_fraction = e.Double("turning_forward_fraction", 0.0, 1.0, env.turning_forward_fraction);
  env.max_walking_turn_rad_s = e.Double("max_walking_turn_rad_s", 0.01, 5.0, env.max_walking_turn_rad_s);
  env.max_spot_turn_rad_s = e.Double("max_spot_turn_rad_s", 0.01, 5.0, env.max_spot_turn_rad_s);
  if (envelope) *envelope = env;
  ConfigTable sp = (*doc)->Root().Table("sprint");
  WalkSprint gear;
  gear.entry_s = sp.Double("entry_s", 0.0, 60.0, gear.entry_s);
  gear.blend_s = sp.Double("blend_s", 0.02, 10.0, gear.blend_s);
  gear.leave_blend_s = sp.Double("leave_blend_s", 0.02, 10.0, gear.leave_blend_s);
  gear.min_forward_fraction = sp.Double("min_forward_fraction", 0.1, 1.0, gear.min_forward_fraction);
  gear.max_turn_rad_s = sp.Double("max_turn_rad_s", 0.0, 1.0, gear.max_turn_rad_s);
  gear.max_side_fraction = sp.Double("max_side_fraction", 0.0, 1.0, gear.max_side_fraction);
  gear.slowed_margin_m_s = sp.Double("slowed_margin_m_s", 0.0, 1.0, gear.slowed_margin_m_s);
  if (sprint) *sprint = gear;
  if (auto st = (*doc)->Finish(); !st) return st.error();
  return w;
}

CpgWalk::CpgWalk(const RobotModel& model, const WalkParameters& params, const WalkSteering& steering)
    : model_(model), params_(params), steering_(steering), oscillators_(params.omega_rad_s, params.w12, params.w23) {
  Reset();
}

void CpgWalk::Reset() {
  oscillators_.Reset();
  state_ = WalkState{};
  state_.alpha_m = params_.alpha0_m;
  smoothed_ = WalkRequest{};
  start_ramp_ = 0.0;
  previous_left_phase_ = oscillators_.left();
  stride_visits_ = {};
  feedback_error_ = {};
}

namespace {
WalkParameters Lerp(const WalkParameters& a, const WalkParameters& b, double u) {
  const auto x = a.AsArray(), y = b.AsArray();
  std::array<double, WalkParameters::kCount> v{};
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = x[i] + u * (y[i] - x[i]);
  WalkParameters p = WalkParameters::FromArray(v);
  const auto fa = a.feedback.Encode(), fb = b.feedback.Encode();
  std::array<double, WalkFeedback::kCount> f{};
  for (std::size_t i = 0; i < f.size(); ++i) f[i] = fa[i] + u * (fb[i] - fa[i]);
  p.feedback = WalkFeedback::Decode(f);
  p.feedback.reference = b.feedback.reference;  // not blended: the target's from the first cycle
  p.arms_out_rad = a.arms_out_rad + u * (b.arms_out_rad - a.arms_out_rad);
  p.support_push_m = a.support_push_m + u * (b.support_push_m - a.support_push_m);
  p.duty_factor = a.duty_factor + u * (b.duty_factor - a.duty_factor);
  p.support_push_peak = a.support_push_peak + u * (b.support_push_peak - a.support_push_peak);
  p.ranges = u < 1.0 ? WalkRanges::kExtended : b.ranges;  // in between, a blend may leave either box
  return p;
}
}  // namespace

void CpgWalk::BlendTo(const WalkParameters& target, double blend_s) {
  blend_from_ = params_;
  blend_to_ = target;
  blend_elapsed_s_ = 0.0;
  blend_s_ = std::max(blend_s, 1e-9);
}

void CpgWalk::SetParameters(const WalkParameters& params) {
  blend_s_ = 0.0;
  Apply(params);
}

void CpgWalk::Apply(const WalkParameters& params) {
  params_ = params;
  oscillators_.SetFrequency(params_.omega_rad_s);
  oscillators_.SetCouplings(params_.w12, params_.w23);
  state_.alpha_m = std::clamp(state_.alpha_m, -params_.alpha_max_m, params_.alpha_max_m);
}

LocomotionLimits CpgWalk::Limits() const {
  // The support foot sweeps 2 alpha in the support fraction of a period: v = 4 alpha f at the design's
  // duty factor of one half, 2 alpha f / duty in general.
  const double f = params_.omega_rad_s / kTwoPi;
  LocomotionLimits l;
  l.max_forward_m_s = 4.0 * params_.alpha_max_m * f * (kDesignDutyFactor / params_.duty_factor);
  l.max_backward_m_s = 0.5 * l.max_forward_m_s;
  l.max_side_m_s = steering_.max_side_fraction * l.max_forward_m_s;
  l.max_turn_rad_s = 2.0 * steering_.max_turn_step_rad * f;
  return l;
}

Eigen::Vector3d CpgWalk::LegTrajectory(double phase, double alpha, double h, double H, double push, double push_peak) {
  // The design's x axis points backward (x = alpha cos phi moves the swing foot from +alpha to -alpha),
  // so forward = -alpha cos phi: forward during swing, backward (pushing the body on) during support.
  const double s = std::sin(phase);
  const double forward = -alpha * std::cos(phase);
  if (s >= 0.0 || push_peak == kMidStancePushPeak) return {0.0, forward, s >= 0.0 ? -H + h * s : -H + push * s};
  // A push peaking elsewhere: the support fraction u in [0, 1) mapped so that push_peak goes to 1/2.
  const double u = std::clamp((PhaseOscillators::Wrap(phase) - kPi) / kPi, 0.0, 1.0);
  const double w = u < push_peak ? 0.5 * u / push_peak : 0.5 + 0.5 * (u - push_peak) / (1.0 - push_peak);
  return {0.0, forward, -H - push * std::sin(kPi * w)};
}

double CpgWalk::DesignPhase(double phase, double duty) {
  if (duty == kDesignDutyFactor) return phase;
  // From the start of support (oscillator phase pi): support for 2 pi duty, then swing.
  const double since_support = PhaseOscillators::Wrap(phase - kPi);
  const double support = kTwoPi * duty;
  if (since_support < support) return kPi + kPi * since_support / support;
  return kPi * (since_support - support) / (kTwoPi - support);
}

void CpgWalk::Sense(const Attitude& attitude) {
  SetMeasuredYawRate(attitude.gyro_rad_s.z());
  attitude_ = attitude;
}

void CpgWalk::StandPose(PerJoint<double>& targets) const {
  for (Side leg : {Side::kLeft, Side::kRight}) LegTargets(leg, 1.5 * kPi, 0.0, 0.0, 0.0, 0.0, targets);
  for (const auto& j : model_.joints) {
    if (!targets.Has(j.id)) targets.Set(j.id, 0.0);
  }
  SetArms(targets);
}

double CpgWalk::StanceHeightM() const {
  PerJoint<double> stance;
  StandPose(stance);
  return SoleDepthBelowTorsoM(model_, stance);
}

void CpgWalk::SetArms(PerJoint<double>& targets) const {
  targets.Set(JointId::kLShoulderPitch, steering_.arms_down_rad);
  targets.Set(JointId::kRShoulderPitch, steering_.arms_down_rad);
  targets.Set(JointId::kLShoulderRoll, params_.arms_out_rad);  // the left arm's roll is positive outwards
  targets.Set(JointId::kRShoulderRoll, -params_.arms_out_rad);
}

void CpgWalk::LegTargets(Side leg, double phase, double alpha, double lateral, double yaw, double roll,
                         PerJoint<double>& targets) const {
  const double lift = params_.h_m * start_ramp_;
  Eigen::Vector3d p = LegTrajectory(phase, alpha, lift, params_.H_m, params_.support_push_m, params_.support_push_peak);
  p.x() += lateral;
  // Turning: the leg's yaw about the vertical through the hip, ground frame.
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // Forward tilt r: the ground frame seen from the torso (eq. 6 holds relative to the ground).
  const Eigen::Matrix3d Rx = Eigen::AngleAxisd(params_.r_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
  LegTarget t;
  t.ankle_in_hip_m = Rx * (Rz * p);
  t.foot_in_torso = Rx * Rz;
  const LegSolution s = SolveLegIk(model_, leg, t);
  const auto ids = LegJoints(leg);
  for (std::size_t i = 0; i < 6; ++i) targets.Set(ids[i], s.angles_rad[i]);
  // Lateral sway at hips and ankles (the sole stays level).
  targets.Set(ids[1], targets[ids[1]] + roll);
  targets.Set(ids[5], targets[ids[5]] - roll);
  if (params_.feedback.Any() && attitude_.valid) {
    // Feedback, faded in with the gait: the torso's pitch and roll off their reference (UpdateFeedbackErrors)
    // are met at the hips and ankles (signs and sizes are the tuner's).
    const WalkFeedback& f = params_.feedback;
    targets.Set(ids[2], targets[ids[2]] + start_ramp_ * f.hip_pitch_per_rad * feedback_error_[0]);
    targets.Set(ids[4], targets[ids[4]] + start_ramp_ * f.ankle_pitch_per_rad_s * feedback_error_[1]);
    targets.Set(ids[1], targets[ids[1]] + start_ramp_ * f.hip_roll_per_rad * feedback_error_[2]);
    targets.Set(ids[5], targets[ids[5]] + start_ramp_ * f.ankle_roll_per_rad_s * feedback_error_[3]);
  }
}

void CpgWalk::UpdateFeedbackErrors() {
  if (!params_.feedback.Any() || !attitude_.valid) return;
  if (params_.feedback.reference == FeedbackReference::kTilt) {
    feedback_error_ = {attitude_.pitch_rad + params_.r_rad, attitude_.rate_rad_s.x(), attitude_.roll_rad, attitude_.rate_rad_s.y()};
    return;
  }
  // Against the stride: the stretch of the left leg's phase this cycle is in. Its first visit only
  // records the attitude (no error yet); later ones answer the departure from the average, then learn.
  const double phase = PhaseOscillators::Wrap(state_.left_phase);
  const auto bin = std::min(kStrideBins - 1, static_cast<std::size_t>(phase / kTwoPi * static_cast<double>(kStrideBins)));
  const std::array<double, 4> now = {attitude_.pitch_rad, attitude_.rate_rad_s.x(), attitude_.roll_rad, attitude_.rate_rad_s.y()};
  auto& usual = stride_attitude_[bin];
  if (stride_visits_[bin]++ == 0) usual = now;
  for (std::size_t i = 0; i < now.size(); ++i) {
    feedback_error_[i] = now[i] - usual[i];
    usual[i] += kStrideLearnRate * (now[i] - usual[i]);
  }
}

void CpgWalk::Step(const WalkRequest& request, double dt, PerJoint<double>& targets) {
  if (blending()) {
    blend_elapsed_s_ += dt;
    const double u = std::min(1.0, blend_elapsed_s_ / blend_s_);
    if (u >= 1.0) blend_s_ = 0.0;
    Apply(u >= 1.0 ? blend_to_ : Lerp(blend_from_, blend_to_, u));
  }
  const LocomotionLimits limits = Limits();
  WalkRequest goal = request;
  goal.forward_m_s = std::clamp(goal.forward_m_s, -limits.max_backward_m_s, limits.max_forward_m_s);
  goal.side_m_s = std::clamp(goal.side_m_s, -limits.max_side_m_s, limits.max_side_m_s);
  goal.turn_rad_s = std::clamp(goal.turn_rad_s, -limits.max_turn_rad_s, limits.max_turn_rad_s);
  smoothed_.forward_m_s = Approach(smoothed_.forward_m_s, goal.forward_m_s, steering_.forward_accel_m_s2 * dt);
  smoothed_.side_m_s = Approach(smoothed_.side_m_s, goal.side_m_s, steering_.side_accel_m_s2 * dt);
  smoothed_.turn_rad_s = Approach(smoothed_.turn_rad_s, goal.turn_rad_s, steering_.turn_accel_rad_s2 * dt);

  const bool wants_motion = std::abs(request.forward_m_s) > 1e-3 || std::abs(request.side_m_s) > 1e-3 ||
                            std::abs(request.turn_rad_s) > 1e-3;
  // A walk in progress goes on until its step amplitude has decayed; standing (alpha at its start value
  // alpha0, which may be > 0) is not motion.
  const bool moving = std::abs(smoothed_.forward_m_s) > 1e-3 || std::abs(smoothed_.side_m_s) > 1e-3 ||
                      std::abs(smoothed_.turn_rad_s) > 1e-3 || (state_.walking && state_.alpha_m > 1e-3);
  if (wants_motion || moving) {
    if (!state_.walking) {
      oscillators_.Reset();
      previous_left_phase_ = oscillators_.left();
      state_.walking = true;
      heading_error_rad_ = 0.0;
      stride_visits_ = {};  // a new walk learns its stride afresh
    }
    start_ramp_ = std::min(1.0, start_ramp_ + dt / steering_.start_ramp_s);
  } else if (state_.walking) {
    start_ramp_ = std::max(0.0, start_ramp_ - dt / steering_.start_ramp_s);
    if (start_ramp_ <= 0.0) {
      state_.walking = false;
      state_.alpha_m = params_.alpha0_m;
    }
  }
  if (!state_.walking) {
    StandPose(targets);
    state_.roll_phase = state_.left_phase = state_.right_phase = 0.0;
    return;
  }

  oscillators_.Step(dt);
  state_.roll_phase = oscillators_.roll();
  state_.left_phase = oscillators_.left();
  state_.right_phase = oscillators_.right();
  state_.left_phase_travel_rad = oscillators_.unwrapped()[1] - kPi;  // from the initial phase pi
  if (state_.left_phase < previous_left_phase_) ++state_.strides;
  previous_left_phase_ = state_.left_phase;

  // Step amplitude for the forward request, ramped by at most St per stride (eq. 7).
  const double f = params_.omega_rad_s / kTwoPi;
  const double speed_per_alpha = 4.0 * f * (kDesignDutyFactor / params_.duty_factor);  // as in Limits()
  const double wanted = f > 0 ? smoothed_.forward_m_s / speed_per_alpha : 0.0;
  const double per_cycle = params_.step_increment_m * f * dt;
  state_.alpha_m = Approach(state_.alpha_m, std::clamp(wanted, -params_.alpha_max_m, params_.alpha_max_m),
                            std::max(per_cycle, 1e-6));
  // Heading hold from the gyro: steer out what was turned beyond the request.
  heading_error_rad_ = std::clamp(heading_error_rad_ + (measured_yaw_rate_ - smoothed_.turn_rad_s) * dt,
                                  -steering_.max_heading_error_rad, steering_.max_heading_error_rad);
  const double turn = std::clamp(smoothed_.turn_rad_s - steering_.heading_gain_per_s * heading_error_rad_, -limits.max_turn_rad_s,
                                 limits.max_turn_rad_s);
  // Turning: per-leg step-length difference and hip yaw during swing; sideways: lateral placement.
  const double turn_fraction = limits.max_turn_rad_s > 0 ? turn / limits.max_turn_rad_s : 0.0;
  const double yaw_step = steering_.max_turn_step_rad * turn_fraction;
  const double side_amp = f > 0 ? smoothed_.side_m_s / (4.0 * f) : 0.0;
  const double hip_half_width = std::abs(model_.Joint(JointId::kLHipRoll)->anchor_in_torso_m.x());
  const double roll = -params_.roll_max_rad * std::sin(state_.roll_phase) * start_ramp_;
  UpdateFeedbackErrors();
  for (Side leg : {Side::kLeft, Side::kRight}) {
    const double phase = DesignPhase(leg == Side::kLeft ? state_.left_phase : state_.right_phase, params_.duty_factor);
    const double sign = leg == Side::kLeft ? 1.0 : -1.0;  // the left leg is on the outside of a left turn
    // Outer leg steps longer in a turn: the arc length difference across the hips.
    const double alpha = state_.alpha_m - sign * turn_fraction * hip_half_width * steering_.max_turn_step_rad;
    // Sideways: x = -s cos(phi) moves the swing foot to the left (model -x) during swing.
    const double lateral = side_amp * std::cos(phase);
    // Hip yaw: opens during swing, closes during support, so the robot turns by yaw_step per step.
    const double yaw = 0.5 * yaw_step * -std::cos(phase);
    LegTargets(leg, phase, alpha, lateral, yaw, roll, targets);
  }
  for (const auto& j : model_.joints) {
    if (!targets.Has(j.id)) targets.Set(j.id, 0.0);
  }
  SetArms(targets);
}

void PdController::Command(const PerJoint<double>& targets, const PerJoint<double>& measured, double dt,
                           PerJoint<double>& velocities) {
  for (const auto& j : model_.joints) {
    if (!targets.Has(j.id)) continue;
    const double target = targets[j.id];
    const double e = target - (measured.Has(j.id) ? measured[j.id] : 0.0);
    const double de = previous_error_.Has(j.id) ? e - previous_error_[j.id] : 0.0;
    const double ff = previous_target_.Has(j.id) ? (target - previous_target_[j.id]) / dt : 0.0;
    const double v = (p_ * e + d_ * de) / dt + ff;
    velocities.Set(j.id, std::clamp(std::isfinite(v) ? v : 0.0, -j.max_speed_rad_s, j.max_speed_rad_s));
    previous_error_.Set(j.id, e);
    previous_target_.Set(j.id, target);
  }
}

}  // namespace nomo::loco
