#pragma once
// What strategy decides for one robot in one cycle, for the skills to carry out: plain data in the
// team frame (own goal at negative x).

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "nomo/core/pose2.h"

namespace nomo {

struct Intent {
  enum class Kind : std::uint8_t {
    kStand,      // stay where you are (and look around)
    kGoTo,       // walk to `target` and face its heading
    kDribble,    // walk the ball towards `ball_target_in_team_m`
    kKick,       // line up behind the ball and kick it towards `ball_target_in_team_m`
    kWalkForward // the walk-forward challenge: full speed straight ahead
  };
  Kind kind = Kind::kStand;
  Pose2 target_in_team;
  Eigen::Vector2d ball_target_in_team_m = Eigen::Vector2d::Zero();
  double speed_fraction = 1.0;  // of the walk's maximum
  // Where to keep an eye: on the ball when it is near and known, else scan for landmarks.
  bool watch_ball = true;
  // Ask the referee for pass mode ((pass), rcssserver3d's rule): opponents are kept 1 m off a still
  // ball for up to 4 s, and the team cannot score for 10 s after it without a real pass.
  bool request_pass_mode = false;
  // This robot holds the team's ball role (it plays the ball): for the match record's count of cycles
  // in which two team-mates believe they do.
  bool plays_ball = false;
  // Beam to this pose this cycle (before kick-off and in goal pauses only).
  std::optional<Pose2> beam_in_team;
  // Say this to the team this cycle (a team message, strategy/team_message.h).
  std::optional<std::string> say;
};

}  // namespace nomo
