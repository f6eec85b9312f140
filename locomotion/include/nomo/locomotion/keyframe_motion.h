#pragma once
// Keyframe motions (stand-up from the front and from the back, the kick, ...) loaded from data files
// in config/motions/: a sequence of frames, each a set of joint targets in degrees reached over the
// frame's duration (cosine interpolation) and optionally held. Joints a frame does not name keep
// their last target.

#include <optional>
#include <string>

#include <Eigen/Core>
#include <vector>

#include "nomo/core/error.h"
#include "nomo/core/pose3.h"
#include "nomo/core/joint_id.h"
#include "nomo/core/robot_model.h"

namespace nomo::loco {

struct Keyframe {
  double duration_s = 0.5;  // time to reach the targets
  double hold_s = 0.0;      // then held this long
  PerJoint<double> target_rad;
  bool mirror = false;      // unused at run time; set when a frame was written for one side
};

struct KeyframeMotion {
  std::string name;
  double p_gain = 0.8;  // tracking gain for this motion
  std::vector<Keyframe> frames;
  // Kicks: where the ball must lie, relative to the kicking foot's centre (forward, to the left), and
  // how far the kick sends it from there (measured in nomo-sim; strategy reads it as data).
  std::optional<Eigen::Vector2d> ball_in_foot_m;
  double kick_distance_m = 0.0;
  double Duration() const;
};

Result<KeyframeMotion> LoadKeyframeMotion(const std::string& file, const RobotModel& model);
// The same motion for the other side: left and right joints swapped, roll and yaw angles negated.
KeyframeMotion Mirrored(const KeyframeMotion& motion);
// A get-up followed by easing into the walk's stance over takeover_s (then held kTakeoverHoldS), as the
// motion controller plays it; takeover_s 0 leaves the motion as it is.
inline constexpr double kTakeoverHoldS = 0.2;
KeyframeMotion WithTakeover(KeyframeMotion getup, const PerJoint<double>& stance, double takeover_s);

class MotionPlayer {
 public:
  // Starts `motion` from the measured joint angles.
  void Start(const KeyframeMotion& motion, const PerJoint<double>& measured_rad);
  // Advances by dt and writes the targets; returns false once the motion has finished.
  bool Step(double dt_s, PerJoint<double>& targets);
  bool active() const { return motion_ != nullptr; }
  double elapsed_s() const { return elapsed_; }

 private:
  const KeyframeMotion* motion_ = nullptr;
  PerJoint<double> from_, to_;
  std::size_t frame_ = 0;
  double frame_time_ = 0.0;
  double elapsed_ = 0.0;
};

// Fall detection from the accelerometer (gravity's direction in the torso frame) and the gyro.
enum class Posture { kUpright, kFalling, kLyingOnFront, kLyingOnBack, kLyingOnSide };

// Stood up, by the ground truth (the get-up search and the acceptance tests): the torso's z axis
// within about 25 deg of vertical and its centre at 85 % of the standing height or higher.
inline constexpr double kStoodUpMinUprightCos = 0.9;
inline constexpr double kStoodUpHeightFraction = 0.85;
inline bool StoodUp(const Pose3& T_world_torso, double stand_height_m) {
  return T_world_torso.RotationMatrix()(2, 2) > kStoodUpMinUprightCos && T_world_torso.translation().z() > kStoodUpHeightFraction * stand_height_m;
}

// config/locomotion.toml [fall] (loaded with the steering, LoadWalkSteering).
struct FallDetectorConfig {
  double up_filter_s = 0.1;           // low-pass of the gravity direction: impacts do not flip the posture
  double upright_max_tilt_rad = 0.6981317007977318;  // 40 deg: upright below this tilt
  double lying_min_tilt_rad = 1.0471975511965976;    // 60 deg: lying above it (falling between)
  double spinning_rate_rad_s = 2.0;   // a rotation about x or y this fast is a fall in progress
};

class FallDetector {
 public:
  explicit FallDetector(FallDetectorConfig config = {}) : config_(config) {}
  // acc: ACC in m/s^2 (the reaction to gravity points up at rest); gyro in rad/s; torso frame.
  Posture Update(const Eigen::Vector3d& acc_m_s2, const Eigen::Vector3d& gyro_rad_s, double dt_s);
  Posture posture() const { return posture_; }
  // Torso tilt from upright, from the filtered gravity direction.
  double tilt_rad() const { return tilt_; }

 private:
  FallDetectorConfig config_;
  Eigen::Vector3d up_ = Eigen::Vector3d::UnitZ();  // low-passed up direction in the torso frame
  Posture posture_ = Posture::kUpright;
  double tilt_ = 0.0;
  double lying_s_ = 0.0;
};

}  // namespace nomo::loco
