#include "nomo/agent/skills.h"

#include <algorithm>
#include <cmath>

#include "nomo/core/angles.h"
#include "nomo/core/config.h"
#include "nomo/strategy/decision.h"

namespace nomo::agent {

namespace {

// The head's pitch for a ball closer than this is that for a ball this far (no look straight down).
// A point in the robot's ground frame: x forward, y to the left.
Eigen::Vector2d InRobot(const Pose2& me, const Eigen::Vector2d& p) { return me.Inverse() * p; }

// A path's intermediate point is walked at from at least this beyond the go-to's far distance (so the
// go-to walks at speed towards it rather than arriving and stopping).
constexpr double kCarrotBeyondFarM = 0.1;

}  // namespace

Result<SkillConfig> LoadSkillConfig(const std::string& file) {
  auto doc = ConfigDocument::Load(file);
  if (!doc) return doc.error();
  ConfigTable t = (*doc)->Root().Table("skills");
  SkillConfig c;
  c.far_m = t.Double("far_m", 0.05, 10.0, c.far_m);
  c.far_turn_gain_per_s = t.Double("far_turn_gain_per_s", 0.0, 20.0, c.far_turn_gain_per_s);
  c.near_gain_per_s = t.Double("near_gain_per_s", 0.0, 20.0, c.near_gain_per_s);
  c.behind_ball_m = t.Double("behind_ball_m", 0.05, 2.0, c.behind_ball_m);
  c.through_ball_m = t.Double("through_ball_m", 0.0, 2.0, c.through_ball_m);
  c.around_ball_m = t.Double("around_ball_m", 0.0, 2.0, c.around_ball_m);
  c.dribble_corridor_m = t.Double("dribble_corridor_m", 0.0, 1.0, c.dribble_corridor_m);
  c.dribble_min_speed_fraction = t.Double("dribble_min_speed_fraction", 0.0, 1.0, c.dribble_min_speed_fraction);
  c.arrive_m = t.Double("arrive_m", 0.0, 1.0, c.arrive_m);
  c.arrive_heading_rad = DegToRad(t.Double("arrive_heading_deg", 0.0, 90.0, RadToDeg(c.arrive_heading_rad)));
  c.far_stop_bearing_rad = DegToRad(t.Double("far_stop_bearing_deg", 1.0, 180.0, RadToDeg(c.far_stop_bearing_rad)));
  c.min_speed_fraction = t.Double("min_speed_fraction", 0.0, 1.0, c.min_speed_fraction);
  c.dribble_behind_m = t.Double("dribble_behind_m", 0.0, 1.0, c.dribble_behind_m);
  c.dribble_corridor_widening = t.Double("dribble_corridor_widening", 0.0, 2.0, c.dribble_corridor_widening);
  c.dribble_corridor_from_m = t.Double("dribble_corridor_from_m", 0.0, 5.0, c.dribble_corridor_from_m);
  c.dribble_heading_rad = DegToRad(t.Double("dribble_heading_deg", 0.0, 180.0, RadToDeg(c.dribble_heading_rad)));
  c.around_from_m = t.Double("around_from_m", 0.0, 2.0, c.around_from_m);
  c.kick_fallback_dribble_s = t.Double("kick_fallback_dribble_s", 0.0, 60.0, c.kick_fallback_dribble_s);
  c.kick_settle_s = t.Double("kick_settle_s", 0.0, 5.0, c.kick_settle_s);
  c.kick_settle_widening = t.Double("kick_settle_widening", 1.0, 5.0, c.kick_settle_widening);
  c.kick_behind_tolerance_m = t.Double("kick_behind_tolerance_m", 0.0, 0.2, c.kick_behind_tolerance_m);
  c.lineup_near_m = t.Double("lineup_near_m", 0.0, 5.0, c.lineup_near_m);
  c.lineup_in_front_m = t.Double("lineup_in_front_m", 0.0, 2.0, c.lineup_in_front_m);
  c.lineup_speed_fraction = t.Double("lineup_speed_fraction", 0.0, 1.0, c.lineup_speed_fraction);
  c.head_track_min_range_m = t.Double("head_track_min_range_m", 0.01, 5.0, c.head_track_min_range_m);
  c.kick_forward_tolerance_m = t.Double("kick_forward_tolerance_m", 0.0, 0.2, c.kick_forward_tolerance_m);
  c.kick_side_tolerance_m = t.Double("kick_side_tolerance_m", 0.0, 0.2, c.kick_side_tolerance_m);
  c.kick_heading_tolerance_rad = DegToRad(t.Double("kick_heading_tolerance_deg", 0.0, 45.0, RadToDeg(c.kick_heading_tolerance_rad)));
  c.kick_lineup_timeout_s = t.Double("kick_lineup_timeout_s", 0.0, 60.0, c.kick_lineup_timeout_s);
  c.lineup_forward_m_s = t.Double("lineup_forward_m_s", 0.0, 1.0, c.lineup_forward_m_s);
  c.lineup_side_m_s = t.Double("lineup_side_m_s", 0.0, 1.0, c.lineup_side_m_s);
  c.lineup_min_m_s = t.Double("lineup_min_m_s", 0.0, 1.0, c.lineup_min_m_s);
  c.sprint_run_min_m = t.Double("sprint_run_min_m", 0.0, 100.0, c.sprint_run_min_m);
  c.sprint_bearing_rad = DegToRad(t.Double("sprint_bearing_deg", 0.0, 45.0, RadToDeg(c.sprint_bearing_rad)));
  c.sprint_keep_bearing_rad = DegToRad(t.Double("sprint_keep_bearing_deg", 0.0, 90.0, RadToDeg(c.sprint_keep_bearing_rad)));
  c.watch_ball_within_m = t.Double("watch_ball_within_m", 0.0, 30.0, c.watch_ball_within_m);
  c.head_pitch_offset_rad = DegToRad(t.Double("head_pitch_offset_deg", -45.0, 45.0, RadToDeg(c.head_pitch_offset_rad)));
  c.head_scan_amplitude_rad = DegToRad(t.Double("head_scan_amplitude_deg", 0.0, 120.0, RadToDeg(c.head_scan_amplitude_rad)));
  c.head_scan_period_s = t.Double("head_scan_period_s", 0.5, 60.0, c.head_scan_period_s);
  c.head_track_max_yaw_rad = DegToRad(t.Double("head_track_max_yaw_deg", 0.0, 120.0, RadToDeg(c.head_track_max_yaw_rad)));
  c.head_track_min_pitch_rad = DegToRad(t.Double("head_track_min_pitch_deg", -90.0, 0.0, RadToDeg(c.head_track_min_pitch_rad)));
  c.head_track_max_pitch_rad = DegToRad(t.Double("head_track_max_pitch_deg", -45.0, 45.0, RadToDeg(c.head_track_max_pitch_rad)));
  c.head_track_min_torso_m = t.Double("head_track_min_torso_m", 0.0, 1.0, c.head_track_min_torso_m);
  c.head_above_torso_m = t.Double("head_above_torso_m", 0.0, 0.5, c.head_above_torso_m);
  c.head_scan_pitch_rad = DegToRad(t.Double("head_scan_pitch_deg", -45.0, 45.0, RadToDeg(c.head_scan_pitch_rad)));
  ConfigTable path = (*doc)->Root().Table("path");
  PathConfig& k = c.path;
  k.enabled = path.Bool("enabled", k.enabled);
  k.min_distance_m = path.Double("min_distance_m", 0.0, 30.0, k.min_distance_m);
  k.lookahead_m = path.Double("lookahead_m", 0.05, 10.0, k.lookahead_m);
  k.robot_radius_m = path.Double("robot_radius_m", 0.0, 1.0, k.robot_radius_m);
  k.margin_m = path.Double("margin_m", 0.0, 2.0, k.margin_m);
  k.teammate_margin_m = path.Double("teammate_margin_m", -0.5, 2.0, k.teammate_margin_m);
  k.ball_margin_m = path.Double("ball_margin_m", 0.0, 2.0, k.ball_margin_m);
  k.set_piece_ball_clearance_m = path.Double("set_piece_ball_clearance_m", 0.0, 10.0, k.set_piece_ball_clearance_m);
  k.max_age_s = path.Double("max_age_s", 0.0, 10.0, k.max_age_s);
  k.goal_tolerance_m = path.Double("goal_tolerance_m", 0.0, 10.0, k.goal_tolerance_m);
  k.max_iterations = static_cast<int>(path.Int("max_iterations", 1, 1000000, k.max_iterations));
  k.max_time_s = path.Double("max_time_s", 0.0001, 1.0, k.max_time_s);
  k.min_velocity_m_s = path.Double("min_velocity_m_s", 0.0, 5.0, k.min_velocity_m_s);
  k.attempts = static_cast<int>(path.Int("attempts", 1, 20, k.attempts));
  k.review_every = static_cast<int>(path.Int("review_every", 1, 1000, k.review_every));
  if (auto st = (*doc)->Finish(); !st) return st.error();
  return c;
}

Pose2 Skills::Around(const WorldState& w, const Pose2& target, bool ball_in_way) {
  const PathConfig& k = config_.path;
  const Eigen::Vector2d me = w.self.pose_in_team.translation();
  if (!k.enabled || (target.translation() - me).norm() < k.min_distance_m) return target;
  strategy::PlanRequest r;
  r.start_m = me;
  r.goal_m = target.translation();
  r.robot_radius_m = k.robot_radius_m;
  r.speed_m_s = std::max(limits_.max_forward_m_s, 0.1);
  r.max_iterations = k.max_iterations;
  r.max_time_s = k.max_time_s;
  r.attempts = k.attempts;
  for (const auto* players : {&w.opponents, &w.teammates}) {
    for (const PlayerState& p : *players) {
      if (p.age_s > k.max_age_s) continue;
      strategy::PathObstacle o;
      o.position_m = p.position_in_team_m;
      // A tracked velocity this small is the track's noise: a standing robot.
      if (p.velocity_in_team_m_s.norm() >= k.min_velocity_m_s) o.velocity_m_s = p.velocity_in_team_m_s;
      o.radius_m = k.robot_radius_m;
      o.margin_m = p.teammate ? k.teammate_margin_m : k.margin_m;
      r.obstacles.push_back(o);
    }
  }
  if (ball_in_way && w.ball.known) {
    strategy::PathObstacle b;
    b.position_m = w.ball.position_in_team_m;
    b.radius_m = 0.042;
    b.margin_m = k.ball_margin_m;
    if (strategy::IsTheirSetPiece(w.game.play_mode, w.side)) {
      // The planner adds our own radius to an obstacle's.
      b.radius_m = std::max(0.042, k.set_piece_ball_clearance_m - k.robot_radius_m);
      b.margin_m = 0.0;
    }
    r.obstacles.push_back(b);
  }
  path_obstacles_ = static_cast<int>(r.obstacles.size());
  const strategy::PlannedPath& p = path_.Update(r);
  if (p.waypoints.size() < 2 || p.status == strategy::PlanStatus::kStraight || p.status == strategy::PlanStatus::kNoPath) return target;
  // The next point at least lookahead_m on; the last one keeps the target's heading.
  for (std::size_t i = 1; i < p.waypoints.size(); ++i) {
    if (i + 1 == p.waypoints.size()) return Pose2(p.waypoints[i], target.heading());
    if ((p.waypoints[i] - me).norm() >= k.lookahead_m) {
      // Walk at it, not up to it and stop: a point as far as the go-to walks at speed, in its direction.
      const Eigen::Vector2d d = p.waypoints[i] - me;
      return Pose2(me + d.normalized() * std::max(d.norm(), config_.far_m + kCarrotBeyondFarM), std::atan2(d.y(), d.x()));
    }
  }
  return target;
}

void Skills::GoTo(const Pose2& me, const Pose2& target, double speed_fraction, LocomotionRequest& r) {
  const Eigen::Vector2d d = InRobot(me, target.translation());
  const double dist = d.norm();
  const double vmax = limits_.max_forward_m_s * std::clamp(speed_fraction, config_.min_speed_fraction, 1.0);
  r.motion = LocomotionRequest::Motion::kWalk;
  if (dist > config_.far_m) {
    // Far: turn towards the target and walk, slower while the bearing is large.
    const double bearing = std::atan2(d.y(), d.x());
    // A long run on a robot with a sprint gear: straight on at full speed, steering only as much as the
    // gear allows, until it is time to shift back and slow down before the target.
    if (limits_.has_sprint && speed_fraction >= 1.0) {
      straight_run_ = straight_run_ ? std::abs(bearing) <= config_.sprint_keep_bearing_rad && dist > config_.far_m + limits_.sprint_stop_m
                                    : std::abs(bearing) <= config_.sprint_bearing_rad && dist >= config_.sprint_run_min_m;
    } else {
      straight_run_ = false;
    }
    if (straight_run_) {
      const double gentle = limits_.sprint_max_turn_rad_s;
      r.turn_rad_s = std::clamp(config_.far_turn_gain_per_s * bearing, -gentle, gentle);
      r.forward_m_s = vmax;
      r.side_m_s = 0.0;
      return;
    }
    r.turn_rad_s = std::clamp(config_.far_turn_gain_per_s * bearing, -limits_.max_turn_rad_s, limits_.max_turn_rad_s);
    r.forward_m_s = vmax * std::clamp(1.0 - std::abs(bearing) / config_.far_stop_bearing_rad, 0.0, 1.0);
    r.side_m_s = 0.0;
    return;
  }
  straight_run_ = false;
  // Near: omnidirectional, and face the target heading.
  const double heading_error = AngleDifference(target.heading(), me.heading());
  if (dist < config_.arrive_m && std::abs(heading_error) < config_.arrive_heading_rad) {
    r.motion = LocomotionRequest::Motion::kStand;
    return;
  }
  r.forward_m_s = std::clamp(config_.near_gain_per_s * d.x(), -limits_.max_backward_m_s, vmax);
  r.side_m_s = std::clamp(config_.near_gain_per_s * d.y(), -limits_.max_side_m_s, limits_.max_side_m_s);
  r.turn_rad_s = std::clamp(config_.near_gain_per_s * heading_error, -limits_.max_turn_rad_s, limits_.max_turn_rad_s);
}

void Skills::Dribble(const WorldState& w, const Eigen::Vector2d& target, LocomotionRequest& r) {
  const Pose2& me = w.self.pose_in_team;
  const Eigen::Vector2d ball = w.ball.position_in_team_m;
  Eigen::Vector2d g = target - ball;
  g = g.norm() > 1e-6 ? g.normalized() : Eigen::Vector2d(1.0, 0.0);
  const Eigen::Vector2d n(-g.y(), g.x());
  const Eigen::Vector2d rel = me.translation() - ball;
  const double along = rel.dot(g);    // negative: behind the ball
  const double across = rel.dot(n);
  const double heading = std::atan2(g.y(), g.x());
  const double corridor = config_.dribble_corridor_m + config_.dribble_corridor_widening * std::max(0.0, -along - config_.dribble_corridor_from_m);
  if (along < -config_.dribble_behind_m && std::abs(across) < corridor && std::abs(AngleDifference(heading, me.heading())) < config_.dribble_heading_rad) {
    // Behind the ball and facing the target: walk through it (round the robots on the way there: the
    // corridor widens with the distance, so this is also the walk to a ball far ahead).
    GoTo(me, Around(w, Pose2(ball + g * config_.through_ball_m, heading), false), 1.0, r);
    r.motion = LocomotionRequest::Motion::kWalk;
    r.forward_m_s = std::max(r.forward_m_s, config_.dribble_min_speed_fraction * limits_.max_forward_m_s);
    return;
  }
  // Get behind it, around the ball if we are in front of it (and round the robots in the way).
  Eigen::Vector2d approach = ball - g * config_.behind_ball_m;
  if (along > -config_.around_from_m) approach += n * (across >= 0 ? config_.around_ball_m : -config_.around_ball_m);
  GoTo(me, Around(w, Pose2(approach, heading), false), 1.0, r);
}

Skills::LineUp Skills::LineUpKick(const WorldState& w, const Eigen::Vector2d& target, double t, LocomotionRequest& r) {
  const Pose2& me = w.self.pose_in_team;
  const Eigen::Vector2d ball = w.ball.position_in_team_m;
  Eigen::Vector2d g = target - ball;
  g = g.norm() > 1e-6 ? g.normalized() : Eigen::Vector2d(1.0, 0.0);
  const Eigen::Vector2d n(-g.y(), g.x());
  const double heading = std::atan2(g.y(), g.x());
  // The torso spot that puts the ball on the kicking foot's spot; take the foot on the nearer side.
  const Eigen::Vector2d b = InRobot(me, ball);
  kick_left_ = b.y() > 0.0;
  const double side = kick_left_ ? -limits_.kick_spot_left_m : limits_.kick_spot_left_m;
  const Eigen::Vector2d spot = ball - g * limits_.kick_spot_forward_m - n * side;
  const double f_err = b.x() - limits_.kick_spot_forward_m;
  const double s_err = b.y() - side;
  const double h_err = AngleDifference(heading, me.heading());
  // Once in it, the window is wider while the robot settles: stopping shifts the torso a little.
  const double k = in_window_since_s_ >= 0 ? config_.kick_settle_widening : 1.0;
  if (f_err > -k * config_.kick_behind_tolerance_m && f_err < k * config_.kick_forward_tolerance_m &&
      std::abs(s_err) < k * config_.kick_side_tolerance_m && std::abs(h_err) < k * config_.kick_heading_tolerance_rad) {
    // In the window: stand still a moment first (a kick started mid-step swings the torso off the
    // spot), then kick if still in it.
    if (in_window_since_s_ < 0) in_window_since_s_ = t;
    if (t - in_window_since_s_ < config_.kick_settle_s) {
      r.motion = LocomotionRequest::Motion::kStand;
      return LineUp::kStepping;
    }
    in_window_since_s_ = -1.0;
    r.motion = kick_left_ ? LocomotionRequest::Motion::kKickLeft : LocomotionRequest::Motion::kKickRight;
    return LineUp::kKicking;
  }
  in_window_since_s_ = -1.0;
  const Eigen::Vector2d rel = me.translation() - ball;
  const double along = rel.dot(g);
  const bool far = (me.translation() - spot).norm() > config_.lineup_near_m;
  if (along > -config_.lineup_in_front_m || far) {
    // Far or in front: to the point behind the ball (around it from in front), never through it: a
    // ball pushed on the way rolls off the spot and the line-up starts again.
    Eigen::Vector2d approach = ball - g * config_.behind_ball_m;
    if (along > -config_.around_from_m) approach += n * (rel.dot(n) >= 0 ? config_.around_ball_m : -config_.around_ball_m);
    GoTo(me, Around(w, Pose2(approach, heading), false), 1.0, r);
    if (far) return LineUp::kApproaching;
  }
  // Close: fine omnidirectional steps onto the spot, slowly.
  GoTo(me, Pose2(spot, heading), config_.lineup_speed_fraction, r);
  r.motion = LocomotionRequest::Motion::kWalk;
  // Each axis at least at the walk's least effective speed while off by more than half its tolerance:
  // asked for less, the gait hardly moves, and a proportional approach stalls short of the spot.
  const auto step = [](double error, double half_tolerance, double min_speed, double max_speed) {
    if (std::abs(error) <= half_tolerance) return 0.0;
    return std::copysign(std::clamp(std::abs(error), min_speed, max_speed), error);
  };
  // Aimed at the middle of the kick's window, from the ball as the robot sees it.
  const double middle = 0.5 * (config_.kick_forward_tolerance_m - config_.kick_behind_tolerance_m);
  const double window = config_.kick_forward_tolerance_m + config_.kick_behind_tolerance_m;
  r.forward_m_s = step(f_err - middle, 0.25 * window, config_.lineup_min_m_s, config_.lineup_forward_m_s);
  r.side_m_s = step(s_err, 0.5 * config_.kick_side_tolerance_m, config_.lineup_min_m_s, config_.lineup_side_m_s);
  return LineUp::kStepping;
}

void Skills::Head(const Intent& intent, const WorldState& w, double t, LocomotionRequest& r) const {
  const bool ball_near = w.ball.known && w.ball.age_s < 1.0 && w.ball.distance_m < config_.watch_ball_within_m;
  if (intent.watch_ball && ball_near) {
    const Eigen::Vector2d b = InRobot(w.self.pose_in_team, w.ball.position_in_team_m);
    r.head_yaw_rad = std::clamp(std::atan2(b.y(), b.x()), -config_.head_track_max_yaw_rad, config_.head_track_max_yaw_rad);
    const double eye_m = std::max(w.self.torso_height_m, config_.head_track_min_torso_m) + config_.head_above_torso_m;
    r.head_pitch_rad = std::clamp(-std::atan2(eye_m, std::max(b.norm(), config_.head_track_min_range_m)) + config_.head_pitch_offset_rad,
                                  config_.head_track_min_pitch_rad, config_.head_track_max_pitch_rad);
    return;
  }
  r.head_yaw_rad = config_.head_scan_amplitude_rad * std::sin(kTwoPi * t / config_.head_scan_period_s);
  r.head_pitch_rad = config_.head_scan_pitch_rad;
}

LocomotionRequest Skills::Execute(const Intent& intent, const WorldState& w, double t) {
  LocomotionRequest r;
  Head(intent, w, t, r);
  if (w.self.fallen) {
    straight_run_ = false;
    r.motion = limits_.can_get_up ? LocomotionRequest::Motion::kGetUp : LocomotionRequest::Motion::kStand;
    lineup_started_s_ = -1.0;
    return r;
  }
  switch (intent.kind) {
    case Intent::Kind::kStand:
      straight_run_ = false;
      r.motion = LocomotionRequest::Motion::kStand;
      break;
    case Intent::Kind::kWalkForward:
      r.motion = LocomotionRequest::Motion::kWalk;
      r.forward_m_s = limits_.max_forward_m_s * intent.speed_fraction;
      break;
    case Intent::Kind::kGoTo:
      GoTo(w.self.pose_in_team, Around(w, intent.target_in_team, true), intent.speed_fraction, r);
      break;
    case Intent::Kind::kDribble:
      Dribble(w, intent.ball_target_in_team_m, r);
      break;
    case Intent::Kind::kKick: {
      if (t < dribble_until_s_) {
        Dribble(w, intent.ball_target_in_team_m, r);
        break;
      }
      // The time-out counts the fine steps only: the walk to the ball takes what the distance takes.
      const LineUp stage = LineUpKick(w, intent.ball_target_in_team_m, t, r);
      if (stage != LineUp::kStepping) {
        lineup_started_s_ = -1.0;
      } else if (lineup_started_s_ < 0) {
        lineup_started_s_ = t;
      } else if (t - lineup_started_s_ > config_.kick_lineup_timeout_s) {
        dribble_until_s_ = t + config_.kick_fallback_dribble_s;  // lining up takes too long (the ball moves, the walk drifts)
        lineup_started_s_ = -1.0;
      }
      break;
    }
  }
  if (intent.kind != Intent::Kind::kKick) lineup_started_s_ = -1.0;
  return r;
}

}  // namespace nomo::agent
