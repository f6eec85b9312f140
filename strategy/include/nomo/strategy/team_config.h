#pragma once
// The team as data (config/team.toml): name, robot type and formation spot per uniform number, and the
// strategy's thresholds.

#include <array>
#include <string>

#include <Eigen/Core>

#include "nomo/core/error.h"
#include "nomo/core/game_state.h"

namespace nomo::strategy {

struct PlayerSlot {
  int robot_type = 0;
  Eigen::Vector2d home_m = Eigen::Vector2d::Zero();     // team frame, ball at the centre
  Eigen::Vector2d kickoff_m = Eigen::Vector2d::Zero();  // beam target before kick-offs
};

struct TeamConfig {
  std::string name = "NomoFC";
  std::array<PlayerSlot, kMaxUniformNumber + 1> players{};  // index = uniform number (0 unused)
  double shift_x = 0.55, shift_y = 0.35;
  double min_x_m = -13.0;
  double penalty_area_margin_m = 0.3;
  double kick_range_m = 4.5;
  double goalie_clear_distance_m = 2.5;
  double set_piece_distance_m = 2.2;
  int kickoff_taker = 10;  // beamed next to the ball, takes our kick-offs with one kick
  double taker_behind_ball_m = 0.5;  // the taker's beam spot, this far behind the ball
  // After its kick-off kick the taker leaves the ball alone (the rules forbid a second touch before
  // another player's) for this long, or until another player has been within hands_off_release_m of it.
  double taker_hands_off_s = 20.0;
  double hands_off_release_m = 0.4;
  double rebeam_interval_s = 2.0;  // while beaming is allowed, beam again this often (a knocked-over robot keeps its spot)
};

// Every uniform number 1-11 must appear exactly once.
Result<TeamConfig> LoadTeamConfig(const std::string& file);

}  // namespace nomo::strategy
