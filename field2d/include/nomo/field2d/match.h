#pragma once
// A whole 2D game on the field2d world, with the referee's 2D subset and the same rules file as
// nomo-sim (config/rules.toml): kick-off (every robot back on its kick-off spot, the ball at the
// centre, the first touch starts play), goals (the score, the goal pause, then the kick-off for the
// team that conceded), the ball out (kick-in, corner or goal kick at the 3D referee's spots, the
// opponents kept free_kick_distance off until the first touch after the pause; a drop ball after
// drop_ball_time_s without one), half time (the other team kicks off) and GameOver.

#include <functional>
#include <optional>
#include <vector>

#include "nomo/core/field.h"
#include "nomo/core/game_state.h"
#include "nomo/core/rules.h"
#include "nomo/field2d/world.h"

namespace nomo::field2d {

// A team's policy: one command per robot of the state (in state order; the other team's are ignored).
using Policy = std::function<void(const State2d& state, const GameState& game, std::vector<Command2d>& commands)>;

struct MatchResult {
  int score_left = 0;
  int score_right = 0;
  double game_time_s = 0.0;
  int steps = 0;
  int kick_ins = 0, corners = 0, goal_kicks = 0, drop_balls = 0;
};

class Match2d {
 public:
  // `kick_off`: every robot on its kick-off spot (world frame); the ball is put at the centre.
  Match2d(const FieldGeometry& field, const Field2dModel& model, const Rules& rules, State2d kick_off);

  // One step of `dt_s`: both policies, the world, the referee.
  Status Step(const Policy& left, const Policy& right, double dt_s = 0.02);
  // Steps until GameOver.
  Result<MatchResult> Play(const Policy& left, const Policy& right, double dt_s = 0.02);

  // Puts the world in `state` and the game in `mode` (scenarios, tests); the score and time stay.
  void SetState(const State2d& state, PlayMode mode);

  const GameState& game() const { return game_; }
  State2d state() const { return world_.state(); }
  const MatchResult& result() const { return result_; }

 private:
  void KickOff(Side side);
  void SetPiece(PlayMode mode, const Eigen::Vector2d& spot);
  void KeepOpponentsOff(Side kicking, const Eigen::Vector2d& spot);
  void Mode(PlayMode m);

  FieldGeometry field_;
  Rules rules_;
  World2d world_;
  State2d kick_off_;
  GameState game_;
  MatchResult result_;
  double mode_time_s_ = 0.0;
  int half_ = 1;
  std::optional<Side> last_touch_;
  std::vector<Command2d> commands_, right_commands_;
};

}  // namespace nomo::field2d
