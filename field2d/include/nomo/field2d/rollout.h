#pragma once
// Pass, shot and dribble candidates rolled out in the 2D model, cheap enough for tens per agent
// cycle: the ball follows the measured roll (dv/dt = -decel - drag v) from the kick, and each robot
// walks to meet it at its type's top speed after turning to face it. The answer is where the ball
// ends, whether it goes in a goal or out first, and who reaches it first (either team).

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "nomo/core/field.h"
#include "nomo/field2d/model.h"
#include "nomo/field2d/world.h"

namespace nomo::field2d {

struct RolloutResult {
  Eigen::Vector2d ball_end_m = Eigen::Vector2d::Zero();  // where it rests, or leaves the field
  double ball_end_s = 0.0;
  std::optional<Side> goal_for;  // it crossed a goal line between the posts (the team that scores)
  bool out = false;              // it crossed a line elsewhere
  // The first robot to reach the ball (index into the state's robots) and when; none if nobody
  // reaches it within the horizon.
  std::optional<int> first_robot;
  double first_robot_s = 0.0;
  std::optional<int> first_left, first_right;  // the first of each team
};

// `ball_velocity_m_s`: the ball's velocity at t = 0 (the kick's); `horizon_s`: how far to look;
// `dt_s`: the time step of the search.
RolloutResult Rollout(const FieldGeometry& field, const Field2dModel& model, const State2d& state, const Eigen::Vector2d& ball_velocity_m_s,
                      double horizon_s, double dt_s = 0.04);

// How long robot `r` takes to get its centre within `reach_m` of `point`: a turn at its type's top
// turn rate to face it, then its top forward speed.
double TimeToReach(const Robot2d& r, const RobotTypeModel& type, const Eigen::Vector2d& point, double reach_m);

}  // namespace nomo::field2d
