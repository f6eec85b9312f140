#pragma once
// The referee of the embedded simulator: play modes and their transitions, kick-offs, set pieces,
// goals, halves, drop balls, beaming rules, team composition and the automatic fouls, as rcssserver3d's
// SoccerRuleAspect applies them (reference section 4e). It runs after every physics step on the
// Simulation and the list of registered players.

#include <array>
#include <map>
#include <optional>
#include <vector>

#include "nomo/core/field.h"
#include "nomo/core/foul_type.h"
#include "nomo/core/game_state.h"
#include "nomo/core/rng.h"
#include "nomo/simserver/charging_rule.h"
#include "nomo/core/rules.h"
#include "nomo/simserver/self_collision_rule.h"
#include "nomo/simserver/simulation.h"
#include "nomo/simserver_client/monitor_scene.h"

namespace nomo::sim {

struct Player {
  int robot_id = -1;
  Side side = Side::kLeft;
  int unum = 0;
  int robot_type = 0;
};


// What the referee did with a (pass) request.
enum class PassModeAnswer { kStarted, kNotPlayOn, kTooSoon, kTeammateTouching, kBallMoving, kTooFar, kOpponentNear };
std::string_view ToString(PassModeAnswer a);

class Referee {
 public:
  // `seed`: the random order in which the rules visit teams and players (the server shuffles them).
  Referee(const FieldGeometry& field, const Rules& rules, std::uint64_t seed = 1);

  const GameState& state() const { return state_; }
  int half() const { return half_; }
  const std::vector<wire::Foul>& fouls() const { return fouls_; }
  // Beaming is allowed before kick-off and during goal pauses.
  bool BeamAllowed() const;
  // Fouls and most rules pause in BeforeKickOff, Goal_* and GameOver.
  bool Paused() const;
  // Joints of a robot frozen by the self-collision rule: commands to them are forced to zero.
  bool JointFrozen(int robot_id, JointId joint) const;

  // Team composition (naosoccersim.rb): may a robot of `type` join a team whose robots have `types`?
  Status CheckComposition(const std::vector<int>& types, int type) const;

  // Where robot `robot_id` goes when taken off the field (incapable foul, trainer (repos ...)): beside
  // the field on the side away from the ball, x = +-0.6 (7 - unum) (SoccerRuleAspect), upright, facing
  // the field. That spot is the same for a left and a right player whose numbers add up to 14, and the
  // real server puts the second into the first. Here (a deviation), while any body of another robot is
  // within the agent radius of the spot, the spot moves a row further out, two agent radii per row.
  Pose3 OffFieldPose(Side side, int unum, const Simulation& sim, int robot_id) const;

  // Trainer commands.
  void SetPlayMode(PlayMode mode, Simulation& sim);
  void KickOff(std::optional<Side> side, Simulation& sim);
  void DropBall(Simulation& sim, const std::vector<Player>& players, bool at_current_position);
  void SetGameTime(double t_s) { state_.game_time_s = t_s; }
  void SetScore(int left, int right) {
    state_.score_left = left;
    state_.score_right = right;
  }

  // (pass) from player `p` (reference 4e): in PlayOn, with the ball still and within reach, no
  // teammate touching it, no opponent near it and the team's last pass mode long enough ago, the
  // play mode becomes pass_left/right.
  PassModeAnswer RequestPassMode(const Player& p, Simulation& sim, const std::vector<Player>& players);
  // Seconds the team must still wait before it may score (0 when it may), for the monitor header.
  double PassModeScoreWait(Side side) const;

  // One cycle, after the physics step.
  void Update(Simulation& sim, const std::vector<Player>& players);

  // A player's foul counters (tests and tools): cycles in the server's units.
  // The starting values are the server's after a reset.
  struct FoulCounters {
    int not_standing = 0;        // cycles in the field with the torso below 0.25 m, cumulative
    int ground = 0;              // cycles in a row below 0.15 m
    int standing = 250;          // cycles in a row at or above 0.25 m
    int charging = 10;           // cycles since the last neutral contact
    int since_ball_touch = 50;
    int since_moved = 50;        // cycles since the referee moved the player
    int foul_cycles = 0;         // the called foul's count: 1 when called, then the lift's cycles
    std::optional<FoulType> foul;
  };
  std::optional<FoulCounters> Counters(int robot_id) const;

 private:
  static constexpr int kVelocitySamples = 3;  // AVERAGE_VELOCITY_MEASUREMENTS
  struct PlayerState {
    FoulCounters counters;
    std::array<Eigen::Vector2d, kVelocitySamples> velocities{};  // torso, ring over the last cycles
    int velocity_slot = 0;
    SelfCollisionRule self_collision;
    bool in_own_area = false;
    int area_entry_order = 0;
    bool touched_alone_last_cycle = true;  // its touch group last cycle was itself only
  };
  void ChangeMode(PlayMode mode);
  void StartSetPiece(PlayMode mode, const Eigen::Vector2d& spot, Simulation& sim);
  void HoldBall(Simulation& sim, const Eigen::Vector2d& spot);
  void KeepAway(Simulation& sim, const std::vector<Player>& players, Side kicking, const Eigen::Vector2d& ball,
                double own_repel_m, double opponent_min_m, bool opponents_out_of_area);
  void KickOffPositions(Simulation& sim, const std::vector<Player>& players, Side kicking);
  void PushOutOfOpponentHalf(Simulation& sim, const std::vector<Player>& players);
  void CheckBall(Simulation& sim, const std::vector<Player>& players);
  void Fouls(Simulation& sim, const std::vector<Player>& players);
  void CountStanding(Simulation& sim, const std::vector<Player>& players);
  void Charging(Simulation& sim, const std::vector<Player>& players);
  void SelfCollisions(Simulation& sim, const std::vector<Player>& players);
  void IllegalDefence(Simulation& sim, const std::vector<Player>& players);
  void Incapable(const std::vector<Player>& players);
  void TouchGroups(Simulation& sim, const std::vector<Player>& players);
  void ClearPlayers(Simulation& sim, const std::vector<Player>& players);
  void ResetFoulCounters(PlayerState& ps) const;
  bool Enforceable(int robot_id) const;
  void SampleVelocities(Simulation& sim, const std::vector<Player>& players);
  void PassModeScoring(const std::vector<const Player*>& touching, const Eigen::Vector2d& ball);
  void RecordFoul(FoulType type, const Player& p);
  void MovePlayer(Simulation& sim, const Player& p, const Eigen::Vector2d& xy_world);
  void PlacePlayer(Simulation& sim, const Player& p, const Pose3& T_world_torso);
  const Player* PlayerOf(const std::vector<Player>& players, int robot_id) const;  // nullptr: not a player

  FieldGeometry field_;
  Rules rules_;
  GameState state_;
  int half_ = 1;
  std::optional<Side> first_kick_off_;  // team of the first half's kick-off
  double mode_time_s_ = 0.0;            // time since the current mode began (runs in every mode)
  Eigen::Vector2d spot_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d previous_ball_ = Eigen::Vector3d::Zero();
  std::optional<int> last_toucher_;      // robot id
  std::optional<Side> last_touch_side_;
  // Kick-off restrictions (with more than 2 players on the field).
  std::optional<int> kick_off_taker_;
  std::optional<Side> kick_off_side_;
  bool kick_off_team_may_not_score_ = false;
  std::map<int, PlayerState> players_;
  int area_entries_ = 0;
  std::vector<wire::Foul> fouls_;
  ChargingSettings charging_;
  Rng rng_;
  // Pass mode, per team (index 0 left, 1 right): when it was last in pass mode (game time), where the
  // ball was, and whether it has since made the real pass that lets it score.
  struct PassModeTeam {
    double last_time_s = -1000.0;
    Eigen::Vector2d ball_m = Eigen::Vector2d::Zero();
    bool ball_left_circle = false;
    int last_toucher_unum = -1;
    bool two_touched = false;
    bool cleared_to_score = false;
  };
  std::array<PassModeTeam, 2> pass_;
};

}  // namespace nomo::sim
