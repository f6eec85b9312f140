#include "nomo/agent/agent.h"

#include <algorithm>
#include <cmath>

#include "nomo/core/sim_clock.h"

namespace nomo::agent {
namespace {
// --deterministic: a time budget no plan reaches; the iteration budget ends every plan.
constexpr double kNoPlanTimeBudgetS = 3600.0;
}  // namespace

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
  auto formations = strategy::LoadFormationSet(o.config_dir + "/formations", a->field_);
  if (!formations) return formations.error();
  a->formations_ = *formations;
  auto set_plays = strategy::LoadSetPlays(o.config_dir + "/setplays.toml");
  if (!set_plays) return set_plays.error();
  a->set_plays_ = *set_plays;
  auto model2d = field2d::LoadField2dModel(o.config_dir + "/field2d.toml");
  if (!model2d) return model2d.error();
  a->model2d_ = *model2d;
  auto imu = LoadAttitudeConfig(o.config_dir + "/imu.toml");
  if (!imu) return imu.error();
  a->attitude_ = AttitudeFilter(*imu);
  auto wm = LoadWorldModelConfig(o.config_dir + "/worldmodel.toml");
  if (!wm) return wm.error();
  a->world_model_ = std::make_unique<WorldModel>(a->field_, a->model_, *wm, o.team_name);
  auto motion = loco::MotionController::Create(a->model_, o.config_dir);
  if (!motion) return motion.error();
  a->motion_ = std::move(motion).value();
  auto skills = LoadSkillConfig(o.config_dir + "/skills.toml");
  if (!skills) return skills.error();
  SkillConfig skill_config = *skills;
  if (o.deterministic) skill_config.path.max_time_s = kNoPlanTimeBudgetS;
  a->skills_ = std::make_unique<Skills>(a->motion_->Limits(), skill_config);
  return a;
}

const Actions& Agent::Step(const Perception& p) {
  actions_ = Actions{};
  const double dt = last_time_s_ < 0 ? kCycleSeconds : std::clamp(p.server_time_s - last_time_s_, 0.0, 0.2);
  last_time_s_ = p.server_time_s;
  ++cycles_;

  const Attitude& attitude = attitude_.Update(p, dt);
  const WorldState& w = world_model_->Update(p, attitude, Odometry{motion_status_.forward_m_s, motion_status_.side_m_s});
  const strategy::DecisionContext decision{field_, team_, motion_->Limits(), options_.strategy};
  const strategy::TeamContext team_play{decision, formations_, set_plays_, model2d_, model_.type};
  const double plan_age_s = coach_plan_ ? p.server_time_s - coach_plan_->time_s : 1e9;
  // A plan from the future is a coach of another game (or a clock gone wrong): not followed.
  const bool fresh = plan_age_s >= -kCycleSeconds && plan_age_s <= team_.play.plan_max_age_s;
  const strategy::PlayerContext context{decision, options_.behavior, motion_status_, &team_play, fresh ? &*coach_plan_ : nullptr};
  memory_.team.followed_plan = false;
  intent_ = strategy::PlayerIntent(w, context, memory_);
  follows_plan_ = memory_.team.followed_plan;
  if (w.game.play_mode == PlayMode::kPlayOn) {
    const std::int64_t cycle = std::llround(p.server_time_s / kCycleSeconds);
    const auto extend = [cycle](CycleRuns& runs) {
      if (!runs.empty() && runs.back().second + 1 >= cycle) {
        runs.back().second = std::max(runs.back().second, cycle);
      } else {
        runs.emplace_back(cycle, cycle);
      }
    };
    extend(play_on_cycles_);
    if (intent_.plays_ball) extend(ball_role_cycles_);
  }
  if (intent_.beam_in_team) {
    const Pose2& b = *intent_.beam_in_team;
    actions_.beam = BeamRequest{b.x(), b.y(), b.heading()};
    world_model_->OnBeam(b);
  }
  actions_.pass = intent_.request_pass_mode;
  if (intent_.say) actions_.say = *intent_.say;
  request_ = skills_->Execute(intent_, w, p.server_time_s);
  motion_status_ = motion_->Step(request_, p, attitude, dt, actions_.joint_velocity_rad_s);
  return actions_;
}

}  // namespace nomo::agent
