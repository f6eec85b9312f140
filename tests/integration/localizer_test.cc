// Localisation on synthetic perceptions made from ground truth with the real noise model and the
// wire's two-decimal rounding (the accuracy targets of docs/results/localisation.md), and the hard views.
#include "nomo/agent/localizer.h"
#include "nomo/agent/world_model.h"

#include <cmath>

#include <gtest/gtest.h>

#include "nomo/core/angles.h"
#include "synthetic_view.h"

namespace nomo::agent {
namespace {

using testing::SyntheticCamera;
using testing::TorsoPose;
using testing::TruthPose;

class LocalizerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto f = LoadFieldGeometry(std::string(NOMO_CONFIG_DIR) + "/field.toml");
    ASSERT_TRUE(f) << f.error().message;
    field_ = *f;
    auto m = LoadRobotModel(NOMO_CONFIG_DIR, 0);
    ASSERT_TRUE(m) << m.error().message;
    model_ = *m;
    auto c = LoadWorldModelConfig(std::string(NOMO_CONFIG_DIR) + "/worldmodel.toml");
    ASSERT_TRUE(c) << c.error().message;
    config_ = c->localizer;
  }

  Pose3 TorsoHead(const Perception& p) const {
    return loco::ForwardKinematics(model_, p.joint_angle_rad)[static_cast<std::size_t>(model_.BodyIndex("head"))];
  }

  // A prior with a real error: the truth moved by N(0, sigma) in x, y, heading and tilt.
  PosePrior NoisyPrior(const TruthPose& t, Rng& rng, double sigma_xy, double sigma_heading, double sigma_tilt = DegToRad(1.0)) const {
    TruthPose p = t;
    p.x += rng.Normal(0, sigma_xy);
    p.y += rng.Normal(0, sigma_xy);
    p.heading += rng.Normal(0, sigma_heading);
    p.tilt_pitch += rng.Normal(0, sigma_tilt);
    p.tilt_roll += rng.Normal(0, sigma_tilt);
    PosePrior prior;
    prior.T_world_torso = TorsoPose(model_, p);
    Eigen::Vector3d t0 = prior.T_world_torso.translation();
    t0.z() += rng.Normal(0, 0.01);
    prior.T_world_torso = Pose3(prior.T_world_torso.rotation(), t0);
    prior.covariance_xy_yaw = Eigen::Vector3d(sigma_xy * sigma_xy, sigma_xy * sigma_xy, sigma_heading * sigma_heading).asDiagonal();
    prior.tilt_sigma_rad = DegToRad(3.0);
    prior.height_sigma_m = 0.02;
    return prior;
  }

  static double HeadingError(const Localization& l, const TruthPose& t) {
    return std::abs(AngleDifference(HeadingOfForwardY(l.T_world_torso.RotationMatrix()), t.heading));
  }
  static double PositionError(const Localization& l, const TruthPose& t) {
    return (l.T_world_torso.translation().head<2>() - Eigen::Vector2d(t.x, t.y)).norm();
  }

  TruthPose RandomPose(Rng& rng) const {
    TruthPose t;
    t.x = rng.Uniform(-field_.HalfLength() + 0.5, field_.HalfLength() - 0.5);
    t.y = rng.Uniform(-field_.HalfWidth() + 0.5, field_.HalfWidth() - 0.5);
    t.heading = rng.Uniform(-kPi, kPi);
    t.tilt_pitch = rng.Normal(0, DegToRad(2.0));
    t.tilt_roll = rng.Normal(0, DegToRad(2.0));
    t.head_yaw = rng.Uniform(-DegToRad(90), DegToRad(90));
    t.head_pitch = rng.Uniform(-DegToRad(35), DegToRad(5));
    return t;
  }

  static int Landmarks(const Vision& v) {
    int n = 0;
    for (const auto& l : v.landmarks) n += l ? 1 : 0;
    return n;
  }

  FieldGeometry field_;
  RobotModel model_;
  LocalizerConfig config_;
};

struct ErrorStats {
  double sum_sq_pos = 0, sum_sq_heading = 0, sum_pos = 0;
  int n = 0;
  double MeanPosition() const { return n ? sum_pos / n : 0.0; }
  void Add(double pos, double heading) {
    sum_pos += pos;
    sum_sq_pos += pos * pos;
    sum_sq_heading += heading * heading;
    ++n;
  }
  double RmsPosition() const { return n ? std::sqrt(sum_sq_pos / n) : 0.0; }
  double RmsHeading() const { return n ? std::sqrt(sum_sq_heading / n) : 0.0; }
};

// Replaces about `fraction` of the line end points by points that belong to no line.
void AddLineOutliers(Vision& v, double fraction, Rng& rng) {
  for (SeenLine& l : v.lines) {
    for (PolarMeasurement* m : {&l.begin, &l.end}) {
      if (rng.Uniform01() < fraction) {
        m->distance_m = rng.Uniform(0.5, 12.0);
        m->horizontal_rad = DegToRad(rng.Uniform(-55, 55));
        m->vertical_rad = DegToRad(rng.Uniform(-55, -2));
      }
    }
  }
}

TEST_F(LocalizerTest, ThousandRandomPosesMeetTheAccuracyTargets) {
  Localizer localizer(field_, config_);
  SyntheticCamera camera(field_, model_, 81);
  Rng rng(7);
  ErrorStats two_or_more, one_with_lines, clean_all, outliers_all, clean_two, outliers_two;
  for (int i = 0; i < 1000; ++i) {
    const TruthPose t = RandomPose(rng);
    const Perception p = camera.See(t);
    const Vision& v = *p.vision;
    const int landmarks = Landmarks(v);
    const PosePrior prior = NoisyPrior(t, rng, 0.2, DegToRad(5.0));
    auto fix = localizer.Solve(v, TorsoHead(p), prior);
    if (landmarks == 0) continue;
    ASSERT_TRUE(fix) << "pose " << i << " with " << landmarks << " landmarks";
    const double pe = PositionError(*fix, t), he = HeadingError(*fix, t);
    if (landmarks >= 2) two_or_more.Add(pe, he);
    if (landmarks == 1 && v.lines.size() >= 2) one_with_lines.Add(pe, he);
    clean_all.Add(pe, he);

    Vision noisy = v;
    AddLineOutliers(noisy, 0.10, rng);
    auto fix_outliers = localizer.Solve(noisy, TorsoHead(p), prior);
    ASSERT_TRUE(fix_outliers);
    outliers_all.Add(PositionError(*fix_outliers, t), HeadingError(*fix_outliers, t));
    if (landmarks >= 2) {
      clean_two.Add(pe, he);
      outliers_two.Add(PositionError(*fix_outliers, t), HeadingError(*fix_outliers, t));
    }
  }
  std::printf("poses with >=2 landmarks: %d, rms %.4f m, %.3f deg\n", two_or_more.n, two_or_more.RmsPosition(),
              RadToDeg(two_or_more.RmsHeading()));
  std::printf("poses with 1 landmark and lines: %d, rms %.4f m, %.3f deg\n", one_with_lines.n, one_with_lines.RmsPosition(),
              RadToDeg(one_with_lines.RmsHeading()));
  std::printf("all with a landmark: %d, rms %.4f m; with 10%% line outliers %.4f m\n", clean_all.n, clean_all.RmsPosition(),
              outliers_all.RmsPosition());
  std::printf("all: mean %.4f m; with outliers %.4f m\n", clean_all.MeanPosition(), outliers_all.MeanPosition());
  std::printf(">=2 landmarks: rms %.4f m; with 10%% line outliers %.4f m\n", clean_two.RmsPosition(), outliers_two.RmsPosition());
  ASSERT_GE(two_or_more.n, 300);
  ASSERT_GE(one_with_lines.n, 50);
  EXPECT_LE(two_or_more.RmsPosition(), 0.03);
  EXPECT_LE(RadToDeg(two_or_more.RmsHeading()), 1.0);
  EXPECT_LE(one_with_lines.RmsPosition(), 0.10);
  // Robust to outliers: where two landmarks hold the pose (RMS), and on average over every view. (The
  // RMS over all views grows by about half: a view of one flag and two lines that loses one of its four
  // line end points to an outlier has too little left and falls back on the prior.)
  EXPECT_LT(outliers_two.RmsPosition(), 1.5 * clean_two.RmsPosition());
  EXPECT_LT(outliers_all.MeanPosition(), 1.5 * clean_all.MeanPosition());
}

TEST_F(LocalizerTest, GlobalSolveFindsThePoseWithoutAPrior) {
  Localizer localizer(field_, config_);
  SyntheticCamera camera(field_, model_, 5);
  Rng rng(11);
  int tried = 0, found = 0, wrong = 0;
  for (int i = 0; i < 300; ++i) {
    TruthPose t = RandomPose(rng);
    const Perception p = camera.See(t);
    if (Landmarks(*p.vision) == 0) continue;
    ++tried;
    auto fix = localizer.SolveGlobal(*p.vision, TorsoHead(p), TorsoPose(model_, t), DegToRad(3.0), 0.02);
    if (!fix) continue;
    ++found;
    if (PositionError(*fix, t) > 0.2 || HeadingError(*fix, t) > DegToRad(5)) ++wrong;
  }
  std::printf("global: %d views with a landmark, %d fixed, %d wrong\n", tried, found, wrong);
  EXPECT_GE(found, tried * 8 / 10);
  EXPECT_LE(wrong, found / 50);  // an ambiguous view is refused rather than guessed
}

TEST_F(LocalizerTest, LinesOnlyAtTheCentreCircleUseThePriorAgainstTheMirrorImage) {
  // Inside the centre circle looking down at it: no landmark in view, and the mirrored pose (rotated by
  // 180 deg about the centre spot) sees exactly the same lines. Only the prior tells them apart.
  Localizer localizer(field_, config_);
  SyntheticCamera camera(field_, model_, 3);
  Rng rng(2);
  int views = 0, solved = 0, right = 0;
  for (int i = 0; i < 600 && views < 40; ++i) {
    TruthPose t;
    t.x = rng.Uniform(-1.5, 1.5);
    t.y = rng.Uniform(-1.5, 1.5);
    t.heading = rng.Uniform(-kPi, kPi);
    t.head_pitch = -DegToRad(45);
    const Perception p = camera.See(t);
    if (Landmarks(*p.vision) != 0 || p.vision->lines.size() < 2) continue;
    ++views;
    auto fix = localizer.Solve(*p.vision, TorsoHead(p), NoisyPrior(t, rng, 0.3, DegToRad(8.0)));
    if (!fix) continue;
    ++solved;
    if (PositionError(*fix, t) < 0.15 && HeadingError(*fix, t) < DegToRad(3.0)) ++right;
  }
  std::printf("lines only: %d views, %d solved, %d right\n", views, solved, right);
  EXPECT_GE(views, 20);
  EXPECT_GE(solved, views * 9 / 10);
  // The circle alone is symmetric under rotation by a chord angle as well; a few views that show
  // nothing but chords slip to a neighbouring vertex.
  EXPECT_GE(right, solved * 8 / 10);
}

TEST_F(LocalizerTest, LyingOnItsSideStillFixesFromTheFlags) {
  Localizer localizer(field_, config_);
  SyntheticCamera camera(field_, model_, 9);
  Rng rng(4);
  int checked = 0;
  for (int i = 0; i < 60; ++i) {
    TruthPose t;
    t.x = rng.Uniform(-10, 10);
    t.y = rng.Uniform(-6, 6);
    t.heading = rng.Uniform(-kPi, kPi);
    t.tilt_roll = DegToRad(80.0);  // fallen to the side: the camera still looks along the ground
    const Perception p = camera.See(t);
    if (Landmarks(*p.vision) < 2) continue;
    ++checked;
    PosePrior prior = NoisyPrior(t, rng, 0.3, DegToRad(15.0), DegToRad(5.0));
    prior.height_sigma_m = 0.15;
    prior.tilt_sigma_rad = DegToRad(10.0);
    auto fix = localizer.Solve(*p.vision, TorsoHead(p), prior);
    ASSERT_TRUE(fix);
    EXPECT_LT(PositionError(*fix, t), 0.10) << i;
    EXPECT_LT(HeadingError(*fix, t), DegToRad(2.0)) << i;
  }
  EXPECT_GE(checked, 10);
}

TEST_F(LocalizerTest, NothingSeenIsNoFix) {
  Localizer localizer(field_, config_);
  Vision empty;
  PosePrior prior;
  EXPECT_FALSE(localizer.Solve(empty, Pose3(), prior));
  EXPECT_FALSE(localizer.SolveGlobal(empty, Pose3(), Pose3(), 0.05, 0.02));
}

TEST(LocalizerConfig, BadFileNamesThePlace) {
  const std::string path = ::testing::TempDir() + "/bad_worldmodel.toml";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fputs("[localizer]\nmax_iterations = -3\nbogus = 1\n", f);
    std::fclose(f);
  }
  auto c = LoadLocalizerConfig(path);
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("bad_worldmodel.toml:2"), std::string::npos) << c.error().message;
  EXPECT_NE(c.error().message.find("bogus"), std::string::npos) << c.error().message;
}

}  // namespace
}  // namespace nomo::agent
