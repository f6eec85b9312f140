#pragma once
// Whole 2D games of the real strategy: every robot of a 2D match decides with the agents' own
// strategy::PlayerIntent (WorldState in, Intent out) from its own noisy view of the 2D state (the
// world model's measured errors, field2d's observation model), and a 2D skill layer carries the
// intent out with the measured walk, kick and fall model (config/field2d.toml): a kick waits out its
// type's measured line-up on the ball, then holds the robot for the kick motion; a dribble pushes the
// ball with the robot's disc.

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lab/team_spec.h"
#include "nomo/core/error.h"
#include "nomo/core/field.h"
#include "nomo/core/rules.h"
#include "nomo/field2d/match.h"

namespace nomo::tactics {

struct LabOptions {
  // Each player decides this often (staggered over the team); the skill layer acts every step.
  double decide_every_s = 0.1;
  bool noise = true;  // decide on the observation model's noisy view (false: the exact 2D state)
  double pass_min_m = 1.0;  // a pass: the ball this far from the passer's touch (as config/match.toml's pass_min_m)
  // A log frame every this many steps (0: no log).
  int log_every_steps = 5;
  // Players who stand still whatever happens (scenarios), per side (0 left, 1 right).
  std::array<std::vector<int>, 2> standing;
};

struct GameResult {
  std::uint64_t seed = 0;
  field2d::MatchResult match;
  std::array<int, 2> kicks{};  // kicks released per side
  double seconds = 0.0;        // wall time of the game
  bool remote = false;         // played on another rank: only the scores, passes and kicks came back
};

// Writes one 2D game as JSON lines: a header ({"format": "nomo-tactics-log", "version": 1, field,
// teams, seed}), then a frame per `log_every_steps` ({"t", "mode", "score", "ball": [x, y], "robots":
// [[side (0 left), unum, type, x, y, heading, fallen], ...]}), world frame, metres and radians.
class GameLog {
 public:
  static Result<std::unique_ptr<GameLog>> Open(const std::string& file);
  void Header(const FieldGeometry& field, const std::string& left, const std::string& right, std::uint64_t seed);
  void Frame(const field2d::State2d& state, const GameState& game);
  Status Close();

 private:
  explicit GameLog(std::FILE* f) : f_(f) {}
  std::FILE* f_ = nullptr;
};

struct LabWorld {
  FieldGeometry field;
  Rules rules;
  field2d::Field2dModel model;
};
Result<LabWorld> LoadLabWorld(const std::string& config_dir);

// A 2D game from a given start (a scenario's): `start` holds the robots on the field and the ball, in
// play mode `mode`; a later kick-off puts the robots back where `start` had them. `on_step` is called
// after every step and returns false to stop. Deterministic for its seed.
Status PlayFrom(const LabWorld& world, const TeamSpec& left, const TeamSpec& right, const field2d::State2d& start, PlayMode mode,
                std::uint64_t seed, const LabOptions& options, const std::function<bool(const field2d::Match2d&)>& on_step,
                GameLog* log = nullptr);

// One full game (both halves of the rules' half time), deterministic for its seed.
Result<GameResult> PlayGame(const LabWorld& world, const TeamSpec& left, const TeamSpec& right, std::uint64_t seed,
                            const LabOptions& options, GameLog* log = nullptr);

}  // namespace nomo::tactics
