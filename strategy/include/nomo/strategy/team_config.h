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

// The team strategy's thresholds (strategy/team_play.h), the [team_play] table.
struct TeamPlayConfig {
  // Possession: we attack while our first player to the ball is there no later than theirs plus
  // this (a side changes only when the other is this much faster).
  double possession_margin_s = 0.5;
  // The SCRAM assignment's costs are times to reach (s); the supporter's weighs this much more.
  double support_role_weight = 1.5;
  double assignment_hysteresis_s = 0.8;
  // A coach's plan (over the bus) is followed while it is at most this old (simulation time); the
  // player decides for itself otherwise.
  double plan_max_age_s = 0.3;
  double fallen_penalty_s = 5.0;
  double stale_penalty_per_s = 0.0;
  double ball_hysteresis_s = 0.8;  // who played the ball last keeps it unless another is this much sooner
  double claim_max_age_s = 0.5;  // a team-mate's "I play the ball" counts this long (each speaks every 0.44 s)  // a team-mate's time to the ball counts this much more per second of its belief's age
  // The supporter stands this far from the ball, behind it (towards our goal) and to the side with
  // more room.
  double support_behind_m = 1.5;
  double support_side_m = 1.8;
  // In play, one more waits ahead of the ball (towards their goal) and to the side, for a ball that
  // comes out of a scramble (0: none).
  double lurk_ahead_m = 2.0;
  double lurk_side_m = 1.2;
  // Markers (when they have the ball): this many, each between its opponent and our goal, this far
  // from it; only opponents in our half are marked.
  int markers = 2;
  double marker_gap_m = 0.8;
  double mark_max_x_m = 0.0;
  // A ball player that sees a team-mate (seen or heard within yield_max_age_s) within yield_at_ball_m
  // of the ball and yield_margin_m nearer to it than itself leaves the ball to it.
  double yield_at_ball_m = 0.6;
  double yield_margin_m = 0.3;
  double yield_max_age_s = 0.5;
  // The goalie: on the line from the goal centre to the ball, this far out.
  double goalie_out_m = 0.8;
};
// What the player at the ball weighs (strategy/ball_decision.h), the [ball_decision] table.
struct BallDecisionConfig {
  int shot_points = 3;                 // across the goal mouth, inside the posts
  double shot_post_margin_m = 0.25;    // that far inside the posts
  int dribble_directions = 7;          // spread over dribble_spread_rad either side of the goal's direction
  double dribble_spread_rad = 1.4;
  double dribble_horizon_s = 3.0;      // a dribble is judged where it takes the ball in this long
  double dribble_speed_fraction = 0.7; // of the type's top speed
  double lead_m = 1.0;                 // a led pass aims this far ahead of the receiver, towards their goal
  double chain_discount = 0.9;         // a pass is worth at least this times the receiver's shot from where it ends
  double clear_max_x_m = -5.0;         // clearances are candidates with the ball behind this x
  double kick_setup_s = 0.0;           // 0: the type's measured line-up time
  double kick_safety_s = 1.0;          // an opponent this much later than the kick is off still counts as a threat
  double rollout_horizon_s = 8.0;
  double value_length_m = 15.0;        // the attack value falls off with the distance to their goal over this
  double danger_length_m = 5.0;        // the danger of losing it near our goal, over this
  double touch_line_margin_m = 0.6;    // a dribble ending closer to a line than this is as good as out
  double pressure_time_s = 1.5;        // an opponent this close (in time) to where a dribble goes is a risk
  // The last choice is kept unless another is better by keep_bonus (the same kind, aimed within
  // keep_within_rad of it).
  double keep_bonus = 0.02;
  double keep_within_rad = 0.35;
  // A dribble away from where the player stands costs the walk around the ball: this much value per
  // radian between its approach and the dribble's direction.
  double reposition_per_rad = 0.02;
};

struct TeamConfig {
  std::string name = "NomoFC";
  // The strategy the team plays when no one says otherwise (nomo-agent's --strategy, the tactics
  // lab's built-in names): play | simple | chase.
  std::string strategy = "play";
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
  double taker_behind_ball_m = 0.5;  // the taker's beam spot, this far behind the ball ...
  double kickoff_beam_max_x_m = -0.55;  // ... and no nearer the halfway line (a robot reaching over it is pushed back to -2.5)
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
  TeamPlayConfig play;
  BallDecisionConfig ball;
};

// Every uniform number 1-11 must appear exactly once.
Result<TeamConfig> LoadTeamConfig(const std::string& file);

}  // namespace nomo::strategy
