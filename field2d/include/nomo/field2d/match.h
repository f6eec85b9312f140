#pragma once
// A whole 2D game on the field2d world, with the referee's 2D subset and the same rules file as
// nomo-sim (config/rules.toml): kick-off (every robot back on its kick-off spot, the ball at the
// centre, the first touch starts play), goals (the score, the goal pause, then the kick-off for the
// team that conceded), the ball out (kick-in, corner or goal kick at the 3D referee's spots, the
// opponents kept free_kick_distance off until the first touch after the pause; a drop ball after
// drop_ball_time_s without one), half time (the other team kicks off) and GameOver; and the two fouls
// that move a player without taking it off, as nomo-sim's referee (and rcssserver3d 0.7.3's) judge
// them: touching (robots in contact form groups; a robot alone the step before whose joining makes a
// group larger than max_touch_group_size is moved agent_radius_m straight away from the group's
// centre, or the last opponent in it is, if the other team has the majority; goalies exempt; a group
// still too large has every member checked) and illegal defence (more than max_players_in_own_area in
// the own penalty area: the latest non-goalie entrant is put agent_radius_m outside its nearest edge),
// illegal defence first, as the 3D referee judges them.

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "nomo/core/field.h"
#include "nomo/core/game_state.h"
#include "nomo/core/rng.h"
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
  // Per side (0 left, 1 right): robot touches of the ball (each robot in each step it touched or
  // kicked it); passes
  // (a touch followed by a team-mate's next touch, pass_min_m or more on, as nomo-match's record
  // counts them); robots felled by contacts.
  std::array<int, 2> touches{}, passes{}, falls{};
  // The referee's fouls that move a player, per side of the offender: touching (a third robot joining
  // a touch group) and illegal defence (a fourth player in the own penalty area).
  std::array<int, 2> touching_fouls{}, illegal_defence{};
  // In play: each robot of each new contact (as nomo-match's record counts them).
  int robot_contacts = 0;
};

class Match2d {
 public:
  // `kick_off`: every robot on its kick-off spot (world frame); the ball is put at the centre. `seed`:
  // the world's generator (World2d::Seed).
  Match2d(const FieldGeometry& field, const Field2dModel& model, const Rules& rules, State2d kick_off, std::uint64_t seed = 1);

  // One step of `dt_s`: both policies, the world, the referee.
  Status Step(const Policy& left, const Policy& right, double dt_s = 0.02);
  // Steps until GameOver.
  Result<MatchResult> Play(const Policy& left, const Policy& right, double dt_s = 0.02);

  // Puts the world in `state` and the game in `mode` (scenarios, tests); the score and time stay.
  void SetState(const State2d& state, PlayMode mode);

  const GameState& game() const { return game_; }
  State2d state() const { return world_.state(); }
  const MatchResult& result() const { return result_; }
  // The robot last on the ball since the last kick-off or SetState (side, uniform number), if any.
  std::optional<std::pair<Side, int>> last_toucher() const;
  // A pass is counted from this far on (config/match.toml's pass_min_m).
  void set_pass_min_m(double m) { pass_min_m_ = m; }

 private:
  void KickOff(Side side);
  void SetPiece(PlayMode mode, const Eigen::Vector2d& spot);
  void KeepOpponentsOff(Side kicking, const Eigen::Vector2d& spot);
  void Mode(PlayMode m);
  void Fouls(const State2d& after, const StepEvents& events);

  FieldGeometry field_;
  Rules rules_;
  World2d world_;
  State2d kick_off_;
  GameState game_;
  MatchResult result_;
  double mode_time_s_ = 0.0;
  int half_ = 1;
  double pass_min_m_ = 1.0;
  Rng rng_{1};  // the touching rule's shuffles
  std::vector<char> alone_;   // per robot: in no touch group (or a group of one) the step before
  std::vector<char> in_area_;  // per robot: in its own penalty area the step before
  std::vector<long> area_entry_;
  long area_entries_ = 0;
  std::vector<std::pair<int, int>> contacts_;  // the robot pairs touching after the last step
  std::optional<Side> last_touch_;
  int last_toucher_ = -1;  // robot index of the last touch (-1: none since the last kick-off)
  Eigen::Vector2d last_touch_at_ = Eigen::Vector2d::Zero();
  std::vector<Command2d> commands_, right_commands_;
};

}  // namespace nomo::field2d
