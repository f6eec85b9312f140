#pragma once
// The agents' beliefs from a bus recording (nomo-match --record-bus), for the viewer to draw beside
// the truth: each agent's believed pose and ball at a game time, in the world frame.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "nomo/core/error.h"

namespace nomo::view {

class BeliefLog {
 public:
  struct Belief {
    double t_s = 0.0;  // game time
    int side = 0;      // 0 left, 1 right
    double x_m = 0.0, y_m = 0.0, heading_rad = 0.0;  // world frame
    bool lost = false, fallen = false;
    bool ball_known = false;
    double ball_x_m = 0.0, ball_y_m = 0.0;
    std::string role;
  };

  // Every AgentBelief of the recording; a file that is not one names itself and why.
  static Result<BeliefLog> Read(const std::string& path);

  std::size_t size() const { return count_; }
  // Each agent's latest belief at or before game time t_s (none for an agent that had none yet):
  // [[side, unum, x, y, heading, lost, fallen, ball_known, ball_x, ball_y, role], ...].
  nlohmann::json At(double t_s) const;

 private:
  std::map<std::pair<std::string, int>, std::vector<Belief>> agents_;  // (team, unum), in time order
  std::size_t count_ = 0;
};

}  // namespace nomo::view
