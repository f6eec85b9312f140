#pragma once
// The fast 2D field: a Box2D 2.4 world of the field in metres, top-down (the 3D world's goals and
// outer walls as static bodies, the ball as a dynamic disc, each robot as a disc of its type), with
// the dynamics measured from nomo-sim (Field2dModel). World frame as the 3D world's: x towards the
// right team's goal, origin at the centre spot. Deterministic for a seed: Box2D's solver is, and the
// one random draw (does a new contact between two robots fell each of them, at the measured rate) comes
// from the world's seeded generator.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "nomo/core/error.h"
#include "nomo/core/field.h"
#include "nomo/core/game_state.h"
#include "nomo/core/pose2.h"
#include "nomo/field2d/model.h"

namespace nomo::field2d {

struct Robot2d {
  Side side = Side::kLeft;
  int unum = 1;
  int type = 0;
  Pose2 pose;  // world frame; heading 0 = facing +x
  Eigen::Vector2d velocity_m_s = Eigen::Vector2d::Zero();  // world frame
  double turn_rad_s = 0.0;
  double fallen_s = 0.0;  // left of a fall (its type's get-up time): no walking, turning or kicking
};

struct Ball2d {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_m_s = Eigen::Vector2d::Zero();
};

// The whole 2D state, plain data.
struct State2d {
  double time_s = 0.0;
  Ball2d ball;
  std::vector<Robot2d> robots;
};

// One robot's command for a step: walk velocities in its own frame (forward, to the left,
// counter-clockwise), clamped to its type's limits; or a kick that sets the ball's velocity (world
// frame) when the ball is within its type's kick reach.
struct Command2d {
  double forward_m_s = 0.0;
  double side_m_s = 0.0;
  double turn_rad_s = 0.0;
  std::optional<Eigen::Vector2d> kick_velocity_m_s;
};

// What happened in a step.
struct StepEvents {
  std::optional<Side> goal_for;  // the team that scored: the ball crossed a goal line between the posts
  bool ball_out = false;         // over a touch or goal line elsewhere
  std::vector<int> ball_touched_by;  // robot indices that touched or kicked the ball
  std::vector<int> fell;             // robot indices a new contact with another robot felled
  std::vector<std::pair<int, int>> robot_contacts;  // robot index pairs (i < j) touching after the step
};

// The ball's centre moving from `before` to `after`: a goal if it crossed a goal line between the posts
// (goal_for: the team that scores), out if it crossed a goal or touch line elsewhere, as the 3D
// referee judges it. `crossing` is where it crossed.
struct LineCrossing {
  std::optional<Side> goal_for;
  bool out = false;
  Eigen::Vector2d crossing = Eigen::Vector2d::Zero();
};
LineCrossing CrossLines(const FieldGeometry& field, const Eigen::Vector2d& before, const Eigen::Vector2d& after);

class World2d {
 public:
  World2d(const FieldGeometry& field, const Field2dModel& model);
  ~World2d();
  World2d(const World2d&) = delete;
  World2d& operator=(const World2d&) = delete;

  // Replaces the world's state (robots are created or removed to match).
  void Reset(const State2d& state);
  // Puts robot `index` at `position_m` (the referee moving a player), still, keeping everything else:
  // its heading, its fall, the contacts of the others.
  void MoveRobot(std::size_t index, const Eigen::Vector2d& position_m);
  // The generator of the contact falls (seed 1 unless set).
  void Seed(std::uint64_t seed);
  // One step of `dt_s` with one command per robot (in state order). A non-finite command, or the
  // wrong number of them, is refused: nothing is stepped.
  Result<StepEvents> Step(double dt_s, const std::vector<Command2d>& commands);
  State2d state() const;
  // The ball's kinetic energy plus the robots' (tests: without commands it never grows).
  double KineticEnergy() const;

  const FieldGeometry& field() const { return field_; }
  const Field2dModel& model() const { return model_; }

 private:
  struct Impl;
  FieldGeometry field_;
  Field2dModel model_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nomo::field2d
