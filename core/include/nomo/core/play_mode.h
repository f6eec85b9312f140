#pragma once
// Play modes exactly as the server names them (rcssserver3d soccertypes.h, reference section 4a).
// The enum value is the index the monitor protocol uses.

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace nomo {

enum class PlayMode : std::uint8_t {
  kBeforeKickOff = 0,
  kKickOffLeft = 1,
  kKickOffRight = 2,
  kPlayOn = 3,
  kKickInLeft = 4,
  kKickInRight = 5,
  kCornerKickLeft = 6,
  kCornerKickRight = 7,
  kGoalKickLeft = 8,
  kGoalKickRight = 9,
  kOffsideLeft = 10,
  kOffsideRight = 11,
  kGameOver = 12,
  kGoalLeft = 13,
  kGoalRight = 14,
  kFreeKickLeft = 15,
  kFreeKickRight = 16,
  kDirectFreeKickLeft = 17,
  kDirectFreeKickRight = 18,
  kPassLeft = 19,
  kPassRight = 20,
  kUnknown = 21,  // the server's "unknown"; never sent for a real mode
};

inline constexpr std::size_t kPlayModeCount = 21;  // without kUnknown

// The wire strings, mixed case as on the wire (the manual's CORNER_KICK_LEFT is wrong).
inline constexpr std::array<std::string_view, kPlayModeCount + 1> kPlayModeNames = {
    "BeforeKickOff",  "KickOff_Left",          "KickOff_Right",         "PlayOn",
    "KickIn_Left",    "KickIn_Right",          "corner_kick_left",      "corner_kick_right",
    "goal_kick_left", "goal_kick_right",       "offside_left",          "offside_right",
    "GameOver",       "Goal_Left",             "Goal_Right",            "free_kick_left",
    "free_kick_right", "direct_free_kick_left", "direct_free_kick_right", "pass_left",
    "pass_right",     "unknown"};

constexpr std::string_view ToWireString(PlayMode mode) { return kPlayModeNames[static_cast<std::size_t>(mode)]; }

// Exact, case-sensitive match against the wire strings; nullopt if none matches.
std::optional<PlayMode> ParsePlayMode(std::string_view wire);
// From the monitor's integer index; nullopt outside 0..20.
std::optional<PlayMode> PlayModeFromIndex(long index);

}  // namespace nomo
