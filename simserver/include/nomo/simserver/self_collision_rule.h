#pragma once
// rcssserver3d's self-collision rule (FoulOnSelfCollisions, reference section 4e) for one robot: when
// two of its box colliders overlap by more than the tolerance, the joints of both limbs are frozen for
// freeze_s (commands to them count as 0), and then for thaw_s it cannot be frozen again. The referee
// applies it to every player; LockstepWorld to its one robot, so that tuning and tests see it too.

#include <vector>

#include "nomo/core/joint_id.h"
#include "nomo/core/rules.h"
#include "nomo/simserver/sim_robot.h"

namespace nomo::sim {

// Defaults: the server's (Rules{}).
struct SelfCollisionSettings {
  double tolerance_m = Rules{}.self_collision_tolerance_m;  // SelfCollisionsTolerance
  double freeze_s = Rules{}.self_collision_freeze_s;
  double thaw_s = Rules{}.self_collision_thaw_s;
};
// The rule as the referee's rules set it (config/rules.toml; Rules{} = the server's).
inline SelfCollisionSettings SelfCollisionSettingsOf(const Rules& rules) {
  return {rules.self_collision_tolerance_m, rules.self_collision_freeze_s, rules.self_collision_thaw_s};
}

class SelfCollisionRule {
 public:
  // After a physics step at time `t_s`: keeps frozen joints at rest, or freezes the colliding limbs.
  // True when this is a new foul.
  bool Update(SimRobot& robot, double t_s, const SelfCollisionSettings& settings);
  // Whether a command to `joint` at time `t_s` is forced to zero.
  bool Frozen(JointId joint, double t_s) const;

 private:
  double frozen_until_s_ = -1.0;
  double thawed_until_s_ = -1.0;
  std::vector<JointId> frozen_;
};

}  // namespace nomo::sim
