#pragma once
// What the player at the ball does with it: candidate shots (at several points of the goal), passes
// (to each team-mate's feet and led ahead of it), dribbles (in several directions) and clearances,
// each scored by a field2d rollout (who reaches the ball first, where it ends) and a value of the field
// position, and the best taken. A pass is also worth the shot its receiver would have from there (a
// two-step chain: a second rollout, the receiver's kick at the goal from where the pass ends). A kick is only a candidate as far as the robot's measured kick can send the ball,
// and only when no opponent reaches the ball before the kick would be off (its measured line-up).

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "nomo/core/field.h"
#include "nomo/core/world_state.h"
#include "nomo/field2d/model.h"
#include "nomo/strategy/team_config.h"

namespace nomo::strategy {


struct BallAction {
  enum class Kind : std::uint8_t { kDribble, kShot, kPass, kClear };
  Kind kind = Kind::kDribble;
  Eigen::Vector2d target_m = Eigen::Vector2d::Zero();  // team frame: where to dribble or kick to
  int receiver_unum = 0;                                // for a pass
  double value = 0.0;
  bool safe = true;                                     // nobody of theirs gets there first
};

const char* BallActionName(BallAction::Kind k);

// Everything the player at the ball considered, scored (the best first).
std::vector<BallAction> ScoreBallActions(const WorldState& w, const FieldGeometry& field, const TeamConfig& team,
                                         const field2d::Field2dModel& model, int robot_type);

// The value of having the ball at `p` (team frame): high near their goal with the goal in view, low,
// negative, near ours.
double PositionValue(const Eigen::Vector2d& p, const FieldGeometry& field, const BallDecisionConfig& config);

}  // namespace nomo::strategy
