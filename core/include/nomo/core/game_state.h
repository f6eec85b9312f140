#pragma once
// Teams, sides and the game state as the server reports it (GS perceptor, monitor header).

#include <cstdint>
#include <optional>
#include <string_view>

#include "nomo/core/play_mode.h"

namespace nomo {

enum class Side : std::uint8_t { kLeft, kRight };

constexpr Side Opponent(Side side) { return side == Side::kLeft ? Side::kRight : Side::kLeft; }
// GS says "left"/"right"; the trainer protocol says "Left"/"Right".
constexpr std::string_view ToWireString(Side side) { return side == Side::kLeft ? "left" : "right"; }
constexpr std::string_view ToTrainerString(Side side) { return side == Side::kLeft ? "Left" : "Right"; }

inline constexpr int kMaxUniformNumber = 11;
inline constexpr int kGoalieUniformNumber = 1;

struct GameState {
  double game_time_s = 0.0;  // GS `t`: 0 in BeforeKickOff, runs on across halves
  int score_left = 0;
  int score_right = 0;
  PlayMode play_mode = PlayMode::kBeforeKickOff;
  // Only in the first GS after a successful init.
  std::optional<int> unum;
  std::optional<Side> side;
};

}  // namespace nomo
