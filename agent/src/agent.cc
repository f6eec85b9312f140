#include "nomo/agent/agent.h"

#include <algorithm>

#include "nomo/core/sim_clock.h"

namespace nomo::agent {

Result<Behavior> ParseBehavior(const std::string& name) {
  if (name == "play") return Behavior::kPlay;
  if (name == "stand") return Behavior::kStand;
  if (name == "walk-forward") return Behavior::kWalkForward;
  if (name == "kick") return Behavior::kKick;
  return Error{"unknown behavior \"" + name + "\" (play, stand, walk-forward, kick)"};
}

Result<strategy::StrategyKind> ParseStrategy(const std::string& name) {
  if (name == "play") return strategy::StrategyKind::kPlay;
  if (name == "chase") return strategy::StrategyKind::kChase;
  return Error{"unknown strategy \"" + name + "\" (play, chase)"};
}

Result<std::unique_ptr<Agent>> Agent::Create(const AgentOptions& o) {
  std::unique_ptr<Agent> a(new Agent());
  a->options_ = o;
  auto team = strategy::LoadTeamConfig(o.config_dir + "/team.toml");
  if (!team) return team.error();
  a->team_ = *team;
  if (o.unum < 1 || o.unum > kMaxUniformNumber) return Error{"uniform number " + std::to_string(o.unum) + " is not in 1-11"};
  const int type = o.robot_type >= 0 ? o.robot_type : a->team_.players[static_cast<std::size_t>(o.unum)].robot_type;
  auto model = LoadRobotModel(o.config_dir, type);
  if (!model) return model.error();
  a->model_ = *model;
  auto field = LoadFieldGeometry(o.config_dir + "/field.toml");
  if (!field) return field.error();
  a->field_ = *field;
  auto wm = LoadWorldModelConfig(o.config_dir + "/worldmodel.toml");
  if (!wm) return wm.error();
  a->world_model_ = std::make_unique<WorldModel>(a->field_, a->model_, *wm, o.team_name);
  auto motion = loco::MotionController::Create(a->model_, o.config_dir);
  if (!motion) return motion.error();
  a->motion_ = std::move(motion).value();
  auto skills = LoadSkillConfig(o.config_dir + "/skills.toml");
  if (!skills) return skills.error();
  a->skills_ = std::make_unique<Skills>(a->motion_->Limits(), *skills);
  return a;
}

void Agent::MaybeBeam(const Perception& p) {
  const WorldState& w = world_model_->state();
  const PlayMode mode = p.game.play_mode;
  if (!strategy::BeamAllowed(mode) || w.unum == 0) return;
  // Once on entering the mode, again every rebeam_interval_s while it lasts (a robot knocked over keeps its spot).
  if (mode == last_mode_ && p.server_time_s - last_beam_s_ < team_.rebeam_interval_s) return;
  Pose2 target = strategy::KickOffPose(team_, w.unum);
  // The kick-off taker (and the kick challenge) stand lined up behind the ball for the right-foot kick,
  // taker_behind_ball_m back: in BeforeKickOff a robot within AgentRadius (0.4 m) of the halfway line is
  // pushed back to 2.5 m (beams carry 5 cm of noise).
  const LocomotionLimits l = motion_->Limits();
  const Pose2 at_ball(-team_.taker_behind_ball_m, -l.kick_spot_left_m, 0.0);
  if (options_.behavior == Behavior::kKick || (options_.behavior == Behavior::kPlay && w.unum == team_.kickoff_taker)) target = at_ball;
  actions_.beam = BeamRequest{target.x(), target.y(), target.heading()};
  world_model_->OnBeam(target);
  last_beam_s_ = p.server_time_s;
  ++beams_;
}

const Actions& Agent::Step(const Perception& p) {
  actions_ = Actions{};
  const double dt = last_time_s_ < 0 ? kCycleSeconds : std::clamp(p.server_time_s - last_time_s_, 0.0, 0.2);
  last_time_s_ = p.server_time_s;
  ++cycles_;

  const loco::WalkRequest odo = motion_->Odometry();
  const WorldState& w = world_model_->Update(p, Odometry{odo.forward_m_s, odo.side_m_s});
  MaybeBeam(p);
  last_mode_ = p.game.play_mode;

  strategy::DecisionContext context{field_, team_, motion_->Limits(), options_.strategy};
  switch (options_.behavior) {
    case Behavior::kPlay:
      intent_ = strategy::Decide(w, context);
      actions_.pass = intent_.request_pass_mode;
      break;
    case Behavior::kStand:
      intent_ = Intent{};
      break;
    case Behavior::kWalkForward:
      intent_ = Intent{};
      if (!strategy::BeamAllowed(w.game.play_mode) && w.game.play_mode != PlayMode::kGameOver) intent_.kind = Intent::Kind::kWalkForward;
      break;
    case Behavior::kKick:
      intent_ = Intent{};
      if (!strategy::BeamAllowed(w.game.play_mode) && w.game.play_mode != PlayMode::kGameOver && w.ball.known) {
        intent_.kind = Intent::Kind::kKick;
        intent_.ball_target_in_team_m = Eigen::Vector2d(field_.HalfLength(), 0.0);
      }
      break;
  }
  // The kick-off taker may not touch the ball again before another player has: after its kick it
  // keeps away for a while.
  if (motion_->kicking() && strategy::IsOurKickOff(w.game.play_mode, w.side)) hands_off_until_s_ = p.server_time_s + team_.taker_hands_off_s;
  if (p.server_time_s < hands_off_until_s_) {
    // Until someone else has been at the ball (as far as we can see).
    for (const auto* players : {&w.teammates, &w.opponents}) {
      for (const PlayerState& o : *players) {
        if (o.age_s < 0.5 && (o.position_in_team_m - w.ball.position_in_team_m).norm() < team_.hands_off_release_m) hands_off_until_s_ = p.server_time_s;
      }
    }
  }
  if (p.server_time_s < hands_off_until_s_ && (intent_.kind == Intent::Kind::kKick || intent_.kind == Intent::Kind::kDribble)) {
    intent_ = Intent{};
  }
  request_ = skills_->Execute(intent_, w, p.server_time_s);
  if (motion_->kicks_started() > 0 && options_.behavior == Behavior::kKick && !motion_->kicking()) request_.motion = LocomotionRequest::Motion::kStand;
  motion_->Step(request_, p, dt, actions_.joint_velocity_rad_s);
  return actions_;
}

}  // namespace nomo::agent
