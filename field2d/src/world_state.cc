#include "nomo/field2d/world_state.h"

#include <cmath>

#include "nomo/core/angles.h"
#include "nomo/core/field.h"

namespace nomo::field2d {
namespace {

// The team frame is the world frame for the left team and turned by 180 deg for the right.
double HeadingToTeam(Side side, double world_rad) { return side == Side::kLeft ? world_rad : NormalizeAngle(world_rad + kPi); }
double HeadingToWorld(Side side, double team_rad) { return HeadingToTeam(side, team_rad); }
Eigen::Vector2d DirectionToTeam(Side side, const Eigen::Vector2d& v) { return side == Side::kLeft ? v : Eigen::Vector2d(-v); }

}  // namespace

WorldState ToWorldState(const State2d& s, std::size_t index, const GameState& game) {
  const Robot2d& me = s.robots.at(index);
  WorldState w;
  w.server_time_s = s.time_s;
  w.game = game;
  w.side = me.side;
  w.unum = me.unum;
  w.game.side = me.side;
  w.game.unum = me.unum;
  w.self.pose_in_team = Pose2(WorldToTeam(me.side, me.pose.translation()), HeadingToTeam(me.side, me.pose.heading()));
  w.self.localized = true;
  w.self.last_fix_s = s.time_s;
  w.ball.known = true;
  w.ball.age_s = 0.0;
  w.ball.position_in_team_m = WorldToTeam(me.side, s.ball.position_m);
  w.ball.velocity_in_team_m_s = DirectionToTeam(me.side, s.ball.velocity_m_s);
  w.ball.distance_m = (s.ball.position_m - me.pose.translation()).norm();
  w.teammates.reserve(s.robots.size());  // once, not as they grow: this runs for every decision of every player
  w.opponents.reserve(s.robots.size());
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    if (i == index) continue;
    const Robot2d& r = s.robots[i];
    PlayerState p;
    p.unum = r.unum;
    p.teammate = r.side == me.side;
    p.position_in_team_m = WorldToTeam(me.side, r.pose.translation());
    p.velocity_in_team_m_s = DirectionToTeam(me.side, r.velocity_m_s);
    p.heading_in_team_rad = HeadingToTeam(me.side, r.pose.heading());
    p.age_s = 0.0;
    (p.teammate ? w.teammates : w.opponents).push_back(p);
  }
  return w;
}

WorldState ToWorldState(const State2d& s, std::size_t index, const GameState& game, const ObservationModel& noise, Rng& rng) {
  WorldState w = ToWorldState(s, index, game);
  const auto jitter = [&](Eigen::Vector2d& p, double sigma) { p += Eigen::Vector2d(rng.Normal(0.0, sigma), rng.Normal(0.0, sigma)); };
  const Eigen::Vector2d me = w.self.pose_in_team.translation();
  Eigen::Vector2d self = me;
  jitter(self, noise.self_sigma_m);
  w.self.pose_in_team = Pose2(self, w.self.pose_in_team.heading() + rng.Normal(0.0, noise.self_heading_sigma_rad));
  jitter(w.ball.position_in_team_m, noise.ball_sigma_m + noise.ball_sigma_per_m * (w.ball.position_in_team_m - me).norm());
  w.ball.distance_m = (w.ball.position_in_team_m - self).norm();
  for (auto* players : {&w.teammates, &w.opponents}) {
    for (PlayerState& p : *players) jitter(p.position_in_team_m, noise.player_sigma_m + noise.player_sigma_per_m * (p.position_in_team_m - me).norm());
  }
  return w;
}

State2d FromWorldState(const WorldState& w, int robot_type) {
  State2d s;
  s.time_s = w.server_time_s;
  const Side side = w.side;
  s.robots.push_back(Robot2d{side, w.unum, robot_type,
                             Pose2(TeamToWorld(side, w.self.pose_in_team.translation()), HeadingToWorld(side, w.self.pose_in_team.heading()))});
  s.ball.position_m = TeamToWorld(side, w.ball.position_in_team_m);
  s.ball.velocity_m_s = DirectionToTeam(side, w.ball.velocity_in_team_m_s);
  for (const auto* players : {&w.teammates, &w.opponents}) {
    for (const PlayerState& p : *players) {
      const Eigen::Vector2d at = TeamToWorld(side, p.position_in_team_m);
      const Eigen::Vector2d to_ball = s.ball.position_m - at;
      const double heading = p.heading_in_team_rad ? HeadingToWorld(side, *p.heading_in_team_rad) : std::atan2(to_ball.y(), to_ball.x());
      Robot2d r{p.teammate ? side : Opponent(side), p.unum, 0, Pose2(at, heading)};
      r.velocity_m_s = DirectionToTeam(side, p.velocity_in_team_m_s);
      s.robots.push_back(r);
    }
  }
  return s;
}

}  // namespace nomo::field2d
