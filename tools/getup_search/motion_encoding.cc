#include "getup_search/motion_encoding.h"

#include <algorithm>

#include "nomo/locomotion/cpg_walk.h"

namespace nomo::getup {
namespace {

constexpr double kArmsAlongBodyRad = -1.5707963267948966;  // shoulder pitch: arms hanging / along the body
constexpr double kSearchedPGain = 0.9;
constexpr double kFlattenS = 0.3, kFlattenHoldS = 0.5;
constexpr double kStandHoldS = 0.2;
constexpr double kRollRestS = 0.5, kRollRestHoldS = 0.5;
constexpr std::array<bool, kJoints> kMirrorSign = {false, true, true, true, false, false, false, false};  // roll joints change sign

double FromUnit(const JointModel& j, double u) { return j.min_rad + u * (j.max_rad - j.min_rad); }
double ToUnit(const JointModel& j, double v, double lo, double hi) { return std::clamp((v - j.min_rad) / (j.max_rad - j.min_rad), lo, hi); }

}  // namespace

const std::array<JointId, kJoints> kLeft = {JointId::kLShoulderPitch, JointId::kLShoulderRoll, JointId::kLElbowRoll,  JointId::kLHipRoll,
                                            JointId::kLHipPitch,      JointId::kLKneePitch,    JointId::kLAnklePitch, JointId::kLHipYawPitch};
const std::array<JointId, kJoints> kRight = {JointId::kRShoulderPitch, JointId::kRShoulderRoll, JointId::kRElbowRoll,  JointId::kRHipRoll,
                                             JointId::kRHipPitch,      JointId::kRKneePitch,    JointId::kRAnklePitch, JointId::kRHipYawPitch};

PerJoint<double> StraightPose(const RobotModel& model) {
  PerJoint<double> pose;
  for (const auto& j : model.joints) pose.Set(j.id, 0.0);
  pose.Set(JointId::kLShoulderPitch, kArmsAlongBodyRad);
  pose.Set(JointId::kRShoulderPitch, kArmsAlongBodyRad);
  return pose;
}

PerJoint<double> StandingPose(const RobotModel& model, const PerJoint<double>& stance) {
  PerJoint<double> pose = StraightPose(model);
  pose.Set(JointId::kLShoulderRoll, stance[JointId::kLShoulderRoll]);
  pose.Set(JointId::kRShoulderRoll, stance[JointId::kRShoulderRoll]);
  loco::RollArmsOut(pose, loco::kLyingArmsOutRad);
  return pose;
}

loco::Keyframe Flatten(const RobotModel& model) {
  loco::Keyframe flat;
  flat.target_rad = StraightPose(model);
  flat.duration_s = kFlattenS;
  flat.hold_s = kFlattenHoldS;
  return flat;
}

loco::KeyframeMotion BuildGetUp(const RobotModel& model, const Eigen::VectorXd& unit, const std::string& name, const PerJoint<double>& stance) {
  loco::KeyframeMotion m;
  m.name = name;
  m.p_gain = kSearchedPGain;
  m.frames.push_back(Flatten(model));
  for (int f = 0; f < kFrames; ++f) {
    loco::Keyframe k;
    for (int j = 0; j < kJoints; ++j) {
      const double v = FromUnit(*model.Joint(kLeft[static_cast<std::size_t>(j)]), unit[f * kPerFrame + j]);
      k.target_rad.Set(kLeft[static_cast<std::size_t>(j)], v);
      const JointModel* rm = model.Joint(kRight[static_cast<std::size_t>(j)]);
      k.target_rad.Set(kRight[static_cast<std::size_t>(j)], std::clamp(kMirrorSign[static_cast<std::size_t>(j)] ? -v : v, rm->min_rad, rm->max_rad));
    }
    k.target_rad.Set(JointId::kLAnkleRoll, 0.0);
    k.target_rad.Set(JointId::kRAnkleRoll, 0.0);
    k.duration_s = kMinFrameS + kFrameSpanS * unit[f * kPerFrame + kJoints];
    m.frames.push_back(k);
  }
  loco::Keyframe stand;
  stand.target_rad = StandingPose(model, stance);
  stand.duration_s = kMinStandS + kStandSpanS * unit[kPerFrame * kFrames];
  stand.hold_s = kStandHoldS;
  m.frames.push_back(stand);
  return m;
}

loco::KeyframeMotion BuildRoll(const RobotModel& model, const Eigen::VectorXd& unit, const PerJoint<double>& stance) {
  loco::KeyframeMotion m;
  m.name = "roll_over";
  m.p_gain = kSearchedPGain;
  m.frames.push_back(Flatten(model));
  for (int f = 0; f < kRollFrames; ++f) {
    loco::Keyframe k;
    for (int side = 0; side < 2; ++side) {
      for (int j = 0; j < kRollJoints; ++j) {
        const JointId id = side == 0 ? kLeft[static_cast<std::size_t>(j)] : kRight[static_cast<std::size_t>(j)];
        k.target_rad.Set(id, FromUnit(*model.Joint(id), unit[f * kRollPerFrame + side * kRollJoints + j]));
      }
    }
    k.duration_s = kMinFrameS + kFrameSpanS * unit[f * kRollPerFrame + 2 * kRollJoints];
    m.frames.push_back(k);
  }
  loco::Keyframe rest;
  rest.target_rad = stance;
  rest.duration_s = kRollRestS;
  rest.hold_s = kRollRestHoldS;
  m.frames.push_back(rest);
  return m;
}

Result<Eigen::VectorXd> EncodeGetUp(const RobotModel& model, const loco::KeyframeMotion& m, double lo, double hi) {
  const std::size_t n = m.frames.size();
  if (n != kFrames + 1 && n != kFrames + 2) {
    return Error{"a get-up of this shape has " + std::to_string(kFrames + 1) + " or " + std::to_string(kFrames + 2) + " frames, not " +
                 std::to_string(n)};
  }
  Eigen::VectorXd u(kParams);
  const std::size_t first = n - kFrames - 1;
  for (int f = 0; f < kFrames; ++f) {
    const loco::Keyframe& frame = m.frames[first + static_cast<std::size_t>(f)];
    for (int j = 0; j < kJoints; ++j) {
      const JointId id = kLeft[static_cast<std::size_t>(j)];
      if (!frame.target_rad.Has(id)) return Error{"frame " + std::to_string(first + static_cast<std::size_t>(f) + 1) + " has no " + std::string(EffectorName(id))};
      u[f * kPerFrame + j] = ToUnit(*model.Joint(id), frame.target_rad[id], lo, hi);
    }
    u[f * kPerFrame + kJoints] = std::clamp((frame.duration_s - kMinFrameS) / kFrameSpanS, lo, hi);
  }
  u[kPerFrame * kFrames] = std::clamp((m.frames.back().duration_s - kMinStandS) / kStandSpanS, lo, hi);
  return u;
}

Result<Eigen::VectorXd> EncodeRoll(const RobotModel& model, const loco::KeyframeMotion& m, double lo, double hi) {
  if (m.frames.size() != kRollFrames + 2) {
    return Error{"a roll of this shape has " + std::to_string(kRollFrames + 2) + " frames, not " + std::to_string(m.frames.size())};
  }
  Eigen::VectorXd u(kRollParams);
  for (int f = 0; f < kRollFrames; ++f) {
    const loco::Keyframe& frame = m.frames[1 + static_cast<std::size_t>(f)];
    for (int side = 0; side < 2; ++side) {
      for (int j = 0; j < kRollJoints; ++j) {
        const JointId id = side == 0 ? kLeft[static_cast<std::size_t>(j)] : kRight[static_cast<std::size_t>(j)];
        if (!frame.target_rad.Has(id)) return Error{"frame " + std::to_string(f + 2) + " has no " + std::string(EffectorName(id))};
        u[f * kRollPerFrame + side * kRollJoints + j] = ToUnit(*model.Joint(id), frame.target_rad[id], lo, hi);
      }
    }
    u[f * kRollPerFrame + 2 * kRollJoints] = std::clamp((frame.duration_s - kMinFrameS) / kFrameSpanS, lo, hi);
  }
  return u;
}

}  // namespace nomo::getup
