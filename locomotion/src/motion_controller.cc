#include "nomo/locomotion/motion_controller.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "nomo/core/angles.h"
#include "nomo/locomotion/kinematics.h"

namespace nomo::loco {

namespace {
double Towards(double from, double to, double step) { return from + std::clamp(to - from, -step, step); }
}  // namespace

Result<std::unique_ptr<MotionController>> MotionController::Create(const RobotModel& model, const std::string& config_dir) {
  auto params = LoadWalkParameters(config_dir, model.type, model);
  if (!params) return params.error();
  WalkEnvelope envelope;
  WalkSprint sprint;
  auto steering = LoadWalkSteering(config_dir + "/locomotion.toml", &envelope, &sprint);
  if (!steering) return steering.error();
  std::unique_ptr<MotionController> c(new MotionController(model, *params, *steering, envelope));
  c->sprint_ = sprint;
  const std::string sprint_file = config_dir + "/walk/sprint_type" + std::to_string(model.type) + ".toml";
  if (std::filesystem::exists(sprint_file)) {
    auto sprint_params = LoadWalkParameters(sprint_file, model);
    if (!sprint_params) return sprint_params.error();
    c->sprint_params_ = *sprint_params;
    c->sprint_top_m_s_ = CpgWalk(model, *sprint_params).Limits().max_forward_m_s;
  }
  auto kick = LoadKeyframeMotion(config_dir + "/motions/kick_right.toml", model);
  if (!kick) return kick.error();
  // The kick was made (and measured) from the zero pose: legs straight, arms forward. From the walk's
  // stance (knees bent, arms down) it first returns there, else the swinging leg meets the arm.
  KeyframeMotion prepared = *kick;
  Keyframe zero;
  zero.duration_s = 0.4;
  zero.hold_s = 0.3;
  for (const auto& j : model.joints) zero.target_rad.Set(j.id, 0.0);
  prepared.frames.insert(prepared.frames.begin(), zero);
  c->kick_right_ = std::make_unique<KeyframeMotion>(prepared);
  c->kick_left_ = std::make_unique<KeyframeMotion>(Mirrored(prepared));
  // Get-ups are per robot type (the leg lengths and masses differ): motions/getup_front_type<T>.toml.
  for (auto [name, slot] : {std::pair{"getup_front", &c->getup_front_}, std::pair{"getup_back", &c->getup_back_}}) {
    const std::string file = config_dir + "/motions/" + name + "_type" + std::to_string(model.type) + ".toml";
    if (!std::filesystem::exists(file)) continue;
    auto loaded = LoadKeyframeMotion(file, model);
    if (!loaded) return loaded.error();
    // A get-up ends straight-legged; handing that to the walk's stance PD at once tipped type 3 over
    // and made 2 of 10 type-0 robots fall in their first steps. Ease into the stance first.
    PerJoint<double> stance;
    c->walk_.StandPose(stance);
    *slot = std::make_unique<KeyframeMotion>(WithTakeover(*loaded, stance, steering->takeover_s));
  }
  // No back get-up of its own: roll onto the front (motions/roll_over_type<T>.toml), then the front one.
  const std::string roll_file = config_dir + "/motions/roll_over_type" + std::to_string(model.type) + ".toml";
  if (!c->getup_back_ && c->getup_front_ && std::filesystem::exists(roll_file)) {
    auto roll = LoadKeyframeMotion(roll_file, model);
    if (!roll) return roll.error();
    KeyframeMotion back = *roll;
    back.name = "roll_over+getup_front";
    back.frames.insert(back.frames.end(), c->getup_front_->frames.begin(), c->getup_front_->frames.end());
    back.p_gain = c->getup_front_->p_gain;
    c->getup_back_ = std::make_unique<KeyframeMotion>(back);
  }
  LocomotionLimits& l = c->limits_;
  c->gait_limits_ = c->walk_.Limits();
  l = c->gait_limits_;
  l.max_forward_m_s *= envelope.max_forward_fraction;
  l.max_backward_m_s *= envelope.max_forward_fraction;
  l.max_side_m_s *= envelope.max_forward_fraction;
  l.max_turn_rad_s = std::min(l.max_turn_rad_s, envelope.max_spot_turn_rad_s);
  l.kick_distance_m = kick->kick_distance_m;
  l.kick_reach_m = 0.03;  // tests/integration/motion_acceptance_test.cc: up to 3 cm beyond the spot still kicks
  // The ball spot relative to the torso in the stand pose: right foot centre plus the motion's offset.
  PerJoint<double> stand;
  c->walk_.StandPose(stand);
  const std::vector<Pose3> bodies = ForwardKinematics(model, stand);
  const Eigen::Vector3d foot = bodies[static_cast<std::size_t>(model.BodyIndex("rfoot"))].translation();
  const Eigen::Vector2d spot = kick->ball_in_foot_m.value_or(Eigen::Vector2d(0.12, 0.0));
  l.kick_spot_forward_m = foot.y() + spot.x();   // torso +y is forward
  l.kick_spot_left_m = -foot.x() + spot.y();     // torso +x is right
  l.can_get_up = c->getup_front_ || c->getup_back_;
  if (c->sprint_params_) {
    l.has_sprint = true;
    l.sprint_max_turn_rad_s = sprint.max_turn_rad_s;
    // Out of a sprint the set blends back over leave_blend_s, straight on at up to the sprint's speed.
    l.sprint_stop_m = c->sprint_top_m_s_ * sprint.leave_blend_s;
  }
  return c;
}

MotionController::MotionController(const RobotModel& model, const WalkParameters& params, const WalkSteering& steering,
                                   const WalkEnvelope& envelope)
    : model_(model), walk_(model, params, steering), walk_pd_(PdController::ForWalk(model, params)), motion_pd_(model, 0.8, 0.0),
      envelope_(envelope), params_(params), head_speed_rad_s_(steering.head_speed_rad_s) {}

LocomotionRequest MotionController::Envelope(const LocomotionRequest& in) const {
  LocomotionRequest r = in;
  const double top = gait_limits_.max_forward_m_s;
  const bool moving = std::abs(r.forward_m_s) > 0.05 * top || std::abs(r.side_m_s) > 0.05 * top;
  const double turn_limit = std::min(moving ? envelope_.max_walking_turn_rad_s : envelope_.max_spot_turn_rad_s, gait_limits_.max_turn_rad_s);
  r.turn_rad_s = std::clamp(r.turn_rad_s, -turn_limit, turn_limit);
  const double u = std::min(1.0, std::abs(r.turn_rad_s) / envelope_.max_walking_turn_rad_s);
  const double fwd = top * (envelope_.max_forward_fraction + u * (envelope_.turning_forward_fraction - envelope_.max_forward_fraction));
  r.forward_m_s = std::clamp(r.forward_m_s, -0.5 * fwd, fwd);
  r.side_m_s = std::clamp(r.side_m_s, -limits_.max_side_m_s, limits_.max_side_m_s);
  return r;
}

void MotionController::LeaveSprint() {
  sprint_wish_s_ = 0.0;
  if (!sprinting_) return;
  sprinting_ = false;
  walk_.BlendTo(params_, sprint_.leave_blend_s);
}

WalkRequest MotionController::Gear(const LocomotionRequest& request, const WalkRequest& enveloped, double dt) {
  if (!sprint_params_) return enveloped;
  const double top = limits_.max_forward_m_s;
  // "Falling" counts: the posture says so for any pitch or roll rate above 2 rad/s, which a fast
  // gait's torso reaches on its own; a real fall ends lying, and that leaves the sprint.
  const Posture posture = posture_;
  const bool on_feet = posture == Posture::kUpright || posture == Posture::kFalling;
  const bool qualifies = request.motion == LocomotionRequest::Motion::kWalk && on_feet &&
                         request.forward_m_s >= sprint_.min_forward_fraction * top &&
                         std::abs(request.turn_rad_s) <= sprint_.max_turn_rad_s && std::abs(request.side_m_s) <= sprint_.max_side_fraction * top;
  if (!qualifies) {
    if (sprinting_) leaving_ = true;
    LeaveSprint();
    // Out of a sprint: straight on until the set is back and the gait has slowed to what is asked
    // (turning at sprint speed threw the robot over in 8 of 10 trials).
    if (leaving_) {
      leaving_ = walk_.blending() || walk_.Odometry().forward_m_s > std::max(0.0, enveloped.forward_m_s) + sprint_.slowed_margin_m_s;
      if (leaving_) return {enveloped.forward_m_s, 0.0, 0.0};
    }
    return enveloped;
  }
  leaving_ = false;
  if (!sprinting_) {
    sprint_wish_s_ += dt;
    if (sprint_wish_s_ < sprint_.entry_s || !walk_.state().walking) return enveloped;
    sprinting_ = true;
    ++sprints_;
    walk_.BlendTo(*sprint_params_, sprint_.blend_s);
  }
  // The sprint set at its own top speed (the walk clamps to what the blended set can do), straight on.
  return {sprint_top_m_s_, 0.0, request.turn_rad_s};
}

void MotionController::StartMotion(const KeyframeMotion* motion, const Perception& p, double p_gain) {
  // After a kick or get-up the walk starts from its own set, even if it was on its way back.
  if (sprint_params_) {
    sprinting_ = leaving_ = false;
    sprint_wish_s_ = 0.0;
    walk_.SetParameters(params_);
  }
  current_ = motion;
  player_.Start(*motion, p.joint_angle_rad);
  motion_pd_.SetGains(p_gain, 0.0);
  motion_pd_.Reset();
  walk_.Reset();
}

MotionStatus MotionController::Status() const {
  MotionStatus s;
  const WalkRequest odo = Odometry();
  s.forward_m_s = odo.forward_m_s;
  s.side_m_s = odo.side_m_s;
  s.kicking = kicking();
  s.getting_up = getting_up();
  s.sprinting = sprinting_;
  s.kicks_started = kicks_;
  s.getups_started = getups_;
  s.sprints_started = sprints_;
  return s;
}

MotionStatus MotionController::Step(const LocomotionRequest& request, const Perception& p, const Attitude& attitude, double dt,
                                    PerJoint<double>& velocities) {
  posture_ = attitude.posture;
  walk_.Sense(attitude);

  if (!player_.active()) {
    const Posture posture = posture_;
    const bool lying = IsLying(posture);
    if (lying && request.motion == LocomotionRequest::Motion::kGetUp) {
      const KeyframeMotion* m = posture == Posture::kLyingOnBack ? getup_back_.get() : getup_front_.get();
      if (m) {
        StartMotion(m, p, m->p_gain);
        ++getups_;
      }
    } else if (!lying && posture == Posture::kUpright &&
               (request.motion == LocomotionRequest::Motion::kKickRight || request.motion == LocomotionRequest::Motion::kKickLeft)) {
      const KeyframeMotion* m = request.motion == LocomotionRequest::Motion::kKickRight ? kick_right_.get() : kick_left_.get();
      StartMotion(m, p, m->p_gain);
      kick_start_attitude_ = attitude;
      ++kicks_;
    }
  }

  if (player_.active()) {
    if (player_.Step(dt, targets_)) {
      if (kicking() && current_->balance) AddBalance(*current_->balance, attitude, kick_start_attitude_, model_, targets_);
      motion_pd_.Command(targets_, p.joint_angle_rad, dt, velocities);
      return Status();
    }
    current_ = nullptr;
    walk_pd_.Reset();
  }

  const Posture posture = posture_;
  WalkRequest walk_request;
  if (request.motion == LocomotionRequest::Motion::kWalk && posture == Posture::kUpright) {
    const LocomotionRequest safe = Envelope(request);
    walk_request = {safe.forward_m_s, safe.side_m_s, safe.turn_rad_s};
  }
  walk_request = Gear(request, walk_request, dt);
  const bool lying = IsLying(posture);
  if (lying) walk_.Reset();
  walk_.Step(walk_request, dt, targets_);
  if (lying) RollArmsOut(targets_, kLyingArmsOutRad);  // out of the thighs' way until a get-up takes over
  // The tracker's gains are the walk set's own, blended with it.
  walk_pd_.SetGains(PdController::kWalkGainPerCycle * walk_.params().p_gain, PdController::kWalkGainPerCycle * walk_.params().d_gain);
  head_yaw_ = Towards(head_yaw_, request.head_yaw_rad, head_speed_rad_s_ * dt);
  head_pitch_ = Towards(head_pitch_, request.head_pitch_rad, head_speed_rad_s_ * dt);
  if (const JointModel* j = model_.Joint(JointId::kHeadYaw)) targets_.Set(JointId::kHeadYaw, std::clamp(head_yaw_, j->min_rad, j->max_rad));
  if (const JointModel* j = model_.Joint(JointId::kHeadPitch)) {
    targets_.Set(JointId::kHeadPitch, std::clamp(head_pitch_, j->min_rad, j->max_rad));
  }
  walk_pd_.Command(targets_, p.joint_angle_rad, dt, velocities);
  return Status();
}

}  // namespace nomo::loco
