#pragma once
// Trainer commands on the monitor port (reference 4f) as typed values, decoded from the wire for a
// server (nomo-sim applies them; the encoder for tools is wire::trainer in monitor_client.h).
// Positions are world coordinates; teams are Left and Right.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "nomo/core/error.h"
#include "nomo/core/game_state.h"
#include "nomo/core/play_mode.h"

namespace nomo::wire {

// (agent ...), (kill ...), (repos ...), (select ...): a player and what to do with it.
struct TrainerAgent {
  enum class Action { kPlace, kKill, kRepos, kSelect } action = Action::kPlace;
  std::optional<int> unum;
  std::optional<Side> side;
  std::optional<Eigen::Vector3d> pos_m;           // (pos X Y Z): the torso there, orientation kept
  std::optional<std::array<double, 4>> move;      // (move X Y Z ANG_DEG): and the heading, 0 = model facing +y
};
struct TrainerBall {
  std::optional<Eigen::Vector3d> pos_m;
  std::optional<Eigen::Vector3d> vel_m_s;
};
struct TrainerPlayMode {
  PlayMode mode = PlayMode::kPlayOn;
};
struct TrainerKickOff {
  std::optional<Side> side;  // None: the coin / next-half rule
};
struct TrainerDropBall {};
struct TrainerTime {
  double game_time_s = 0.0;
};
struct TrainerScore {
  std::optional<int> left, right;
};
struct TrainerRequestFullState {};
struct TrainerKillSim {};
struct TrainerGetAck {};  // answered only by a monitor system the server does not register

using TrainerCommand = std::variant<TrainerAgent, TrainerBall, TrainerPlayMode, TrainerKickOff, TrainerDropBall, TrainerTime,
                                    TrainerScore, TrainerRequestFullState, TrainerKillSim, TrainerGetAck>;

// Every predicate of one monitor-port message, in order. As the real server does, a bad predicate is
// skipped (its error names it and what is wrong) and the others are kept; a malformed message (an
// unbalanced parenthesis) loses its tail.
struct DecodedTrainerCommands {
  std::vector<TrainerCommand> commands;
  std::vector<std::string> errors;
};
DecodedTrainerCommands DecodeTrainerCommands(std::string_view message);

}  // namespace nomo::wire
