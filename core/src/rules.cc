#include "nomo/core/rules.h"

#include "nomo/core/config.h"

namespace nomo {

Result<Rules> LoadRules(const std::string& file) {
  auto doc = ConfigDocument::Load(file);
  if (!doc) return doc.error();
  ConfigTable root = (*doc)->Root();
  Rules r;
  ConfigTable game = root.Table("game");
  r.half_time_s = game.Double("half_time_s", 1.0, 36000.0, r.half_time_s);
  r.goal_pause_s = game.Double("goal_pause_s", 0.0, 60.0, r.goal_pause_s);
  r.kick_in_pause_s = game.Double("kick_in_pause_s", 0.0, 60.0, r.kick_in_pause_s);
  r.drop_ball_time_s = game.Double("drop_ball_time_s", 0.1, 600.0, r.drop_ball_time_s);
  r.free_kick_distance_m = game.Double("free_kick_distance_m", 0.0, 20.0, r.free_kick_distance_m);
  r.free_kick_move_dist_m = game.Double("free_kick_move_dist_m", 0.0, 20.0, r.free_kick_move_dist_m);
  r.kick_repel_dist_m = game.Double("kick_repel_dist_m", 0.0, 5.0, r.kick_repel_dist_m);
  r.agent_radius_m = game.Double("agent_radius_m", 0.05, 2.0, r.agent_radius_m);
  r.max_players_per_team = static_cast<int>(game.Int("max_players_per_team", 1, 11, r.max_players_per_team));
  ConfigTable ball = root.Table("ball");
  r.ball_radius_m = ball.Double("radius_m", 0.01, 1.0, r.ball_radius_m);
  r.out_margin_m = ball.Double("out_margin_m", 0.0, 1.0, r.out_margin_m);
  r.corner_y_m = ball.Double("corner_y_m", 0.0, 50.0, r.corner_y_m);
  r.goal_kick_x_m = ball.Double("goal_kick_x_m", 0.0, 100.0, r.goal_kick_x_m);
  ConfigTable box = root.Table("goal_box");
  r.goal_box_centre_x_m = box.Double("centre_x_m", 0.0, 100.0, r.goal_box_centre_x_m);
  r.goal_box_depth_m = box.Double("depth_m", 0.01, 10.0, r.goal_box_depth_m);
  r.goal_box_width_m = box.Double("width_m", 0.01, 20.0, r.goal_box_width_m);
  r.goal_box_height_m = box.Double("height_m", 0.01, 10.0, r.goal_box_height_m);
  ConfigTable init = root.Table("init");
  r.init_x_m = init.Double("x_m", -100.0, 100.0, r.init_x_m);
  r.init_y_m = init.Double("y_m", -100.0, 100.0, r.init_y_m);
  r.init_step_y_m = init.Double("step_y_m", -10.0, 10.0, r.init_step_y_m);
  ConfigTable beam = root.Table("beam");
  r.beam_noise_xy_m = beam.Double("noise_xy_m", 0.0, 5.0, r.beam_noise_xy_m);
  r.beam_noise_angle_deg = beam.Double("noise_angle_deg", 0.0, 180.0, r.beam_noise_angle_deg);
  ConfigTable fouls = root.Table("fouls");
  r.not_standing_height_m = fouls.Double("not_standing_height_m", 0.0, 2.0, r.not_standing_height_m);
  r.not_standing_max_time_s = fouls.Double("not_standing_max_time_s", 0.0, 3600.0, r.not_standing_max_time_s);
  r.not_standing_max_time_goalie_s = fouls.Double("not_standing_max_time_goalie_s", 0.0, 3600.0, r.not_standing_max_time_goalie_s);
  r.ground_height_m = fouls.Double("ground_height_m", 0.0, 2.0, r.ground_height_m);
  r.ground_max_time_s = fouls.Double("ground_max_time_s", 0.0, 3600.0, r.ground_max_time_s);
  r.ground_max_time_goalie_s = fouls.Double("ground_max_time_goalie_s", 0.0, 3600.0, r.ground_max_time_goalie_s);
  r.standing_reset_time_s = fouls.Double("standing_reset_time_s", 0.0, 60.0, r.standing_reset_time_s);
  r.max_players_in_own_area = static_cast<int>(fouls.Int("max_players_in_own_area", 1, 11, r.max_players_in_own_area));
  r.max_touch_group_size = static_cast<int>(fouls.Int("max_touch_group_size", 1, 22, r.max_touch_group_size));
  r.self_collision_tolerance_m = fouls.Double("self_collision_tolerance_m", 0.0, 1.0, r.self_collision_tolerance_m);
  r.self_collision_freeze_s = fouls.Double("self_collision_freeze_s", 0.0, 60.0, r.self_collision_freeze_s);
  r.self_collision_thaw_s = fouls.Double("self_collision_thaw_s", 0.0, 60.0, r.self_collision_thaw_s);
  r.foul_hold_time_s = fouls.Double("foul_hold_time_s", 0.0, 60.0, r.foul_hold_time_s);
  r.recently_moved_time_s = fouls.Double("recently_moved_time_s", 0.0, 60.0, r.recently_moved_time_s);
  ConfigTable charging = root.Table("charging");
  r.charging = charging.Bool("enabled", r.charging);
  r.charging_min_speed_m_s = charging.Double("min_speed_m_s", 0.0, 10.0, r.charging_min_speed_m_s);
  r.charging_min_ball_speed_angle_deg = charging.Double("min_ball_speed_angle_deg", 0.0, 180.0, r.charging_min_ball_speed_angle_deg);
  r.charging_min_delta_dist_m = charging.Double("min_delta_dist_m", 0.0, 10.0, r.charging_min_delta_dist_m);
  r.charging_min_delta_angle_deg = charging.Double("min_delta_angle_deg", 0.0, 180.0, r.charging_min_delta_angle_deg);
  r.charging_immunity_time_s = charging.Double("immunity_time_s", 0.0, 60.0, r.charging_immunity_time_s);
  r.charging_collision_min_time_s = charging.Double("collision_min_time_s", 0.0, 60.0, r.charging_collision_min_time_s);
  r.charging_max_ball_rules_dist_m = charging.Double("max_ball_rules_dist_m", 0.0, 100.0, r.charging_max_ball_rules_dist_m);
  r.charging_min_coll_ball_dist_m = charging.Double("min_coll_ball_dist_m", 0.0, 10.0, r.charging_min_coll_ball_dist_m);
  r.charging_min_collision_speed_m_s = charging.Double("min_collision_speed_m_s", 0.0, 10.0, r.charging_min_collision_speed_m_s);
  ConfigTable pass = root.Table("pass_mode");
  r.pass_mode_max_ball_speed_m_s = pass.Double("max_ball_speed_m_s", 0.0, 10.0, r.pass_mode_max_ball_speed_m_s);
  r.pass_mode_max_ball_dist_m = pass.Double("max_ball_dist_m", 0.0, 10.0, r.pass_mode_max_ball_dist_m);
  r.pass_mode_min_opp_ball_dist_m = pass.Double("min_opp_ball_dist_m", 0.0, 10.0, r.pass_mode_min_opp_ball_dist_m);
  r.pass_mode_duration_s = pass.Double("duration_s", 0.0, 60.0, r.pass_mode_duration_s);
  r.pass_mode_score_wait_time_s = pass.Double("score_wait_time_s", 0.0, 600.0, r.pass_mode_score_wait_time_s);
  r.pass_mode_retry_wait_time_s = pass.Double("retry_wait_time_s", 0.0, 600.0, r.pass_mode_retry_wait_time_s);
  ConfigTable comp = root.Table("composition");
  r.max_robots_of_one_type = static_cast<int>(comp.Int("max_robots_of_one_type", 1, 11, r.max_robots_of_one_type));
  r.max_robots_in_two_types = static_cast<int>(comp.Int("max_robots_in_two_types", 1, 11, r.max_robots_in_two_types));
  r.min_robot_types = static_cast<int>(comp.Int("min_robot_types", 1, 5, r.min_robot_types));
  ConfigTable hearing = root.Table("hearing");
  r.message_max_chars = static_cast<int>(hearing.Int("message_max_chars", 1, 1000, r.message_max_chars));
  r.audio_cut_distance_m = hearing.Double("audio_cut_distance_m", 0.0, 1000.0, r.audio_cut_distance_m);
  if (auto s = (*doc)->Finish(); !s) return s.error();
  return r;
}

}  // namespace nomo
