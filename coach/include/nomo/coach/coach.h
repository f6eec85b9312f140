#pragma once
// The coach: fuses its team's beliefs (the agents' own poses; the ball and the opponents from every
// agent, weighted by their uncertainty and age) into one team belief, and makes the team's plan from
// it with the same strategy library the agents run (situation, formation, the ball player and the SCRAM
// assignment of the others). Plain data in and out: nomo-coach owns the bus.
//
// Only agents whose belief is fresh count; the targets of one that is gone go to those still there,
// the more important first (the ball, the support, the markers, then the formation's spots).

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "nomo/bus/messages.pb.h"
#include "nomo/core/error.h"
#include "nomo/core/field.h"
#include "nomo/core/world_state.h"
#include "nomo/strategy/team_config.h"
#include "nomo/strategy/team_play.h"

namespace nomo::coach {

// config/coach.toml.
struct CoachConfig {
  double rate_hz = 10.0;             // plans per second of simulation time
  double belief_max_age_s = 0.5;     // an agent whose last belief is older is gone
  double ball_max_age_s = 2.0;       // a ball an agent saw longer ago does not count
  double opponent_max_age_s = 1.5;   // nor does an opponent
  double opponent_merge_m = 0.6;     // two sightings this near (and not of two known numbers) are one robot
  double ball_speed_uncertainty_m_s = 0.5;  // a belief's ball grows this uncertain per second of age
  // An opponent sighting's weight: 1 / (base + per_s * age + per_m2 * distance^2).
  double sighting_base = 0.01, sighting_per_s = 0.1, sighting_per_m2 = 0.0025;
};
Result<CoachConfig> LoadCoachConfig(const std::string& file);

// The fused belief of the team at one moment.
struct TeamBelief {
  double time_s = 0.0;
  int agents = 0;  // with a fresh belief
  std::array<bool, kMaxUniformNumber + 1> present{};
  WorldState world;  // seen from the lowest-numbered field player present (its team-mates: the others)
};

class Coach {
 public:
  // The config folder's field.toml, team.toml, formations/, setplays.toml, field2d.toml and coach.toml.
  static Result<std::unique_ptr<Coach>> Create(const std::string& config_dir, std::string team);

  // Keeps the newest belief of each agent (an older one than what it has is ignored, one with a
  // number that is not finite or a negative age is counted and dropped).
  void OnBelief(const bus::AgentBelief& belief);
  std::uint64_t unusable_beliefs() const { return unusable_; }
  // The team belief at `now_s`, seen from field player `as_unum` (0: the lowest-numbered one fresh);
  // nullopt when that one (or every field player) is not fresh.
  std::optional<TeamBelief> Fuse(double now_s, int as_unum = 0) const;
  // The plan at `now_s` (the header is the publisher's); nullopt when no field player is fresh.
  std::optional<bus::TeamPlan> Plan(double now_s);
  const std::string& team() const { return team_; }
  double latest_time_s() const { return latest_s_; }
  const CoachConfig& config() const { return config_; }  // the agents' median time, never going back

 private:
  Coach() = default;
  std::string team_;
  CoachConfig config_;
  FieldGeometry field_;
  strategy::TeamConfig team_config_;
  strategy::TeamData data_;
  strategy::TeamMemory memory_;
  std::array<std::optional<bus::AgentBelief>, kMaxUniformNumber + 1> beliefs_;
  double latest_s_ = -1e9;
  std::uint64_t unusable_ = 0;
};

}  // namespace nomo::coach
