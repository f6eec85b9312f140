#include "nomo/simserver/charging_rule.h"

#include <cmath>

#include "nomo/core/angles.h"

namespace nomo::sim {
namespace {

constexpr double kCycleS = 0.02;  // every referee timer counts cycles of 0.02 s

// |angle of v - angle of `to`| in degrees, 0..180.
double AngleBetweenDeg(const Eigen::Vector2d& v, const Eigen::Vector2d& to) {
  return std::abs(RadToDeg(NormalizeAngle(std::atan2(v.y(), v.x()) - std::atan2(to.y(), to.x()))));
}

}  // namespace

ChargingSettings ChargingSettingsOf(const Rules& r) {
  ChargingSettings s;
  s.min_speed_m_s = r.charging_min_speed_m_s;
  s.min_ball_speed_angle_deg = r.charging_min_ball_speed_angle_deg;
  s.min_delta_dist_m = r.charging_min_delta_dist_m;
  s.min_delta_angle_deg = r.charging_min_delta_angle_deg;
  // The server keeps the immunity in whole seconds and the collision time as a float.
  s.immunity_cycles = std::floor(r.charging_immunity_time_s) / kCycleS;
  s.collision_min_cycles = static_cast<double>(static_cast<float>(r.charging_collision_min_time_s)) / kCycleS;
  s.max_ball_rules_dist_m = r.charging_max_ball_rules_dist_m;
  s.min_coll_ball_dist_m = r.charging_min_coll_ball_dist_m;
  s.min_collision_speed_m_s = r.charging_min_collision_speed_m_s;
  return s;
}

ChargingVerdict JudgeCollision(const std::array<ChargingPlayer, 2>& p, const Eigen::Vector2d& ball_m,
                               const Eigen::Vector2d& contact_m, const ChargingSettings& s) {
  std::array<double, 2> d{}, speed{}, a_vb{}, a_vo{};
  for (int i = 0; i < 2; ++i) {
    const ChargingPlayer& me = p[static_cast<std::size_t>(i)];
    const ChargingPlayer& other = p[static_cast<std::size_t>(1 - i)];
    d[i] = (me.torso_m - ball_m).norm();
    speed[i] = me.velocity_m_s.norm();
    a_vb[i] = AngleBetweenDeg(me.velocity_m_s, ball_m - me.torso_m);
    a_vo[i] = AngleBetweenDeg(me.velocity_m_s, other.torso_m - me.torso_m);
  }
  // Near the ball: a player charges when it runs more at the opponent than at the ball. Far from it
  // (or neither so), both are suspects until the collision-speed test below.
  std::array<bool, 2> charging{true, true};
  if (d[0] < s.max_ball_rules_dist_m || d[1] < s.max_ball_rules_dist_m) {
    for (int i = 0; i < 2; ++i) {
      charging[i] = a_vb[i] >= a_vo[i] && a_vb[i] >= s.min_ball_speed_angle_deg && speed[i] >= s.min_speed_m_s;
    }
    if (!charging[0] && !charging[1] && std::abs(d[0] - d[1]) > s.min_delta_dist_m) {
      // Both heading for the ball: the one farther from it charges if their headings to each other
      // differ enough, or the other is nearly still.
      const bool headings_differ = std::abs(a_vo[0] - a_vo[1]) > s.min_delta_angle_deg;
      charging[0] = d[0] > d[1] && (headings_differ || speed[1] < s.min_speed_m_s);
      charging[1] = d[1] > d[0] && (headings_differ || speed[0] < s.min_speed_m_s);
    }
  }
  // Speed towards the collision: along the line to the midpoint of the contact and the opponent.
  for (int i = 0; i < 2; ++i) {
    const ChargingPlayer& me = p[static_cast<std::size_t>(i)];
    const ChargingPlayer& other = p[static_cast<std::size_t>(1 - i)];
    Eigen::Vector2d to = (contact_m + other.torso_m) / 2.0 - me.torso_m;
    if (to.norm() > 0.0) to.normalize();
    const double collision_speed = me.velocity_m_s.dot(to);
    charging[i] = charging[i] && speed[i] >= s.min_speed_m_s && collision_speed >= s.min_collision_speed_m_s;
  }
  ChargingVerdict v;
  for (int i = 0; i < 2; ++i) {
    if (!charging[i]) continue;
    const ChargingPlayer& me = p[static_cast<std::size_t>(i)];
    // A charger passes on its ball-touch immunity (a protected goalie gives full immunity) and its
    // charging timer to its victim, before the cancellation below.
    if (me.protected_goalie) {
      v.victim_since_ball_touch[i] = 0;
    } else if (me.since_ball_touch_cycles < s.immunity_cycles) {
      v.victim_since_ball_touch[i] = me.since_ball_touch_cycles;
    }
    v.victim_charging_cycles[i] = me.charging_cycles;
  }
  if ((charging[0] && charging[1]) || (contact_m - ball_m).norm() < s.min_coll_ball_dist_m) {
    charging = {false, false};  // both at fault, or a fight for the ball itself: nobody
  }
  for (int i = 0; i < 2; ++i) {
    const ChargingPlayer& me = p[static_cast<std::size_t>(i)];
    v.foul[i] = charging[i] && !me.protected_goalie && me.charging_cycles >= s.collision_min_cycles &&
                me.since_ball_touch_cycles >= s.immunity_cycles;
  }
  v.neutral = !charging[0] && !charging[1];
  return v;
}

}  // namespace nomo::sim
