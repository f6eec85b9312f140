#include "nomo/bus/convert.h"

#include <cmath>
#include <string>

namespace nomo::bus {

namespace {

void Set(Vec2* out, const Eigen::Vector2d& v) {
  out->set_x(v.x());
  out->set_y(v.y());
}
Eigen::Vector2d Get(const Vec2& v) { return {v.x(), v.y()}; }

void SetPlayer(SeenPlayer* out, const PlayerState& p) {
  out->set_unum(static_cast<std::uint32_t>(std::max(p.unum, 0)));
  out->set_teammate(p.teammate);
  Set(out->mutable_position_m(), p.position_in_team_m);
  Set(out->mutable_velocity_m_s(), p.velocity_in_team_m_s);
  out->set_has_heading(p.heading_in_team_rad.has_value());
  out->set_heading_rad(p.heading_in_team_rad.value_or(0.0));
  out->set_fallen(p.fallen);
  out->set_age_s(p.age_s);
}

PlayerState GetPlayer(const SeenPlayer& s) {
  PlayerState p;
  p.unum = static_cast<int>(std::min<std::uint32_t>(s.unum(), kMaxUniformNumber));
  p.teammate = s.teammate();
  p.position_in_team_m = Get(s.position_m());
  p.velocity_in_team_m_s = Get(s.velocity_m_s());
  if (s.has_heading()) p.heading_in_team_rad = s.heading_rad();
  p.fallen = s.fallen();
  p.age_s = s.age_s();
  return p;
}

}  // namespace

const char* IntentName(Intent::Kind kind) {
  switch (kind) {
    case Intent::Kind::kStand: return "stand";
    case Intent::Kind::kGoTo: return "goto";
    case Intent::Kind::kDribble: return "dribble";
    case Intent::Kind::kKick: return "kick";
    case Intent::Kind::kWalkForward: return "walk";
  }
  return "?";
}

AgentBelief MakeBelief(const WorldState& w, const Intent& intent, std::string_view team, int robot_type, std::string_view role,
                       bool follows_plan) {
  AgentBelief b;
  FillBelief(w, intent, team, robot_type, role, follows_plan, b);
  return b;
}

void FillBelief(const WorldState& w, const Intent& intent, std::string_view team, int robot_type, std::string_view role,
                bool follows_plan, AgentBelief& b) {
  b.Clear();
  b.set_team(std::string(team));
  b.set_unum(static_cast<std::uint32_t>(std::max(w.unum, 0)));
  b.set_robot_type(static_cast<std::uint32_t>(std::max(robot_type, 0)));
  b.set_side(std::string(ToWireString(w.side)));
  b.set_play_mode(std::string(ToWireString(w.game.play_mode)));
  b.set_game_time_s(w.game.game_time_s);
  const bool left = w.side == Side::kLeft;
  b.set_score_ours(static_cast<std::uint32_t>(left ? w.game.score_left : w.game.score_right));
  b.set_score_theirs(static_cast<std::uint32_t>(left ? w.game.score_right : w.game.score_left));
  b.set_x_m(w.self.pose_in_team.translation().x());
  b.set_y_m(w.self.pose_in_team.translation().y());
  b.set_heading_rad(w.self.pose_in_team.heading());
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) b.add_pose_covariance(w.self.covariance(r, c));
  }
  b.set_localized(w.self.localized);
  b.set_lost(w.self.lost);
  b.set_fallen(w.self.fallen);
  b.set_torso_height_m(w.self.torso_height_m);
  b.set_tilt_rad(w.self.tilt_rad);
  b.set_ball_known(w.ball.known);
  Set(b.mutable_ball_m(), w.ball.position_in_team_m);
  Set(b.mutable_ball_velocity_m_s(), w.ball.velocity_in_team_m_s);
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 2; ++c) b.add_ball_covariance(w.ball.position_covariance(r, c));
  }
  b.set_ball_age_s(w.ball.age_s);
  for (const auto* players : {&w.teammates, &w.opponents}) {
    for (const PlayerState& p : *players) SetPlayer(b.add_players(), p);
  }
  b.set_role(std::string(role));
  b.set_plays_ball(intent.plays_ball);
  b.set_intent(IntentName(intent.kind));
  Set(b.mutable_target_m(), intent.target_in_team.translation());
  Set(b.mutable_ball_target_m(), intent.ball_target_in_team_m);
  b.set_follows_plan(follows_plan);
}

WorldState BeliefToWorld(const AgentBelief& b) {
  WorldState w;
  w.server_time_s = b.header().sim_time_s();
  w.unum = static_cast<int>(std::min<std::uint32_t>(b.unum(), kMaxUniformNumber));
  w.side = b.side() == "right" ? Side::kRight : Side::kLeft;
  w.game.play_mode = ParsePlayMode(b.play_mode()).value_or(PlayMode::kUnknown);
  w.game.game_time_s = b.game_time_s();
  const bool left = w.side == Side::kLeft;
  const int ours = static_cast<int>(b.score_ours()), theirs = static_cast<int>(b.score_theirs());
  w.game.score_left = left ? ours : theirs;
  w.game.score_right = left ? theirs : ours;
  w.self.pose_in_team = Pose2(Eigen::Vector2d(b.x_m(), b.y_m()), b.heading_rad());
  if (b.pose_covariance_size() == 9) {
    for (int i = 0; i < 9; ++i) w.self.covariance(i / 3, i % 3) = b.pose_covariance(i);
  }
  w.self.localized = b.localized();
  w.self.lost = b.lost();
  w.self.fallen = b.fallen();
  w.self.torso_height_m = b.torso_height_m();
  w.self.tilt_rad = b.tilt_rad();
  w.ball.known = b.ball_known();
  w.ball.position_in_team_m = Get(b.ball_m());
  w.ball.velocity_in_team_m_s = Get(b.ball_velocity_m_s());
  if (b.ball_covariance_size() == 4) {
    for (int i = 0; i < 4; ++i) w.ball.position_covariance(i / 2, i % 2) = b.ball_covariance(i);
  }
  w.ball.age_s = b.ball_age_s();
  w.ball.distance_m = (w.ball.position_in_team_m - w.self.pose_in_team.translation()).norm();
  for (const SeenPlayer& s : b.players()) (s.teammate() ? w.teammates : w.opponents).push_back(GetPlayer(s));
  return w;
}

nomo::CoachPlan PlanFromMessage(const bus::TeamPlan& m) {
  nomo::CoachPlan p;
  p.time_s = m.header().sim_time_s();
  p.situation = m.situation();
  p.ball_player = m.ball_player() <= kMaxUniformNumber ? static_cast<int>(m.ball_player()) : 0;
  if (m.has_pass_target()) p.pass_target_m = Get(m.pass_target_m());
  if (p.pass_target_m && !p.pass_target_m->allFinite()) p.pass_target_m.reset();
  for (const PlanRole& r : m.roles()) {
    if (r.unum() < 1 || r.unum() > kMaxUniformNumber) continue;  // not a player: ignored
    if (!std::isfinite(r.target_m().x()) || !std::isfinite(r.target_m().y())) continue;  // no target to walk to
    p.role[r.unum()] = r.role();
    p.target_m[r.unum()] = Get(r.target_m());
  }
  return p;
}

bus::TeamPlan PlanToMessage(const nomo::CoachPlan& p, std::string_view team) {
  bus::TeamPlan m;
  m.set_team(std::string(team));
  m.set_situation(p.situation);
  m.set_ball_player(static_cast<std::uint32_t>(std::max(p.ball_player, 0)));
  m.set_has_pass_target(p.pass_target_m.has_value());
  if (p.pass_target_m) Set(m.mutable_pass_target_m(), *p.pass_target_m);
  for (int u = 1; u <= kMaxUniformNumber; ++u) {
    if (!p.target_m[static_cast<std::size_t>(u)]) continue;
    PlanRole* r = m.add_roles();
    r->set_unum(static_cast<std::uint32_t>(u));
    r->set_role(p.role[static_cast<std::size_t>(u)]);
    Set(r->mutable_target_m(), *p.target_m[static_cast<std::size_t>(u)]);
  }
  return m;
}

}  // namespace nomo::bus
