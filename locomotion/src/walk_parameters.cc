#include "nomo/locomotion/walk_parameters.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>

#include "nomo/core/angles.h"
#include "nomo/core/config.h"

namespace nomo::loco {

std::array<double, WalkParameters::kCount> WalkParameters::AsArray() const {
  return {omega_rad_s, w12, w23, alpha_max_m, alpha0_m, step_increment_m, h_m, H_m, r_rad, roll_max_rad, p_gain, d_gain};
}

WalkParameters WalkParameters::FromArray(const std::array<double, kCount>& v) {
  WalkParameters p;
  p.omega_rad_s = v[0];
  p.w12 = v[1];
  p.w23 = v[2];
  p.alpha_max_m = v[3];
  p.alpha0_m = v[4];
  p.step_increment_m = v[5];
  p.h_m = v[6];
  p.H_m = v[7];
  p.r_rad = v[8];
  p.roll_max_rad = v[9];
  p.p_gain = v[10];
  p.d_gain = v[11];
  return p;
}

WalkFeedback WalkFeedback::Decode(const std::array<double, kCount>& unit) {
  auto gain = [](double u, double max) { return max * (2.0 * std::clamp(std::isfinite(u) ? u : 0.5, 0.0, 1.0) - 1.0); };
  WalkFeedback f;
  f.hip_pitch_per_rad = gain(unit[0], kMaxAngleGain);
  f.ankle_pitch_per_rad_s = gain(unit[1], kMaxRateGain);
  f.hip_roll_per_rad = gain(unit[2], kMaxAngleGain);
  f.ankle_roll_per_rad_s = gain(unit[3], kMaxRateGain);
  return f;
}

std::array<double, WalkFeedback::kCount> WalkFeedback::Encode() const {
  auto unit = [](double g, double max) { return std::clamp(0.5 + 0.5 * g / max, 0.0, 1.0); };
  return {unit(hip_pitch_per_rad, kMaxAngleGain), unit(ankle_pitch_per_rad_s, kMaxRateGain),
          unit(hip_roll_per_rad, kMaxAngleGain), unit(ankle_roll_per_rad_s, kMaxRateGain)};
}

WalkParameterRanges::WalkParameterRanges(const LegLengths& legs, WalkRanges b) : leg_m(legs.thigh_m + legs.shank_m), box(b) {}

const char* WalkRangesName(WalkRanges r) { return r == WalkRanges::kExtended ? "extended" : "design"; }

std::optional<WalkRanges> ParseWalkRanges(std::string_view name) {
  if (name == "design") return WalkRanges::kDesign;
  if (name == "extended") return WalkRanges::kExtended;
  return std::nullopt;
}

namespace {
double MaxOmega(WalkRanges r) { return r == WalkRanges::kExtended ? kExtendedMaxOmega : kDesignMaxOmega; }
double MaxTiltDeg(WalkRanges r) { return r == WalkRanges::kExtended ? kExtendedMaxTiltDeg : kDesignMaxTiltDeg; }
}  // namespace

std::array<double, WalkParameters::kCount> WalkParameterRanges::Lower(const WalkParameters&) const {
  return {2.0, -1.0, -1.0, 0.0, 0.0, 0.0, 0.0, leg_m / 2.0, 0.0, 0.0, 0.0, -5.0};
}

std::array<double, WalkParameters::kCount> WalkParameterRanges::Upper(const WalkParameters& p) const {
  const double h = std::clamp(p.H_m, leg_m / 2.0, leg_m);
  const double alpha_max = 2.0 * std::sqrt(std::max(0.0, leg_m * leg_m - h * h));
  const double a = std::clamp(p.alpha_max_m, 0.0, alpha_max);
  return {MaxOmega(box), 1.0, 1.0, alpha_max, a, a, leg_m / 2.0, leg_m, DegToRad(MaxTiltDeg(box)), DegToRad(10.0), 5.0, 5.0};
}

Status WalkParameterRanges::Validate(const WalkParameters& p) const {
  const auto v = p.AsArray();
  const auto lo = Lower(p);
  const auto hi = Upper(p);
  for (std::size_t i = 0; i < WalkParameters::kCount; ++i) {
    if (!std::isfinite(v[i]) || v[i] < lo[i] - 1e-12 || v[i] > hi[i] + 1e-12) {
      return Error{std::string(kWalkParameterNames[i]) + " = " + std::to_string(v[i]) + " is outside [" +
                   std::to_string(lo[i]) + ", " + std::to_string(hi[i]) + "]"};
    }
  }
  return Ok{};
}

WalkParameters WalkParameterRanges::Decode(const std::array<double, WalkParameters::kCount>& unit) const {
  std::array<double, WalkParameters::kCount> u = unit;
  for (double& x : u) x = std::clamp(std::isfinite(x) ? x : 0.5, 0.0, 1.0);
  WalkParameters p;
  // Independent bounds first, then H -> alpha_max -> alpha0, St.
  const auto lo = Lower(p);
  auto value = [&](std::size_t i, double hi) { return lo[i] + u[i] * (hi - lo[i]); };
  p.H_m = value(7, leg_m);
  auto hi = Upper(p);
  p.alpha_max_m = value(3, hi[3]);
  hi = Upper(p);
  std::array<double, WalkParameters::kCount> v{};
  for (std::size_t i = 0; i < WalkParameters::kCount; ++i) v[i] = value(i, hi[i]);
  v[7] = p.H_m;
  v[3] = p.alpha_max_m;
  WalkParameters decoded = WalkParameters::FromArray(v);
  decoded.ranges = box;
  return decoded;
}

std::array<double, WalkParameters::kCount> WalkParameterRanges::Encode(const WalkParameters& p) const {
  const auto v = p.AsArray();
  const auto lo = Lower(p);
  const auto hi = Upper(p);
  std::array<double, WalkParameters::kCount> u{};
  for (std::size_t i = 0; i < WalkParameters::kCount; ++i) {
    u[i] = hi[i] > lo[i] ? std::clamp((v[i] - lo[i]) / (hi[i] - lo[i]), 0.0, 1.0) : 0.0;
  }
  return u;
}

std::optional<double> ExactDegrees(double rad) {
  constexpr int kNeighboursEachSide = 16;  // doubles tried either side of RadToDeg(rad); past a few ulps none converts back
  double up = RadToDeg(rad), down = up;
  if (DegToRad(up) == rad) return up;
  for (int k = 0; k < kNeighboursEachSide; ++k) {
    up = std::nextafter(up, std::numeric_limits<double>::infinity());
    down = std::nextafter(down, -std::numeric_limits<double>::infinity());
    if (DegToRad(up) == rad) return up;
    if (DegToRad(down) == rad) return down;
  }
  return std::nullopt;
}

namespace {

// An angle the file holds in degrees (`<name>_deg`) and, where no degree value converts back to it
// exactly, also in radians (`<name>_rad`, which must agree with the degrees).
double LoadAngle(ConfigTable& w, const std::string& name, double max_deg, bool optional) {
  const std::string deg_key = name + "_deg", rad_key = name + "_rad";
  const double deg = optional ? w.OptionalDouble(deg_key, 0.0, max_deg).value_or(0.0) : w.Double(deg_key, 0.0, max_deg);
  double rad = DegToRad(deg);
  constexpr double kAgreementRad = 1e-12;  // the radians may differ from the degrees by rounding only
  if (auto exact = w.OptionalDouble(rad_key, 0.0, DegToRad(max_deg) + kAgreementRad)) {
    if (std::abs(*exact - rad) > kAgreementRad) {
      w.Fail(rad_key, "is " + std::to_string(*exact) + " rad, but " + deg_key + " says " + std::to_string(rad) +
                          " rad (edit both, or delete " + rad_key + ")");
    }
    rad = *exact;
  }
  return rad;
}

// The lines that write such an angle back.
std::string AngleLines(const std::string& name, double rad) {
  char buf[256];
  if (auto deg = ExactDegrees(rad)) {
    std::snprintf(buf, sizeof buf, "%s_deg = %.17g\n", name.c_str(), *deg);
  } else {
    std::snprintf(buf, sizeof buf, "%s_deg = %.17g\n%s_rad = %.17g  # exact: no degree value converts back to it\n", name.c_str(),
                  RadToDeg(rad), name.c_str(), rad);
  }
  return buf;
}

}  // namespace

Result<WalkParameters> LoadWalkParameters(const std::string& file, const RobotModel& model) {
  auto doc = ConfigDocument::Load(file);
  if (!doc) return doc.error();
  ConfigTable root = (*doc)->Root();
  const int type = static_cast<int>(root.Int("robot_type", 0, kRobotTypeCount - 1));
  if (type != model.type) root.Fail("robot_type", "walk parameters for type " + std::to_string(type) + " given for type " + std::to_string(model.type));
  (void)root.OptionalString("comment");
  ConfigTable w = root.Table("walk");
  WalkParameters p;
  if (auto name = w.OptionalString("ranges")) {
    auto box = ParseWalkRanges(*name);
    if (!box) w.Fail("ranges", "\"" + *name + "\" is neither \"design\" nor \"extended\"");
    p.ranges = box.value_or(WalkRanges::kDesign);
  }
  p.omega_rad_s = w.Double("omega_rad_s", 2.0, MaxOmega(p.ranges));
  p.w12 = w.Double("w12", -1.0, 1.0);
  p.w23 = w.Double("w23", -1.0, 1.0);
  p.alpha_max_m = w.Double("alpha_max_m", 0.0, 1.0);
  p.alpha0_m = w.Double("alpha0_m", 0.0, 1.0);
  p.step_increment_m = w.Double("step_increment_m", 0.0, 1.0);
  p.h_m = w.Double("h_m", 0.0, 1.0);
  p.H_m = w.Double("H_m", 0.0, 1.0);
  p.r_rad = LoadAngle(w, "r", MaxTiltDeg(p.ranges), false);
  p.roll_max_rad = LoadAngle(w, "roll_max", 10.0, false);
  p.p_gain = w.Double("p_gain", 0.0, 5.0);
  p.d_gain = w.Double("d_gain", -5.0, 5.0);
  p.arms_out_rad = LoadAngle(w, "arms_out", kMaxArmsOutDeg, true);
  p.support_push_m = w.OptionalDouble("support_push_m", 0.0, kMaxSupportPushM).value_or(0.0);
  p.support_push_peak = w.OptionalDouble("support_push_peak", kMinPushPeak, kMaxPushPeak).value_or(kMidStancePushPeak);
  p.duty_factor = w.OptionalDouble("duty_factor", kMinDutyFactor, kMaxDutyFactor).value_or(kDesignDutyFactor);
  // The bounds that depend on the leg lengths and on other parameters.
  if (auto s = WalkParameterRanges(model.Legs(), p.ranges).Validate(p); !s) w.Fail("H_m", s.error().message);
  if (root.Has("feedback")) {
    ConfigTable f = root.Table("feedback");
    constexpr double a = WalkFeedback::kMaxAngleGain, r = WalkFeedback::kMaxRateGain;
    p.feedback.hip_pitch_per_rad = f.Double("hip_pitch_per_rad", -a, a);
    p.feedback.ankle_pitch_per_rad_s = f.Double("ankle_pitch_per_rad_s", -r, r);
    p.feedback.hip_roll_per_rad = f.Double("hip_roll_per_rad", -a, a);
    p.feedback.ankle_roll_per_rad_s = f.Double("ankle_roll_per_rad_s", -r, r);
    p.feedback.reference = FeedbackReference::kTilt;
    if (auto ref = f.OptionalString("reference")) {
      if (*ref == FeedbackReferenceName(FeedbackReference::kStride)) p.feedback.reference = FeedbackReference::kStride;
      else if (*ref != FeedbackReferenceName(FeedbackReference::kTilt)) f.Fail("reference", "reference is \"" + *ref + "\"; it is \"tilt\" or \"stride\"");
    }
  }
  if (auto s = (*doc)->Finish(); !s) return s.error();
  return p;
}

Result<WalkParameters> LoadWalkParameters(const std::string& config_dir, int robot_type, const RobotModel& model) {
  return LoadWalkParameters(config_dir + "/walk/type" + std::to_string(robot_type) + ".toml", model);
}

// Written with 17 significant digits, and the angles so that they load back bit for bit: the walk is
// chaotic, so a set rounded to 6 decimals, or an angle off by its last bit, can walk differently from
// the one the tuner measured.
Status SaveWalkParameters(const std::string& file, const WalkParameters& p, int robot_type, const std::string& comment) {
  std::ofstream out(file);
  if (!out) return Error{file + ": cannot write"};
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "# NomoFC CPG walk parameters (the twelve of Table 1 of the design%s), robot type %d.\n"
                "robot_type = %d\ncomment = \"%s\"\n\n[walk]\n"
                "omega_rad_s = %.17g\nw12 = %.17g\nw23 = %.17g\nalpha_max_m = %.17g\nalpha0_m = %.17g\nstep_increment_m = %.17g\n"
                "h_m = %.17g\nH_m = %.17g\n",
                p.ranges == WalkRanges::kExtended ? ", in the extended box" : "", robot_type, robot_type, comment.c_str(), p.omega_rad_s, p.w12, p.w23, p.alpha_max_m, p.alpha0_m,
                p.step_increment_m, p.h_m, p.H_m);
  out << buf << AngleLines("r", p.r_rad) << AngleLines("roll_max", p.roll_max_rad);
  std::snprintf(buf, sizeof buf, "p_gain = %.17g\nd_gain = %.17g\n", p.p_gain, p.d_gain);
  out << buf;
  if (p.ranges != WalkRanges::kDesign) {
    out << "# Beyond Table 1: omega up to " << kExtendedMaxOmega << " rad/s, r up to " << kExtendedMaxTiltDeg << " deg.\n"
        << "ranges = \"" << WalkRangesName(p.ranges) << "\"\n";
  }
  if (p.arms_out_rad != 0.0) {
    out << "# Not one of the twelve: shoulder roll outwards (arms clear of the thighs).\n" << AngleLines("arms_out", p.arms_out_rad);
  }
  if (p.support_push_m != 0.0) {
    std::snprintf(buf, sizeof buf, "# Not one of the twelve: the support leg's extension mid-stance.\nsupport_push_m = %.17g\n", p.support_push_m);
    out << buf;
  }
  // The shortest digits that load back bit for bit (0.45, not 0.45000000000000001).
  const auto shortest = [&buf](double v) { return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr); };
  if (p.support_push_peak != kMidStancePushPeak) {
    out << "# Not one of the twelve: where in support the push peaks (0.5: mid-stance).\nsupport_push_peak = "
        << shortest(p.support_push_peak) << "\n";
  }
  if (p.duty_factor != kDesignDutyFactor) {
    out << "# Not one of the twelve: the fraction of each leg's cycle in support.\nduty_factor = " << shortest(p.duty_factor) << "\n";
  }
  if (p.feedback.Any()) {
    std::snprintf(buf, sizeof buf,
                  "\n# Sensory feedback (not one of the twelve): torso pitch and roll from gyro and accelerometer.\n"
                  "[feedback]\nhip_pitch_per_rad = %.17g\nankle_pitch_per_rad_s = %.17g\nhip_roll_per_rad = %.17g\n"
                  "ankle_roll_per_rad_s = %.17g\n",
                  p.feedback.hip_pitch_per_rad, p.feedback.ankle_pitch_per_rad_s, p.feedback.hip_roll_per_rad,
                  p.feedback.ankle_roll_per_rad_s);
    out << buf;
    if (p.feedback.reference != FeedbackReference::kTilt) out << "reference = \"" << FeedbackReferenceName(p.feedback.reference) << "\"\n";
  }
  if (!out) return Error{file + ": write failed"};
  return Ok{};
}

}  // namespace nomo::loco
