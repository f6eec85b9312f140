#pragma once
// A scripted match scenario as data (scenarios/*.toml): the set-up (play mode, ball, the players of
// each side with their robot type, pose, strategy, behaviour, standing or lying, coaches), timed
// events (a process killed), and the outcome as predicates over the game's events, with how many of
// N seeds must pass. Placed through the trainer port, so one file runs on nomo-sim and on a real
// rcssserver3d; `field2d` runs the predicates it can decide. The format is docs/scenarios.md.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nomo/core/error.h"
#include "nomo/core/field.h"
#include "nomo/core/game_state.h"
#include "nomo/core/play_mode.h"

namespace nomo::scenario {

// A part of the field: a rectangle (either range may be the whole field), a circle, or a named one
// resolved against the field's geometry on load.
struct Area {
  enum class Shape { kRect, kCircle } shape = Shape::kRect;
  Eigen::Vector2d min_m{-1e9, -1e9}, max_m{1e9, 1e9};  // kRect
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();  // kCircle
  double radius_m = 0.0;
  std::string text;  // as written, for messages
  bool Contains(const Eigen::Vector2d& p) const;
};

struct PlayerSetup {
  Side side = Side::kLeft;
  int unum = 1;
  std::optional<int> robot_type;   // default: the team file's for the number
  Eigen::Vector3d pose{0, 0, 0};   // x, y (world, m), heading (world, rad; 0 faces +x)
  std::string strategy;            // play | simple | chase ("": the team's)
  std::string behavior = "play";   // play | stand | walk-forward | kick
  bool lying = false;              // lets itself fall at the start of play, then plays
};

struct TimedEvent {
  double at_s = 0.0;  // scenario time
  enum class Kind { kKillAgent, kKillCoach } kind = Kind::kKillAgent;
  Side side = Side::kLeft;
  int unum = 0;  // kKillAgent
};

// The predicates (docs/scenarios.md has each one's keys and meaning).
enum class PredicateKind {
  kGoal,          // side scores within within_s
  kNoGoal,        // side does not score (within within_s, else the whole run)
  kBallIn,        // the ball is in area within within_s
  kBallNeverIn,   // the ball is never in area
  kNoFoul,        // no foul of kinds (all when empty) by side (both when unset)
  kTouchesBall,   // a player of side (unum if set) is on the ball within within_s
  kPass,          // side completes a pass (from / to if set) within within_s
  kStandsAgain,   // player side/unum is down at some time, then up for hold_s, within within_s
  kReaches,       // player side/unum (any of side if unset) is in area within within_s
  kKeepsOut,      // no player of side (but except) in area (while the play mode is one of modes)
  kNoContact,     // no player of side (unum if set) within contact_m of an opponent, torso to torso
  kGameRunning,   // the game time reaches until_s with the server up
  kExitReported,  // the run's record reports player side/unum as exited with a problem
  kNotMoved,      // no player of side (unum if set) moved by the referee: no jump of jump_m between frames
};

struct Predicate {
  PredicateKind kind = PredicateKind::kGoal;
  std::string name;  // the file's word for it
  std::optional<Side> side;
  std::optional<int> unum, from, to;
  std::optional<double> within_s;
  double hold_s = 1.0;
  double until_s = 0.0;
  std::optional<double> contact_m;  // default: config/match.toml's contact_distance_m
  double jump_m = 0.25;             // kNotMoved: more than this between two frames 0.1 s or less apart
  std::optional<Area> area;
  std::vector<int> except;
  std::vector<int> foul_kinds;      // FoulType indices
  std::vector<PlayMode> modes;
};

struct Scenario {
  std::string file;
  std::string name;         // default: the file's stem
  std::string description;
  double duration_s = 30.0;        // the longest a run lasts (scenario time)
  std::optional<double> half_time_s;  // the rules' half length (default: rules.toml's)
  int seeds = 1;            // runs, seeds 1..seeds unless told otherwise
  int must_pass = 1;        // of them
  PlayMode play_mode = PlayMode::kPlayOn;
  Eigen::Vector3d ball_m{0, 0, 0.042};   // z: the ball's radius unless given
  Eigen::Vector3d ball_vel_m_s = Eigen::Vector3d::Zero();
  std::array<std::string, 2> team_names{"NomoFC", "NomoOpp"};
  std::array<std::string, 2> team_strategy{"play", "play"};
  std::array<bool, 2> coach{false, false};
  std::vector<PlayerSetup> players;
  std::vector<TimedEvent> events;
  std::vector<Predicate> expect;
  bool needs_processes() const;  // kills or exit predicates: not in 2D
};

// Reads and validates one scenario: every error names the file, line and key; an unknown key or
// predicate is an error. `field` resolves named areas and bounds positions.
Result<Scenario> LoadScenario(const std::string& file, const FieldGeometry& field);

std::string SideWord(Side side);  // "left" / "right"

}  // namespace nomo::scenario
