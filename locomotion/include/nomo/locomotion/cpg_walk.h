#pragma once
// The NomoFC CPG walk with curve walking: the oscillators drive per-leg ankle targets relative to the
// hips (eqs. 3, 4: swing ellipse, support line; eq. 7: step-length ramp), a lateral sway
// R = roll_max sin(phi_roll) at hips and ankles, a forward torso tilt r, and leg IK (eq. 6 keeps the
// soles parallel to the ground). The walk request (forward, sideways, turn) steers it: step length and
// its left/right difference, lateral foot placement and hip yaw during swing; requests change
// smoothly, and the walk starts and stops from standing.

#include <algorithm>
#include <string>

#include "nomo/core/attitude.h"
#include "nomo/core/error.h"
#include "nomo/core/joint_id.h"
#include "nomo/core/locomotion_request.h"
#include "nomo/core/perception.h"
#include "nomo/core/robot_model.h"
#include "nomo/locomotion/phase_oscillators.h"
#include "nomo/locomotion/walk_parameters.h"

namespace nomo::loco {

// Rolls both arms at least `at_least_rad` outwards (shoulder roll; the left arm's is positive outwards).
inline void RollArmsOut(PerJoint<double>& targets, double at_least_rad) {
  targets.Set(JointId::kLShoulderRoll, std::max(at_least_rad, targets.Has(JointId::kLShoulderRoll) ? targets[JointId::kLShoulderRoll] : 0.0));
  targets.Set(JointId::kRShoulderRoll, std::min(-at_least_rad, targets.Has(JointId::kRShoulderRoll) ? targets[JointId::kRShoulderRoll] : 0.0));
}

struct WalkRequest {
  double forward_m_s = 0.0;
  double side_m_s = 0.0;   // to the left
  double turn_rad_s = 0.0; // counter-clockwise
};

// Steering and heading-hold constants, from config/locomotion.toml ([steering]); defaults = that file.
struct WalkSteering {
  double forward_accel_m_s2 = 0.6;
  double side_accel_m_s2 = 0.4;
  double turn_accel_rad_s2 = 2.0;
  double start_ramp_s = 0.6;
  double max_side_fraction = 0.5;
  double max_turn_step_rad = 0.25;
  double heading_gain_per_s = 2.0;
  double max_heading_error_rad = 0.5;
  double arms_down_rad = -1.5707963267948966;
  // After a get-up: from its last pose into the walk's stance over this time (WithTakeover).
  double takeover_s = 0.4;
  // Head speed for tracking and scanning ([head] speed_rad_s): fast enough to follow the ball, slow
  // enough not to rock the walk. The motion controller moves the head; it is here with the walk it rocks.
  double head_speed_rad_s = 2.0;
};

// The safe part of the walk's range for play ([envelope] of config/locomotion.toml).
struct WalkEnvelope {
  double max_forward_fraction = 0.55;
  double turning_forward_fraction = 0.40;
  double max_walking_turn_rad_s = 0.3;
  double max_spot_turn_rad_s = 0.5;
};

// When the motion controller shifts into its sprint set (walk/sprint_typeT.toml, optional per type) and
// back ([sprint] of config/locomotion.toml): only for a straight request at the envelope's top speed,
// held for entry_s; the parameters blend over blend_s in and leave_blend_s out (CpgWalk::BlendTo).
struct WalkSprint {
  double entry_s = 1.0;               // the straight full-speed request held this long before shifting up
  double blend_s = 2.0;               // parameter blend into the sprint set
  double leave_blend_s = 1.0;         // ... and back out of it
  double min_forward_fraction = 0.95;  // of the envelope's forward limit: what counts as "full speed"
  double max_turn_rad_s = 0.05;        // a request turning more leaves (or never enters) the sprint
  double max_side_fraction = 0.05;     // ... or stepping sideways more than this of the forward limit
  double slowed_margin_m_s = 0.02;     // on the way out: straight on until the gait is this close to the request
};

Result<WalkSteering> LoadWalkSteering(const std::string& file, WalkEnvelope* envelope = nullptr, WalkSprint* sprint = nullptr);

struct WalkState {
  bool walking = false;
  double alpha_m = 0.0;  // current step amplitude
  double roll_phase = 0.0, left_phase = 0.0, right_phase = 0.0;
  int strides = 0;
  double left_phase_travel_rad = 0.0;  // the left leg's unwrapped phase since the walk started
};

class CpgWalk {
 public:
  CpgWalk(const RobotModel& model, const WalkParameters& params, const WalkSteering& steering = {});

  // What this parameter set can do: max speeds as the request mapping assumes them.
  LocomotionLimits Limits() const;
  // The standing pose the walk starts from and returns to (legs at height H, arms down).
  void StandPose(PerJoint<double>& targets) const;
  // The torso's height above the soles in that stance (where a get-up hands over to the walk).
  double StanceHeightM() const;

  // Advances the gait by dt for the (smoothed) request and writes target joint angles.
  void Step(const WalkRequest& request, double dt_s, PerJoint<double>& targets);
  // The torso's measured yaw rate (GYR z, rad/s) of the latest perception. With it the walk holds its
  // heading: the difference between the measured and the requested turn is integrated and steered
  // out (an open-loop CPG drifts a little sideways on every step otherwise).
  void SetMeasuredYawRate(double yaw_rate_rad_s) { measured_yaw_rate_ = yaw_rate_rad_s; }
  // The torso's attitude once per cycle (its gyro's yaw rate as above; pitch and roll for the feedback).
  void Sense(const Attitude& attitude);
  void Reset();
  const WalkState& state() const { return state_; }
  // The request as the gait currently realises it (after smoothing): the walk's odometry.
  WalkRequest Odometry() const { return state_.walking ? smoothed_ : WalkRequest{}; }
  const WalkParameters& params() const { return params_; }
  // Changes to another parameter set without stopping: each of the twelve (and the feedback gains)
  // moves linearly from its current value to `target`'s over `blend_s`, so the oscillators keep their
  // phases, the stance height changes smoothly and the step amplitude follows the blended alpha_max
  // down. Used by the motion controller to shift into its sprint set and back.
  void BlendTo(const WalkParameters& target, double blend_s);
  // At once (and ends a blend): for a walk that is about to be reset anyway.
  void SetParameters(const WalkParameters& params);
  bool blending() const { return blend_s_ > 0.0; }
  // Where the current blend is heading (the current set when not blending).
  const WalkParameters& target_params() const { return blending() ? blend_to_ : params_; }

  // Ankle target of one leg relative to its hip, ground-aligned frame (x right, y forward, z up), for a
  // leg phase and amplitude: swing (sin phi >= 0) follows the ellipse, support the line (or, with a
  // push, the lower half-ellipse down to -H - push, or with a later push_peak its skewed version).
  static Eigen::Vector3d LegTrajectory(double phase, double alpha_m, double h_m, double H_m, double push_m = 0.0,
                                       double push_peak = kMidStancePushPeak);
  // The design's leg phase for an oscillator phase and a duty factor (WalkParameters::duty_factor): the
  // support half [pi, 2 pi) takes `duty` of the cycle from the oscillator phase pi on, the swing half
  // [0, pi) the rest, both at a constant rate. The identity at the design's 0.5 (bit for bit).
  static double DesignPhase(double phase, double duty);

 private:
  void SetArms(PerJoint<double>& targets) const;  // hanging, rolled out by the set's arms_out_rad
  void LegTargets(Side leg, double phase, double alpha_fwd, double lateral, double yaw, double roll,
                  PerJoint<double>& targets) const;
  // The set, the oscillators' frequency and couplings, and the step amplitude within its alpha_max.
  void Apply(const WalkParameters& params);
  // The feedback's four errors for this cycle (against the set's FeedbackReference), before the legs.
  void UpdateFeedbackErrors();

  RobotModel model_;
  WalkParameters params_;
  WalkSteering steering_;
  PhaseOscillators oscillators_;
  WalkState state_;
  WalkRequest smoothed_;
  double previous_left_phase_ = 0.0;
  double start_ramp_ = 0.0;  // 0 standing .. 1 full gait amplitude (h, sway)
  double measured_yaw_rate_ = 0.0;
  WalkParameters blend_from_, blend_to_;
  double blend_s_ = 0.0, blend_elapsed_s_ = 0.0;  // blend_s_ 0: not blending
  Attitude attitude_;  // the latest, for the feedback
  // FeedbackReference::kStride: the attitude (pitch, pitch rate, roll, roll rate) the stride usually has
  // at each of kStrideBins stretches of the left leg's phase, learnt while walking (an exponential
  // average per stretch, kStrideLearnRate per visit), and this cycle's errors against it.
  static constexpr std::size_t kStrideBins = 20;
  static constexpr double kStrideLearnRate = 0.25;
  std::array<std::array<double, 4>, kStrideBins> stride_attitude_{};
  std::array<int, kStrideBins> stride_visits_{};
  std::array<double, 4> feedback_error_{};  // pitch, pitch rate, roll, roll rate
  double heading_error_rad_ = 0.0;  // measured minus requested heading change while walking
};

// PD tracking: joint velocity commands (rad/s) from target and measured angles, within each joint's
// speed limit. v = (P e + D (e - e_prev)) / dt + feed-forward of the target's own rate, so that the
// joints keep up despite the server's two-cycle latency.
class PdController {
 public:
  PdController(const RobotModel& model, double p_gain, double d_gain) : model_(model), p_(p_gain), d_(d_gain) {}
  // The walk's tracker from the design's Pgain (0..5) and Dgain (-5..5): per cycle it corrects
  // 0.12 Pgain of the error (kWalkGainPerCycle), i.e. up to 30 1/s. A per-cycle gain near 1 or more is
  // unstable with the server's actuation delay, so unscaled, four fifths of the design's Pgain range
  // shook the robot over (measured: type 0 falls at every per-cycle P >= 0.8).
  static constexpr double kWalkGainPerCycle = 0.12;
  static PdController ForWalk(const RobotModel& model, const WalkParameters& params) {
    return PdController(model, kWalkGainPerCycle * params.p_gain, kWalkGainPerCycle * params.d_gain);
  }
  void SetGains(double p_gain, double d_gain) {
    p_ = p_gain;
    d_ = d_gain;
  }
  void Command(const PerJoint<double>& targets, const PerJoint<double>& measured, double dt_s, PerJoint<double>& velocities);
  void Reset() {
    previous_error_ = {};
    previous_target_ = {};
  }

 private:
  RobotModel model_;
  double p_, d_;
  PerJoint<double> previous_error_;
  PerJoint<double> previous_target_;
};

}  // namespace nomo::loco
