#pragma once
// One player's strategy for a cycle, with the rules that need memory from cycle to cycle: when and
// where to beam, the kick-off taker keeping off the ball after its kick (the rules forbid its second
// touch before another player's), and the challenge behaviours that select a single skill. Plain data
// in, one Intent out; the memory is a plain struct the caller keeps.

#include <cstdint>
#include <string>

#include "nomo/core/error.h"
#include "nomo/core/intent.h"
#include "nomo/core/locomotion_request.h"
#include "nomo/core/world_state.h"
#include "nomo/strategy/decision.h"
#include "nomo/strategy/team_play.h"

namespace nomo::strategy {

// Challenge behaviours select a single skill, as the league's challenges measure them.
enum class Behavior : std::uint8_t { kPlay, kStand, kWalkForward, kKick };

Result<Behavior> ParseBehavior(const std::string& name);                 // play|stand|walk-forward|kick
Result<StrategyKind> ParseStrategy(const std::string& name);             // play|simple|chase

struct PlayerContext {
  DecisionContext decision;
  Behavior behavior = Behavior::kPlay;
  MotionStatus motion;  // what locomotion did last cycle
  const TeamContext* team_play = nullptr;  // the team strategy's data (for StrategyKind::kPlay)
  const CoachPlan* plan = nullptr;         // a fresh coach's plan to follow, if there is one
};

struct PlayerMemory {
  PlayMode last_mode = PlayMode::kUnknown;
  double last_beam_s = -1e9;
  double hands_off_until_s = -1e9;
  int beams = 0;
  TeamMemory team;
};

Intent PlayerIntent(const WorldState& world, const PlayerContext& context, PlayerMemory& memory);

}  // namespace nomo::strategy
