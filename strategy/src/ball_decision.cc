#include "nomo/strategy/ball_decision.h"

#include <algorithm>
#include <cmath>

#include "nomo/core/angles.h"
#include "nomo/field2d/rollout.h"

namespace nomo::strategy {
namespace {

// The values of outcomes that are not a position: losing the ball costs kLossValue more than the
// danger where it goes; a ball nobody reaches is worth kLooseBallShare of its position.
constexpr double kLossValue = 0.1;
constexpr double kLooseBallShare = 0.5;
// Clearances aim this far, upfield and kClearSpreadRad to either side.
constexpr double kClearAimM = 5.0;
constexpr double kClearSpreadRad = 0.8;

// The normal distribution's cumulative probability.
double Phi(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

// The world of the decision in the team frame (we are the left team there): the team-mates of their
// types and the opponents, without the kicker (it stands in its kick while the ball rolls).
field2d::State2d TeamFrameState(const WorldState& w, const TeamConfig& team, const field2d::Field2dModel& model, double max_age_s) {
  field2d::State2d s;
  s.time_s = w.server_time_s;
  s.ball.position_m = w.ball.position_in_team_m;
  for (const PlayerState& p : w.teammates) {
    if (p.age_s > max_age_s || p.fallen) continue;
    const int type = p.unum >= 1 && p.unum <= kMaxUniformNumber ? team.players[static_cast<std::size_t>(p.unum)].robot_type : 0;
    const Eigen::Vector2d to_ball = s.ball.position_m - p.position_in_team_m;
    s.robots.push_back({Side::kLeft, p.unum, type, Pose2(p.position_in_team_m, p.heading_in_team_rad.value_or(std::atan2(to_ball.y(), to_ball.x())))});
  }
  for (const PlayerState& p : w.opponents) {
    if (p.age_s > max_age_s) continue;
    const Eigen::Vector2d to_ball = s.ball.position_m - p.position_in_team_m;
    field2d::Robot2d r{Side::kRight, p.unum, 0, Pose2(p.position_in_team_m, p.heading_in_team_rad.value_or(std::atan2(to_ball.y(), to_ball.x())))};
    // A fallen opponent gets up first (type 0's measured get-up: their types are unknown).
    r.fallen_s = p.fallen ? field2d::TypeOf(model, 0).getup_s : 0.0;
    s.robots.push_back(r);
  }
  return s;
}

// Each opponent walks towards the ball for `t` (the time the kick takes to be off), stopping at it.
void AdvanceOpponents(field2d::State2d& s, const field2d::Field2dModel& model, double t) {
  for (field2d::Robot2d& r : s.robots) {
    if (r.side != Side::kRight) continue;
    const field2d::RobotTypeModel& type = field2d::TypeOf(model, r.type);
    const Eigen::Vector2d d = s.ball.position_m - r.pose.translation();
    const double gap = std::max(0.0, d.norm() - type.radius_m - model.ball.radius_m);
    const double walk = std::min(gap, type.max_forward_m_s * std::max(0.0, t - r.fallen_s));
    if (d.norm() > 1e-9) r.pose = Pose2(r.pose.translation() + d.normalized() * walk, std::atan2(d.y(), d.x()));
  }
}

// The earliest an opponent reaches `point`.
double OpponentTime(const field2d::State2d& s, const field2d::Field2dModel& model, const Eigen::Vector2d& point) {
  double best = 1e9;
  for (const field2d::Robot2d& r : s.robots) {
    if (r.side != Side::kRight) continue;
    const field2d::RobotTypeModel& type = field2d::TypeOf(model, r.type);
    best = std::min(best, r.fallen_s + field2d::TimeToReach(r, type, point, type.radius_m + model.ball.radius_m));
  }
  return best;
}

double Danger(const Eigen::Vector2d& p, const FieldGeometry& field, const BallDecisionConfig& c) {
  return std::exp(-(p - Eigen::Vector2d(-field.HalfLength(), 0.0)).norm() / c.danger_length_m);
}

struct Judge {
  const FieldGeometry& field;
  const field2d::Field2dModel& model;
  const BallDecisionConfig& config;

  // The value of a kick's outcome: a goal, the ball out, or the ball to whoever is there first.
  double Outcome(const field2d::State2d& s, const field2d::RolloutResult& r, int* receiver) const {
    if (r.goal_for) return *r.goal_for == Side::kLeft ? 1.0 : -1.0;
    if (r.out) return -kLossValue - Danger(r.ball_end_m, field, config);
    if (r.first_robot && s.robots[static_cast<std::size_t>(*r.first_robot)].side == Side::kLeft) {
      if (receiver) *receiver = s.robots[static_cast<std::size_t>(*r.first_robot)].unum;
      return PositionValue(r.ball_end_m, field, config);
    }
    if (!r.first_robot) return kLooseBallShare * PositionValue(r.ball_end_m, field, config);  // nobody near: a loose ball
    return -kLossValue - Danger(r.ball_end_m, field, config);
  }

  field2d::RolloutResult Kick(const field2d::State2d& s, int type, double direction_rad) const {
    return field2d::Rollout(field, model, s, field2d::KickVelocity(model, type, direction_rad, nullptr), config.rollout_horizon_s);
  }
};

}  // namespace

const char* BallActionName(BallAction::Kind k) {
  switch (k) {
    case BallAction::Kind::kDribble: return "dribble";
    case BallAction::Kind::kShot: return "shot";
    case BallAction::Kind::kPass: return "pass";
    case BallAction::Kind::kClear: return "clear";
  }
  return "?";
}

double PositionValue(const Eigen::Vector2d& p, const FieldGeometry& field, const BallDecisionConfig& c) {
  const Eigen::Vector2d goal(field.HalfLength(), 0.0);
  return std::exp(-(p - goal).norm() / c.value_length_m) - Danger(p, field, c);
}

std::vector<BallAction> ScoreBallActions(const WorldState& w, const FieldGeometry& field, const TeamConfig& team,
                                         const field2d::Field2dModel& model, int robot_type) {
  const BallDecisionConfig& c = team.ball;
  std::vector<BallAction> out;
  const Eigen::Vector2d ball = w.ball.position_in_team_m;
  const field2d::RobotTypeModel& me = field2d::TypeOf(model, robot_type);
  const Judge judge{field, model, c};
  const field2d::State2d now = TeamFrameState(w, team, model, team.teammate_max_age_s);

  // Kicks: only when the kick is off before an opponent is at the ball.
  const double setup_s = c.kick_setup_s > 0.0 ? c.kick_setup_s : me.kick_lineup_s;
  const bool can_kick = me.kick_distance_m > 0.0 && OpponentTime(now, model, ball) > setup_s + c.kick_safety_s;
  if (can_kick) {
    field2d::State2d s = now;
    AdvanceOpponents(s, model, setup_s);
    // The receiver's shot after a pass: its type's kick from where the ball stops, aimed at the goal's
    // centre, with its direction spread, after the ball's roll and the receiver's own line-up.
    const auto ChainShot = [&](const field2d::State2d& before, const field2d::RolloutResult& pass, int receiver_unum) {
      field2d::State2d after = before;
      after.ball.position_m = pass.ball_end_m;
      after.ball.velocity_m_s.setZero();
      int type = 0;
      for (auto it = after.robots.begin(); it != after.robots.end(); ++it) {
        if (it->side == Side::kLeft && it->unum == receiver_unum) {
          type = it->type;
          after.robots.erase(it);  // it kicks: not one of those who reach the ball
          break;
        }
      }
      const field2d::RobotTypeModel& kicker = field2d::TypeOf(model, type);
      AdvanceOpponents(after, model, pass.ball_end_s + (c.kick_setup_s > 0.0 ? c.kick_setup_s : kicker.kick_lineup_s));
      const Eigen::Vector2d from = pass.ball_end_m, goal(field.HalfLength(), 0.0);
      if (OpponentTime(after, model, from) < c.kick_safety_s) return -1.0;  // they are there first
      const double dir = std::atan2(goal.y() - from.y(), goal.x() - from.x());
      const double lo = std::atan2(-field.goal_width_m / 2.0 - from.y(), goal.x() - from.x());
      const double hi = std::atan2(field.goal_width_m / 2.0 - from.y(), goal.x() - from.x());
      const double sd = std::max(kicker.kick_direction_sd_rad, 1e-3);
      const double on_target = Phi((hi - dir) / sd) - Phi((lo - dir) / sd);
      const field2d::RolloutResult shot = judge.Kick(after, type, dir);
      const double v = judge.Outcome(after, shot, nullptr);
      return on_target * v + (1.0 - on_target) * std::min(v, 0.0);
    };
    const auto add_kick = [&](BallAction::Kind kind, const Eigen::Vector2d& aim, double on_target) {
      const Eigen::Vector2d d = aim - ball;
      if (d.norm() < 1e-6) return;
      const double dir = std::atan2(d.y(), d.x());
      int receiver = 0;
      const field2d::RolloutResult r = judge.Kick(s, robot_type, dir);
      double value = judge.Outcome(s, r, &receiver);
      if (kind == BallAction::Kind::kShot) value = on_target * value + (1.0 - on_target) * std::min(value, 0.0);
      // A pass that reaches a team-mate is worth at least the shot it then has (a two-step chain): its
      // kick at the goal's centre from where the ball ends, the opponents closer by then.
      if (kind == BallAction::Kind::kPass && receiver != 0 && !r.goal_for) value = std::max(value, c.chain_discount * ChainShot(s, r, receiver));
      // Safe: a goal, or the ball to one of ours (or to nobody, for a clearance).
      const bool safe = r.goal_for ? *r.goal_for == Side::kLeft : !r.out && (receiver != 0 || (kind == BallAction::Kind::kClear && !r.first_robot));
      out.push_back({kind, aim, receiver, value, safe});
    };
    // Shots across the goal mouth: the chance the measured direction spread keeps it inside the posts.
    const double half = field.goal_width_m / 2.0 - c.shot_post_margin_m;
    const Eigen::Vector2d goal(field.HalfLength(), 0.0);
    const double lo = std::atan2(-field.goal_width_m / 2.0 - ball.y(), goal.x() - ball.x());
    const double hi = std::atan2(field.goal_width_m / 2.0 - ball.y(), goal.x() - ball.x());
    for (int i = 0; i < c.shot_points; ++i) {
      const double y = c.shot_points == 1 ? 0.0 : -half + 2.0 * half * i / (c.shot_points - 1);
      const Eigen::Vector2d aim(goal.x(), y);
      const double dir = std::atan2(aim.y() - ball.y(), aim.x() - ball.x());
      const double sd = std::max(me.kick_direction_sd_rad, 1e-3);
      add_kick(BallAction::Kind::kShot, aim, Phi((hi - dir) / sd) - Phi((lo - dir) / sd));
    }
    // Passes to the feet and led towards their goal, to the team-mates the kick can reach.
    for (const PlayerState& p : w.teammates) {
      if (p.age_s > team.teammate_max_age_s || p.fallen) continue;
      const double d = (p.position_in_team_m - ball).norm();
      if (d < 0.4 * me.kick_distance_m || d > me.kick_distance_m + 2.0 * me.kick_distance_sd_m) continue;
      add_kick(BallAction::Kind::kPass, p.position_in_team_m, 1.0);
      add_kick(BallAction::Kind::kPass, p.position_in_team_m + Eigen::Vector2d(c.lead_m, 0.0), 1.0);
    }
    // Clearances from our end: upfield, and towards either touch line.
    if (ball.x() < c.clear_max_x_m) {
      for (const double a : {-kClearSpreadRad, 0.0, kClearSpreadRad}) add_kick(BallAction::Kind::kClear, ball + kClearAimM * Eigen::Vector2d(std::cos(a), std::sin(a)), 1.0);
    }
  }

  // Dribbles: where the ball gets to in the horizon, against how soon an opponent is there.
  const double speed = c.dribble_speed_fraction * me.max_forward_m_s;
  const Eigen::Vector2d to_goal = Eigen::Vector2d(field.HalfLength(), 0.0) - ball;
  const double goal_dir = std::atan2(to_goal.y(), to_goal.x());
  for (int i = 0; i < c.dribble_directions; ++i) {
    const double a = goal_dir + (c.dribble_directions == 1 ? 0.0 : c.dribble_spread_rad * (2.0 * i / (c.dribble_directions - 1) - 1.0));
    const Eigen::Vector2d end = ball + speed * c.dribble_horizon_s * Eigen::Vector2d(std::cos(a), std::sin(a));
    if (std::abs(end.y()) > field.HalfWidth() - c.touch_line_margin_m) continue;
    if (end.x() > field.HalfLength() - c.touch_line_margin_m && std::abs(end.y()) > field.goal_width_m / 2.0) continue;
    if (end.x() < -field.HalfLength() + c.touch_line_margin_m) continue;
    // How much sooner than us an opponent is where the ball is going (at half way and at the end).
    const double t_mid = OpponentTime(now, model, 0.5 * (ball + end)) - 0.5 * c.dribble_horizon_s;
    const double t_end = OpponentTime(now, model, end) - c.dribble_horizon_s;
    const double keep = std::clamp(0.5 + std::min(t_mid, t_end) / (2.0 * c.pressure_time_s), 0.0, 1.0);
    // Walking round the ball first costs time: the angle between the approach (from where the player
    // stands) and the dribble's direction.
    const Eigen::Vector2d approach = ball - w.self.pose_in_team.translation();
    const double around = approach.norm() > 1e-6 ? std::abs(AngleDifference(std::atan2(approach.y(), approach.x()), a)) : 0.0;
    const double value = keep * PositionValue(end, field, c) + (1.0 - keep) * (-kLossValue - Danger(ball, field, c)) - c.reposition_per_rad * around;
    out.push_back({BallAction::Kind::kDribble, end, 0, value, keep >= 0.5});
  }
  if (out.empty()) out.push_back({BallAction::Kind::kDribble, Eigen::Vector2d(field.HalfLength(), 0.0), 0, -1.0, false});
  std::stable_sort(out.begin(), out.end(), [](const BallAction& a, const BallAction& b) { return a.value > b.value; });
  return out;
}

}  // namespace nomo::strategy
