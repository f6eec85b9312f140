#include "nomo/strategy/decision.h"

#include <algorithm>
#include <cmath>

#include "nomo/core/angles.h"
#include "intents.h"

namespace nomo::strategy {

namespace {

using detail::AwayFromBall;
using detail::GoTo;
using detail::HeadingTo;
using detail::WithBall;

bool Mine(PlayMode left_mode, PlayMode right_mode, PlayMode mode, Side side) {
  return mode == (side == Side::kLeft ? left_mode : right_mode);
}

// Whether we are the team-mate who reaches the ball first, from what we see of the others.
bool FirstToBall(const WorldState& w, const DecisionContext& c, bool include_goalie) {
  const Eigen::Vector2d ball = w.ball.position_in_team_m;
  const double my_time = TimeToReach(w.self.pose_in_team, ball, c.limits.max_forward_m_s, c.limits.max_turn_rad_s) +
                         (w.self.fallen ? c.team.chase_fallen_penalty_s : 0.0);
  for (const PlayerState& p : w.teammates) {
    if (p.age_s > c.team.teammate_max_age_s || p.fallen) continue;
    if (!include_goalie && p.unum == kGoalieUniformNumber) continue;
    const Pose2 pose(p.position_in_team_m, p.heading_in_team_rad.value_or(HeadingTo(p.position_in_team_m, ball)));
    const double t = TimeToReach(pose, ball, c.limits.max_forward_m_s, c.limits.max_turn_rad_s) + c.team.chase_tie_break_s_per_unum * p.unum;
    // Hysteresis: only someone clearly faster takes the ball over.
    if (t < my_time + c.team.chase_tie_break_s_per_unum * w.unum - c.team.chase_hysteresis_s) return false;
  }
  return true;
}

// Pass mode pays for a kick from our own end with an opponent closing in: it is kept off the ball
// while we kick, and the 10 s without scoring that follows costs nothing so far from their goal.
bool WantsPassMode(const WorldState& w, const DecisionContext& c) {
  if (!c.team.pass_mode || w.game.play_mode != PlayMode::kPlayOn || !w.ball.known) return false;
  const Eigen::Vector2d ball = w.ball.position_in_team_m;
  if (ball.x() > c.team.pass_mode_max_ball_x_m || w.ball.velocity_in_team_m_s.norm() > c.team.pass_mode_ball_speed_m_s) return false;
  if ((ball - w.self.pose_in_team.translation()).norm() > c.team.pass_mode_ball_reach_m) return false;
  bool pressed = false;
  for (const PlayerState& o : w.opponents) {
    if (o.age_s > c.team.teammate_max_age_s) continue;
    const double d = (o.position_in_team_m - ball).norm();
    if (d < c.team.pass_mode_min_opponent_m) return false;  // too late: the referee refuses
    pressed |= d < c.team.pass_mode_pressure_m;
  }
  return pressed;
}

Intent WithPassMode(Intent i, const WorldState& w, const DecisionContext& c) {
  i.request_pass_mode = i.kind == Intent::Kind::kKick && WantsPassMode(w, c);
  return i;
}

Intent AttackBall(const WorldState& w, const DecisionContext& c) {
  const Eigen::Vector2d ball = w.ball.position_in_team_m;
  const Eigen::Vector2d goal(c.field.HalfLength(), 0.0);
  // Aim inside the posts, towards the side the ball is on.
  const double aim_max = c.field.goal_width_m * c.team.aim_max_fraction;
  const Eigen::Vector2d aim(goal.x(), std::clamp(ball.y() * c.team.aim_follow_fraction, -aim_max, aim_max));
  if ((aim - ball).norm() < c.team.kick_range_m) return WithBall(Intent::Kind::kKick, aim);
  return WithBall(Intent::Kind::kDribble, aim);
}

Intent Goalie(const WorldState& w, const DecisionContext& c) {
  const Eigen::Vector2d ball = w.ball.position_in_team_m;
  const Eigen::Vector2d goal(-c.field.HalfLength(), 0.0);
  const bool in_area = ball.x() < -c.field.HalfLength() + c.field.penalty_length_m &&
                       std::abs(ball.y()) < c.field.PenaltyAreaHalfWidth();
  const double dist = (ball - w.self.pose_in_team.translation()).norm();
  if (w.ball.known && in_area && dist < c.team.goalie_clear_distance_m && w.game.play_mode == PlayMode::kPlayOn) {
    // Clear: away from the goal, towards the touch line on the ball's side.
    return WithPassMode(WithBall(Intent::Kind::kKick, Eigen::Vector2d(0.0, ball.y() >= 0 ? c.team.goalie_clear_y_m : -c.team.goalie_clear_y_m)), w, c);
  }
  const double y_max = c.field.goal_width_m * c.team.goalie_max_fraction;
  const double y = std::clamp(ball.y() * c.team.goalie_follow_fraction, -y_max, y_max);
  const Eigen::Vector2d spot(goal.x() + c.team.goalie_line_offset_m, y);
  return GoTo(spot, HeadingTo(spot, ball));
}

}  // namespace

bool IsOurKickOff(PlayMode mode, Side side) { return Mine(PlayMode::kKickOffLeft, PlayMode::kKickOffRight, mode, side); }

bool IsOurSetPiece(PlayMode mode, Side side) {
  return Mine(PlayMode::kKickInLeft, PlayMode::kKickInRight, mode, side) ||
         Mine(PlayMode::kCornerKickLeft, PlayMode::kCornerKickRight, mode, side) ||
         Mine(PlayMode::kGoalKickLeft, PlayMode::kGoalKickRight, mode, side) ||
         Mine(PlayMode::kFreeKickLeft, PlayMode::kFreeKickRight, mode, side) ||
         Mine(PlayMode::kDirectFreeKickLeft, PlayMode::kDirectFreeKickRight, mode, side);
}

bool IsTheirSetPiece(PlayMode mode, Side side) {
  const Side them = Opponent(side);
  // Their pass mode too: the referee keeps us 1 m off the ball while it lasts.
  return IsOurSetPiece(mode, them) || IsOurKickOff(mode, them) || Mine(PlayMode::kPassLeft, PlayMode::kPassRight, mode, them);
}

bool BeamAllowed(PlayMode mode) {
  return mode == PlayMode::kBeforeKickOff || mode == PlayMode::kGoalLeft || mode == PlayMode::kGoalRight;
}

double TimeToReach(const Pose2& pose, const Eigen::Vector2d& point, double speed, double turn_rate) {
  const Eigen::Vector2d d = point - pose.translation();
  const double turn = d.norm() > 0.3 ? std::abs(AngleDifference(std::atan2(d.y(), d.x()), pose.heading())) : 0.0;
  return d.norm() / std::max(speed, 0.05) + turn / std::max(turn_rate, 0.1);
}

Pose2 KickOffPose(const TeamConfig& team, int unum) {
  const int u = std::clamp(unum, 1, kMaxUniformNumber);
  return Pose2(team.players[static_cast<std::size_t>(u)].kickoff_m, 0.0);
}

Eigen::Vector2d FormationSpot(const TeamConfig& team, const FieldGeometry& field, int unum, const Eigen::Vector2d& ball) {
  const int u = std::clamp(unum, 1, kMaxUniformNumber);
  const Eigen::Vector2d home = team.players[static_cast<std::size_t>(u)].home_m;
  Eigen::Vector2d spot(home.x() + team.shift_x * ball.x(), home.y() + team.shift_y * ball.y());
  spot.x() = std::clamp(spot.x(), team.min_x_m, field.HalfLength() - field.penalty_length_m - team.penalty_area_margin_m);
  spot.y() = std::clamp(spot.y(), -field.HalfWidth() + team.touch_line_margin_m, field.HalfWidth() - team.touch_line_margin_m);
  // Out of the own penalty area: only the goalie and the player at the ball belong there.
  const double area_x = -field.HalfLength() + field.penalty_length_m + team.penalty_area_margin_m;
  const double area_y = field.PenaltyAreaHalfWidth() + team.penalty_area_margin_m;
  if (spot.x() < area_x && std::abs(spot.y()) < area_y) spot.x() = area_x;
  return spot;
}

Intent Decide(const WorldState& w, const DecisionContext& c) {
  const PlayMode mode = w.game.play_mode;
  const Eigen::Vector2d ball = w.ball.known ? w.ball.position_in_team_m : Eigen::Vector2d::Zero();
  const Eigen::Vector2d me = w.self.pose_in_team.translation();
  if (mode == PlayMode::kGameOver || BeamAllowed(mode)) {
    Intent i;
    i.kind = Intent::Kind::kStand;
    return i;
  }
  if (w.self.lost || !w.ball.known) {
    Intent i;  // stand, scan for landmarks and the ball
    i.kind = Intent::Kind::kStand;
    i.watch_ball = false;
    return i;
  }

  if (c.kind == StrategyKind::kChase) {
    if (IsTheirSetPiece(mode, w.side)) return GoTo(AwayFromBall(me, ball, c.team.set_piece_distance_m), HeadingTo(me, ball));
    return WithBall(Intent::Kind::kDribble, Eigen::Vector2d(c.field.HalfLength(), 0.0));
  }

  const bool goalie = w.unum == kGoalieUniformNumber;
  if (IsOurKickOff(mode, w.side)) {
    // One touch by the taker (it may not touch the ball again before someone else has): a kick forward.
    if (w.unum == c.team.kickoff_taker) return WithBall(Intent::Kind::kKick, c.team.kickoff_kick_target_m);
    const Eigen::Vector2d spot = FormationSpot(c.team, c.field, w.unum, Eigen::Vector2d::Zero());
    return goalie ? Goalie(w, c) : GoTo(Eigen::Vector2d(std::min(spot.x(), c.team.kickoff_max_x_m), spot.y()), HeadingTo(spot, ball));
  }
  if (IsTheirSetPiece(mode, w.side)) {
    if (goalie) return Goalie(w, c);
    Eigen::Vector2d spot = AwayFromBall(FormationSpot(c.team, c.field, w.unum, ball), ball, c.team.set_piece_distance_m);
    if (IsOurKickOff(mode, Opponent(w.side))) spot.x() = std::min(spot.x(), c.team.kickoff_max_x_m);
    return GoTo(spot, HeadingTo(spot, ball));
  }
  if (goalie) return Goalie(w, c);
  if (FirstToBall(w, c, false)) return AttackBall(w, c);
  const Eigen::Vector2d spot = FormationSpot(c.team, c.field, w.unum, ball);
  return GoTo(spot, HeadingTo(spot, ball));
}

}  // namespace nomo::strategy
