#pragma once
// Keyframe motions (stand-up from the front and from the back, the kick, ...) loaded from data files
// in config/motions/: a sequence of frames, each a set of joint targets in degrees reached over the
// frame's duration (cosine interpolation) and optionally held. Joints a frame does not name keep
// their last target.

#include <optional>
#include <string>

#include <Eigen/Core>
#include <vector>

#include "nomo/core/attitude.h"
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

// Kicks: the support foot's ankle corrects the torso's attitude error against its attitude when the
// motion started (a PD on pitch and on roll, in radians of ankle per radian and per rad/s), so that a
// harder swing does not topple the robot. All gains zero: the motion plays open loop.
struct MotionBalance {
  double pitch_gain = 0.0, pitch_rate_gain = 0.0;
  double roll_gain = 0.0, roll_rate_gain = 0.0;
  bool support_left = true;  // the right kick stands on the left foot (Mirrored swaps it)
  bool active() const { return pitch_gain != 0.0 || pitch_rate_gain != 0.0 || roll_gain != 0.0 || roll_rate_gain != 0.0; }
};

struct KeyframeMotion {
  std::string name;
  double p_gain = 0.8;  // tracking gain for this motion
  std::vector<Keyframe> frames;
  // Kicks: where the ball must lie, relative to the kicking foot's centre (forward, to the left), and
  // how far the kick sends it from there (measured in nomo-sim; strategy reads it as data).
  std::optional<Eigen::Vector2d> ball_in_foot_m;
  double kick_distance_m = 0.0;
  std::optional<MotionBalance> balance;  // [balance] of the file, for kicks
  double Duration() const;
};

// This cycle's ankle corrections of `b` (the attitude now against the one at the motion's start),
// added to `targets` and kept within `model`'s joint limits.
void AddBalance(const MotionBalance& b, const Attitude& now, const Attitude& start, const RobotModel& model, PerJoint<double>& targets);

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

// Stood up, by the ground truth (the get-up search and the acceptance tests): the torso's z axis
// within about 25 deg of vertical and its centre at 85 % of the standing height or higher.
inline constexpr double kStoodUpMinUprightCos = 0.9;
inline constexpr double kStoodUpHeightFraction = 0.85;
inline bool StoodUp(const Pose3& T_world_torso, double stand_height_m) {
  return T_world_torso.RotationMatrix()(2, 2) > kStoodUpMinUprightCos && T_world_torso.translation().z() > kStoodUpHeightFraction * stand_height_m;
}

}  // namespace nomo::loco
