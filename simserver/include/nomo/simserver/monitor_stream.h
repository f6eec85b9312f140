#pragma once
// The monitor stream in rcssserver3d's format (reference section 4f, ../shared/traces/monitor_trace.txt):
// header predicates, then (RSG 0 1) with the whole scene graph or (RDS 0 1) with a partial update of
// the same shape in which unchanged nodes are empty and a transform is resent only when one of its
// elements moved by more than 0.005. Existing monitors (RoboViz) and our MonitorScene can follow it.

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "nomo/core/field.h"
#include "nomo/core/game_state.h"
#include "nomo/core/rules.h"
#include "nomo/simserver/simulation.h"
#include "nomo/simserver_client/monitor_scene.h"

namespace nomo::sim {

struct MonitorRobot {
  int robot_id = -1;
  std::optional<Side> side;
  int unum = 0;
};

struct MonitorGame {
  GameState state;
  int half = 1;
  std::string team_left;
  std::string team_right;
  const std::vector<wire::Foul>* fouls = nullptr;
  // Seconds each team (left, right) must still wait to score after its pass mode; 0: not waiting.
  std::array<double, 2> pass_mode_score_wait_s{};
};

class MonitorStream {
 public:
  MonitorStream(const FieldGeometry& field, const Rules& rules, const PhysicsConstants& physics);

  // A full state (RSG) with every header predicate; resets what partial updates compare against.
  std::string Full(const Simulation& sim, const std::vector<MonitorRobot>& robots, const MonitorGame& game);
  // A partial update (RDS) against the last message; needs a full state first, and the same robots.
  std::string Partial(const Simulation& sim, const std::vector<MonitorRobot>& robots, const MonitorGame& game);
  // True when the robots differ from those of the last full state (a full state is due).
  bool SceneChanged(const std::vector<MonitorRobot>& robots) const;

 private:
  struct Transform {
    double m[16];
  };
  void Header(const MonitorGame& game, bool full, std::string& out);
  // Appends the dynamic nodes (ball, robots); `full` writes everything, else only changed transforms.
  void Dynamic(const Simulation& sim, const std::vector<MonitorRobot>& robots, bool full, std::string& out);
  void AppendTransform(const Pose3& pose, int key, bool full, std::string& out);

  FieldGeometry field_;
  Rules rules_;
  PhysicsConstants physics_;
  std::string static_full_;     // lights, field, goals, walls
  std::string static_partial_;  // the same nodes, all unchanged
  // The robots of the last full state with their team materials: a robot that arrives, leaves or gets
  // its team and number at init changes the scene graph, and the real server then sends a full state.
  std::vector<MonitorRobot> scene_robots_;
  std::map<int, Transform> sent_;  // last transform sent per node key
  // Last header values sent (only changes are resent in partial updates).
  std::optional<PlayMode> sent_mode_;
  std::optional<int> sent_score_left_, sent_score_right_, sent_half_;
  std::string sent_team_left_, sent_team_right_;
  std::size_t sent_fouls_ = 0;
};

}  // namespace nomo::sim
