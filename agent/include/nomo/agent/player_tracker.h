#pragma once
// Teammates and opponents from their seen body parts (head, lower arms, feet), in world coordinates:
// position (the feet's midpoint when seen, else the head), heading when both arms or both feet are seen
// (perpendicular to the left-right line), fallen when the head is low, and the age of the last sighting.

#include <array>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "nomo/core/perception.h"

namespace nomo::agent {

struct TrackedPlayer {
  int unum = 0;
  bool teammate = false;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_m_s = Eigen::Vector2d::Zero();
  std::optional<double> heading_rad;
  bool fallen = false;
  double last_seen_s = 0.0;
};

// config/worldmodel.toml [players].
struct PlayerTrackerConfig {
  double fallen_head_height_m = 0.3;  // a head below this is a robot on the ground
  double forget_after_s = 10.0;       // a track not seen for this long is dropped
  double velocity_weight = 0.3;       // each sighting's share in the smoothed velocity
};

class PlayerTracker {
 public:
  explicit PlayerTracker(const PlayerTrackerConfig& config = {}) : config_(config) {}

  // One seen player, its parts already in world coordinates (absent parts nullopt).
  void Observe(bool teammate, int unum, const std::array<std::optional<Eigen::Vector3d>, kSeenBodyPartCount>& parts_in_world,
               double time_s);
  // Drops tracks older than forget_after_s.
  void Age(double time_s);
  void Clear() { tracks_.clear(); }

  const std::map<std::pair<bool, int>, TrackedPlayer>& tracks() const { return tracks_; }

 private:
  PlayerTrackerConfig config_;
  std::map<std::pair<bool, int>, TrackedPlayer> tracks_;
};

}  // namespace nomo::agent
