#pragma once
// The team strategy, 2D-league style, as a function of one robot's world state (team frame):
//
// - the situation (our or their kick-off, attack or defence by who reaches the ball first, our or
//   their set piece) picks a formation (config/formations/), whose spots follow the ball;
// - the ten field players are matched each cycle to ten targets: the ball to the one who reaches it
//   first (with hysteresis), and the other nine by the SCRAM assignment on time to reach to the
//   supporter's spot beside the ball, markers on the opponents nearest our goal when they have the
//   ball, and the formation's spots for the rest, with hysteresis; every team-mate computes it from its
//   own beliefs (its sight and what the team says), so they agree as far as their beliefs do;
// - the one who plays the ball takes the best of its candidate actions (ball_decision.h), or the set
//   play of the mode (config/setplays.toml);
// - the goalie keeps to the line between the ball and the goal centre and clears.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nomo/core/coach_plan.h"
#include "nomo/core/error.h"
#include "nomo/core/intent.h"
#include "nomo/core/world_state.h"
#include "nomo/field2d/model.h"
#include "nomo/strategy/ball_decision.h"
#include "nomo/strategy/decision.h"
#include "nomo/strategy/formation.h"

namespace nomo::strategy {

// A set play: where the taker kicks and where its receiver stands, relative to the ball (team
// frame, for a ball on the left half: mirrored for the right), for one kind of set piece.
struct SetPlay {
  Eigen::Vector2d kick_to_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d receiver_at_m = Eigen::Vector2d::Zero();
};
struct SetPlays {
  SetPlay kick_off, kick_in, corner_kick, goal_kick, free_kick;
  double their_distance_m = 2.2;  // how far everyone keeps from the ball at their set pieces (the rule: 2 m)
  // The taker kicks while the set piece is younger than this, then dribbles towards the kick's target
  // instead: a touch starts play, and 15 s without one is a drop ball (a kick's walk and line-up take
  // 7-16 s, config/field2d.toml).
  double kick_within_s = 7.0;
};
Result<SetPlays> LoadSetPlays(const std::string& file);


// The team strategy's data in a config folder: formations/, setplays.toml and field2d.toml.
struct TeamData {
  FormationSet formations;
  SetPlays set_plays;
  field2d::Field2dModel model;
};
Result<TeamData> LoadTeamData(const std::string& config_dir, const FieldGeometry& field);

// What the team strategy remembers from cycle to cycle (the caller keeps it).
struct TeamMemory {
  int ball_player = 0;  // who played the ball last cycle (uniform number; 0: nobody)
  // The last assignment: each field player's (uniform number - 2) target by its identity (a spot's
  // index, or 100 + the rank of a ball, support, lurker or marker target), -1 for none.
  std::array<int, kFormationSpots> target_key{-1, -1, -1, -1, -1, -1, -1, -1, -1, -1};
  bool attacking = false;
  BallAction::Kind last_action = BallAction::Kind::kDribble;  // the ball player's last choice
  Eigen::Vector2d last_target_m = Eigen::Vector2d::Constant(1e9);
  PlayMode mode = PlayMode::kUnknown;  // the play mode, and since when
  double mode_since_s = 0.0;
  // Our kick-off's taker may not touch the ball again before another player: since when it keeps off
  // (the kick-off's end), -1e9 once someone else has been at the ball or the time is up.
  double taker_hands_off_since_s = -1e9;
  std::string role;  // this robot's role of the last decision
  bool followed_plan = false;  // the last decision was the coach's plan's ("goalie", "ball", a spot's name, ...)
};

// The targets of the assignment and who took which, for tests, logs and the tactics lab.
struct TeamPicture {
  Situation situation = Situation::kDefence;
  std::array<Eigen::Vector2d, kFormationSpots> targets{};  // 0: the ball, 1: support, then markers and spots
  std::array<const char*, kFormationSpots> role_names{};
  std::array<int, kFormationSpots> target_of{};  // per field player (uniform number - 2)
  int my_target = -1;
  bool plays_ball = false;  // this robot holds the ball role
};

struct TeamContext {
  const DecisionContext& decision;
  const FormationSet& formations;
  const SetPlays& set_plays;
  const field2d::Field2dModel& model;
  int robot_type = 0;
};

// The situation of the moment for the team.
Situation CurrentSituation(const WorldState& w, const TeamContext& c, bool was_attacking);

// The assignment for the moment (every field player's target), from this robot's beliefs.
TeamPicture Picture(const WorldState& w, const TeamContext& c, TeamMemory& memory);

// Whether a player other than `taker` (our kick-off's taker) has been at the ball, as this robot
// sees it: the release of the taker's keeping off the ball (team.toml hands_off_*).
bool AnotherPlayerAtBall(const WorldState& w, const TeamConfig& team, int taker);

// The situation of a name (SituationName's); nullopt for another.
std::optional<Situation> SituationOfName(const std::string& name);

// This robot's decision. With a coach's plan (fresh: the caller checks its age) that has a target for
// this robot, the plan's says who plays the ball and where the others go; the ball player still
// chooses its action with the ball itself. Without one, its own picture.
Intent TeamDecide(const WorldState& w, const TeamContext& c, TeamMemory& memory, TeamPicture* picture = nullptr,
                  const CoachPlan* plan = nullptr);

}  // namespace nomo::strategy
