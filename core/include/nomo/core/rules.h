#pragma once
// The soccer rules, loaded from config/rules.toml (defaults = rcssserver3d's): the embedded
// simulator's referee and the 2D field's play by the same file.

#include <string>

#include "nomo/core/error.h"

namespace nomo {

struct Rules {
  double half_time_s = 300.0;
  double goal_pause_s = 3.0;
  double kick_in_pause_s = 1.0;
  double drop_ball_time_s = 15.0;
  double free_kick_distance_m = 2.0;
  double free_kick_move_dist_m = 2.5;
  double kick_repel_dist_m = 0.5;
  double agent_radius_m = 0.4;
  int max_players_per_team = 11;

  double ball_radius_m = 0.042;
  double out_margin_m = 0.043;
  double corner_y_m = 5.483;
  double goal_kick_x_m = 14.0;

  double goal_box_centre_x_m = 15.3;
  double goal_box_depth_m = 0.516;
  double goal_box_width_m = 2.016;
  double goal_box_height_m = 0.8;

  double init_x_m = -14.2;
  double init_y_m = 9.2;
  double init_step_y_m = 1.2;

  double beam_noise_xy_m = 0.05;
  double beam_noise_angle_deg = 10.0;

  double not_standing_height_m = 0.25;
  double not_standing_max_time_s = 30.0;
  double not_standing_max_time_goalie_s = 60.0;
  double ground_height_m = 0.15;
  double ground_max_time_s = 15.0;
  double ground_max_time_goalie_s = 30.0;
  double standing_reset_time_s = 0.5;
  int max_players_in_own_area = 3;
  int max_touch_group_size = 2;
  double self_collision_tolerance_m = 0.04;
  double self_collision_freeze_s = 1.0;
  double self_collision_thaw_s = 2.0;
  double foul_hold_time_s = 0.5;       // a removed player is held lifted this long, then moved outside
  double recently_moved_time_s = 1.0;  // a player moved by the referee is not judged for charging

  bool charging = true;  // UseCharging
  double charging_min_speed_m_s = 0.4;
  double charging_min_ball_speed_angle_deg = 30.0;
  double charging_min_delta_dist_m = 0.05;
  double charging_min_delta_angle_deg = 15.0;
  double charging_immunity_time_s = 1.0;
  double charging_collision_min_time_s = 0.2;
  double charging_max_ball_rules_dist_m = 1.0;
  double charging_min_coll_ball_dist_m = 0.1;
  double charging_min_collision_speed_m_s = 0.2;

  double pass_mode_max_ball_speed_m_s = 0.05;
  double pass_mode_max_ball_dist_m = 0.5;
  double pass_mode_min_opp_ball_dist_m = 1.0;
  double pass_mode_duration_s = 4.0;
  double pass_mode_score_wait_time_s = 10.0;
  double pass_mode_retry_wait_time_s = 3.0;

  int max_robots_of_one_type = 7;
  int max_robots_in_two_types = 9;
  int min_robot_types = 3;

  int message_max_chars = 20;
  double audio_cut_distance_m = 50.0;
};

Result<Rules> LoadRules(const std::string& file);

}  // namespace nomo

namespace nomo::sim {
using nomo::LoadRules;
using nomo::Rules;
}  // namespace nomo::sim
