#pragma once
// say/hear as rcssserver3d delivers it (reference 4a, Say / hear): a message reaches every listener
// within the audio cut distance; each listener hears at most one message per team every 2 cycles
// (a capacity of 2, +1 a cycle, -2 a message heard, per team), the first speaker in a cycle first;
// a speaker always hears itself (`self`), without limit. Directions are in the listener's team frame.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "nomo/core/game_state.h"
#include "nomo/core/perception.h"

namespace nomo::sim {

struct Speaker {
  int id = -1;  // the speaking connection, to recognise its own message
  Side side = Side::kLeft;
  std::string team;
  Eigen::Vector2d torso_m = Eigen::Vector2d::Zero();
  std::string message;
};

// One listener's capacity (agentstate.cpp: max 2).
struct HearingCapacity {
  int team = 2;
  int opponents = 2;
};

// This cycle's messages for one listener, appended to `heard`; `capacity` is the listener's own and is
// carried from cycle to cycle.
void Hear(int listener_id, Side listener_side, const Eigen::Vector2d& listener_torso_m, const std::vector<Speaker>& speakers,
          double game_time_s, double audio_cut_distance_m, HearingCapacity& capacity, std::vector<HeardMessage>& heard);

}  // namespace nomo::sim
