#include "nomo/simserver/vision.h"

#include <gtest/gtest.h>

#include <cmath>

#include "nomo/core/angles.h"

namespace nomo::sim {
namespace {

FieldGeometry Field() { return *LoadFieldGeometry(std::string(NOMO_CONFIG_DIR) + "/field.toml"); }

// A head at (-2, 0, 0.5) looking along world +x: model forward (+y) is rotated onto world +x.
Pose3 HeadFacingPlusX() {
  return Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(-kPi / 2.0, Eigen::Vector3d::UnitZ())), Eigen::Vector3d(-2.0, 0.0, 0.5));
}

TEST(VisionTest, PolarConventions) {
  // Straight ahead (+y), to the left (-x in the model frame), up.
  EXPECT_NEAR(VisionSensor::ToPolar({0, 2, 0}).horizontal_rad, 0.0, 1e-12);
  EXPECT_NEAR(VisionSensor::ToPolar({-1, 1, 0}).horizontal_rad, DegToRad(45.0), 1e-12);
  EXPECT_NEAR(VisionSensor::ToPolar({1, 1, 0}).horizontal_rad, DegToRad(-45.0), 1e-12);
  EXPECT_NEAR(VisionSensor::ToPolar({0, 1, 1}).vertical_rad, DegToRad(45.0), 1e-12);
  EXPECT_NEAR(VisionSensor::ToPolar({3, 4, 0}).distance_m, 5.0, 1e-12);
}

TEST(VisionTest, ViewConesAndNearLimit) {
  Rng rng(1);
  const VisionSensor v(VisionNoise{false}, VisionLimits{}, rng);
  auto at = [](double h_deg, double v_deg, double d) {
    const double h = DegToRad(h_deg + 90.0), e = DegToRad(v_deg);
    return Eigen::Vector3d(d * std::cos(e) * std::cos(h), d * std::cos(e) * std::sin(h), d * std::sin(e));
  };
  EXPECT_TRUE(v.InView(at(59.5, 0, 5)));
  EXPECT_FALSE(v.InView(at(60.5, 0, 5)));
  EXPECT_TRUE(v.InView(at(-59.5, 0, 5)));
  EXPECT_FALSE(v.InView(at(-60.5, 0, 5)));
  EXPECT_TRUE(v.InView(at(0, -59.5, 5)));
  EXPECT_FALSE(v.InView(at(0, -60.5, 5)));
  EXPECT_FALSE(v.InView(at(0, 0, 0.09)));   // closer than 0.1 m: the own head
  EXPECT_FALSE(v.InView(at(180, 0, 5)));    // behind: no occlusion, but no eyes in the back either
}

TEST(VisionTest, LinesAreClippedToTheFrustum) {
  Rng rng(1);
  const VisionSensor v(VisionNoise{false}, VisionLimits{}, rng);
  // A line across the whole view, 5 m ahead: clipped at +-60 degrees.
  Eigen::Vector3d a(-20, 5, 0), b(20, 5, 0);
  ASSERT_TRUE(v.ClipToFrustum(a, b));
  EXPECT_NEAR(RadToDeg(VisionSensor::ToPolar(a).horizontal_rad), 60.0, 1e-6);
  EXPECT_NEAR(RadToDeg(VisionSensor::ToPolar(b).horizontal_rad), -60.0, 1e-6);
  // Entirely behind: dropped. Entirely inside: unchanged.
  Eigen::Vector3d c(-1, -3, 0), d(1, -3, 0);
  EXPECT_FALSE(v.ClipToFrustum(c, d));
  Eigen::Vector3d e(-0.5, 4, -0.3), f(0.5, 6, -0.3);
  const Eigen::Vector3d e0 = e, f0 = f;
  ASSERT_TRUE(v.ClipToFrustum(e, f));
  EXPECT_LT((e - e0).norm() + (f - f0).norm(), 1e-12);
}

TEST(VisionTest, SeesLandmarksBallLinesAndPlayers) {
  Rng rng(2);
  const VisionSensor v(VisionNoise{false}, VisionLimits{}, rng);
  Vision out;
  std::vector<VisibleRobot> robots(1);
  robots[0].team = "Opp";
  robots[0].unum = 7;
  robots[0].parts_in_world_m = {Eigen::Vector3d(3, 0, 0.5), Eigen::Vector3d(3, -0.1, 0.3), Eigen::Vector3d(3, 0.1, 0.3),
                                Eigen::Vector3d(3, -0.05, 0.02), Eigen::Vector3d(3, 0.05, 0.02)};
  v.See(HeadFacingPlusX(), Field(), Eigen::Vector3d(1.0, 0.0, 0.042), robots, rng, out);
  // Facing the right goal from (-2, 0): G1R, G2R, F1R and F2R are within +-60 deg; the left ones are not.
  for (LandmarkId id : {LandmarkId::kG1R, LandmarkId::kG2R, LandmarkId::kF1R, LandmarkId::kF2R}) {
    EXPECT_TRUE(out.landmarks[static_cast<std::size_t>(id)].has_value());
  }
  EXPECT_FALSE(out.landmarks[static_cast<std::size_t>(LandmarkId::kF1L)].has_value());
  const auto& g1r = *out.landmarks[static_cast<std::size_t>(LandmarkId::kG1R)];
  EXPECT_NEAR(g1r.distance_m, std::sqrt(17 * 17 + 1.05 * 1.05 + 0.3 * 0.3), 1e-9);
  EXPECT_GT(g1r.horizontal_rad, 0.0);  // G1R is at +y: to the left when facing +x
  ASSERT_TRUE(out.ball.has_value());
  EXPECT_NEAR(out.ball->distance_m, std::sqrt(9 + 0.458 * 0.458), 1e-9);
  ASSERT_EQ(out.players.size(), 1u);
  EXPECT_EQ(out.players[0].team, "Opp");
  EXPECT_EQ(out.players[0].id, 7);
  EXPECT_TRUE(out.players[0].parts[0].has_value());
  EXPECT_GE(out.lines.size(), 5u);
}

TEST(VisionTest, NoiseStatisticsMatchTheRealServer) {
  // 2000 readings of a motionless robot; the real server's own check used 980 (vision_noise_static.txt).
  Rng rng(3);
  const VisionSensor v(VisionNoise{}, VisionLimits{}, rng);
  EXPECT_LE(v.calibration_offset().cwiseAbs().maxCoeff(), 0.005);
  EXPECT_GT(v.calibration_offset().norm(), 0.0);
  const FieldGeometry field = Field();
  const int n = 2000;
  std::array<double, 3> sum{}, sum2{};
  std::array<double, 3> rel_sum{}, rel_sum2{};
  for (int i = 0; i < n; ++i) {
    Vision out;
    v.See(HeadFacingPlusX(), field, std::nullopt, {}, rng, out);
    const auto& p = *out.landmarks[static_cast<std::size_t>(LandmarkId::kF1R)];  // about 21 m away
    const double values[3] = {p.distance_m, RadToDeg(p.horizontal_rad), RadToDeg(p.vertical_rad)};
    for (int k = 0; k < 3; ++k) {
      sum[static_cast<std::size_t>(k)] += values[k];
      sum2[static_cast<std::size_t>(k)] += values[k] * values[k];
    }
    (void)rel_sum;
    (void)rel_sum2;
  }
  std::array<double, 3> sd{};
  for (std::size_t k = 0; k < 3; ++k) {
    const double mean = sum[k] / n;
    sd[k] = std::sqrt(sum2[k] / n - mean * mean);
  }
  const double d = (field.landmarks[static_cast<std::size_t>(LandmarkId::kF1R)].position_in_world_m -
                    HeadFacingPlusX().translation()).norm();
  EXPECT_NEAR(sd[0] / d, 0.0965 / 100.0, 0.1 * 0.0965 / 100.0);
  EXPECT_NEAR(sd[1], 0.1480, 0.1 * 0.1480);
  EXPECT_NEAR(sd[2], 0.1225, 0.1 * 0.1225);
}

}  // namespace
}  // namespace nomo::sim
