#include "nomo/simserver/hearing.h"

#include <algorithm>
#include <cmath>

#include "nomo/core/field.h"

namespace nomo::sim {

namespace {
constexpr int kMaxCapacity = 2;
constexpr int kCostPerMessage = 2;
}  // namespace

void Hear(int listener_id, Side listener_side, const Eigen::Vector2d& me, const std::vector<Speaker>& speakers, double game_time_s,
          double audio_cut_distance_m, HearingCapacity& capacity, std::vector<HeardMessage>& heard) {
  capacity.team = std::min(capacity.team + 1, kMaxCapacity);
  capacity.opponents = std::min(capacity.opponents + 1, kMaxCapacity);
  for (const Speaker& s : speakers) {
    HeardMessage h;
    h.team = s.team;
    h.game_time_s = game_time_s;
    h.message = s.message;
    if (s.id == listener_id) {
      h.self = true;
      heard.push_back(std::move(h));
      continue;
    }
    const Eigen::Vector2d d = s.torso_m - me;
    if (d.norm() > audio_cut_distance_m) continue;
    int& c = s.side == listener_side ? capacity.team : capacity.opponents;
    if (c < kCostPerMessage) continue;
    c -= kCostPerMessage;
    // Direction in the listener's team frame (the right team's is rotated by 180 deg), not its head.
    const Eigen::Vector2d d_team = WorldToTeam(listener_side, d);
    h.direction_rad = std::atan2(d_team.y(), d_team.x());
    heard.push_back(std::move(h));
  }
}

}  // namespace nomo::sim
