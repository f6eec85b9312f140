#include "view/beliefs.h"

#include <algorithm>
#include <cmath>

#include "nomo/bus/bus.h"
#include "nomo/bus/recording.h"

namespace nomo::view {

Result<BeliefLog> BeliefLog::Read(const std::string& path) {
  auto playback = bus::Playback::Open(path);
  if (!playback) return playback.error();
  BeliefLog log;
  for (;;) {
    auto next = (*playback)->Next();
    if (!next) return next.error();
    if (!next->has_value()) break;
    const bus::RecordedMessage& m = **next;
    if (m.kind != bus::Kind::kBelief) continue;
    bus::AgentBelief b;
    if (!b.ParseFromString(m.payload)) return Error{path + ": a belief on " + m.topic + " that is not an AgentBelief"};
    if (b.unum() == 0) continue;  // sent before the server gave the agent its number (and side)
    Belief out;
    out.t_s = b.game_time_s();
    out.side = b.side() == "right" ? 1 : 0;
    // The belief is in the team's frame: the right team's is the world's turned half a turn.
    const double s = out.side == 1 ? -1.0 : 1.0;
    out.x_m = s * b.x_m();
    out.y_m = s * b.y_m();
    out.heading_rad = b.heading_rad() + (out.side == 1 ? M_PI : 0.0);
    out.lost = b.lost();
    out.fallen = b.fallen();
    out.ball_known = b.ball_known();
    out.ball_x_m = s * b.ball_m().x();
    out.ball_y_m = s * b.ball_m().y();
    out.role = b.role();
    log.agents_[{b.team(), static_cast<int>(b.unum())}].push_back(std::move(out));
    ++log.count_;
  }
  for (auto& [key, v] : log.agents_) {
    std::stable_sort(v.begin(), v.end(), [](const Belief& a, const Belief& b) { return a.t_s < b.t_s; });
  }
  return log;
}

nlohmann::json BeliefLog::At(double t_s) const {
  const auto round = [](double v) { return std::round(v * 1000.0) / 1000.0; };
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [key, v] : agents_) {
    auto it = std::upper_bound(v.begin(), v.end(), t_s + 1e-9, [](double t, const Belief& b) { return t < b.t_s; });
    if (it == v.begin()) continue;
    const Belief& b = *std::prev(it);
    out.push_back({b.side, key.second, round(b.x_m), round(b.y_m), round(b.heading_rad), b.lost, b.fallen, b.ball_known,
                   round(b.ball_x_m), round(b.ball_y_m), b.role});
  }
  return out;
}

}  // namespace nomo::view
