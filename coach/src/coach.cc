#include "nomo/coach/coach.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "nomo/bus/convert.h"
#include "nomo/core/config.h"
#include "nomo/strategy/ball_decision.h"
#include "nomo/strategy/formation.h"

namespace nomo::coach {

namespace {

constexpr int kFieldPlayers = strategy::kFormationSpots;

// A sighting's weight: less for an old one and for one far from its observer (vision's noise grows
// with distance), so that the nearest fresh view counts most.
double SightingWeight(const CoachConfig& k, double age_s, double distance_m) {
  return 1.0 / (k.sighting_base + k.sighting_per_s * age_s + k.sighting_per_m2 * distance_m * distance_m);
}

struct Cluster {
  int unum = 0;
  double weight = 0.0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_sum = Eigen::Vector2d::Zero();
  double age_s = 1e9;
  int fallen_votes = 0, votes = 0;
  Eigen::Vector2d Mean() const { return sum / weight; }
};

}  // namespace

Result<CoachConfig> LoadCoachConfig(const std::string& file) {
  auto doc = ConfigDocument::Load(file);
  if (!doc) return doc.error();
  ConfigTable root = (*doc)->Root();
  CoachConfig k;
  k.rate_hz = root.Double("rate_hz", 1.0, 50.0, k.rate_hz);
  k.belief_max_age_s = root.Double("belief_max_age_s", 0.02, 10.0, k.belief_max_age_s);
  k.ball_max_age_s = root.Double("ball_max_age_s", 0.0, 30.0, k.ball_max_age_s);
  k.opponent_max_age_s = root.Double("opponent_max_age_s", 0.0, 30.0, k.opponent_max_age_s);
  k.opponent_merge_m = root.Double("opponent_merge_m", 0.0, 5.0, k.opponent_merge_m);
  k.ball_speed_uncertainty_m_s = root.Double("ball_speed_uncertainty_m_s", 0.0, 20.0, k.ball_speed_uncertainty_m_s);
  ConfigTable w = root.Table("sighting_weight");
  k.sighting_base = w.Double("base", 1e-6, 100.0, k.sighting_base);
  k.sighting_per_s = w.Double("per_s", 0.0, 100.0, k.sighting_per_s);
  k.sighting_per_m2 = w.Double("per_m2", 0.0, 100.0, k.sighting_per_m2);
  if (auto st = (*doc)->Finish(); !st) return st.error();
  return k;
}

Result<std::unique_ptr<Coach>> Coach::Create(const std::string& config_dir, std::string team) {
  std::unique_ptr<Coach> c(new Coach());
  c->team_ = std::move(team);
  auto config = LoadCoachConfig(config_dir + "/coach.toml");
  if (!config) return config.error();
  c->config_ = *config;
  auto field = LoadFieldGeometry(config_dir + "/field.toml");
  if (!field) return field.error();
  c->field_ = *field;
  auto tc = strategy::LoadTeamConfig(config_dir + "/team.toml");
  if (!tc) return tc.error();
  c->team_config_ = *tc;
  auto data = strategy::LoadTeamData(config_dir, c->field_);
  if (!data) return data.error();
  c->data_ = *data;
  return c;
}

namespace {

bool Finite(const bus::Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

// A belief whose numbers can be used: finite positions and times, no negative age (a sender's bug or
// garbage that parsed must not turn the fused belief into NaN).
bool Usable(const bus::AgentBelief& b) {
  if (!std::isfinite(b.header().sim_time_s()) || !std::isfinite(b.x_m()) || !std::isfinite(b.y_m()) || !std::isfinite(b.heading_rad())) return false;
  if (b.ball_known() && (!Finite(b.ball_m()) || !Finite(b.ball_velocity_m_s()) || !(b.ball_age_s() >= 0.0))) return false;
  for (const double c : b.ball_covariance()) {
    if (!std::isfinite(c)) return false;
  }
  for (const bus::SeenPlayer& p : b.players()) {
    if (!Finite(p.position_m()) || !Finite(p.velocity_m_s()) || !(p.age_s() >= 0.0)) return false;
  }
  return true;
}

}  // namespace

void Coach::OnBelief(const bus::AgentBelief& b) {
  if (b.unum() < 1 || b.unum() > kMaxUniformNumber || b.team() != team_) return;
  if (!Usable(b)) {
    ++unusable_;
    return;
  }
  std::optional<bus::AgentBelief>& slot = beliefs_[b.unum()];
  if (slot && slot->header().sim_time_s() > b.header().sim_time_s()) return;
  slot = b;
  // The coach's clock: the agents' median time, so that one agent far ahead (a replay onto a live
  // bus, a stray process) cannot make every other belief look old.
  std::vector<double> times;
  for (const auto& held : beliefs_) {
    if (held) times.push_back(held->header().sim_time_s());
  }
  std::nth_element(times.begin(), times.begin() + static_cast<std::ptrdiff_t>(times.size() / 2), times.end());
  latest_s_ = std::max(latest_s_, times[times.size() / 2]);
}

std::optional<TeamBelief> Coach::Fuse(double now_s, int as_unum) const {
  TeamBelief out;
  out.time_s = now_s;
  std::vector<const bus::AgentBelief*> fresh;
  for (int u = 1; u <= kMaxUniformNumber; ++u) {
    const auto& b = beliefs_[static_cast<std::size_t>(u)];
    if (!b || std::abs(now_s - b->header().sim_time_s()) > config_.belief_max_age_s) continue;
    fresh.push_back(&*b);
    // One that does not know where it is can take no target: absent for the plan.
    out.present[static_cast<std::size_t>(u)] = b->localized() && !b->lost();
  }
  out.agents = static_cast<int>(fresh.size());
  const bus::AgentBelief* self = nullptr;
  for (const bus::AgentBelief* b : fresh) {
    if (b->unum() >= 2 && b->localized() && !b->lost() && (as_unum == 0 || static_cast<int>(b->unum()) == as_unum)) {
      self = b;
      break;
    }
  }
  if (!self) return std::nullopt;
  // The game as the newest belief has it; ourselves as that agent.
  const bus::AgentBelief* newest = *std::max_element(fresh.begin(), fresh.end(), [](auto* a, auto* b) { return a->header().sim_time_s() < b->header().sim_time_s(); });
  WorldState w = bus::BeliefToWorld(*self);
  const WorldState game = bus::BeliefToWorld(*newest);
  w.game = game.game;
  w.server_time_s = now_s;
  w.teammates.clear();
  w.opponents.clear();
  // Team-mates: each one's own pose, aged by its belief's age; a lost one does not count.
  for (const bus::AgentBelief* b : fresh) {
    if (b == self || b->lost() || !b->localized()) continue;
    PlayerState p;
    p.unum = static_cast<int>(b->unum());
    p.teammate = true;
    p.position_in_team_m = Eigen::Vector2d(b->x_m(), b->y_m());
    p.heading_in_team_rad = b->heading_rad();
    p.fallen = b->fallen();
    p.age_s = std::max(0.0, now_s - b->header().sim_time_s());
    p.ball_claim_age_s = b->plays_ball() ? p.age_s : 1e9;
    w.teammates.push_back(p);
  }
  // The ball: every fresh sighting moved on by its velocity to now, weighted by the inverse of its
  // variance (its covariance's trace, grown with its age).
  double weight = 0.0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero(), velocity = Eigen::Vector2d::Zero();
  double best_age = 1e9;
  for (const bus::AgentBelief* b : fresh) {
    if (!b->ball_known() || b->ball_age_s() > config_.ball_max_age_s) continue;
    const double age = b->ball_age_s() + std::max(0.0, now_s - b->header().sim_time_s());
    const double trace = b->ball_covariance_size() == 4 ? b->ball_covariance(0) + b->ball_covariance(3) : 1.0;
    const double grown = config_.ball_speed_uncertainty_m_s * age;
    const double wgt = 1.0 / (std::max(trace, 1e-4) + grown * grown);
    const Eigen::Vector2d v(b->ball_velocity_m_s().x(), b->ball_velocity_m_s().y());
    const Eigen::Vector2d at = Eigen::Vector2d(b->ball_m().x(), b->ball_m().y()) + v * std::max(0.0, now_s - b->header().sim_time_s());
    sum += wgt * at;
    velocity += wgt * v;
    weight += wgt;
    best_age = std::min(best_age, age);
  }
  w.ball.known = weight > 0.0;
  if (w.ball.known) {
    w.ball.position_in_team_m = sum / weight;
    w.ball.velocity_in_team_m_s = velocity / weight;
    w.ball.position_covariance = Eigen::Matrix2d::Identity() * (1.0 / weight);
    w.ball.age_s = best_age;
    w.ball.distance_m = (w.ball.position_in_team_m - w.self.pose_in_team.translation()).norm();
  }
  // Opponents: sightings of the same number, or near each other when a number is unknown, are one
  // robot; the heaviest sightings first found the clusters.
  struct Sighting {
    int unum;
    Eigen::Vector2d at, velocity;
    double weight, age;
    bool fallen;
  };
  std::vector<Sighting> sightings;
  for (const bus::AgentBelief* b : fresh) {
    const Eigen::Vector2d observer(b->x_m(), b->y_m());
    const double belief_age = std::max(0.0, now_s - b->header().sim_time_s());
    for (const bus::SeenPlayer& s : b->players()) {
      if (s.teammate() || s.age_s() > config_.opponent_max_age_s) continue;
      const Eigen::Vector2d at(s.position_m().x(), s.position_m().y());
      const double age = s.age_s() + belief_age;
      sightings.push_back({static_cast<int>(std::min<std::uint32_t>(s.unum(), kMaxUniformNumber)), at,
                           Eigen::Vector2d(s.velocity_m_s().x(), s.velocity_m_s().y()), SightingWeight(config_, age, (at - observer).norm()), age, s.fallen()});
    }
  }
  std::sort(sightings.begin(), sightings.end(), [](const Sighting& a, const Sighting& b) { return a.weight > b.weight; });
  std::vector<Cluster> clusters;
  for (const Sighting& s : sightings) {
    Cluster* home = nullptr;
    for (Cluster& c : clusters) {
      const bool numbers_differ = s.unum > 0 && c.unum > 0 && s.unum != c.unum;
      if (numbers_differ) continue;
      if ((s.unum > 0 && s.unum == c.unum) || (c.Mean() - s.at).norm() < config_.opponent_merge_m) {
        home = &c;
        break;
      }
    }
    if (!home) home = &clusters.emplace_back();
    if (home->unum == 0) home->unum = s.unum;
    home->weight += s.weight;
    home->sum += s.weight * s.at;
    home->velocity_sum += s.weight * s.velocity;
    home->age_s = std::min(home->age_s, s.age);
    home->fallen_votes += s.fallen;
    ++home->votes;
  }
  for (const Cluster& c : clusters) {
    PlayerState p;
    p.unum = c.unum;
    p.position_in_team_m = c.Mean();
    p.velocity_in_team_m_s = c.velocity_sum / c.weight;
    p.fallen = 2 * c.fallen_votes > c.votes;
    p.age_s = c.age_s;
    w.opponents.push_back(p);
  }
  out.world = std::move(w);
  return out;
}

std::optional<bus::TeamPlan> Coach::Plan(double now_s) {
  const std::optional<TeamBelief> belief = Fuse(now_s);
  if (!belief || !belief->world.ball.known) return std::nullopt;
  const WorldState& w = belief->world;
  const strategy::DecisionContext decision{field_, team_config_, LocomotionLimits{}, strategy::StrategyKind::kPlay};
  const strategy::TeamContext context{decision, data_.formations, data_.set_plays, data_.model, 0};
  strategy::TeamPicture pic = strategy::Picture(w, context, memory_);
  // The targets of a player who is gone (or lost) go to the nearest present player whose own target
  // is less important (the targets are in order: the ball, the support, the markers, the spots).
  std::array<Eigen::Vector2d, kFieldPlayers> at{};
  for (int q = 0; q < kFieldPlayers; ++q) {
    if (q + 2 == w.unum) at[static_cast<std::size_t>(q)] = w.self.pose_in_team.translation();
  }
  for (const PlayerState& p : w.teammates) {
    if (p.unum >= 2 && p.unum <= kMaxUniformNumber) at[static_cast<std::size_t>(p.unum - 2)] = p.position_in_team_m;
  }
  for (int r = 0; r < kFieldPlayers; ++r) {
    if (belief->present[static_cast<std::size_t>(r + 2)]) continue;
    int& gone = pic.target_of[static_cast<std::size_t>(r)];
    if (gone < 0) continue;
    const Eigen::Vector2d target = pic.targets[static_cast<std::size_t>(gone)];
    int swap_row = -1;
    for (int q = 0; q < kFieldPlayers; ++q) {
      if (!belief->present[static_cast<std::size_t>(q + 2)] || pic.target_of[static_cast<std::size_t>(q)] <= gone) continue;
      if (swap_row < 0 || (at[static_cast<std::size_t>(q)] - target).norm() < (at[static_cast<std::size_t>(swap_row)] - target).norm()) swap_row = q;
    }
    if (swap_row >= 0) std::swap(gone, pic.target_of[static_cast<std::size_t>(swap_row)]);
  }
  CoachPlan plan;
  int set_play_receiver = 0;
  plan.time_s = now_s;
  plan.situation = strategy::SituationName(pic.situation);
  const bool theirs = pic.situation == strategy::Situation::kTheirSetPiece || pic.situation == strategy::Situation::kTheirKickOff;
  for (int r = 0; r < kFieldPlayers; ++r) {
    const int u = r + 2;
    const int t = pic.target_of[static_cast<std::size_t>(r)];
    if (!belief->present[static_cast<std::size_t>(u)] || t < 0) continue;
    plan.target_m[static_cast<std::size_t>(u)] = pic.targets[static_cast<std::size_t>(t)];
    const char* name = pic.role_names[static_cast<std::size_t>(t)];
    plan.role[static_cast<std::size_t>(u)] = name ? name : "";
    if (t == 0 && !theirs) plan.ball_player = u;
    // At our set pieces the ball player's pass goes to the set play's receiver.
    if (name && std::string(name) == "receiver") {
      plan.pass_target_m = pic.targets[static_cast<std::size_t>(t)];
      set_play_receiver = u;
    }
  }
  // The ball player's best action, from its place with the team's belief (the same rollouts as the
  // agent's); at our set pieces the set play's receiver, as above.
  std::string action;
  int receiver = 0;
  if (plan.ball_player != 0 && !plan.pass_target_m) {
    if (const std::optional<TeamBelief> seen = Fuse(now_s, plan.ball_player); seen && seen->world.ball.known) {
      const int type = team_config_.players[static_cast<std::size_t>(plan.ball_player)].robot_type;
      const std::vector<strategy::BallAction> actions = strategy::ScoreBallActions(seen->world, field_, team_config_, data_.model, type);
      const auto best = std::max_element(actions.begin(), actions.end(), [](const auto& a, const auto& b) { return a.value < b.value; });
      if (best != actions.end()) {
        plan.pass_target_m = best->target_m;
        receiver = best->kind == strategy::BallAction::Kind::kPass ? best->receiver_unum : 0;
        action = best->kind == strategy::BallAction::Kind::kShot   ? "shot"
                 : best->kind == strategy::BallAction::Kind::kPass ? "pass"
                 : best->kind == strategy::BallAction::Kind::kClear ? "clear"
                                                                    : "dribble";
      }
    }
  }
  bus::TeamPlan m = bus::PlanToMessage(plan, team_);
  m.set_ball_action(action.empty() && plan.pass_target_m ? "pass" : action);
  m.set_pass_receiver(static_cast<std::uint32_t>(std::max(set_play_receiver != 0 ? set_play_receiver : receiver, 0)));
  m.set_formation(plan.situation);
  if (pic.situation == strategy::Situation::kOurSetPiece || pic.situation == strategy::Situation::kOurKickOff) {
    m.set_set_play(std::string(ToWireString(w.game.play_mode)));
  }
  m.set_agents_heard(static_cast<std::uint32_t>(belief->agents));
  m.set_ball_known(true);
  m.mutable_ball_m()->set_x(w.ball.position_in_team_m.x());
  m.mutable_ball_m()->set_y(w.ball.position_in_team_m.y());
  for (const PlayerState& o : w.opponents) {
    bus::SeenPlayer* s = m.add_opponents();
    s->set_unum(static_cast<std::uint32_t>(o.unum));
    s->mutable_position_m()->set_x(o.position_in_team_m.x());
    s->mutable_position_m()->set_y(o.position_in_team_m.y());
    s->mutable_velocity_m_s()->set_x(o.velocity_in_team_m_s.x());
    s->mutable_velocity_m_s()->set_y(o.velocity_in_team_m_s.y());
    s->set_fallen(o.fallen);
    s->set_age_s(o.age_s);
  }
  return m;
}

}  // namespace nomo::coach
