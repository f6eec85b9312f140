#pragma once
// The strategies' small builders of an Intent, and the geometry they share (private to strategy/).

#include <cmath>

#include <Eigen/Core>

#include "nomo/core/intent.h"
#include "nomo/core/pose2.h"

namespace nomo::strategy::detail {

inline double HeadingTo(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  const Eigen::Vector2d d = to - from;
  return d.squaredNorm() > 1e-12 ? std::atan2(d.y(), d.x()) : 0.0;
}

inline Intent GoTo(const Eigen::Vector2d& spot, double heading, bool watch_ball = true) {
  Intent i;
  i.kind = Intent::Kind::kGoTo;
  i.target_in_team = Pose2(spot, heading);
  i.watch_ball = watch_ball;
  return i;
}

// Dribble or kick the ball towards `target`: the robot plays the ball.
inline Intent WithBall(Intent::Kind kind, const Eigen::Vector2d& target) {
  Intent i;
  i.kind = kind;
  i.ball_target_in_team_m = target;
  i.plays_ball = true;
  return i;
}

// `spot`, or the point `distance` from the ball in its direction when it is nearer (the opponents'
// set pieces).
inline Eigen::Vector2d AwayFromBall(const Eigen::Vector2d& spot, const Eigen::Vector2d& ball, double distance) {
  const Eigen::Vector2d d = spot - ball;
  if (d.norm() >= distance) return spot;
  const Eigen::Vector2d dir = d.norm() > 1e-6 ? d.normalized() : Eigen::Vector2d(-1.0, 0.0);
  return ball + dir * distance;
}

}  // namespace nomo::strategy::detail
