#pragma once
// A kick as a point of the unit box for CMA-ES (nomo-kick-search), and one kick trial in nomo-sim's
// physics.
//
// The kick (right foot; the left one is its mirror): shift the weight onto the support foot (both
// hips and ankles rolled), wind up (kicking hip, knee and ankle; the support hip and ankle lean),
// swing (hip, knee, ankle), follow through (knee), the support knee bent from the wind-up on, the
// support ankle's balance gains on the torso's pitch and roll (MotionBalance), then back onto both feet over a fixed 0.6 s. The
// search also places the ball (ahead of and beside the kicking foot's centre) and sets the motion's
// tracking gain. Coordinate u of a parameter maps to lo + u (hi - lo) of its range (kParams below);
// joint targets are then clamped to the joint's limits.

#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "nomo/core/robot_model.h"
#include "nomo/locomotion/keyframe_motion.h"

namespace nomo::kick {

struct Param {
  const char* name;
  double lo, hi;
};
inline constexpr int kParamCount = 22;
extern const std::array<Param, kParamCount> kParams;

// Where a search starts: the configured kick (config/motions/kick_right.toml) in this shape.
Eigen::VectorXd StartPoint();
// The motion of unit point `unit` (size kParamCount), named `name`.
loco::KeyframeMotion BuildKick(const RobotModel& model, const Eigen::VectorXd& unit, const std::string& name);
// The unit point of a motion of this shape (one BuildKick wrote), clamped to [0, 1]; an error says
// what does not fit.
Result<Eigen::VectorXd> EncodeKick(const loco::KeyframeMotion& m);

struct TrialSettings {
  double ball_spot_error_m = 0.02;   // trial k > 0: the ball off its spot by up to this, forward and sideways
  double joint_error_rad = 0.03;     // trial k > 0: every joint of the stance off by up to this
  double window_s = 7.0;             // from the start of the motion until the ball is measured
  double fallen_torso_m = 0.25;      // the match record's fallen height
};

struct Trial {
  double forward_m = 0.0;   // the ball's travel along the robot's facing
  double lateral_m = 0.0;   // and across it (to the left positive)
  double contact_s = -1.0;  // from the start of the motion until the ball first moved 1 cm (-1: never)
  double swing_start_s = 0.0;  // when the motion's swing frame begins (a contact before it is a push)
  bool fell = false;
  bool standing = false;    // upright at the end of the window
  int self_collisions = 0;
  double DirectionRad() const;
};

// Kick trial `k` of type `model` (k = 0: the ball exactly on its spot, the stance exact; k > 0: both
// off by seeded amounts), `left`: the mirrored kick.
Trial RunTrial(const RobotModel& model, const loco::KeyframeMotion& right_kick, bool left, int k, std::uint64_t seed,
               const TrialSettings& settings = {});

}  // namespace nomo::kick
