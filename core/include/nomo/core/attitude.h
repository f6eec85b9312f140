#pragma once
// The torso's attitude and posture, estimated once per cycle from the IMU (GYR and ACC) and read by
// everyone who needs them: the world model (its tilt for localisation, "fallen" for behaviour) and
// locomotion (the walk's feedback, the fall handling, which get-up). config/imu.toml.
//
// The filter propagates gravity's direction in the torso frame with the gyro and pulls it towards the
// accelerometer's when that reads about 1 g (a complementary filter); the pull is stronger while the
// torso does not rotate, so a robot put down in a new attitude (a trainer, a reset) is believed in a
// fraction of a second, while impacts during a fall do not flip the estimate.

#include <string>

#include <Eigen/Core>

#include "nomo/core/error.h"
#include "nomo/core/perception.h"

namespace nomo {

// Upright, falling (tipping past the upright cone or rotating fast), or lying (past the lying tilt and
// no longer rotating fast), on which side.
enum class Posture { kUpright, kFalling, kLyingOnFront, kLyingOnBack, kLyingOnSide };

inline bool IsLying(Posture p) { return p == Posture::kLyingOnFront || p == Posture::kLyingOnBack || p == Posture::kLyingOnSide; }
const char* PostureName(Posture p);

struct AttitudeFilterConfig {
  double accel_correction_per_s = 2.0;         // the accelerometer's pull on the gyro-propagated gravity
  double static_correction_per_s = 10.0;       // ... while the torso is still (below static_rate_rad_s)
  double static_rate_rad_s = 0.2;
  double accel_min_m_s2 = 7.0;                 // the accelerometer counts between these (no impact, no
  double accel_max_m_s2 = 12.5;                // free fall)
  double rate_filter_s = 0.04;                 // low-pass of the gyro for the rates (its 0.01 deg/s steps)
};

struct PostureConfig {
  double upright_max_tilt_rad = 0.6981317007977318;  // 40 deg: upright below this tilt (and not spinning)
  double fallen_tilt_rad = 0.8726646259971648;       // 50 deg: fallen past this tilt (stop walking, ask to get up)
  double lying_tilt_rad = 1.0471975511965976;        // 60 deg: lying past this once still (a get-up may start)
  double spinning_rate_rad_s = 2.0;                  // about x or y faster than this: a fall in progress
};

struct AttitudeConfig {
  AttitudeFilterConfig filter;
  PostureConfig posture;
};

// config/imu.toml: [filter] and [posture], ranges checked, unknown keys rejected.
Result<AttitudeConfig> LoadAttitudeConfig(const std::string& file);

struct Attitude {
  bool valid = false;                                       // an IMU reading has arrived
  Eigen::Vector3d up_in_torso = Eigen::Vector3d::UnitZ();   // unit, opposite to gravity
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();     // this cycle's reading, torso frame
  Eigen::Vector3d rate_rad_s = Eigen::Vector3d::Zero();     // low-passed
  double tilt_rad = 0.0;                                    // of the torso's z axis from vertical
  // Torso x right, y forward, z up: pitch nose-up about x, roll right side down about y.
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
  Posture posture = Posture::kUpright;
  bool fallen = false;  // past the fallen tilt, lying or still tipping: stop walking, get up (lying => fallen)
};

class AttitudeFilter {
 public:
  explicit AttitudeFilter(AttitudeConfig config = {}) : config_(config) {}
  // One cycle of IMU readings (either may be missing: the estimate is propagated with what there is).
  const Attitude& Update(const Perception& p, double dt_s);
  const Attitude& Update(const std::optional<Eigen::Vector3d>& accel_m_s2, const std::optional<Eigen::Vector3d>& gyro_rad_s,
                         double dt_s);
  const Attitude& attitude() const { return a_; }
  void Reset() { a_ = Attitude{}; }
  const AttitudeConfig& config() const { return config_; }

 private:
  void Classify();

  AttitudeConfig config_;
  Attitude a_;
};

}  // namespace nomo
