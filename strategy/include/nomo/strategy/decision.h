#pragma once
// Decisions for one robot as a pure function of its world state (2D, team frame): who goes to the
// ball, where the others stand, what the goalie does, and how each play mode is respected: WorldState
// in, Intent out.

#include <cstdint>
#include <string_view>

#include "nomo/core/field.h"
#include "nomo/core/intent.h"
#include "nomo/core/locomotion_request.h"
#include "nomo/core/pose2.h"
#include "nomo/core/world_state.h"
#include "nomo/strategy/team_config.h"

namespace nomo::strategy {

enum class StrategyKind : std::uint8_t {
  kPlay,    // the team strategy (team_play.h): formations from data, SCRAM roles, decisions by rollouts
  kSimple,  // a fixed formation shifted with the ball, the fastest player to the ball, a goalie (Decide)
  kChase,   // the baseline: everyone runs at the ball and dribbles it towards the opponent goal
};

struct DecisionContext {
  const FieldGeometry& field;
  const TeamConfig& team;
  LocomotionLimits limits;
  StrategyKind kind = StrategyKind::kPlay;
};

// The simple and the chase strategies (kPlay is team_play.h's TeamDecide; here it plays as kSimple).
Intent Decide(const WorldState& world, const DecisionContext& context);

// Where this player is beamed before a kick-off (team frame, facing the opponent goal).
Pose2 KickOffPose(const TeamConfig& team, int unum);

// Play-mode helpers in our terms.
bool IsOurKickOff(PlayMode mode, Side side);
bool IsOurSetPiece(PlayMode mode, Side side);    // kick-in, corner, goal kick, free kicks (not kick-off)
bool IsTheirSetPiece(PlayMode mode, Side side);  // the same for the opponents, kick-off included
bool BeamAllowed(PlayMode mode);                 // BeforeKickOff and the goal pauses

// Seconds for a player at `pose` to reach `point` (walking at `speed`, turning at `turn_rate`).
double TimeToReach(const Pose2& pose, const Eigen::Vector2d& point, double speed_m_s, double turn_rad_s);

// The formation spot of `unum` for a ball at `ball` (team frame): home plus a shift towards the ball,
// kept out of the own penalty area (illegal defence) and out of the opponents' (illegal attack).
Eigen::Vector2d FormationSpot(const TeamConfig& team, const FieldGeometry& field, int unum, const Eigen::Vector2d& ball);

}  // namespace nomo::strategy
