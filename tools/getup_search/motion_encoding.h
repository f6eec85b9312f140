#pragma once
// How nomo-getup-search encodes a motion as a point of the unit box for CMA-ES, both ways.
//
// A get-up: a fixed lie-flat frame (legs straight, arms along the body, held until the body rests),
// kFrames symmetric keyframes of kJoints joints of the left side (mirrored to the right, roll joints
// with the sign changed) and a duration each, and a fixed final frame (standing, arms rolled out of
// the thighs' way) whose duration is searched too. A roll-over: the lie-flat frame, kRollFrames free
// keyframes (both sides independent), then the walk's stance.
//
// Unit coordinate u of a joint maps to min + u (max - min) of that joint's range; a keyframe's
// duration is kMinFrameS + u * kFrameSpanS, the final frame's kMinStandS + u * kStandSpanS.

#include <array>
#include <string>

#include <Eigen/Core>

#include "nomo/core/error.h"
#include "nomo/core/joint_id.h"
#include "nomo/core/robot_model.h"
#include "nomo/locomotion/keyframe_motion.h"

namespace nomo::getup {

// Per frame: shoulder pitch, shoulder roll, elbow roll, hip roll, hip pitch, knee, ankle pitch, hip
// yaw-pitch, duration (the roll uses the first seven on each side).
inline constexpr int kJoints = 8;
inline constexpr int kPerFrame = kJoints + 1;
inline constexpr int kFrames = 4;
inline constexpr int kParams = kPerFrame * kFrames + 1;  // + the final frame's duration
inline constexpr int kRollFrames = 2;
inline constexpr int kRollJoints = 7;
inline constexpr int kRollPerFrame = 2 * kRollJoints + 1;  // left, right, duration
inline constexpr int kRollParams = kRollFrames * kRollPerFrame;

inline constexpr double kMinFrameS = 0.15, kFrameSpanS = 1.0;
inline constexpr double kMinStandS = 0.3, kStandSpanS = 1.2;

extern const std::array<JointId, kJoints> kLeft;
extern const std::array<JointId, kJoints> kRight;

// Legs straight, arms along the body: where every motion starts (lying flat).
PerJoint<double> StraightPose(const RobotModel& model);
// Where every get-up ends: the same with the arms rolled out of the thighs' way, at least as far as
// in the walk's `stance`.
PerJoint<double> StandingPose(const RobotModel& model, const PerJoint<double>& stance);
loco::Keyframe Flatten(const RobotModel& model);

loco::KeyframeMotion BuildGetUp(const RobotModel& model, const Eigen::VectorXd& unit, const std::string& name, const PerJoint<double>& stance);
loco::KeyframeMotion BuildRoll(const RobotModel& model, const Eigen::VectorXd& unit, const PerJoint<double>& stance);

// The inverse, for a motion of this shape (a get-up with or without its lie-flat frame; a roll with
// it): its unit-box point, each coordinate clamped to [lo, hi]. An error says what does not fit.
Result<Eigen::VectorXd> EncodeGetUp(const RobotModel& model, const loco::KeyframeMotion& m, double lo = 0.0, double hi = 1.0);
Result<Eigen::VectorXd> EncodeRoll(const RobotModel& model, const loco::KeyframeMotion& m, double lo = 0.0, double hi = 1.0);

}  // namespace nomo::getup
