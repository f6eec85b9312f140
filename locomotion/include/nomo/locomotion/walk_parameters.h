#pragma once
// The twelve parameters of the NomoFC CPG walk (Table 1 of the design), typed and validated, with
// ranges computed from each robot type's leg lengths, mapped to and from [0,1] for the optimiser,
// and stored per robot type in config/walk/typeT.toml.

#include <algorithm>
#include <array>
#include <optional>
#include <string_view>
#include <string>

#include "nomo/core/error.h"
#include "nomo/core/robot_model.h"

namespace nomo::loco {

// Sensory feedback on top of the design's open-loop CPG (an extension; all zero = the design): the
// torso's pitch and roll, estimated from gyro and accelerometer, offset the leg targets. Angle gains in
// rad per rad of error (pitch against the forward tilt r, roll against upright), rate gains in rad per
// rad/s. Tuned together with the twelve by `nomo-gait-tune --feedback`; [feedback] of typeT.toml.
// What the errors are measured against ([feedback] reference): kTilt, the design's standing attitude
// (pitch against -r, roll and both rates against zero), so that the stride's own periodic swing of a
// few degrees is answered as if it were a stumble; or kStride, the walk's own attitude at this point of
// the stride (a per-phase average the walk learns as it goes), so that only a departure from the
// stride's usual swing is answered.
enum class FeedbackReference { kTilt, kStride };
// As [feedback] reference and --feedback-reference spell it.
inline const char* FeedbackReferenceName(FeedbackReference r) { return r == FeedbackReference::kStride ? "stride" : "tilt"; }
struct WalkFeedback {
  double hip_pitch_per_rad = 0.0;
  double ankle_pitch_per_rad_s = 0.0;
  double hip_roll_per_rad = 0.0;
  double ankle_roll_per_rad_s = 0.0;

  FeedbackReference reference = FeedbackReference::kTilt;  // not searched; Decode leaves the default

  static constexpr std::size_t kCount = 4;
  static constexpr double kMaxAngleGain = 1.0;  // |gain| bounds, also the tuner's search range
  static constexpr double kMaxRateGain = 0.25;
  bool Any() const { return hip_pitch_per_rad != 0 || ankle_pitch_per_rad_s != 0 || hip_roll_per_rad != 0 || ankle_roll_per_rad_s != 0; }
  // [0,1]^4 <-> gains; 0.5 is no feedback.
  static WalkFeedback Decode(const std::array<double, kCount>& unit);
  std::array<double, kCount> Encode() const;
};

// The box the twelve live in. kDesign is Table 1. kExtended, an extension for speed, lets the
// oscillator frequency go up to kExtendedMaxOmega and the forward tilt up to kExtendedMaxTiltDeg, the rest
// as Table 1: every fast set found in Table 1 sits at its omega = 10 rad/s and r = 30 deg bounds, and in
// the extended box the tuner's bests lie inside both (docs/results/gait_tuning.md).
enum class WalkRanges { kDesign, kExtended };
inline constexpr double kDesignMaxOmega = 10.0;       // rad/s, Table 1
inline constexpr double kDesignMaxTiltDeg = 30.0;     // Table 1
inline constexpr double kExtendedMaxOmega = 20.0;     // rad/s
inline constexpr double kExtendedMaxTiltDeg = 50.0;
inline constexpr double kMaxArmsOutDeg = 45.0;         // WalkParameters::arms_out_rad, in a set file
inline constexpr double kMaxSupportPushM = 0.03;       // WalkParameters::support_push_m, in a set file
inline constexpr double kMidStancePushPeak = 0.5;      // WalkParameters::support_push_peak: mid-stance
inline constexpr double kMinPushPeak = 0.05;          // ... and its bounds in a set file
inline constexpr double kMaxPushPeak = 0.95;
inline constexpr double kDesignDutyFactor = 0.5;       // WalkParameters::duty_factor: the design's
inline constexpr double kMinDutyFactor = 0.3;          // ... and its bounds in a set file
inline constexpr double kMaxDutyFactor = 0.7;
// The duty factor as the tuner searches it (`nomo-gait-tune --search-duty`): [0,1] <-> its bounds.
inline double DutyFactorFromUnit(double u) { return kMinDutyFactor + u * (kMaxDutyFactor - kMinDutyFactor); }
inline double DutyFactorToUnit(double duty) { return (duty - kMinDutyFactor) / (kMaxDutyFactor - kMinDutyFactor); }
// The support push and its peak as the tuner searches them (`--search-push`): [0,1] <-> their bounds.
// (Clamped: a sum's last bit must not carry them past the bounds a set file is loaded with.)
inline double SupportPushFromUnit(double u) { return std::clamp(u * kMaxSupportPushM, 0.0, kMaxSupportPushM); }
inline double SupportPushToUnit(double push_m) { return push_m / kMaxSupportPushM; }
inline double PushPeakFromUnit(double u) { return std::clamp(kMinPushPeak + u * (kMaxPushPeak - kMinPushPeak), kMinPushPeak, kMaxPushPeak); }
inline double PushPeakToUnit(double peak) { return (peak - kMinPushPeak) / (kMaxPushPeak - kMinPushPeak); }
// Lying and getting up, the arms are held at least this far out (shoulder roll): legs straight and arms
// along the body, the lower arms overlap the thighs' boxes by 3.1-3.8 cm, and the joint angles a fall
// leaves take that past the referee's 4 cm self-collision tolerance (1 s frozen).
inline constexpr double kLyingArmsOutRad = 0.20943951023931953;  // 12 deg

struct WalkParameters {
  double omega_rad_s = 6.0;        // oscillator frequency (all three)
  double w12 = 0.5;                // coupling roll <-> legs (w12 = w21 = w13 = w31)
  double w23 = 0.5;                // coupling left <-> right leg (w23 = w32)
  double alpha_max_m = 0.03;       // maximum step amplitude (the foot moves +-alpha)
  double alpha0_m = 0.0;           // initial step amplitude
  double step_increment_m = 0.01;  // St: amplitude added per stride
  double h_m = 0.02;               // swing foot lift
  double H_m = 0.2;                // hip-to-ankle height of the support leg
  double r_rad = 0.1;              // forward tilt of the torso
  double roll_max_rad = 0.05;      // lateral sway amplitude
  double p_gain = 0.5;             // PD tracking: PdController::ForWalk corrects 0.12 p_gain of the error per cycle
  double d_gain = 0.0;
  WalkFeedback feedback;           // not one of the twelve (see WalkFeedback)
  // Not one of the twelve either: shoulder roll outwards while walking and standing ([walk] arms_out_deg,
  // default 0 = the design's arms hanging straight down). Hanging straight, a type-3 robot's lower arms
  // overlap its thighs' boxes by 3.2 cm, and walking brings that past the referee's 4 cm self-collision
  // tolerance; for types 0-2 and 4 it is 1.7 cm.
  double arms_out_rad = 0.0;
  // Not one of the twelve either: the support leg extends by up to this much mid-stance, z = -H + push
  // sin(phi) while sin(phi) < 0 ([walk] support_push_m, default 0 = the design's flat support z = -H).
  // Standing is the mid-stance pose, so the robot stands H + push tall. A push beyond the leg's reach
  // is stretched straight by the IK, like any target out of reach.
  double support_push_m = 0.0;
  // Where in support the push peaks, as a fraction of the support from touch-down ([walk]
  // support_push_peak, default 0.5 = mid-stance, z = -H + push sin(phi)). Later, the leg extends through
  // most of the support and folds back just before it lifts: a push-off. The extension is
  // sin(pi w) with w the support fraction mapped piecewise linearly so that the peak falls here.
  double support_push_peak = kMidStancePushPeak;
  // Not one of the twelve either: the fraction of each leg's cycle it spends in support ([walk]
  // duty_factor, default 0.5 = the design's halves, sin(phi) < 0). The leg's phase is warped piecewise
  // linearly (CpgWalk::DesignPhase) so that the design's support half takes this fraction of the
  // oscillator's cycle and the swing half the rest. Below 0.5 both feet are off the ground between one
  // support and the next (a flight phase: a run); above it, both are on the ground at each step.
  double duty_factor = kDesignDutyFactor;
  WalkRanges ranges = WalkRanges::kDesign;  // the box the set was tuned in and is checked against

  static constexpr std::size_t kCount = 12;
  std::array<double, kCount> AsArray() const;
  static WalkParameters FromArray(const std::array<double, kCount>& v);
};

inline constexpr std::array<const char*, WalkParameters::kCount> kWalkParameterNames = {
    "omega_rad_s", "w12", "w23", "alpha_max_m", "alpha0_m", "step_increment_m",
    "h_m", "H_m", "r_deg", "roll_max_deg", "p_gain", "d_gain"};

// Table 1 ranges for a robot with these leg lengths (L1 thigh, L2 shank). alpha0 and St range up to
// alpha_max, and alpha_max up to 2 sqrt((L1+L2)^2 - H^2): those bounds depend on other parameters, so
// the [0,1] mapping decodes H first, then alpha_max, then alpha0 and St.
struct WalkParameterRanges {
  explicit WalkParameterRanges(const LegLengths& legs, WalkRanges box = WalkRanges::kDesign);
  double leg_m;  // L1 + L2
  WalkRanges box;
  std::array<double, WalkParameters::kCount> Lower(const WalkParameters& p) const;
  std::array<double, WalkParameters::kCount> Upper(const WalkParameters& p) const;
  Status Validate(const WalkParameters& p) const;
  WalkParameters Decode(const std::array<double, WalkParameters::kCount>& unit) const;
  std::array<double, WalkParameters::kCount> Encode(const WalkParameters& p) const;
};

Result<WalkParameters> LoadWalkParameters(const std::string& file, const RobotModel& model);
// The file's `ranges` key: "design" (the default when absent) or "extended".
const char* WalkRangesName(WalkRanges r);
std::optional<WalkRanges> ParseWalkRanges(std::string_view name);
// config_dir/walk/type<T>.toml
Result<WalkParameters> LoadWalkParameters(const std::string& config_dir, int robot_type, const RobotModel& model);
Status SaveWalkParameters(const std::string& file, const WalkParameters& p, int robot_type, const std::string& comment);

// A value in degrees whose DegToRad is `rad` exactly, if a double next to RadToDeg(rad) has one (about
// 9 in 10 angles); the files hold angles in degrees, and SaveWalkParameters adds the radians otherwise.
std::optional<double> ExactDegrees(double rad);

}  // namespace nomo::loco
