#pragma once
// The 2D state and the agents' WorldState, both ways, so that the strategy runs unchanged on the 2D
// field and in the 3D game: what robot `index` of a 2D state would believe with perfect perception,
// and the 2D state of what an agent believes.

#include "nomo/core/game_state.h"
#include "nomo/core/world_state.h"
#include "nomo/field2d/world.h"

namespace nomo::field2d {

// Robot `index`'s view of `state` (team frame, every player and the ball known and fresh), in
// the game `game`.
WorldState ToWorldState(const State2d& state, std::size_t index, const GameState& game);
// The same with the observation model's errors drawn from `rng` (deterministic for its seed).
WorldState ToWorldState(const State2d& state, std::size_t index, const GameState& game, const ObservationModel& noise, Rng& rng);

// The 2D state of an agent's belief: itself, the ball and the players it tracks (a tracked player
// of unknown type is type 0; one without a heading faces the ball).
State2d FromWorldState(const WorldState& world, int robot_type);

}  // namespace nomo::field2d
