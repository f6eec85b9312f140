#include "nomo/strategy/team_config.h"

#include "nomo/core/config.h"

namespace nomo::strategy {

Result<TeamConfig> LoadTeamConfig(const std::string& file) {
  auto doc = ConfigDocument::Load(file);
  if (!doc) return doc.error();
  TeamConfig c;
  ConfigTable root = (*doc)->Root();
  c.name = root.String("name", c.name);
  if (auto st = root.OptionalString("strategy_kind")) {
    if (*st != "play" && *st != "simple" && *st != "chase") root.Fail("strategy_kind", "strategy_kind must be play, simple or chase, not \"" + *st + "\"");
    c.strategy = *st;
  }
  ConfigTable shift = root.Table("shift");
  c.shift_x = shift.Double("shift_x", 0.0, 1.0, c.shift_x);
  c.shift_y = shift.Double("shift_y", 0.0, 1.0, c.shift_y);
  c.min_x_m = shift.Double("min_x", -15.0, 15.0, c.min_x_m);
  c.penalty_area_margin_m = shift.Double("penalty_area_margin_m", 0.0, 5.0, c.penalty_area_margin_m);
  ConfigTable s = root.Table("strategy");
  c.kick_range_m = s.Double("kick_range_m", 0.0, 30.0, c.kick_range_m);
  c.goalie_clear_distance_m = s.Double("goalie_clear_distance_m", 0.0, 30.0, c.goalie_clear_distance_m);
  c.set_piece_distance_m = s.Double("set_piece_distance_m", 0.0, 10.0, c.set_piece_distance_m);
  c.kickoff_taker = static_cast<int>(s.Int("kickoff_taker", 2, kMaxUniformNumber, c.kickoff_taker));  // a field player
  c.kickoff_kick_target_m = s.Vector2("kickoff_kick_target_m", -15.0, 15.0);
  c.kickoff_max_x_m = s.Double("kickoff_max_x_m", -15.0, 0.0, c.kickoff_max_x_m);
  c.touch_line_margin_m = s.Double("touch_line_margin_m", 0.0, 5.0, c.touch_line_margin_m);
  c.taker_behind_ball_m = s.Double("taker_behind_ball_m", 0.1, 2.0, c.taker_behind_ball_m);
  c.kickoff_beam_max_x_m = s.Double("kickoff_beam_max_x_m", -15.0, -0.4, c.kickoff_beam_max_x_m);
  c.taker_hands_off_s = s.Double("taker_hands_off_s", 0.0, 300.0, c.taker_hands_off_s);
  c.hands_off_release_m = s.Double("hands_off_release_m", 0.0, 5.0, c.hands_off_release_m);
  c.hands_off_seen_max_age_s = s.Double("hands_off_seen_max_age_s", 0.0, 10.0, c.hands_off_seen_max_age_s);
  c.rebeam_interval_s = s.Double("rebeam_interval_s", 0.1, 60.0, c.rebeam_interval_s);
  c.chase_fallen_penalty_s = s.Double("chase_fallen_penalty_s", 0.0, 60.0, c.chase_fallen_penalty_s);
  c.teammate_max_age_s = s.Double("teammate_max_age_s", 0.0, 60.0, c.teammate_max_age_s);
  c.chase_tie_break_s_per_unum = s.Double("chase_tie_break_s_per_unum", 0.0, 1.0, c.chase_tie_break_s_per_unum);
  c.chase_hysteresis_s = s.Double("chase_hysteresis_s", 0.0, 10.0, c.chase_hysteresis_s);
  c.aim_follow_fraction = s.Double("aim_follow_fraction", 0.0, 1.0, c.aim_follow_fraction);
  c.aim_max_fraction = s.Double("aim_max_fraction", 0.0, 0.5, c.aim_max_fraction);
  c.goalie_line_offset_m = s.Double("goalie_line_offset_m", 0.0, 5.0, c.goalie_line_offset_m);
  c.goalie_follow_fraction = s.Double("goalie_follow_fraction", 0.0, 1.0, c.goalie_follow_fraction);
  c.goalie_max_fraction = s.Double("goalie_max_fraction", 0.0, 0.5, c.goalie_max_fraction);
  c.goalie_clear_y_m = s.Double("goalie_clear_y_m", 0.0, 10.0, c.goalie_clear_y_m);
  ConfigTable pm = root.Table("pass_mode");
  c.pass_mode = pm.Bool("enabled", c.pass_mode);
  c.pass_mode_max_ball_x_m = pm.Double("max_ball_x_m", -15.0, 15.0, c.pass_mode_max_ball_x_m);
  c.pass_mode_pressure_m = pm.Double("pressure_m", 0.0, 20.0, c.pass_mode_pressure_m);
  c.pass_mode_ball_reach_m = pm.Double("ball_reach_m", 0.0, 2.0, c.pass_mode_ball_reach_m);
  c.pass_mode_ball_speed_m_s = pm.Double("ball_speed_m_s", 0.0, 5.0, c.pass_mode_ball_speed_m_s);
  c.pass_mode_min_opponent_m = pm.Double("min_opponent_m", 0.0, 5.0, c.pass_mode_min_opponent_m);
  ConfigTable tp = root.Table("team_play");
  TeamPlayConfig& k = c.play;
  k.possession_margin_s = tp.Double("possession_margin_s", 0.0, 30.0, k.possession_margin_s);
  k.support_role_weight = tp.Double("support_role_weight", 0.1, 100.0, k.support_role_weight);
  k.assignment_hysteresis_s = tp.Double("assignment_hysteresis_s", 0.0, 60.0, k.assignment_hysteresis_s);
  k.fallen_penalty_s = tp.Double("fallen_penalty_s", 0.0, 60.0, k.fallen_penalty_s);
  k.stale_penalty_per_s = tp.Double("stale_penalty_per_s", 0.0, 10.0, k.stale_penalty_per_s);
  k.ball_hysteresis_s = tp.Double("ball_hysteresis_s", 0.0, 30.0, k.ball_hysteresis_s);
  k.plan_max_age_s = tp.Double("plan_max_age_s", 0.0, 10.0, k.plan_max_age_s);
  k.claim_max_age_s = tp.Double("claim_max_age_s", 0.0, 10.0, k.claim_max_age_s);
  k.support_behind_m = tp.Double("support_behind_m", -10.0, 10.0, k.support_behind_m);
  k.support_side_m = tp.Double("support_side_m", 0.0, 10.0, k.support_side_m);
  k.lurk_ahead_m = tp.Double("lurk_ahead_m", 0.0, 10.0, k.lurk_ahead_m);
  k.lurk_side_m = tp.Double("lurk_side_m", 0.0, 10.0, k.lurk_side_m);
  k.markers = static_cast<int>(tp.Int("markers", 0, 8, k.markers));
  k.marker_gap_m = tp.Double("marker_gap_m", 0.0, 5.0, k.marker_gap_m);
  k.mark_max_x_m = tp.Double("mark_max_x_m", -15.0, 15.0, k.mark_max_x_m);
  k.yield_at_ball_m = tp.Double("yield_at_ball_m", 0.0, 5.0, k.yield_at_ball_m);
  k.yield_margin_m = tp.Double("yield_margin_m", 0.0, 5.0, k.yield_margin_m);
  k.yield_max_age_s = tp.Double("yield_max_age_s", 0.0, 10.0, k.yield_max_age_s);
  k.goalie_out_m = tp.Double("goalie_out_m", 0.0, 5.0, k.goalie_out_m);
  ConfigTable bd = root.Table("ball_decision");
  BallDecisionConfig& b = c.ball;
  b.shot_points = static_cast<int>(bd.Int("shot_points", 1, 15, b.shot_points));
  b.shot_post_margin_m = bd.Double("shot_post_margin_m", 0.0, 1.0, b.shot_post_margin_m);
  b.dribble_directions = static_cast<int>(bd.Int("dribble_directions", 1, 31, b.dribble_directions));
  b.dribble_spread_rad = bd.Double("dribble_spread_deg", 0.0, 180.0, b.dribble_spread_rad * 180.0 / 3.14159265358979323846) * 3.14159265358979323846 / 180.0;
  b.dribble_horizon_s = bd.Double("dribble_horizon_s", 0.1, 30.0, b.dribble_horizon_s);
  b.dribble_speed_fraction = bd.Double("dribble_speed_fraction", 0.05, 1.0, b.dribble_speed_fraction);
  b.lead_m = bd.Double("lead_m", 0.0, 5.0, b.lead_m);
  b.chain_discount = bd.Double("chain_discount", 0.0, 1.0, b.chain_discount);
  b.clear_max_x_m = bd.Double("clear_max_x_m", -15.0, 15.0, b.clear_max_x_m);
  b.kick_setup_s = bd.Double("kick_setup_s", 0.0, 60.0, b.kick_setup_s);
  b.kick_safety_s = bd.Double("kick_safety_s", 0.0, 30.0, b.kick_safety_s);
  b.rollout_horizon_s = bd.Double("rollout_horizon_s", 0.5, 60.0, b.rollout_horizon_s);
  b.value_length_m = bd.Double("value_length_m", 0.5, 100.0, b.value_length_m);
  b.danger_length_m = bd.Double("danger_length_m", 0.5, 100.0, b.danger_length_m);
  b.touch_line_margin_m = bd.Double("touch_line_margin_m", 0.0, 5.0, b.touch_line_margin_m);
  b.pressure_time_s = bd.Double("pressure_time_s", 0.05, 30.0, b.pressure_time_s);
  b.keep_bonus = bd.Double("keep_bonus", 0.0, 10.0, b.keep_bonus);
  b.keep_within_rad = bd.Double("keep_within_deg", 0.0, 180.0, b.keep_within_rad * 180.0 / 3.14159265358979323846) * 3.14159265358979323846 / 180.0;
  b.reposition_per_rad = bd.Double("reposition_per_rad", 0.0, 10.0, b.reposition_per_rad);
  std::array<bool, kMaxUniformNumber + 1> seen{};
  for (ConfigTable p : root.TableArray("player")) {
    const int unum = static_cast<int>(p.Int("unum", 1, kMaxUniformNumber, 1));
    if (seen[static_cast<std::size_t>(unum)]) p.Fail("unum", "uniform number " + std::to_string(unum) + " appears twice");
    seen[static_cast<std::size_t>(unum)] = true;
    PlayerSlot& slot = c.players[static_cast<std::size_t>(unum)];
    slot.robot_type = static_cast<int>(p.Int("type", 0, 4, 0));
    slot.home_m = p.Vector2("home", -15.0, 15.0);
    slot.kickoff_m = p.Vector2("kickoff", -15.0, 15.0);
    if (slot.kickoff_m.x() > 0.0) p.Fail("kickoff", "a kick-off position must be in the own half (x <= 0)");
  }
  for (int u = 1; u <= kMaxUniformNumber; ++u) {
    if (!seen[static_cast<std::size_t>(u)]) root.Fail("player", "no [[player]] with unum = " + std::to_string(u));
  }
  if (auto st = (*doc)->Finish(); !st) return st.error();
  return c;
}

}  // namespace nomo::strategy
