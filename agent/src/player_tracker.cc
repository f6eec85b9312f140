#include "nomo/agent/player_tracker.h"

#include <cmath>

namespace nomo::agent {

namespace {
constexpr std::size_t kHead = 0, kRArm = 1, kLArm = 2, kRFoot = 3, kLFoot = 4;
}

void PlayerTracker::Observe(bool teammate, int unum, const std::array<std::optional<Eigen::Vector3d>, kSeenBodyPartCount>& p,
                            double time_s) {
  std::optional<Eigen::Vector2d> position;
  if (p[kRFoot] && p[kLFoot]) {
    position = 0.5 * (p[kRFoot]->head<2>() + p[kLFoot]->head<2>());
  } else if (p[kHead]) {
    position = p[kHead]->head<2>();
  } else {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int n = 0;
    for (const auto& part : p) {
      if (part) {
        sum += part->head<2>();
        ++n;
      }
    }
    if (n == 0) return;
    position = sum / n;
  }
  // The robot's left is -x of its torso: forward = (left - right) turned by -90 degrees.
  std::optional<double> heading;
  auto from_pair = [](const Eigen::Vector3d& right, const Eigen::Vector3d& left) {
    const Eigen::Vector2d l = (left - right).head<2>();
    return std::atan2(-l.x(), l.y());
  };
  if (p[kRArm] && p[kLArm]) {
    heading = from_pair(*p[kRArm], *p[kLArm]);
  } else if (p[kRFoot] && p[kLFoot]) {
    heading = from_pair(*p[kRFoot], *p[kLFoot]);
  }

  TrackedPlayer& t = tracks_[{teammate, unum}];
  const bool fresh = t.unum == 0;
  const double dt = time_s - t.last_seen_s;
  if (!fresh && dt > 1e-6 && dt < 1.0) {
    const Eigen::Vector2d v = (*position - t.position_m) / dt;
    t.velocity_m_s = (1.0 - config_.velocity_weight) * t.velocity_m_s + config_.velocity_weight * v;
  } else {
    t.velocity_m_s.setZero();
  }
  t.unum = unum;
  t.teammate = teammate;
  t.position_m = *position;
  if (heading) t.heading_rad = heading;
  if (p[kHead]) t.fallen = p[kHead]->z() < config_.fallen_head_height_m;
  t.last_seen_s = time_s;
}

void PlayerTracker::Age(double time_s) {
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    it = time_s - it->second.last_seen_s > config_.forget_after_s ? tracks_.erase(it) : std::next(it);
  }
}

}  // namespace nomo::agent
