#include "nomo/locomotion/cpg_walk.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "nomo/core/angles.h"
#include "nomo/core/rng.h"

namespace nomo::loco {
namespace {

RobotModel Model(int type) { return *LoadRobotModel(NOMO_CONFIG_DIR, type); }

double PhaseDiff(double a, double b) { return std::abs(NormalizeAngle(a - b)); }

std::string FileText(const std::string& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A type-3 set with every key of the twelve plus `extra_line`, which is out of its range: the load
// must refuse it and name `key`.
void ExpectLoadRefusesNaming(const std::string& file, const RobotModel& m, const std::string& extra_line, const std::string& key) {
  {
    std::ofstream out(file);
    out << "robot_type = 3\n[walk]\nomega_rad_s = 9\nw12 = 0\nw23 = 0\nalpha_max_m = 0.05\nalpha0_m = 0\nstep_increment_m = 0.01\n"
           "h_m = 0.02\nH_m = 0.22\nr_deg = 5\nroll_max_deg = 5\np_gain = 1\nd_gain = 0\n"
        << extra_line << "\n";
  }
  auto bad = LoadWalkParameters(file, m);
  ASSERT_FALSE(bad.ok()) << extra_line;
  EXPECT_NE(bad.error().message.find(key), std::string::npos) << bad.error().message;
}

// An optional [walk] key: not written for `base` (its default), written for `changed` and loaded back
// into `loaded`, whose field the caller compares with `changed`'s (bit for bit).
void ExpectOptionalKeyRoundTrips(const RobotModel& m, const std::string& file, const WalkParameters& base,
                                 const WalkParameters& changed, const std::string& key, WalkParameters* loaded) {
  ASSERT_TRUE(SaveWalkParameters(file, base, 3, "default").ok());
  EXPECT_EQ(FileText(file).find(key), std::string::npos);
  ASSERT_TRUE(SaveWalkParameters(file, changed, 3, "changed").ok());
  EXPECT_NE(FileText(file).find("\n" + key + " = "), std::string::npos) << FileText(file);
  auto q = LoadWalkParameters(file, m);
  ASSERT_TRUE(q.ok()) << q.error().message;
  *loaded = *q;
}

TEST(PhaseOscillatorsTest, LockWithLegsInAntiPhaseFromThePapersInitialConditions) {
  PhaseOscillators osc(6.0, 0.5, 0.5);  // phi = (0, pi, 0): already the locked pattern
  for (int i = 0; i < 500; ++i) osc.Step(0.02);
  EXPECT_NEAR(PhaseDiff(osc.left(), osc.right()), kPi, 1e-9);
  EXPECT_NEAR(PhaseDiff(osc.roll(), osc.right()), 0.0, 1e-9);
  // The common frequency is omega: 500 steps of 20 ms at 6 rad/s.
  EXPECT_NEAR(osc.unwrapped()[2], 6.0 * 10.0, 1e-6);
}

TEST(PhaseOscillatorsTest, PerturbedPhasesConvergeToTheSamePattern) {
  Rng rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    PhaseOscillators osc(rng.Uniform(2, 10), rng.Uniform(0.3, 1.0), rng.Uniform(0.3, 1.0));
    osc.Reset({rng.Uniform(0, 6), rng.Uniform(0, 6), rng.Uniform(0, 6)});
    for (int i = 0; i < 3000; ++i) osc.Step(0.02);
    EXPECT_NEAR(PhaseDiff(osc.left(), osc.right()), kPi, 1e-3) << trial;
    EXPECT_NEAR(PhaseDiff(osc.roll(), osc.right()), 0.0, 1e-3) << trial;
  }
}

TEST(PhaseOscillatorsTest, Rk4IsAccurateAtTheControlRate) {
  // Against the same system integrated with 100x smaller steps.
  PhaseOscillators coarse(9.0, 0.8, -0.4), fine(9.0, 0.8, -0.4);
  coarse.Reset({0.3, 2.0, 4.0});
  fine.Reset({0.3, 2.0, 4.0});
  for (int i = 0; i < 100; ++i) {
    coarse.Step(0.02);
    for (int k = 0; k < 100; ++k) fine.Step(0.0002);
  }
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(coarse.unwrapped()[i], fine.unwrapped()[i], 1e-6);
}

TEST(TrajectoryTest, StepLengthAndHeight) {
  const double alpha = 0.04, h = 0.03, H = 0.2;
  double min_fwd = 1, max_fwd = -1, max_z = -1;
  for (int i = 0; i < 1000; ++i) {
    const double phi = kTwoPi * i / 1000.0;
    const Eigen::Vector3d p = CpgWalk::LegTrajectory(phi, alpha, h, H);
    min_fwd = std::min(min_fwd, p.y());
    max_fwd = std::max(max_fwd, p.y());
    max_z = std::max(max_z, p.z());
    if (std::sin(phi) < 0) {
      EXPECT_DOUBLE_EQ(p.z(), -H);  // support: on the line
    }
  }
  EXPECT_NEAR(max_fwd - min_fwd, 2 * alpha, 1e-6);  // the commanded step
  EXPECT_NEAR(max_z, -H + h, 1e-6);                 // the swing apex
  // Swing moves the foot forward, support backward (pushing the body on).
  EXPECT_LT(CpgWalk::LegTrajectory(0.1, alpha, h, H).y(), CpgWalk::LegTrajectory(3.0, alpha, h, H).y());
  EXPECT_GT(CpgWalk::LegTrajectory(3.3, alpha, h, H).y(), CpgWalk::LegTrajectory(6.1, alpha, h, H).y());
}

// With a support push the support half follows -H + push sin(phi) (deepest, -H - push, mid-stance at
// 3 pi / 2) and meets the swing's ellipse at both ends; the step and the swing are the design's.
TEST(TrajectoryTest, SupportPushExtendsTheLegMidStance) {
  const double alpha = 0.04, h = 0.03, H = 0.2, push = 0.01;
  for (int i = 0; i < 1000; ++i) {
    const double phi = kTwoPi * i / 1000.0;
    const Eigen::Vector3d flat = CpgWalk::LegTrajectory(phi, alpha, h, H);
    const Eigen::Vector3d pushed = CpgWalk::LegTrajectory(phi, alpha, h, H, push);
    EXPECT_DOUBLE_EQ(pushed.y(), flat.y());
    if (std::sin(phi) >= 0) {
      EXPECT_DOUBLE_EQ(pushed.z(), flat.z());
    } else {
      EXPECT_DOUBLE_EQ(pushed.z(), -H + push * std::sin(phi));
      EXPECT_LT(pushed.z(), flat.z());
    }
  }
  EXPECT_NEAR(CpgWalk::LegTrajectory(1.5 * kPi, alpha, h, H, push).z(), -H - push, 1e-12);
  EXPECT_NEAR(CpgWalk::LegTrajectory(kPi + 1e-9, alpha, h, H, push).z(), -H, 1e-9);
  EXPECT_NEAR(CpgWalk::LegTrajectory(kTwoPi - 1e-9, alpha, h, H, push).z(), -H, 1e-9);
}

// With a later push peak the support leg extends through most of the support, deepest (-H - push) at
// that fraction of it, and folds back to -H by lift-off: a push-off. Swing and sweep are unchanged, and
// the default peak is the mid-stance push bit for bit.
TEST(TrajectoryTest, LatePushPeakExtendsTheLegLateInSupport) {
  const double alpha = 0.04, h = 0.03, H = 0.2, push = 0.01, peak = 0.8;
  double deepest_z = 0.0, deepest_at = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const double phi = kTwoPi * i / 1000.0;
    const Eigen::Vector3d mid = CpgWalk::LegTrajectory(phi, alpha, h, H, push);
    EXPECT_EQ(CpgWalk::LegTrajectory(phi, alpha, h, H, push, 0.5), mid);
    const Eigen::Vector3d late = CpgWalk::LegTrajectory(phi, alpha, h, H, push, peak);
    EXPECT_DOUBLE_EQ(late.y(), mid.y());
    if (std::sin(phi) >= 0) {
      EXPECT_DOUBLE_EQ(late.z(), mid.z());
    } else {
      EXPECT_LE(late.z(), -H);
      EXPECT_GE(late.z(), -H - push - 1e-12);
      if (late.z() < deepest_z) {
        deepest_z = late.z();
        deepest_at = (phi - kPi) / kPi;
      }
    }
  }
  EXPECT_NEAR(deepest_z, -H - push, 1e-6);
  EXPECT_NEAR(deepest_at, peak, 0.002);
  // Three quarters into the support it is still extending, where the mid-stance push is folding back.
  const double at = kPi + 0.75 * kPi;
  EXPECT_LT(CpgWalk::LegTrajectory(at + 0.01, alpha, h, H, push, peak).z(), CpgWalk::LegTrajectory(at, alpha, h, H, push, peak).z());
  EXPECT_GT(CpgWalk::LegTrajectory(at + 0.01, alpha, h, H, push).z(), CpgWalk::LegTrajectory(at, alpha, h, H, push).z());
  EXPECT_NEAR(CpgWalk::LegTrajectory(kTwoPi - 1e-9, alpha, h, H, push, peak).z(), -H, 1e-7);
  EXPECT_NEAR(CpgWalk::LegTrajectory(kPi + 1e-9, alpha, h, H, push, peak).z(), -H, 1e-7);
}

// support_push_m: optional in a set (0 = the design), written back only when set, bounded; the robot
// stands on the mid-stance pose, so with a push its knees are straighter.
TEST(WalkParametersTest, SupportPushRoundTripsIsBoundedAndStraightensTheStance) {
  const RobotModel m = Model(3);
  WalkParameters p = *LoadWalkParameters(NOMO_CONFIG_DIR, 3, m);
  ASSERT_EQ(p.support_push_m, 0.0);
  const std::string file = ::testing::TempDir() + "/walk_push.toml";
  WalkParameters pushed = p, q;
  pushed.support_push_m = 0.0123456789012345;
  ExpectOptionalKeyRoundTrips(m, file, p, pushed, "support_push_m", &q);
  EXPECT_EQ(q.support_push_m, pushed.support_push_m);
  PerJoint<double> flat_stand, pushed_stand;
  CpgWalk(m, p).StandPose(flat_stand);
  CpgWalk(m, q).StandPose(pushed_stand);
  EXPECT_LT(std::abs(pushed_stand[JointId::kLKneePitch]), std::abs(flat_stand[JointId::kLKneePitch]) - 0.01);
  ExpectLoadRefusesNaming(file, m, "support_push_m = 0.05", "support_push_m");
  // Its peak: written only when not mid-stance, in its shortest digits, and bounded.
  WalkParameters push_off = pushed, off;
  push_off.support_push_peak = 0.75;
  ExpectOptionalKeyRoundTrips(m, file, pushed, push_off, "support_push_peak", &off);
  EXPECT_NE(FileText(file).find("\nsupport_push_peak = 0.75\n"), std::string::npos) << FileText(file);
  EXPECT_EQ(off.support_push_peak, 0.75);
  ExpectLoadRefusesNaming(file, m, "support_push_peak = 1", "support_push_peak");
}

// The duty factor warps the oscillator phase: the identity at the design's one half; otherwise the
// support half takes that fraction of the cycle from phase pi on, continuously and monotonically, so
// that with the legs in antiphase a duty below one half leaves both feet in swing (a flight phase)
// and one above it both in support, never the other way round.
TEST(TrajectoryTest, DutyFactorWarpsSupportToItsFractionOfTheCycle) {
  constexpr int kSamples = 10000;
  for (int i = 0; i < kSamples; ++i) {
    const double phi = kTwoPi * i / kSamples;
    EXPECT_EQ(CpgWalk::DesignPhase(phi, 0.5), phi);
  }
  EXPECT_DOUBLE_EQ(CpgWalk::DesignPhase(kPi, 0.4), kPi);  // support starts where the design's does
  EXPECT_NEAR(CpgWalk::DesignPhase(kPi + 0.8 * kPi - 1e-12, 0.4), kTwoPi, 1e-9);  // and ends after 40 %
  EXPECT_NEAR(CpgWalk::DesignPhase(kPi + 0.8 * kPi + 1e-12, 0.4), 0.0, 1e-9);     // swing from there on
  for (double duty : {0.35, 0.4, 0.6, 0.7}) {
    int support = 0, both_swing = 0, both_support = 0;
    double previous = CpgWalk::DesignPhase(kPi, duty);
    for (int i = 1; i <= kSamples; ++i) {
      const double phi = kPi + kTwoPi * i / kSamples;
      const double d = CpgWalk::DesignPhase(phi, duty);
      ASSERT_GE(d, 0.0);
      ASSERT_LT(d, kTwoPi);
      // Forward, by at most the faster half's rate times the sample step (the wrap at 2 pi aside).
      const double step = PhaseOscillators::Wrap(d - previous);
      EXPECT_LE(step, kPi / std::min(duty, 1.0 - duty) / kSamples + 1e-9) << duty << " at " << phi;
      previous = d;
      const bool in_support = std::sin(d) < 0.0;
      const bool other_in_support = std::sin(CpgWalk::DesignPhase(phi + kPi, duty)) < 0.0;
      support += in_support;
      both_swing += !in_support && !other_in_support;
      both_support += in_support && other_in_support;
    }
    EXPECT_NEAR(static_cast<double>(support) / kSamples, duty, 2.0 / kSamples) << duty;
    if (duty < 0.5) {
      EXPECT_NEAR(static_cast<double>(both_swing) / kSamples, 1.0 - 2.0 * duty, 3.0 / kSamples) << duty;
      EXPECT_EQ(both_support, 0) << duty;
    } else {
      EXPECT_NEAR(static_cast<double>(both_support) / kSamples, 2.0 * duty - 1.0, 3.0 / kSamples) << duty;
      EXPECT_EQ(both_swing, 0) << duty;
    }
  }
}

// duty_factor: optional in a set (0.5 = the design), written back only when set, bounded; the request
// mapping follows the faster sweep (2 alpha in duty of the period).
TEST(WalkParametersTest, DutyFactorRoundTripsIsBoundedAndScalesTheSpeed) {
  const RobotModel m = Model(3);
  WalkParameters p = *LoadWalkParameters(NOMO_CONFIG_DIR, 3, m);
  ASSERT_EQ(p.duty_factor, 0.5);
  const std::string file = ::testing::TempDir() + "/walk_duty.toml";
  WalkParameters running = p, q;
  running.duty_factor = 0.41234567890123;
  ExpectOptionalKeyRoundTrips(m, file, p, running, "duty_factor", &q);
  EXPECT_EQ(q.duty_factor, running.duty_factor);
  EXPECT_NEAR(CpgWalk(m, q).Limits().max_forward_m_s, CpgWalk(m, p).Limits().max_forward_m_s * 0.5 / running.duty_factor, 1e-12);
  ExpectLoadRefusesNaming(file, m, "duty_factor = 0.2", "duty_factor");
  ExpectLoadRefusesNaming(file, m, "duty_factor = 0.8", "duty_factor");
}

TEST(WalkParametersTest, UnitMappingRoundTripsForEveryType) {
  Rng rng(9);
  for (int type = 0; type < kRobotTypeCount; ++type) {
    for (WalkRanges box : {WalkRanges::kDesign, WalkRanges::kExtended}) {
      const WalkParameterRanges ranges(Model(type).Legs(), box);
      for (int trial = 0; trial < 200; ++trial) {
        std::array<double, WalkParameters::kCount> u{};
        for (double& x : u) x = rng.Uniform01();
        const WalkParameters p = ranges.Decode(u);
        EXPECT_TRUE(ranges.Validate(p).ok()) << ranges.Validate(p).error().message;
        const auto back = ranges.Encode(p);
        for (std::size_t i = 0; i < u.size(); ++i) EXPECT_NEAR(back[i], u[i], 1e-9) << kWalkParameterNames[i];
      }
      // The ranges follow the leg: H in [(L1+L2)/2, L1+L2].
      WalkParameters p;
      p.H_m = ranges.leg_m * 1.01;
      EXPECT_FALSE(ranges.Validate(p).ok());
    }
  }
}

// The walk set in `file` with `text` appended, loaded again.
Result<WalkParameters> LoadAfterAppending(const std::string& file, const char* text, const RobotModel& m) {
  std::FILE* fh = std::fopen(file.c_str(), "a");
  if (fh == nullptr) return Error{file + ": cannot append"};
  std::fputs(text, fh);
  std::fclose(fh);
  return LoadWalkParameters(file, m);
}

TEST(WalkParametersTest, TomlRoundTripAndErrors) {
  const RobotModel m = Model(1);
  WalkParameters p;
  p.H_m = 0.23;
  p.alpha_max_m = 0.04;
  p.omega_rad_s = 7.5;
  const std::string file = ::testing::TempDir() + "/walk_type1.toml";
  ASSERT_TRUE(SaveWalkParameters(file, p, 1, "test").ok());
  auto q = LoadWalkParameters(file, m);
  ASSERT_TRUE(q.ok()) << q.error().message;
  EXPECT_NEAR(q->H_m, 0.23, 1e-6);
  EXPECT_NEAR(q->omega_rad_s, 7.5, 1e-6);
  EXPECT_NEAR(q->r_rad, p.r_rad, 1e-6);
  EXPECT_FALSE(LoadWalkParameters(file, Model(0)).ok());  // parameters of another type
  auto bad = LoadAfterAppending(file, "omega = 3\n", m);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("unknown key \"walk.omega\""), std::string::npos) << bad.error().message;
}

// The angles load back bit for bit: most as degrees that convert back exactly, the rest also as radians
// (about 1 in 10; one in a tuned type-0 set walked 8.76 m instead of its measured 9.04 m, roll off by its
// last bit). The two must agree, so a hand-edited degree value is not silently overridden.
TEST(WalkParametersTest, AnglesLoadBackBitForBitAndTheirRadiansMustAgreeWithTheDegrees) {
  const RobotModel m = Model(0);
  WalkParameters p;
  p.H_m = 0.19;
  p.alpha_max_m = 0.05;
  // A roll and a tilt that no degree value converts back to, and arms out that one does.
  double roll = 0.0001217506, tilt = 0.3;
  while (ExactDegrees(roll)) roll = std::nextafter(roll, 1.0);
  while (ExactDegrees(tilt)) tilt = std::nextafter(tilt, 1.0);
  p.roll_max_rad = roll;
  p.r_rad = tilt;
  p.arms_out_rad = DegToRad(10.0);
  ASSERT_TRUE(ExactDegrees(p.arms_out_rad).has_value());
  EXPECT_NE(DegToRad(RadToDeg(roll)), roll);  // what the file used to give back
  const std::string file = ::testing::TempDir() + "/walk_angles.toml";
  ASSERT_TRUE(SaveWalkParameters(file, p, 0, "angles").ok());
  auto q = LoadWalkParameters(file, m);
  ASSERT_TRUE(q.ok()) << q.error().message;
  EXPECT_EQ(q->roll_max_rad, roll);
  EXPECT_EQ(q->r_rad, tilt);
  EXPECT_EQ(q->arms_out_rad, p.arms_out_rad);
  const std::string text = FileText(file);
  EXPECT_NE(text.find("roll_max_rad = "), std::string::npos);
  EXPECT_EQ(text.find("arms_out_rad"), std::string::npos);  // 10 degrees converts back exactly
  // A degree value edited by hand while the radians stayed: refused, naming both keys.
  std::string edited = text;
  const std::size_t at = edited.find("roll_max_deg = ");
  edited = edited.substr(0, at) + "roll_max_deg = 5.0" + edited.substr(edited.find('\n', at));
  const std::string edited_file = ::testing::TempDir() + "/walk_angles_edited.toml";
  std::ofstream(edited_file) << edited;
  auto bad = LoadWalkParameters(edited_file, m);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("roll_max_rad"), std::string::npos) << bad.error().message;
  EXPECT_NE(bad.error().message.find("roll_max_deg"), std::string::npos) << bad.error().message;
}

// The extended box: omega up to 20 rad/s and r up to 50 deg, the rest as Table 1. A set in it says so
// in its file; without that, the design's bounds hold and the file is refused naming the key.
TEST(WalkParametersTest, ExtendedRangesWidenOnlyFrequencyAndTiltAndAreStatedInTheFile) {
  const RobotModel m = Model(0);
  const WalkParameterRanges design(m.Legs());
  const WalkParameterRanges extended(m.Legs(), WalkRanges::kExtended);
  std::array<double, WalkParameters::kCount> centre{};
  centre.fill(0.5);
  const WalkParameters d = design.Decode(centre);
  const WalkParameters e = extended.Decode(centre);
  EXPECT_DOUBLE_EQ(d.omega_rad_s, 6.0);
  EXPECT_DOUBLE_EQ(e.omega_rad_s, 11.0);
  EXPECT_NEAR(RadToDeg(d.r_rad), 15.0, 1e-12);
  EXPECT_NEAR(RadToDeg(e.r_rad), 25.0, 1e-12);
  EXPECT_EQ(d.ranges, WalkRanges::kDesign);
  EXPECT_EQ(e.ranges, WalkRanges::kExtended);
  const auto da = d.AsArray(), ea = e.AsArray();
  for (std::size_t i = 1; i < WalkParameters::kCount; ++i) {
    if (i != 8) {
      EXPECT_DOUBLE_EQ(da[i], ea[i]) << kWalkParameterNames[i];
    }
  }
  EXPECT_FALSE(design.Validate(e).ok());  // omega 11 is beyond Table 1
  EXPECT_TRUE(extended.Validate(e).ok());

  const std::string file = ::testing::TempDir() + "/walk_extended_type0.toml";
  WalkParameters fast = e;
  fast.omega_rad_s = 13.5;
  fast.r_rad = DegToRad(40.0);
  ASSERT_TRUE(SaveWalkParameters(file, fast, 0, "extended").ok());
  auto loaded = LoadWalkParameters(file, m);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->ranges, WalkRanges::kExtended);
  EXPECT_EQ(loaded->AsArray(), fast.AsArray());
  // The same numbers claimed as a design set: refused, naming omega.
  std::string body = FileText(file);
  body.replace(body.find("ranges = \"extended\""), std::string("ranges = \"extended\"").size(), "ranges = \"design\"");
  const std::string design_file = ::testing::TempDir() + "/walk_extended_as_design_type0.toml";
  std::ofstream(design_file) << body;
  auto refused = LoadWalkParameters(design_file, m);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("omega_rad_s"), std::string::npos) << refused.error().message;
  // An unknown box name is refused by name.
  body.replace(body.find("ranges = \"design\""), std::string("ranges = \"design\"").size(), "ranges = \"wide\"");
  std::ofstream(design_file) << body;
  auto unknown = LoadWalkParameters(design_file, m);
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("\"wide\" is neither"), std::string::npos) << unknown.error().message;
  // A design set is written without the key, as before.
  ASSERT_TRUE(SaveWalkParameters(file, d, 0, "design").ok());
  EXPECT_EQ(FileText(file).find("ranges"), std::string::npos);
}

TEST(WalkParametersTest, FeedbackGainsMapAndRoundTrip) {
  const WalkFeedback none = WalkFeedback::Decode({0.5, 0.5, 0.5, 0.5});
  EXPECT_FALSE(none.Any());
  const WalkFeedback f = WalkFeedback::Decode({0.0, 1.0, 0.75, 0.25});
  EXPECT_NEAR(f.hip_pitch_per_rad, -WalkFeedback::kMaxAngleGain, 1e-12);
  EXPECT_NEAR(f.ankle_pitch_per_rad_s, WalkFeedback::kMaxRateGain, 1e-12);
  EXPECT_NEAR(f.hip_roll_per_rad, 0.5 * WalkFeedback::kMaxAngleGain, 1e-12);
  const auto u = f.Encode();
  EXPECT_NEAR(u[2], 0.75, 1e-12);
  EXPECT_NEAR(u[3], 0.25, 1e-12);

  const RobotModel m = Model(0);
  WalkParameters p;
  p.feedback = f;
  const std::string file = ::testing::TempDir() + "/walk_feedback.toml";
  ASSERT_TRUE(SaveWalkParameters(file, p, 0, "feedback").ok());
  auto q = LoadWalkParameters(file, m);
  ASSERT_TRUE(q.ok()) << q.error().message;
  EXPECT_NEAR(q->feedback.hip_pitch_per_rad, f.hip_pitch_per_rad, 1e-6);
  EXPECT_NEAR(q->feedback.ankle_roll_per_rad_s, f.ankle_roll_per_rad_s, 1e-6);
  // A set without [feedback] is the open-loop design.
  ASSERT_TRUE(SaveWalkParameters(file, WalkParameters{}, 0, "none").ok());
  auto open = LoadWalkParameters(file, m);
  ASSERT_TRUE(open.ok()) << open.error().message;
  EXPECT_FALSE(open->feedback.Any());
  // A gain out of its range is named.
  auto bad = LoadAfterAppending(file,
                                "\n[feedback]\nhip_pitch_per_rad = 3\nankle_pitch_per_rad_s = 0\nhip_roll_per_rad = "
                                "0\nankle_roll_per_rad_s = 0\n",
                                m);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("hip_pitch_per_rad"), std::string::npos) << bad.error().message;
}

// arms_out_deg: optional in a set (0 = arms hanging straight down), written back when set, bounded; the
// walk's stance and gait roll both arms outwards by it, and a blend moves it with the twelve.
TEST(WalkParametersTest, ArmsOutRollsTheArmsOutwardsAndRoundTrips) {
  const RobotModel m = Model(3);
  WalkParameters p = *LoadWalkParameters(NOMO_CONFIG_DIR, 3, m);
  p.arms_out_rad = DegToRad(10.0);
  const std::string file = ::testing::TempDir() + "/walk_arms.toml";
  ASSERT_TRUE(SaveWalkParameters(file, p, 3, "arms").ok());
  auto q = LoadWalkParameters(file, m);
  ASSERT_TRUE(q.ok()) << q.error().message;
  EXPECT_DOUBLE_EQ(q->arms_out_rad, p.arms_out_rad);
  PerJoint<double> stand, gait;
  CpgWalk walk(m, *q);
  walk.StandPose(stand);
  EXPECT_NEAR(stand[JointId::kLShoulderRoll], DegToRad(10.0), 1e-12);
  EXPECT_NEAR(stand[JointId::kRShoulderRoll], -DegToRad(10.0), 1e-12);
  walk.Step(WalkRequest{0.2, 0.0, 0.0}, 0.02, gait);
  EXPECT_NEAR(gait[JointId::kLShoulderRoll], DegToRad(10.0), 1e-12);
  // Halfway through a blend to a set with the arms hanging: half the roll.
  WalkParameters hanging = *q;
  hanging.arms_out_rad = 0.0;
  walk.BlendTo(hanging, 1.0);
  for (int n = 0; n < 25; ++n) walk.Step(WalkRequest{0.2, 0.0, 0.0}, 0.02, gait);
  EXPECT_NEAR(gait[JointId::kLShoulderRoll], DegToRad(5.0), DegToRad(0.5));
  // Without the key: hanging straight down.
  ASSERT_TRUE(SaveWalkParameters(file, hanging, 3, "hanging").ok());
  EXPECT_EQ(LoadWalkParameters(file, m)->arms_out_rad, 0.0);
  EXPECT_EQ(FileText(file).find("arms_out_deg"), std::string::npos);
  // Out of its range: named.
  ExpectLoadRefusesNaming(file, m, "arms_out_deg = 60", "arms_out_deg");
}

// The feedback meets the torso's attitude as the gyro and accelerometer report it: a torso leaning
// forward moves the hip pitch targets by gain x lean; without feedback the lean changes nothing.
TEST(CpgWalkTest, FeedbackMeetsALeaningTorso) {
  const RobotModel m = Model(0);
  auto targets_after = [&](const WalkParameters& params, double lean_rad) {
    CpgWalk walk(m, params);
    AttitudeFilter imu;
    Perception p;
    p.gyro_in_torso_rad_s = Eigen::Vector3d::Zero();
    // Leaning forward by `lean`: nose down, a negative pitch.
    p.accel_in_torso_m_s2 = Eigen::Vector3d(0.0, 9.81 * std::sin(-lean_rad), 9.81 * std::cos(lean_rad));
    PerJoint<double> t;
    for (int i = 0; i < 60; ++i) {
      walk.Sense(imu.Update(p, 0.02));
      walk.Step({0.2, 0, 0}, 0.02, t);
    }
    return t;
  };
  WalkParameters open;
  open.r_rad = 0.0;
  WalkParameters closed = open;
  closed.feedback.hip_pitch_per_rad = 0.5;
  const double lean = 0.1;
  const auto level = targets_after(closed, 0.0);
  const auto leaning = targets_after(closed, lean);
  for (JointId hip : {JointId::kLHipPitch, JointId::kRHipPitch}) {
    EXPECT_NEAR(leaning[hip] - level[hip], 0.5 * -lean, 1e-3) << PerceptorName(hip);
  }
  EXPECT_NEAR(leaning[JointId::kLKneePitch], level[JointId::kLKneePitch], 1e-9);
  const auto open_level = targets_after(open, 0.0);
  const auto open_leaning = targets_after(open, lean);
  for (const auto& j : m.joints) EXPECT_EQ(open_level[j.id], open_leaning[j.id]) << PerceptorName(j.id);
}

// Against the stride (FeedbackReference::kStride): a lean the torso always has is the stride's usual
// attitude and is not answered; a lean that appears mid-walk is, at first by gain x change, and then
// less and less as the walk learns it as usual.
TEST(CpgWalkTest, StrideReferencedFeedbackAnswersAChangeOfLeanAndLearnsItAway) {
  const RobotModel m = Model(0);
  const auto accel = [](double lean_rad) { return Eigen::Vector3d(0.0, 9.81 * std::sin(-lean_rad), 9.81 * std::cos(lean_rad)); };
  WalkParameters open;
  open.r_rad = 0.0;
  WalkParameters stride = open;
  stride.feedback.hip_pitch_per_rad = 0.5;
  stride.feedback.reference = FeedbackReference::kStride;
  // hip pitch (left) minus the open-loop walk's, cycle by cycle: the lean is `lean_rad` from cycle `from` on.
  const auto hip_offsets = [&](double lean_before, double lean_after, int from, int cycles) {
    CpgWalk closed_walk(m, stride), open_walk(m, open);
    AttitudeFilter imu;
    Perception p;
    p.gyro_in_torso_rad_s = Eigen::Vector3d::Zero();
    std::vector<double> offsets;
    PerJoint<double> tc, to;
    for (int i = 0; i < cycles; ++i) {
      p.accel_in_torso_m_s2 = accel(i < from ? lean_before : lean_after);
      const Attitude& attitude = imu.Update(p, 0.02);
      closed_walk.Sense(attitude);
      open_walk.Sense(attitude);
      closed_walk.Step({0.2, 0, 0}, 0.02, tc);
      open_walk.Step({0.2, 0, 0}, 0.02, to);
      offsets.push_back(tc[JointId::kLHipPitch] - to[JointId::kLHipPitch]);
    }
    return offsets;
  };
  // Always leaning 0.1 rad: nothing to answer (the tilt reference would answer 0.05 rad, as above).
  for (double o : hip_offsets(0.1, 0.1, 0, 200)) EXPECT_NEAR(o, 0.0, 1e-9);
  // Upright for 4 s, then leaning 0.1 rad forward: once the attitude filter has caught up (a few
  // cycles), the hips move by up to gain x lean, and three seconds on by well under half of that.
  const auto o = hip_offsets(0.0, 0.1, 200, 400);
  const double first = *std::min_element(o.begin() + 200, o.begin() + 250);
  EXPECT_LT(first, -0.5 * 0.5 * 0.1);
  EXPECT_GT(first, -0.5 * 0.1 - 1e-3);
  for (int i = 0; i < 200; ++i) EXPECT_NEAR(o[static_cast<std::size_t>(i)], 0.0, 1e-9) << "cycle " << i;
  for (std::size_t i = 350; i < 400; ++i) EXPECT_GT(o[i], 0.4 * first) << "cycle " << i;
  // The reference is written and read back; anything but tilt or stride is named.
  const std::string file = ::testing::TempDir() + "/walk_stride_feedback.toml";
  ASSERT_TRUE(SaveWalkParameters(file, stride, 0, "stride").ok());
  EXPECT_NE(FileText(file).find("reference = \"stride\""), std::string::npos);
  auto q = LoadWalkParameters(file, m);
  ASSERT_TRUE(q.ok()) << q.error().message;
  EXPECT_EQ(q->feedback.reference, FeedbackReference::kStride);
  WalkParameters tilt = stride;
  tilt.feedback.reference = FeedbackReference::kTilt;
  ASSERT_TRUE(SaveWalkParameters(file, tilt, 0, "tilt").ok());
  EXPECT_EQ(FileText(file).find("reference"), std::string::npos);
  EXPECT_EQ(LoadWalkParameters(file, m)->feedback.reference, FeedbackReference::kTilt);
  ExpectLoadRefusesNaming(file, Model(3),
                          "[feedback]\nhip_pitch_per_rad = 0.5\nankle_pitch_per_rad_s = 0\nhip_roll_per_rad = 0\n"
                          "ankle_roll_per_rad_s = 0\nreference = \"phase\"",
                          "reference");
}

TEST(CpgWalkTest, TargetsStayFiniteAndInsideTheLimitsWhileSteering) {
  for (int type = 0; type < kRobotTypeCount; ++type) {
    const RobotModel m = Model(type);
    WalkParameters p;
    p.H_m = 0.9 * WalkParameterRanges(m.Legs()).leg_m;
    CpgWalk walk(m, p);
    PerJoint<double> t;
    walk.Step({}, 0.02, t);
    EXPECT_FALSE(walk.state().walking);
    // Stand pose: symmetric legs.
    EXPECT_NEAR(t[JointId::kLHipPitch], t[JointId::kRHipPitch], 1e-9);
    EXPECT_NEAR(t[JointId::kLKneePitch], t[JointId::kRKneePitch], 1e-9);
    const WalkRequest requests[] = {{0.3, 0, 0}, {0.1, 0.05, 0.5}, {0, 0, -0.8}, {-0.1, -0.05, 0}, {0, 0, 0}};
    for (const auto& req : requests) {
      for (int i = 0; i < 150; ++i) {
        walk.Step(req, 0.02, t);
        for (const auto& j : m.joints) {
          ASSERT_TRUE(t.Has(j.id));
          ASSERT_TRUE(std::isfinite(t[j.id]));
          EXPECT_GE(t[j.id], j.min_rad - 1e-9) << PerceptorName(j.id);
          EXPECT_LE(t[j.id], j.max_rad + 1e-9) << PerceptorName(j.id);
        }
      }
    }
    EXPECT_GT(walk.state().strides, 3);
  }
}

TEST(CpgWalkTest, StartsAndStopsFromStanding) {
  const RobotModel m = Model(0);
  CpgWalk walk(m, WalkParameters{});
  PerJoint<double> t;
  for (int i = 0; i < 100; ++i) walk.Step({0.2, 0, 0}, 0.02, t);
  EXPECT_TRUE(walk.state().walking);
  EXPECT_GT(walk.state().alpha_m, 0.0);
  for (int i = 0; i < 500; ++i) walk.Step({}, 0.02, t);
  EXPECT_FALSE(walk.state().walking);
  EXPECT_NEAR(walk.state().alpha_m, WalkParameters{}.alpha0_m, 1e-9);
}

// A set that starts with a step amplitude (alpha0 > 0) still stands when nothing is asked: before it
// walks, and after it stopped (it once walked in place for ever, its alpha0 counting as motion).
TEST(CpgWalkTest, StartAmplitudeIsNotMotion) {
  const RobotModel m = Model(0);
  WalkParameters p;
  p.alpha0_m = 0.03;
  CpgWalk walk(m, p);
  PerJoint<double> t;
  for (int i = 0; i < 50; ++i) walk.Step({}, 0.02, t);
  EXPECT_FALSE(walk.state().walking);
  EXPECT_EQ(walk.state().strides, 0);
  for (int i = 0; i < 100; ++i) walk.Step({0.2, 0, 0}, 0.02, t);
  EXPECT_TRUE(walk.state().walking);
  for (int i = 0; i < 500; ++i) walk.Step({}, 0.02, t);
  EXPECT_FALSE(walk.state().walking);
  const int strides = walk.state().strides;
  for (int i = 0; i < 200; ++i) {
    walk.Step({}, 0.02, t);
    ASSERT_FALSE(walk.state().walking) << "cycle " << i;
  }
  EXPECT_EQ(walk.state().strides, strides);
}

// BlendTo: the parameters move linearly to the target's over the blend time, the oscillators keep
// their phases (no jump), and the step amplitude follows a smaller alpha_max down.
TEST(CpgWalkTest, BlendsIntoAnotherSetWithoutAPhaseJump) {
  const RobotModel m = Model(1);
  const WalkParameters from = *LoadWalkParameters(NOMO_CONFIG_DIR, 1, m);
  WalkParameters to = from;
  to.omega_rad_s = from.omega_rad_s + 2.0;
  to.H_m = from.H_m - 0.01;
  to.alpha_max_m = 0.5 * from.alpha_max_m;
  to.p_gain = from.p_gain + 1.0;
  CpgWalk walk(m, from);
  PerJoint<double> t;
  for (int i = 0; i < 300; ++i) walk.Step({1.0, 0, 0}, 0.02, t);  // at full step amplitude
  ASSERT_NEAR(walk.state().alpha_m, from.alpha_max_m, 1e-9);
  walk.BlendTo(to, 1.0);
  EXPECT_TRUE(walk.blending());
  EXPECT_EQ(walk.target_params().omega_rad_s, to.omega_rad_s);
  double phase = walk.state().left_phase_travel_rad;
  for (int i = 0; i < 25; ++i) {
    walk.Step({1.0, 0, 0}, 0.02, t);
    const double advance = walk.state().left_phase_travel_rad - phase;
    phase = walk.state().left_phase_travel_rad;
    EXPECT_GT(advance, 0.0);
    EXPECT_LT(advance, 2.0 * to.omega_rad_s * 0.02) << "cycle " << i;  // no jump
    EXPECT_LE(walk.state().alpha_m, walk.params().alpha_max_m + 1e-12);
  }
  // Half-way: every parameter half-way.
  EXPECT_NEAR(walk.params().omega_rad_s, 0.5 * (from.omega_rad_s + to.omega_rad_s), 1e-9);
  EXPECT_NEAR(walk.params().H_m, from.H_m - 0.005, 1e-9);
  EXPECT_NEAR(walk.params().p_gain, from.p_gain + 0.5, 1e-9);
  EXPECT_NEAR(walk.state().alpha_m, 0.75 * from.alpha_max_m, 1e-9);
  for (int i = 0; i < 25; ++i) walk.Step({1.0, 0, 0}, 0.02, t);
  EXPECT_FALSE(walk.blending());
  EXPECT_EQ(walk.params().AsArray(), to.AsArray());
  EXPECT_NEAR(walk.state().alpha_m, to.alpha_max_m, 1e-9);
  EXPECT_TRUE(walk.state().walking);
  // At once: the set is the given one straight away.
  walk.SetParameters(from);
  EXPECT_FALSE(walk.blending());
  EXPECT_EQ(walk.params().AsArray(), from.AsArray());
}

TEST(WalkSteeringTest, ConfigFileLoadsAndMatchesTheDefaults) {
  auto s = LoadWalkSteering(std::string(NOMO_CONFIG_DIR) + "/locomotion.toml");
  ASSERT_TRUE(s.ok()) << s.error().message;
  const WalkSteering d;
  EXPECT_NEAR(s->forward_accel_m_s2, d.forward_accel_m_s2, 1e-9);
  EXPECT_NEAR(s->max_turn_step_rad, d.max_turn_step_rad, 1e-6);
  EXPECT_NEAR(s->max_heading_error_rad, d.max_heading_error_rad, 1e-6);
  EXPECT_NEAR(s->arms_down_rad, d.arms_down_rad, 1e-9);
  EXPECT_NEAR(s->head_speed_rad_s, d.head_speed_rad_s, 1e-9);
  WalkSprint sprint{0, 0, 0, 0, 0, 0, 0};
  ASSERT_TRUE(LoadWalkSteering(std::string(NOMO_CONFIG_DIR) + "/locomotion.toml", nullptr, &sprint).ok());
  const WalkSprint ds;
  EXPECT_NEAR(sprint.entry_s, ds.entry_s, 1e-9);
  EXPECT_NEAR(sprint.blend_s, ds.blend_s, 1e-9);
  EXPECT_NEAR(sprint.min_forward_fraction, ds.min_forward_fraction, 1e-9);
  EXPECT_NEAR(sprint.max_turn_rad_s, ds.max_turn_rad_s, 1e-9);
  EXPECT_NEAR(sprint.leave_blend_s, ds.leave_blend_s, 1e-9);
  EXPECT_NEAR(sprint.max_side_fraction, ds.max_side_fraction, 1e-9);
  EXPECT_NEAR(sprint.slowed_margin_m_s, ds.slowed_margin_m_s, 1e-9);
  // A bad file is refused, naming the place.
  auto load = [](const std::string& name, const char* text) {
    const std::string file = ::testing::TempDir() + "/" + name;
    std::FILE* fh = std::fopen(file.c_str(), "w");
    std::fputs(text, fh);
    std::fclose(fh);
    return LoadWalkSteering(file);
  };
  // The head may not be asked to turn faster than its joints can ([head] speed_rad_s, 6.1395 rad/s).
  auto h = load("locomotion_fast_head.toml", "[head]\nspeed_rad_s = 7\n");
  ASSERT_FALSE(h.ok());
  EXPECT_NE(h.error().message.find("speed_rad_s"), std::string::npos) << h.error().message;
  auto b = load("locomotion_bad.toml", "[steering]\nforward_accel_m_s2 = -1\n");
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("locomotion_bad.toml:2:"), std::string::npos) << b.error().message;
}

TEST(PdControllerTest, ClampsToEachJointsSpeedAndFeedsForward) {
  const RobotModel m = Model(2);
  PdController pd(m, 1.0, 0.0);
  PerJoint<double> target, measured, v;
  target.Set(JointId::kLAnklePitch, 1.0);
  target.Set(JointId::kLAnkleRoll, -1.0);
  measured.Set(JointId::kLAnklePitch, 0.0);
  measured.Set(JointId::kLAnkleRoll, 0.0);
  pd.Command(target, measured, 0.02, v);
  EXPECT_DOUBLE_EQ(v[JointId::kLAnklePitch], 8.80667);
  EXPECT_DOUBLE_EQ(v[JointId::kLAnkleRoll], -3.47234);
  // On target and the target moving at 0.5 rad/s: the command is the feed-forward.
  PdController pd2(m, 0.5, 0.0);
  target.Set(JointId::kHeadYaw, 0.0);
  measured.Set(JointId::kHeadYaw, 0.0);
  pd2.Command(target, measured, 0.02, v);
  target.Set(JointId::kHeadYaw, 0.01);
  measured.Set(JointId::kHeadYaw, 0.01);
  pd2.Command(target, measured, 0.02, v);
  EXPECT_NEAR(v[JointId::kHeadYaw], 0.5, 1e-9);
}

}  // namespace
}  // namespace nomo::loco
