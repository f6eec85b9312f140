#pragma once
// rcssserver3d's charging foul for one colliding pair of opponents (reference section 4h.2), as a
// function of what the referee measured this cycle. Index 0 is the left player, 1 the right one.
// The referee owns the timers and applies the verdict; this decides it.

#include <array>
#include <optional>

#include <Eigen/Core>

#include "nomo/core/rules.h"

namespace nomo::sim {

// The rule's thresholds in the referee's units (cycles), from the rules: ChargingSettingsOf.
struct ChargingSettings {
  double min_speed_m_s = 0.0;              // ChargingMinSpeed
  double min_ball_speed_angle_deg = 0.0;   // ChargingMinBallSpeedAngle
  double min_delta_dist_m = 0.0;           // ChargingMinDeltaDist
  double min_delta_angle_deg = 0.0;        // ChargingMinDeltaAng
  double immunity_cycles = 0.0;            // ChargingImmunityTime / 0.02 (an int of seconds in the server)
  double collision_min_cycles = 0.0;       // ChargingCollisionMinTime / 0.02, a float: 0.2f / 0.02
  double max_ball_rules_dist_m = 0.0;      // ChargingMaxBallRulesDist
  double min_coll_ball_dist_m = 0.0;       // ChargingMinCollBallDist
  double min_collision_speed_m_s = 0.0;    // ChargingMinCollisionSpeed
};
ChargingSettings ChargingSettingsOf(const Rules& rules);

struct ChargingPlayer {
  Eigen::Vector2d torso_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_m_s = Eigen::Vector2d::Zero();  // mean of the last 3 torso velocities
  bool protected_goalie = false;  // the goalie inside its own penalty area (stretched behind the line)
  int charging_cycles = 0;        // cycles since its last neutral contact
  int since_ball_touch_cycles = 0;
};

struct ChargingVerdict {
  std::array<bool, 2> foul{false, false};
  // Both contacts judged neutral: both players' charging timers restart at 0.
  bool neutral = false;
  // What a charger hands its victim (1 - i): the victim's timers become the minimum of their own
  // and these, applied after every pair of the cycle is judged.
  std::array<std::optional<int>, 2> victim_since_ball_touch;
  std::array<std::optional<int>, 2> victim_charging_cycles;
};

// `contact_m`: the mean of this cycle's contact points between the two robots.
ChargingVerdict JudgeCollision(const std::array<ChargingPlayer, 2>& p, const Eigen::Vector2d& ball_m,
                               const Eigen::Vector2d& contact_m, const ChargingSettings& s);

}  // namespace nomo::sim
