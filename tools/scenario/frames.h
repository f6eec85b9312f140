#pragma once
// Frames for the judge from what an engine shows: the monitor stream with the match recorder's
// touches, passes and fouls (nomo-sim, rcssserver3d), or a field2d match. The builder keeps the
// counts of the frame before, so each frame carries what is new.

#include <array>
#include <optional>
#include <utility>

#include <nlohmann/json.hpp>

#include "match/match_recorder.h"
#include "nomo/field2d/match.h"
#include "nomo/simserver_client/monitor_scene.h"
#include "scenario/predicates.h"

namespace nomo::scenario {

// The frame's ball, robots, mode and score (a run's end in its result.json).
nlohmann::json FrameJson(const Frame& f);

class FrameBuilder {
 public:
  explicit FrameBuilder(double fallen_torso_m) : fallen_torso_m_(fallen_torso_m) {}

  // After `recorder` has observed `scene`.
  Frame FromMonitor(const wire::MonitorScene& scene, const match::MatchRecorder& recorder, double t_s);
  // A field2d match after a step.
  Frame From2d(const field2d::Match2d& match, double t_s);

 private:
  void Touch(Frame& f, const std::optional<std::pair<Side, int>>& toucher, int touches);

  double fallen_torso_m_;
  std::optional<std::pair<Side, int>> last_toucher_;
  int touches_ = -1;
  std::array<int, 2> passes_{-1, -1};
  std::size_t fouls_ = 0;
  std::array<int, 2> touching_{}, illegal_defence_{};
};

}  // namespace nomo::scenario
