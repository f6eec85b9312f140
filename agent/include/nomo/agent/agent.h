#pragma once
// One player's per-cycle pipeline, perception -> world model -> decision -> skills -> locomotion ->
// actions, with no sockets and no wall clock: the tool around it (nomo-agent) owns the connection, a
// test feeds it recorded or simulated perceptions.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "nomo/agent/skills.h"
#include "nomo/agent/world_model.h"
#include "nomo/core/action.h"
#include "nomo/core/coach_plan.h"
#include "nomo/core/error.h"
#include "nomo/core/intent.h"
#include "nomo/core/world_state.h"
#include "nomo/field2d/model.h"
#include "nomo/locomotion/motion_controller.h"
#include "nomo/strategy/decision.h"
#include "nomo/strategy/player.h"
#include "nomo/strategy/team_config.h"
#include "nomo/strategy/team_play.h"

namespace nomo::agent {

using strategy::Behavior;
using strategy::ParseBehavior;
using strategy::ParseStrategy;

struct AgentOptions {
  std::string config_dir = "config";
  std::string team_name = "NomoFC";
  int unum = 1;
  int robot_type = -1;  // -1: the team file's type for this uniform number
  strategy::StrategyKind strategy = strategy::StrategyKind::kPlay;
  Behavior behavior = Behavior::kPlay;
  // Plan paths by the planner's iteration budget only, without its time budget, so that a run in
  // sync mode repeats exactly whatever the machine's load (scenarios, tests).
  bool deterministic = false;
};

class Agent {
 public:
  static Result<std::unique_ptr<Agent>> Create(const AgentOptions& options);

  // One cycle, glue only: perception -> attitude (from the IMU, once) -> world model -> strategy
  // (PlayerIntent) -> skills -> locomotion -> actions, each stage plain data in and out; the world model reads last cycle's
  // odometry from locomotion's status, strategy its motion state. Scene and init are the caller's
  // (AgentLink::CreateRobot, which consumes the first perception).
  const Actions& Step(const Perception& perception);

  // A coach's plan (from the bus): followed in the cycles while it is fresh (team.toml
  // [team_play] plan_max_age_s), the agent's own decisions otherwise.
  void SetCoachPlan(const CoachPlan& plan) { coach_plan_ = plan; }
  bool follows_plan() const { return follows_plan_; }  // this cycle's decision was a plan's
  const std::string& role() const { return memory_.team.role; }

  const WorldState& world() const { return world_model_->state(); }
  const WorldModel& world_model() const { return *world_model_; }
  const Intent& intent() const { return intent_; }
  const LocomotionRequest& request() const { return request_; }
  const RobotModel& model() const { return model_; }
  int robot_type() const { return model_.type; }
  const loco::MotionController& motion() const { return *motion_; }
  const Skills& skills() const { return *skills_; }
  std::int64_t cycles() const { return cycles_; }
  std::int64_t beams() const { return memory_.beams; }
  const MotionStatus& motion_status() const { return motion_status_; }
  const Attitude& attitude() const { return attitude_.attitude(); }
  // The server cycles (server time / 20 ms) in PlayOn, and those in which this robot held the team's
  // ball role, as runs [first, last] (the match record counts the cycles two team-mates held it).
  using CycleRuns = std::vector<std::pair<std::int64_t, std::int64_t>>;
  const CycleRuns& play_on_cycles() const { return play_on_cycles_; }
  const CycleRuns& ball_role_cycles() const { return ball_role_cycles_; }

 private:
  Agent() = default;

  AgentOptions options_;
  RobotModel model_;
  FieldGeometry field_;
  strategy::TeamConfig team_;
  strategy::FormationSet formations_;
  strategy::SetPlays set_plays_;
  field2d::Field2dModel model2d_;
  AttitudeFilter attitude_;
  std::unique_ptr<WorldModel> world_model_;
  std::unique_ptr<loco::MotionController> motion_;
  std::unique_ptr<Skills> skills_;
  Intent intent_;
  LocomotionRequest request_;
  Actions actions_;
  strategy::PlayerMemory memory_;
  MotionStatus motion_status_;
  std::optional<CoachPlan> coach_plan_;
  bool follows_plan_ = false;
  double last_time_s_ = -1.0;
  std::int64_t cycles_ = 0;
  CycleRuns play_on_cycles_, ball_role_cycles_;
};

}  // namespace nomo::agent
