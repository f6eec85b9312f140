// The attitude and posture estimated once from the IMU: gravity's direction, tilt, pitch and roll, the
// posture, "fallen", and config/imu.toml.
#include "nomo/core/attitude.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "nomo/core/angles.h"

namespace nomo {
namespace {

constexpr double kG = 9.81;
constexpr double kDt = 0.02;

// What the accelerometer reads at rest when the torso is rotated by R (torso to world).
Eigen::Vector3d AccelAtRest(const Eigen::Matrix3d& R) { return R.transpose() * Eigen::Vector3d(0, 0, kG); }

TEST(AttitudeFilterTest, PostureFromGravityAndRotation) {
  AttitudeFilter f;
  for (int i = 0; i < 50; ++i) f.Update(Eigen::Vector3d(0, 0, kG), Eigen::Vector3d::Zero(), kDt);
  EXPECT_TRUE(f.attitude().valid);
  EXPECT_EQ(f.attitude().posture, Posture::kUpright);
  EXPECT_FALSE(f.attitude().fallen);
  // A fast rotation (a few cycles, for the rate low-pass) is a fall in progress even while upright.
  for (int i = 0; i < 3; ++i) f.Update(Eigen::Vector3d(0, 0, kG), Eigen::Vector3d(3.0, 0, 0), kDt);
  EXPECT_EQ(f.attitude().posture, Posture::kFalling);
  for (int i = 0; i < 50; ++i) f.Update(Eigen::Vector3d(0, -kG, 0), Eigen::Vector3d::Zero(), kDt);  // forward axis down
  EXPECT_EQ(f.attitude().posture, Posture::kLyingOnFront);
  EXPECT_TRUE(f.attitude().fallen);
  for (int i = 0; i < 50; ++i) f.Update(Eigen::Vector3d(0, kG, 0), Eigen::Vector3d::Zero(), kDt);
  EXPECT_EQ(f.attitude().posture, Posture::kLyingOnBack);
  for (int i = 0; i < 50; ++i) f.Update(Eigen::Vector3d(kG, 0, 0), Eigen::Vector3d::Zero(), kDt);
  EXPECT_EQ(f.attitude().posture, Posture::kLyingOnSide);
  EXPECT_TRUE(IsLying(f.attitude().posture));
  // Leaning at 55 deg and still (on another robot, a goal post): fallen, but not lying yet.
  const Eigen::Matrix3d leaning = Eigen::AngleAxisd(DegToRad(55.0), Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (int i = 0; i < 50; ++i) f.Update(AccelAtRest(leaning), Eigen::Vector3d::Zero(), kDt);
  EXPECT_TRUE(f.attitude().fallen);
  EXPECT_EQ(f.attitude().posture, Posture::kFalling);
}

TEST(AttitudeFilterTest, AnImpactSpikeDoesNotFlipAnUprightRobot) {
  AttitudeFilter f;
  for (int i = 0; i < 50; ++i) f.Update(Eigen::Vector3d(0, 0, kG), Eigen::Vector3d::Zero(), kDt);
  f.Update(Eigen::Vector3d(0, 40.0, -20.0), Eigen::Vector3d::Zero(), kDt);  // 4.6 g: outside the gate
  EXPECT_EQ(f.attitude().posture, Posture::kUpright);
  EXPECT_LT(f.attitude().tilt_rad, 1e-9);
}

// A fall forward at 2.5 rad/s about x, the accelerometer useless meanwhile (free fall, impacts): the
// gyro alone carries the tilt, "fallen" comes at 50 deg, "lying" (past 60 deg) once the rotation has stopped.
TEST(AttitudeFilterTest, TheGyroCarriesTheTiltThroughAFallAndLyingWaitsForStillness) {
  AttitudeFilter f;
  for (int i = 0; i < 20; ++i) f.Update(Eigen::Vector3d(0, 0, kG), Eigen::Vector3d::Zero(), kDt);
  const Eigen::Vector3d spin(-2.5, 0, 0);  // nose down: a negative rotation about the torso's x
  int fallen_at = -1;
  for (int i = 0; i < 31; ++i) {  // 0.62 s: 1.55 rad, about 89 deg
    f.Update(Eigen::Vector3d(0, 0, 0.5), spin, kDt);  // near free fall: ignored
    if (fallen_at < 0 && f.attitude().fallen) fallen_at = i;
    if (i >= 2) {  // the rate low-pass
      EXPECT_NE(f.attitude().posture, Posture::kUpright) << "cycle " << i;
    }
    EXPECT_FALSE(IsLying(f.attitude().posture)) << "still rotating, cycle " << i;
  }
  EXPECT_NEAR(RadToDeg(f.attitude().tilt_rad), RadToDeg(31 * kDt * 2.5), 0.5);
  EXPECT_LT(f.attitude().pitch_rad, -1.4);  // nose down
  // 50 deg at 2.5 rad/s is the 18th cycle (0.349 s)
  EXPECT_EQ(fallen_at, 17);
  const Eigen::Matrix3d lying = Eigen::AngleAxisd(-31 * kDt * 2.5, Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (int i = 0; i < 5; ++i) f.Update(AccelAtRest(lying), Eigen::Vector3d::Zero(), kDt);
  EXPECT_EQ(f.attitude().posture, Posture::kLyingOnFront);
}

// Put down in a new attitude without a rotation the gyro saw (a trainer's move, a reset): believed within
// a quarter of a second while still; while rotating, the accelerometer pulls at the slower rate.
TEST(AttitudeFilterTest, ARobotPutDownAnewIsBelievedQuicklyWhenStill) {
  AttitudeFilter f;
  for (int i = 0; i < 20; ++i) f.Update(Eigen::Vector3d(0, 0, kG), Eigen::Vector3d::Zero(), kDt);
  const Eigen::Matrix3d back = Eigen::AngleAxisd(DegToRad(90.0), Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (int i = 0; i < 13; ++i) f.Update(AccelAtRest(back), Eigen::Vector3d::Zero(), kDt);
  EXPECT_EQ(f.attitude().posture, Posture::kLyingOnBack);
  EXPECT_GT(RadToDeg(f.attitude().tilt_rad), 80.0);

  AttitudeFilter moving;
  for (int i = 0; i < 20; ++i) moving.Update(Eigen::Vector3d(0, 0, kG), Eigen::Vector3d::Zero(), kDt);
  const Eigen::Matrix3d leaning = Eigen::AngleAxisd(DegToRad(10.0), Eigen::Vector3d::UnitY()).toRotationMatrix();
  // A yaw rotation (it does not tilt the torso) keeps the filter in its moving gain: 2/s.
  for (int i = 0; i < 10; ++i) moving.Update(AccelAtRest(leaning), Eigen::Vector3d(0, 0, 1.0), kDt);
  const double expected_deg = 10.0 * (1.0 - std::pow(1.0 - 2.0 * kDt, 10));  // about 3.4 deg
  EXPECT_NEAR(RadToDeg(moving.attitude().tilt_rad), expected_deg, 0.3);
  EXPECT_GT(moving.attitude().roll_rad, 0.0);  // rotated about +y: the right side down, a positive roll
}

TEST(AttitudeFilterTest, PitchAndRollOfAStandingLean) {
  AttitudeFilter f;
  const Eigen::Matrix3d pitched = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()).toRotationMatrix();
  f.Update(AccelAtRest(pitched), Eigen::Vector3d::Zero(), kDt);  // the first reading is believed outright
  EXPECT_NEAR(f.attitude().pitch_rad, 0.1, 1e-9);
  EXPECT_NEAR(f.attitude().roll_rad, 0.0, 1e-9);
  EXPECT_NEAR(f.attitude().tilt_rad, 0.1, 1e-9);
  // Without any IMU reading there is nothing to believe yet.
  AttitudeFilter none;
  none.Update(std::nullopt, std::nullopt, kDt);
  EXPECT_FALSE(none.attitude().valid);
}

TEST(AttitudeConfigTest, LoadsTheFileAndNamesWhatIsWrong) {
  auto c = LoadAttitudeConfig(std::string(NOMO_CONFIG_DIR) + "/imu.toml");
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_NEAR(RadToDeg(c->posture.fallen_tilt_rad), 50.0, 1e-9);
  EXPECT_GT(c->filter.static_correction_per_s, c->filter.accel_correction_per_s);
  // The shipped file with one line changed.
  std::stringstream text;
  text << std::ifstream(std::string(NOMO_CONFIG_DIR) + "/imu.toml").rdbuf();
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string s = text.str();
    const std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  const std::string file = ::testing::TempDir() + "/imu_bad.toml";
  std::ofstream(file) << with("fallen_tilt_deg = 50.0", "fallen_tilt_deg = 30.0");
  auto bad = LoadAttitudeConfig(file);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("imu_bad.toml:"), std::string::npos) << bad.error().message;  // at the line
  EXPECT_NE(bad.error().message.find("must not be below upright_max_tilt_deg"), std::string::npos) << bad.error().message;
  std::ofstream(file) << with("[filter]\n", "[filter]\nup_filter_s = 0.1\n");
  bad = LoadAttitudeConfig(file);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("up_filter_s"), std::string::npos) << bad.error().message;
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace nomo
