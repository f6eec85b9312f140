#include "nomo/simserver/self_collision_rule.h"

#include <algorithm>

namespace nomo::sim {

bool SelfCollisionRule::Update(SimRobot& robot, double t_s, const SelfCollisionSettings& settings) {
  if (frozen_until_s_ >= t_s) {
    for (JointId j : frozen_) robot.FreezeJoint(j);
    return false;
  }
  if (thawed_until_s_ >= t_s) return false;  // thaw period: cannot be frozen again yet
  std::vector<JointId> joints = robot.SelfCollisionJoints(settings.tolerance_m);
  if (joints.empty()) return false;
  frozen_ = std::move(joints);
  frozen_until_s_ = t_s + settings.freeze_s;
  thawed_until_s_ = frozen_until_s_ + settings.thaw_s;
  for (JointId j : frozen_) robot.FreezeJoint(j);
  return true;
}

bool SelfCollisionRule::Frozen(JointId joint, double t_s) const {
  if (frozen_until_s_ < t_s) return false;
  return std::find(frozen_.begin(), frozen_.end(), joint) != frozen_.end();
}

}  // namespace nomo::sim
