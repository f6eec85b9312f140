#pragma once
// The referee's foul kinds, numbered as rcssserver3d's monitor records give them
// (`(foul IDX TYPE TEAM UNUM)`, SoccerRuleAspect's EFoulType): one definition for the simulator's
// referee, the monitor client and the match recorder.

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace nomo {

enum class FoulType : std::uint8_t {
  kCrowding = 0,
  kTouching = 1,
  kIllegalDefence = 2,
  kIllegalAttack = 3,
  kIncapable = 4,
  kKickOff = 5,
  kCharging = 6,
  kSelfCollision = 7,
};
inline constexpr int kFoulTypeCount = 8;

inline constexpr std::array<std::string_view, kFoulTypeCount> kFoulTypeNames = {
    "crowding", "touching", "illegal_defence", "illegal_attack", "incapable", "kick_off", "charging", "self_collision"};

constexpr std::string_view ToString(FoulType t) { return kFoulTypeNames[static_cast<std::size_t>(t)]; }

// The wire's TYPE number; nullopt outside 0..7.
constexpr std::optional<FoulType> FoulTypeFromIndex(int index) {
  if (index < 0 || index >= kFoulTypeCount) return std::nullopt;
  return static_cast<FoulType>(index);
}

// A removal (lifted, then moved off the field) is recorded in every cycle it lasts.
constexpr bool RecordedEveryCycle(FoulType t) { return t == FoulType::kIncapable || t == FoulType::kCharging; }

}  // namespace nomo
