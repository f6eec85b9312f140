#include "nomo/field2d/rollout.h"

#include <algorithm>
#include <cmath>

#include "nomo/core/angles.h"

namespace nomo::field2d {

double TimeToReach(const Robot2d& r, const RobotTypeModel& t, const Eigen::Vector2d& point, double reach_m) {
  const Eigen::Vector2d d = point - r.pose.translation();
  const double dist = std::max(0.0, d.norm() - reach_m);
  if (dist <= 0.0) return 0.0;
  const double turn = std::abs(AngleDifference(std::atan2(d.y(), d.x()), r.pose.heading()));
  return turn / std::max(t.max_turn_rad_s, 1e-3) + dist / std::max(t.max_forward_m_s, 1e-3);
}

RolloutResult Rollout(const FieldGeometry& field, const Field2dModel& model, const State2d& state, const Eigen::Vector2d& v0,
                      double horizon_s, double dt) {
  RolloutResult out;
  const BallModel& ball = model.ball;
  Eigen::Vector2d p = state.ball.position_m;
  Eigen::Vector2d v = v0;
  double t = 0.0;
  bool moving = v.norm() > ball.stop_speed_m_s;
  const auto reach_of = [&](const Robot2d& r) { return TypeOf(model, r.type).radius_m + ball.radius_m; };
  // Who is there first: the earliest t at which a robot could be at the ball's position at t.
  const auto check_interceptions = [&](const Eigen::Vector2d& at, double when) {
    for (std::size_t i = 0; i < state.robots.size(); ++i) {
      const Robot2d& r = state.robots[i];
      const RobotTypeModel& tm = TypeOf(model, r.type);
      if (TimeToReach(r, tm, at, reach_of(r)) > when) continue;
      auto& team = r.side == Side::kLeft ? out.first_left : out.first_right;
      if (!team) team = static_cast<int>(i);
      if (!out.first_robot) {
        out.first_robot = static_cast<int>(i);
        out.first_robot_s = when;
      }
    }
  };
  check_interceptions(p, 0.0);
  while (t < horizon_s && (!out.first_left || !out.first_right)) {
    if (moving && !out.goal_for && !out.out) {
      const double speed = v.norm();
      const RollStep step = Roll(ball, speed, dt);
      const Eigen::Vector2d before = p;
      p += v / speed * step.distance_m;
      v *= step.speed_m_s / speed;
      moving = step.speed_m_s > 0.0;
      const LineCrossing crossed = CrossLines(field, before, p);
      if (crossed.goal_for || crossed.out) {
        out.goal_for = crossed.goal_for;
        out.out = crossed.out;
        p = crossed.crossing;
      }
      out.ball_end_m = p;
      out.ball_end_s = t + dt;
    }
    t += dt;
    check_interceptions(p, t);
  }
  if (out.ball_end_s == 0.0) out.ball_end_m = p;
  return out;
}

}  // namespace nomo::field2d
