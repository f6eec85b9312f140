#pragma once
// A coach's plan for its team (from the bus, bus/proto/nomo/bus/messages.proto): who plays the ball,
// where everyone else goes, in the team frame. Plain data: the agent follows it while it is fresh and
// decides for itself otherwise.

#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "nomo/core/game_state.h"

namespace nomo {

struct CoachPlan {
  double time_s = -1e9;    // the server time it was made for
  std::string situation;   // strategy's situation name ("attack", ...)
  int ball_player = 0;     // uniform number, 0: nobody
  std::optional<Eigen::Vector2d> pass_target_m;  // where the ball player's best action sends the ball
  // By uniform number (index 0 unused): the role's name ("" when the plan has none for it) and target.
  std::array<std::string, kMaxUniformNumber + 1> role{};
  std::array<std::optional<Eigen::Vector2d>, kMaxUniformNumber + 1> target_m{};
};

}  // namespace nomo
