#include "nomo/locomotion/keyframe_motion.h"

#include <algorithm>
#include <cmath>

#include "nomo/core/angles.h"
#include "nomo/core/config.h"

namespace nomo::loco {

double KeyframeMotion::Duration() const {
  double t = 0.0;
  for (const auto& f : frames) t += f.duration_s + f.hold_s;
  return t;
}

Result<KeyframeMotion> LoadKeyframeMotion(const std::string& file, const RobotModel& model) {
  auto doc = ConfigDocument::Load(file);
  if (!doc) return doc.error();
  ConfigTable root = (*doc)->Root();
  KeyframeMotion m;
  m.name = root.String("name");
  if (auto p = root.OptionalDouble("p_gain", 0.05, 5.0)) m.p_gain = *p;
  if (root.Has("ball")) {
    ConfigTable ball = root.Table("ball");
    m.ball_in_foot_m = Eigen::Vector2d(ball.Double("forward_m", -0.5, 0.5), ball.Double("left_m", -0.5, 0.5));
    m.kick_distance_m = ball.Double("kick_distance_m", 0.0, 30.0);
  }
  if (root.Has("balance")) {
    ConfigTable b = root.Table("balance");
    MotionBalance mb;
    mb.pitch_gain = b.Double("pitch_gain", -20.0, 20.0, 0.0);
    mb.pitch_rate_gain = b.Double("pitch_rate_gain", -5.0, 5.0, 0.0);
    mb.roll_gain = b.Double("roll_gain", -20.0, 20.0, 0.0);
    mb.roll_rate_gain = b.Double("roll_rate_gain", -5.0, 5.0, 0.0);
    const std::string support = b.String("support", "left");
    if (support != "left" && support != "right") return Error{file + ": [balance] support must be \"left\" or \"right\", not \"" + support + "\""};
    mb.support_left = support == "left";
    m.balance = mb;
  }
  for (ConfigTable f : root.TableArray("frame")) {
    Keyframe k;
    k.duration_s = f.Double("duration_s", 0.02, 10.0, 0.5);
    if (auto h = f.OptionalDouble("hold_s", 0.0, 10.0)) k.hold_s = *h;
    ConfigTable joints = f.Table("joints_deg");
    for (const std::string& name : joints.Keys()) {
      const auto id = JointFromPerceptorName(name);
      if (!id) {
        joints.Fail(name, "unknown joint \"" + name + "\"");
        (void)joints.OptionalDouble(name, -1e9, 1e9);
        continue;
      }
      const JointModel* j = model.Joint(*id);
      if (!j) {
        // The toe joints of type 4 in a motion for every type: ignored on types without toes.
        (void)joints.OptionalDouble(name, -180.0, 180.0);
        continue;
      }
      const auto deg = joints.OptionalDouble(name, RadToDeg(j->min_rad) - 1e-9, RadToDeg(j->max_rad) + 1e-9);
      if (deg) k.target_rad.Set(*id, DegToRad(*deg));
    }
    m.frames.push_back(k);
  }
  if (m.frames.empty()) root.Fail("frame", "a motion needs at least one [[frame]]");
  if (auto s = (*doc)->Finish(); !s) return s.error();
  return m;
}

KeyframeMotion WithTakeover(KeyframeMotion getup, const PerJoint<double>& stance, double takeover_s) {
  if (takeover_s > 0.0) {
    Keyframe k;
    k.target_rad = stance;
    k.duration_s = takeover_s;
    k.hold_s = kTakeoverHoldS;
    getup.frames.push_back(k);
  }
  return getup;
}

KeyframeMotion Mirrored(const KeyframeMotion& motion) {
  // Left <-> right; roll (aj2, aj4, lj2, lj6) and yaw (hj1, aj3) change sign, pitch keeps it. The hip
  // yaw-pitch lj1 keeps its sign: both legs' axes are mirror images already.
  auto other = [](JointId id) {
    const std::string_view n = PerceptorName(id);
    std::string m(n);
    if (m[0] == 'l') m[0] = 'r';
    else if (m[0] == 'r') m[0] = 'l';
    return JointFromPerceptorName(m).value_or(id);
  };
  auto negate = [](JointId id) {
    const std::string_view n = PerceptorName(id);
    if (n == "hj1") return true;
    if (n.size() == 4 && (n[3] == '2' || n[3] == '3' || n[3] == '4') && n[1] == 'a') return true;  // arm roll/yaw
    if (n.size() == 4 && (n[3] == '2' || n[3] == '6') && n[1] == 'l') return true;                // hip/ankle roll
    return false;
  };
  KeyframeMotion out = motion;
  out.name = motion.name + "_mirrored";
  if (out.ball_in_foot_m) out.ball_in_foot_m->y() = -out.ball_in_foot_m->y();
  // The mirror stands on the other foot; its roll error and its ankle-roll joint both change sign, so
  // the gains stay as they are.
  if (out.balance) out.balance->support_left = !out.balance->support_left;
  for (std::size_t f = 0; f < motion.frames.size(); ++f) {
    out.frames[f].target_rad = PerJoint<double>{};
    for (std::size_t i = 0; i < kJointCount; ++i) {
      if (!motion.frames[f].target_rad.present[i]) continue;
      const auto id = static_cast<JointId>(i);
      const double v = motion.frames[f].target_rad.value[i];
      out.frames[f].target_rad.Set(other(id), negate(id) ? -v : v);
    }
  }
  return out;
}

void MotionPlayer::Start(const KeyframeMotion& motion, const PerJoint<double>& measured) {
  motion_ = &motion;
  from_ = measured;
  to_ = measured;
  frame_ = 0;
  frame_time_ = 0.0;
  elapsed_ = 0.0;
  if (!motion.frames.empty()) {
    for (std::size_t i = 0; i < kJointCount; ++i) {
      if (motion.frames[0].target_rad.present[i]) to_.Set(static_cast<JointId>(i), motion.frames[0].target_rad.value[i]);
    }
  }
}

bool MotionPlayer::Step(double dt, PerJoint<double>& targets) {
  if (!motion_) return false;
  elapsed_ += dt;
  frame_time_ += dt;
  const Keyframe& f = motion_->frames[frame_];
  const double s = std::clamp(frame_time_ / f.duration_s, 0.0, 1.0);
  const double w = 0.5 - 0.5 * std::cos(kPi * s);  // cosine ease in and out
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (!to_.present[i]) continue;
    const double a = from_.present[i] ? from_.value[i] : to_.value[i];
    targets.Set(static_cast<JointId>(i), a + w * (to_.value[i] - a));
  }
  if (frame_time_ >= f.duration_s + f.hold_s) {
    if (++frame_ >= motion_->frames.size()) {
      motion_ = nullptr;
      return false;
    }
    from_ = to_;
    const Keyframe& next = motion_->frames[frame_];
    for (std::size_t i = 0; i < kJointCount; ++i) {
      if (next.target_rad.present[i]) to_.Set(static_cast<JointId>(i), next.target_rad.value[i]);
    }
    frame_time_ = 0.0;
  }
  return true;
}

void AddBalance(const MotionBalance& b, const Attitude& now, const Attitude& start, const RobotModel& model, PerJoint<double>& targets) {
  if (!b.active() || !now.valid || !start.valid) return;
  const JointId pitch = b.support_left ? JointId::kLAnklePitch : JointId::kRAnklePitch;
  const JointId roll = b.support_left ? JointId::kLAnkleRoll : JointId::kRAnkleRoll;
  const auto add = [&](JointId j, double delta) {
    const JointModel* jm = model.Joint(j);
    if (!jm || !targets.Has(j)) return;
    targets.Set(j, std::clamp(targets[j] + delta, jm->min_rad, jm->max_rad));
  };
  add(pitch, b.pitch_gain * (now.pitch_rad - start.pitch_rad) + b.pitch_rate_gain * now.rate_rad_s.x());
  add(roll, b.roll_gain * (now.roll_rad - start.roll_rad) + b.roll_rate_gain * now.rate_rad_s.y());
}

}  // namespace nomo::loco
