#include "nomo/field2d/model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "nomo/core/angles.h"
#include "nomo/core/config.h"

namespace nomo::field2d {

Result<Field2dModel> LoadField2dModel(const std::string& file) {
  auto doc = ConfigDocument::Load(file);
  if (!doc) return doc.error();
  ConfigTable root = (*doc)->Root();
  Field2dModel m;
  ConfigTable b = root.Table("ball");
  m.ball.radius_m = b.Double("radius_m", 0.01, 1.0, m.ball.radius_m);
  m.ball.mass_kg = b.Double("mass_kg", 0.001, 10.0, m.ball.mass_kg);
  m.ball.decel_m_s2 = b.Double("decel_m_s2", 0.0, 100.0, m.ball.decel_m_s2);
  m.ball.drag_per_s = b.Double("drag_per_s", 0.0, 100.0, m.ball.drag_per_s);
  m.ball.stop_speed_m_s = b.Double("stop_speed_m_s", 0.0, 1.0, m.ball.stop_speed_m_s);
  m.ball.restitution = b.Double("restitution", 0.0, 1.0, m.ball.restitution);
  if (m.ball.decel_m_s2 <= 0.0 && m.ball.drag_per_s <= 0.0) b.Fail("decel_m_s2", "a ball must slow down: decel_m_s2 or drag_per_s above 0");
  for (ConfigTable r : b.TableArray("roll")) {
    m.ball.measured_stop_m.emplace_back(r.Double("speed_m_s", 0.0, 50.0), r.Double("distance_m", 0.0, 200.0));
  }
  ConfigTable o = root.Table("observation");
  ObservationModel& n = m.observation;
  n.self_sigma_m = o.Double("self_sigma_m", 0.0, 5.0, n.self_sigma_m);
  n.self_heading_sigma_rad = DegToRad(o.Double("self_heading_sigma_deg", 0.0, 90.0, RadToDeg(n.self_heading_sigma_rad)));
  n.ball_sigma_m = o.Double("ball_sigma_m", 0.0, 5.0, n.ball_sigma_m);
  n.ball_sigma_per_m = o.Double("ball_sigma_per_m", 0.0, 1.0, n.ball_sigma_per_m);
  n.player_sigma_m = o.Double("player_sigma_m", 0.0, 5.0, n.player_sigma_m);
  n.player_sigma_per_m = o.Double("player_sigma_per_m", 0.0, 1.0, n.player_sigma_per_m);
  ConfigTable contacts = root.Table("contacts");
  m.contacts.fall_rate = contacts.Double("fall_rate", 0.0, 1.0, m.contacts.fall_rate);
  m.contacts.contacts_measured = static_cast<int>(contacts.Int("contacts_measured", 0, 100000000));
  std::array<bool, kRobotTypeCount> seen{};
  for (ConfigTable t : root.TableArray("robot")) {
    const auto type = static_cast<std::size_t>(t.Int("type", 0, kRobotTypeCount - 1));
    if (seen[type]) t.Fail("type", "robot type " + std::to_string(type) + " appears twice");
    seen[type] = true;
    RobotTypeModel& r = m.types[type];
    r.radius_m = t.Double("radius_m", 0.05, 1.0, r.radius_m);
    r.max_forward_m_s = t.Double("max_forward_m_s", 0.0, 5.0);
    r.max_backward_m_s = t.Double("max_backward_m_s", 0.0, 5.0);
    r.max_side_m_s = t.Double("max_side_m_s", 0.0, 5.0);
    r.max_turn_rad_s = t.Double("max_turn_rad_s", 0.0, 20.0);
    r.accel_m_s2 = t.Double("accel_m_s2", 0.01, 100.0, r.accel_m_s2);
    r.kick_reach_m = t.Double("kick_reach_m", 0.0, 2.0, r.kick_reach_m);
    r.measured_walk_5m_s = t.Double("measured_walk_5m_s", 0.0, 600.0);
    r.measured_turn_180_s = t.Double("measured_turn_180_s", 0.0, 600.0);
    r.kick_lineup_s = t.Double("kick_lineup_s", 0.0, 120.0);
    r.kick_motion_s = t.Double("kick_motion_s", 0.0, 20.0);
    r.kick_distance_m = t.Double("kick_distance_m", 0.0, 40.0);
    r.kick_distance_sd_m = t.Double("kick_distance_sd_m", 0.0, 40.0);
    r.kick_direction_sd_rad = DegToRad(t.Double("kick_direction_sd_deg", 0.0, 180.0));
    r.getup_s = t.Double("getup_s", 0.0, 120.0);
    r.getup_success = t.Double("getup_success", 0.0, 1.0);
    for (ConfigTable k : t.Has("kick") ? t.TableArray("kick") : std::vector<ConfigTable>{}) {  // none: it never kicked
      r.kicks.push_back({k.Double("distance_m", 0.0, 40.0), DegToRad(k.Double("direction_error_deg", -180.0, 180.0))});
    }
  }
  for (std::size_t t = 0; t < seen.size(); ++t) {
    if (!seen[t]) root.Fail("robot", "no [[robot]] with type = " + std::to_string(t));
  }
  if (auto s = (*doc)->Finish(); !s) return s.error();
  return m;
}

std::string FormatField2dModel(const Field2dModel& m, const std::string& header) {
  std::string out = header;
  char buf[256];
  auto line = [&](const char* fmt, auto... v) {
    std::snprintf(buf, sizeof buf, fmt, v...);
    out += buf;
  };
  line("\n[ball]\nradius_m = %.17g\nmass_kg = %.17g\ndecel_m_s2 = %.17g\ndrag_per_s = %.17g\nstop_speed_m_s = %.17g\nrestitution = %.17g\n",
       m.ball.radius_m, m.ball.mass_kg, m.ball.decel_m_s2, m.ball.drag_per_s, m.ball.stop_speed_m_s, m.ball.restitution);
  for (const auto& [v, d] : m.ball.measured_stop_m) line("[[ball.roll]]\nspeed_m_s = %.17g\ndistance_m = %.17g\n", v, d);
  const ObservationModel& n = m.observation;
  line("\n[observation]\nself_sigma_m = %.17g\nself_heading_sigma_deg = %.15g\nball_sigma_m = %.17g\nball_sigma_per_m = %.17g\n", n.self_sigma_m,
       RadToDeg(n.self_heading_sigma_rad), n.ball_sigma_m, n.ball_sigma_per_m);
  line("player_sigma_m = %.17g\nplayer_sigma_per_m = %.17g\n", n.player_sigma_m, n.player_sigma_per_m);
  line("\n[contacts]\nfall_rate = %.17g\ncontacts_measured = %d\n", m.contacts.fall_rate, m.contacts.contacts_measured);
  for (std::size_t t = 0; t < m.types.size(); ++t) {
    const RobotTypeModel& r = m.types[t];
    line("\n[[robot]]\ntype = %zu\nradius_m = %.17g\nmax_forward_m_s = %.17g\nmax_backward_m_s = %.17g\nmax_side_m_s = %.17g\n", t, r.radius_m,
         r.max_forward_m_s, r.max_backward_m_s, r.max_side_m_s);
    line("max_turn_rad_s = %.17g\naccel_m_s2 = %.17g\nkick_reach_m = %.17g\n", r.max_turn_rad_s, r.accel_m_s2, r.kick_reach_m);
    line("measured_walk_5m_s = %.17g\nmeasured_turn_180_s = %.17g\n", r.measured_walk_5m_s, r.measured_turn_180_s);
    line("kick_lineup_s = %.17g\nkick_motion_s = %.17g\nkick_distance_m = %.17g\nkick_distance_sd_m = %.17g\n", r.kick_lineup_s,
         r.kick_motion_s, r.kick_distance_m, r.kick_distance_sd_m);
    line("kick_direction_sd_deg = %.17g\ngetup_s = %.17g\ngetup_success = %.17g\n", RadToDeg(r.kick_direction_sd_rad), r.getup_s,
         r.getup_success);
    for (const KickSample& k : r.kicks) {
      line("[[robot.kick]]\ndistance_m = %.17g\ndirection_error_deg = %.17g\n", k.distance_m, RadToDeg(k.direction_error_rad));
    }
  }
  return out;
}

RollStep Roll(const BallModel& ball, double speed, double dt) {
  const double a = ball.decel_m_s2, b = ball.drag_per_s;
  RollStep s;
  if (b > 1e-12) {
    const double decay = std::exp(-b * dt);
    s.speed_m_s = (speed + a / b) * decay - a / b;
    s.distance_m = (speed + a / b) * (1.0 - decay) / b - a / b * dt;
  } else {
    s.speed_m_s = speed - a * dt;
    s.distance_m = (speed + std::max(s.speed_m_s, 0.0)) / 2.0 * dt;
  }
  s.distance_m = std::max(0.0, s.distance_m);
  if (s.speed_m_s <= ball.stop_speed_m_s) s.speed_m_s = 0.0;
  return s;
}

double RollDistance(const BallModel& ball, double v0) {
  const double a = ball.decel_m_s2, b = ball.drag_per_s;
  const double v1 = std::max(0.0, v0 - ball.stop_speed_m_s);  // rolls until it is slower than the stop speed
  if (b <= 1e-12) return a > 0.0 ? v1 * (v0 + ball.stop_speed_m_s) / (2.0 * a) : 0.0;
  if (a <= 1e-12) return v1 / b;
  // x = (v0 - vs)/b - a/b^2 ln((a + b v0) / (a + b vs))
  return v1 / b - a / (b * b) * std::log((a + b * v0) / (a + b * ball.stop_speed_m_s));
}

double LaunchSpeedFor(const BallModel& ball, double distance_m) {
  if (distance_m <= 0.0) return 0.0;
  // RollDistance grows with the speed: bisect.
  double lo = 0.0, hi = 1.0;
  while (RollDistance(ball, hi) < distance_m && hi < 1e4) hi *= 2.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (RollDistance(ball, mid) < distance_m ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Eigen::Vector2d KickVelocity(const Field2dModel& model, int type, double direction_rad, Rng* rng) {
  const RobotTypeModel& t = TypeOf(model, type);
  double distance = t.kick_distance_m, direction = direction_rad;
  if (rng && !t.kicks.empty()) {
    const auto i = std::min(t.kicks.size() - 1, static_cast<std::size_t>(rng->Uniform01() * static_cast<double>(t.kicks.size())));
    distance = t.kicks[i].distance_m;
    direction += t.kicks[i].direction_error_rad;
  }
  return LaunchSpeedFor(model.ball, distance) * Eigen::Vector2d(std::cos(direction), std::sin(direction));
}

}  // namespace nomo::field2d
