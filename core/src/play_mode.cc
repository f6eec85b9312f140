#include "nomo/core/play_mode.h"

namespace nomo {

std::optional<PlayMode> ParsePlayMode(std::string_view wire) {
  for (std::size_t i = 0; i < kPlayModeNames.size(); ++i) {
    if (kPlayModeNames[i] == wire) return static_cast<PlayMode>(i);
  }
  return std::nullopt;
}

std::optional<PlayMode> PlayModeFromIndex(long index) {
  if (index < 0 || index >= static_cast<long>(kPlayModeCount)) return std::nullopt;
  return static_cast<PlayMode>(index);
}

}  // namespace nomo
