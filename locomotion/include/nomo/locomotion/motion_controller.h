#pragma once
// The one writer for motion: each cycle it takes the LocomotionRequest from behaviour and the measured
// state, and produces the joint velocity commands, with the CPG walk, the keyframe motions (kicks,
// get-ups) and head control behind it. Behaviour never reaches the walk engine directly.

#include <memory>
#include <optional>
#include <string>

#include "nomo/core/attitude.h"
#include "nomo/core/error.h"
#include "nomo/core/locomotion_request.h"
#include "nomo/core/perception.h"
#include "nomo/core/robot_model.h"
#include "nomo/locomotion/cpg_walk.h"
#include "nomo/locomotion/keyframe_motion.h"

namespace nomo::loco {

class MotionController {
 public:
  // Loads walk/typeT.toml, locomotion.toml and the motions under config_dir (motions/kick_right.toml;
  // motions/getup_front_typeT.toml and getup_back_typeT.toml when present for this type), and the
  // sprint set walk/sprint_typeT.toml when present.
  static Result<std::unique_ptr<MotionController>> Create(const RobotModel& model, const std::string& config_dir);

  // One cycle: the request, the latest perception and the attitude estimated from it (AttitudeFilter)
  // in; joint velocities and what it did out.
  MotionStatus Step(const LocomotionRequest& request, const Perception& perception, const Attitude& attitude, double dt_s,
                    PerJoint<double>& velocities);
  // The same status as the last Step returned.
  MotionStatus Status() const;

  LocomotionLimits Limits() const { return limits_; }
  // The torso's height above the soles in the walk set's stance (a get-up has stood up near it).
  double StanceHeightM() const { return walk_.StanceHeightM(); }
  // A keyframe motion (kick, get-up) is running and ignores new requests until it ends.
  bool busy() const { return player_.active(); }
  bool kicking() const { return player_.active() && (current_ == kick_right_.get() || current_ == kick_left_.get()); }
  bool getting_up() const { return player_.active() && !kicking(); }
  Posture posture() const { return posture_; }  // as the last Step was told
  // How the body moved last cycle according to the gait (robot ground frame).
  WalkRequest Odometry() const { return player_.active() ? WalkRequest{} : walk_.Odometry(); }
  int kicks_started() const { return kicks_; }
  // The sprint gear ([sprint] of locomotion.toml): this type has a sprint set, and is in it (or
  // blending into it) now.
  bool has_sprint() const { return sprint_params_.has_value(); }
  bool sprinting() const { return sprinting_; }
  int sprints_started() const { return sprints_; }
  int getups_started() const { return getups_; }

 private:
  MotionController(const RobotModel& model, const WalkParameters& params, const WalkSteering& steering, const WalkEnvelope& envelope);
  // The request clamped to the envelope: less forward speed while turning.
  LocomotionRequest Envelope(const LocomotionRequest& request) const;
  void StartMotion(const KeyframeMotion* motion, const Perception& p, double p_gain);
  // Shifts into the sprint set or back for this cycle's request; returns the request for the walk.
  WalkRequest Gear(const LocomotionRequest& request, const WalkRequest& enveloped, double dt_s);
  // Ends a sprint: back to the walk set over leave_blend_s.
  void LeaveSprint();

  RobotModel model_;
  Attitude kick_start_attitude_;  // the kick's balance (if its file has one) holds the torso to this
  CpgWalk walk_;
  PdController walk_pd_;
  PdController motion_pd_;
  MotionPlayer player_;
  Posture posture_ = Posture::kUpright;
  std::unique_ptr<KeyframeMotion> kick_right_, kick_left_, getup_front_, getup_back_;
  const KeyframeMotion* current_ = nullptr;
  LocomotionLimits limits_;
  LocomotionLimits gait_limits_;  // what the gait can do at most
  WalkEnvelope envelope_;
  WalkParameters params_;                       // the walk set (walk/typeT.toml)
  std::optional<WalkParameters> sprint_params_;  // walk/sprint_typeT.toml
  double sprint_top_m_s_ = 0.0;                 // its forward limit
  WalkSprint sprint_;
  bool sprinting_ = false;
  bool leaving_ = false;        // out of the sprint, slowing down straight before anything else
  double sprint_wish_s_ = 0.0;  // how long the request has qualified for the sprint
  int sprints_ = 0;
  PerJoint<double> targets_;
  double head_yaw_ = 0.0, head_pitch_ = 0.0;
  double head_speed_rad_s_;
  int kicks_ = 0, getups_ = 0;
};

}  // namespace nomo::loco
