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
  Eigen::Vector2d kickoff_kick_target_m{5.0, -1.0};  // where the taker's one kick aims
  double kickoff_max_x_m = -0.3;  // at kick-offs the others hold their spots no further forward than this
  double touch_line_margin_m = 0.5;  // formation spots stay this far inside the touch lines
  double taker_behind_ball_m = 0.5;  // the taker's beam spot, this far behind the ball
  // After its kick-off kick the taker leaves the ball alone (the rules forbid a second touch before
  // another player's) for this long, or until another player has been within hands_off_release_m of it.
  double taker_hands_off_s = 20.0;
  double hands_off_release_m = 0.4;
  double hands_off_seen_max_age_s = 0.5;  // only players seen this recently count for that
  double rebeam_interval_s = 2.0;  // while beaming is allowed, beam again this often (a knocked-over robot keeps its spot)
  // Who goes to the ball: the team-mate with the least time to reach it (TimeToReach, s). A fallen
  // robot counts chase_fallen_penalty_s more; a team-mate's position older than teammate_max_age_s
  // does not count; ties break by chase_tie_break_s_per_unum per uniform number; a team-mate has to be
  // chase_hysteresis_s faster to take the ball over.
  double chase_fallen_penalty_s = 5.0;
  double teammate_max_age_s = 3.0;
  double chase_tie_break_s_per_unum = 0.02;
  double chase_hysteresis_s = 0.3;
  // Attack: aim at ball.y * aim_follow_fraction, within aim_max_fraction of the goal width either side.
  double aim_follow_fraction = 0.3;
  double aim_max_fraction = 0.3;
  // Goalie: stands goalie_line_offset_m in front of its goal line, at ball.y * goalie_follow_fraction
  // within goalie_max_fraction of the goal width; clears towards the touch line to y = +-goalie_clear_y_m.
  double goalie_line_offset_m = 0.6;
  double goalie_follow_fraction = 0.25;
  double goalie_max_fraction = 0.4;
  double goalie_clear_y_m = 6.0;
  // Pass mode: the player about to kick a still ball (at most pass_mode_ball_speed_m_s, within
  // pass_mode_ball_reach_m of its torso) asks for it when an opponent closes in (within
  // pass_mode_pressure_m of the ball, none yet within the rule's 1 m), and only with the ball behind
  // x = pass_mode_max_ball_x_m in the team frame, where giving up 10 s of scoring costs nothing.
  bool pass_mode = true;
  double pass_mode_max_ball_x_m = -4.0;
  double pass_mode_pressure_m = 2.5;
  double pass_mode_ball_reach_m = 0.45;
  double pass_mode_ball_speed_m_s = 0.04;
  double pass_mode_min_opponent_m = 1.05;
};

// Every uniform number 1-11 must appear exactly once.
Result<TeamConfig> LoadTeamConfig(const std::string& file);

}  // namespace nomo::strategy
