#include "lab/game2d.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "nomo/core/angles.h"
#include "nomo/core/rng.h"
#include "nomo/core/sim_clock.h"
#include "nomo/field2d/world_state.h"
#include "nomo/strategy/player.h"

namespace nomo::tactics {
namespace {

using field2d::Command2d;
using field2d::Robot2d;
using field2d::RobotTypeModel;
using field2d::State2d;

// The 2D skill layer's settings (how it steers, not what the robot can do: that is field2d.toml's).
constexpr double kNearM = 0.5;               // closer than this a robot steps omnidirectionally, facing its heading
constexpr double kTurnGainPerS = 2.0;        // turn rate per radian of heading error (1/s)
constexpr double kCycleSecondsGainPerS = 2.0;        // step speed per metre of error when near (1/s)
constexpr double kWalkMaxErrorRad = 1.0;     // farther off the way than this it turns on the spot
constexpr double kArrivedM = 0.05;           // within this of its target it keeps its heading
constexpr double kMinSpeedFraction = 0.05;   // the slowest walk an intent may ask for
constexpr double kRoundBallSideM = 0.25;     // rounding the ball: this far beside it past touching ...
constexpr double kRoundBallBackM = 0.1;      // ... and this far behind the ball's spot
constexpr double kBehindMinSideM = 0.15;     // behind the ball: at most this far (or 0.6 of the way back) off the aim line
constexpr double kBehindSideFraction = 0.6;
constexpr double kDribbleLeadM = 1.0;        // a dribble walks through where the ball goes, this far ahead
constexpr double kKickStartMaxErrorRad = 0.35;  // a kick's line-up starts facing the aim within this ...
constexpr double kKickKeepMaxErrorRad = 0.5;    // ... and is given up beyond this
constexpr double kMinFineLineUpS = 0.4;      // the line-up's last standing still (the kick skill's 0.4 s)
constexpr double kLineUpFromM = 1.0;         // the measured line-up started this far from the ball

double HeadingToWorld(Side side, double team_rad) { return side == Side::kLeft ? team_rad : NormalizeAngle(team_rad + kPi); }

LocomotionLimits LimitsOf(const RobotTypeModel& t) {
  LocomotionLimits l;
  l.max_forward_m_s = t.max_forward_m_s;
  l.max_backward_m_s = t.max_backward_m_s;
  l.max_side_m_s = t.max_side_m_s;
  l.max_turn_rad_s = t.max_turn_rad_s;
  l.kick_reach_m = t.kick_reach_m;
  l.kick_distance_m = t.kick_distance_m;
  l.can_get_up = true;
  return l;
}

// Walks to `point` (world frame): facing the way while far, stepping there omnidirectionally while
// near, then turning to `heading` if one is given.
Command2d WalkTo(const Robot2d& r, const RobotTypeModel& t, const Eigen::Vector2d& point, std::optional<double> heading,
                 double speed_fraction) {
  Command2d c;
  const Eigen::Vector2d d = point - r.pose.translation();
  const double dist = d.norm();
  const double ch = std::cos(r.pose.heading()), sh = std::sin(r.pose.heading());
  const Eigen::Vector2d local(ch * d.x() + sh * d.y(), -sh * d.x() + ch * d.y());
  const double top = t.max_forward_m_s * std::clamp(speed_fraction, kMinSpeedFraction, 1.0);
  if (dist > kNearM) {
    const double err = NormalizeAngle(std::atan2(d.y(), d.x()) - r.pose.heading());
    c.turn_rad_s = std::clamp(kTurnGainPerS * err, -t.max_turn_rad_s, t.max_turn_rad_s);
    c.forward_m_s = std::abs(err) < kWalkMaxErrorRad ? top * std::cos(err) : 0.0;
    c.side_m_s = std::clamp(local.y(), -t.max_side_m_s, t.max_side_m_s) * (std::abs(err) < kWalkMaxErrorRad ? 1.0 : 0.0);
  } else {
    c.forward_m_s = std::clamp(kCycleSecondsGainPerS * local.x(), -t.max_backward_m_s, top);
    c.side_m_s = std::clamp(kCycleSecondsGainPerS * local.y(), -t.max_side_m_s, t.max_side_m_s);
    const double want = heading ? *heading : (dist > kArrivedM ? std::atan2(d.y(), d.x()) : r.pose.heading());
    c.turn_rad_s = std::clamp(kTurnGainPerS * NormalizeAngle(want - r.pose.heading()), -t.max_turn_rad_s, t.max_turn_rad_s);
  }
  return c;
}

// One side's eleven as a Match2d policy.
class Team2d {
 public:
  Team2d(const LabWorld& world, const TeamSpec& spec, Side side, std::uint64_t seed, const LabOptions& options)
      : world_(world), spec_(spec), side_(side), options_(options), rng_(seed) {
    decide_every_ = std::max(1, static_cast<int>(std::lround(options.decide_every_s / kCycleSeconds)));
  }

  // The robots on their kick-off spots (world frame), as their beam intents put them.
  void KickOff(State2d& s) {
    GameState g;
    g.play_mode = PlayMode::kBeforeKickOff;
    for (int unum = 1; unum <= kMaxUniformNumber; ++unum) {
      Robot2d r{side_, unum, spec_.team.players[static_cast<std::size_t>(unum)].robot_type, Pose2()};
      s.robots.push_back(r);
    }
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      if (s.robots[i].side != side_) continue;
      Player& p = PlayerOf(s.robots[i]);
      WorldState w = field2d::ToWorldState(s, i, g);
      const Intent intent = Decide(s.robots[i], w, p);
      const Pose2 at = intent.beam_in_team ? *intent.beam_in_team : strategy::KickOffPose(spec_.team, s.robots[i].unum);
      s.robots[i].pose = Pose2(TeamToWorld(side_, at.translation()), HeadingToWorld(side_, at.heading()));
      p = Player{};  // the game starts with fresh memories
    }
  }

  void Act(const State2d& s, const GameState& g, std::vector<Command2d>& out) {
    const bool mode_changed = g.play_mode != last_mode_;
    last_mode_ = g.play_mode;
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      const Robot2d& r = s.robots[i];
      if (r.side != side_) continue;
      Player& p = PlayerOf(r);
      const RobotTypeModel& t = field2d::TypeOf(world_.model, r.type);
      const auto& standing = options_.standing[side_ == Side::kLeft ? 0 : 1];
      if (std::find(standing.begin(), standing.end(), r.unum) != standing.end()) continue;
      if (r.fallen_s > 0.0) {
        p.phase = Phase::kFree;  // a fall ends a line-up or a kick motion
        p.motion.kicking = false;
        p.motion.getting_up = true;
        continue;
      }
      p.motion.getting_up = false;
      if (p.phase == Phase::kKicking) {
        p.phase_left_s -= kCycleSeconds;
        if (p.phase_left_s > 0.0) continue;
        p.phase = Phase::kFree;
        p.motion.kicking = false;
      }
      if (!p.decided || mode_changed || (step_ + r.unum) % decide_every_ == 0) {
        p.intent = Decide(r, View(s, i, g), p);
        p.decided = true;
      }
      const bool was_kicking = p.motion.kicking;
      out[i] = Carry(s, r, t, p);
      // The kick motion has started: the player sees itself kicking before the ball is off (in 3D
      // the foot meets the ball some cycles in), which arms the kick-off taker's keeping off the ball.
      if (p.motion.kicking && !was_kicking) (void)Decide(r, View(s, i, g), p);
    }
    ++step_;
  }

  std::array<int, 2>& kicks() { return kicks_; }

 private:
  enum class Phase { kFree, kLiningUp, kKicking };
  struct Player {
    strategy::PlayerMemory memory;
    MotionStatus motion;
    Intent intent;
    bool decided = false;
    Phase phase = Phase::kFree;
    double phase_left_s = 0.0;
  };

  // Robot `i`'s view of the state: noisy unless asked otherwise, with who is on the ground.
  WorldState View(const State2d& s, std::size_t i, const GameState& g) {
    WorldState w = options_.noise ? field2d::ToWorldState(s, i, g, world_.model.observation, rng_) : field2d::ToWorldState(s, i, g);
    w.self.fallen = false;
    for (PlayerState& m : w.teammates) m.fallen = FallenOf(s, side_, m.unum);
    for (PlayerState& m : w.opponents) m.fallen = FallenOf(s, Opponent(side_), m.unum);
    return w;
  }

  static bool FallenOf(const State2d& s, Side side, int unum) {
    for (const Robot2d& r : s.robots) {
      if (r.side == side && r.unum == unum) return r.fallen_s > 0.0;
    }
    return false;
  }

  Player& PlayerOf(const Robot2d& r) { return players_[static_cast<std::size_t>(std::clamp(r.unum, 1, kMaxUniformNumber))]; }

  Intent Decide(const Robot2d& r, const WorldState& w, Player& p) {
    const RobotTypeModel& t = field2d::TypeOf(world_.model, r.type);
    const strategy::DecisionContext decision{world_.field, spec_.team, LimitsOf(t), spec_.kind};
    const strategy::TeamContext team{decision, spec_.data.formations, spec_.data.set_plays, spec_.data.model, r.type};
    const strategy::PlayerContext context{decision, strategy::Behavior::kPlay, p.motion, &team, nullptr};
    return strategy::PlayerIntent(w, context, p.memory);
  }

  // The 2D skills: the intent (team frame) as a command for this step.
  Command2d Carry(const State2d& s, const Robot2d& r, const RobotTypeModel& t, Player& p) {
    const Intent& in = p.intent;
    const Eigen::Vector2d ball = s.ball.position_m;
    switch (in.kind) {
      case Intent::Kind::kStand:
        p.phase = Phase::kFree;
        return Command2d{};
      case Intent::Kind::kGoTo:
      case Intent::Kind::kWalkForward: {
        p.phase = Phase::kFree;
        const Eigen::Vector2d at = TeamToWorld(side_, in.target_in_team.translation());
        return WalkTo(r, t, at, HeadingToWorld(side_, in.target_in_team.heading()), in.speed_fraction);
      }
      case Intent::Kind::kDribble:
      case Intent::Kind::kKick:
        break;
    }
    const Eigen::Vector2d aim = TeamToWorld(side_, in.ball_target_in_team_m);
    Eigen::Vector2d u = aim - ball;
    if (u.norm() < 1e-6) u = Eigen::Vector2d(side_ == Side::kLeft ? 1.0 : -1.0, 0.0);
    u.normalize();
    const Eigen::Vector2d n(-u.y(), u.x());
    const Eigen::Vector2d rel = r.pose.translation() - ball;
    const double behind = -rel.dot(u), beside = rel.dot(n);
    const double contact = t.radius_m + world_.model.ball.radius_m;
    const double aim_heading = std::atan2(u.y(), u.x());
    const bool can_kick = in.kind == Intent::Kind::kKick && !t.kicks.empty() && t.kick_distance_m > 0.0;
    // Round the ball to its back first: never walk through it.
    if (behind < 0.5 * contact || std::abs(beside) > std::max(kBehindMinSideM, kBehindSideFraction * behind)) {
      p.phase = Phase::kFree;
      const double s_side = beside >= 0.0 ? 1.0 : -1.0;
      const Eigen::Vector2d via = behind < 0.5 * contact ? Eigen::Vector2d(ball + n * s_side * (contact + kRoundBallSideM) - u * kRoundBallBackM)
                                                         : Eigen::Vector2d(ball - u * (contact + kRoundBallBackM));
      return WalkTo(r, t, via, aim_heading, 1.0);
    }
    if (!can_kick) {
      // Push the ball along the aim: walk at the dribble's speed through where it is going.
      p.phase = Phase::kFree;
      Command2d c = WalkTo(r, t, ball + u * kDribbleLeadM, std::nullopt, in.speed_fraction);
      return c;
    }
    const double heading_err = std::abs(NormalizeAngle(aim_heading - r.pose.heading()));
    const double dist = rel.norm();
    if (p.phase == Phase::kLiningUp) {
      if (dist > t.kick_reach_m || heading_err > kKickKeepMaxErrorRad) {
        p.phase = Phase::kFree;  // the ball got away: start again
      } else {
        p.phase_left_s -= kCycleSeconds;
        if (p.phase_left_s > 0.0) return Command2d{};
        Command2d c;
        c.kick_velocity_m_s = field2d::KickVelocity(world_.model, r.type, aim_heading, &rng_);
        p.phase = Phase::kKicking;
        p.phase_left_s = t.kick_motion_s;
        p.motion.kicking = true;
        ++p.motion.kicks_started;
        ++kicks_[side_ == Side::kLeft ? 0 : 1];
        return c;
      }
    }
    if (dist <= t.kick_reach_m && heading_err < kKickStartMaxErrorRad) {
      // On the spot: the rest of the measured line-up (it was measured from 1 m away), standing.
      p.phase = Phase::kLiningUp;
      p.phase_left_s = std::max(kMinFineLineUpS, t.kick_lineup_s - kLineUpFromM / std::max(kMinSpeedFraction, t.max_forward_m_s));
      return Command2d{};
    }
    // The kick spot: touching the ball, within reach of it (the reach is a few millimetres past touching).
    const double spot = t.kick_reach_m > contact ? 0.5 * (contact + t.kick_reach_m) : contact;
    return WalkTo(r, t, ball - u * spot, aim_heading, 1.0);
  }

  const LabWorld& world_;
  const TeamSpec& spec_;
  Side side_;
  LabOptions options_;
  Rng rng_;
  int decide_every_ = 5;
  long step_ = 0;
  PlayMode last_mode_ = PlayMode::kUnknown;
  std::array<Player, kMaxUniformNumber + 1> players_{};
  std::array<int, 2> kicks_{};
};

// Steps `match` with the two teams until GameOver or `on_step` says stop, logging a frame every
// log_every_steps and the last.
Status Run(field2d::Match2d& match, Team2d& l, Team2d& r, const LabOptions& options, const std::function<bool(const field2d::Match2d&)>& on_step,
           GameLog* log, const FieldGeometry& field, const std::string& left, const std::string& right, std::uint64_t seed) {
  const field2d::Policy lp = [&](const State2d& s, const GameState& g, std::vector<Command2d>& c) { l.Act(s, g, c); };
  const field2d::Policy rp = [&](const State2d& s, const GameState& g, std::vector<Command2d>& c) { r.Act(s, g, c); };
  if (log) log->Header(field, left, right, seed);
  while (match.game().play_mode != PlayMode::kGameOver) {
    if (log && options.log_every_steps > 0 && match.result().steps % options.log_every_steps == 0) log->Frame(match.state(), match.game());
    if (auto st = match.Step(lp, rp); !st) return st.error();
    if (!on_step(match)) break;
  }
  if (log) log->Frame(match.state(), match.game());
  return Ok{};
}

}  // namespace

Result<std::unique_ptr<GameLog>> GameLog::Open(const std::string& file) {
  std::FILE* f = std::fopen(file.c_str(), "w");
  if (!f) return Error{"log " + file + ": cannot open for writing"};
  return std::unique_ptr<GameLog>(new GameLog(f));
}

void GameLog::Header(const FieldGeometry& field, const std::string& left, const std::string& right, std::uint64_t seed) {
  const nlohmann::json h = {{"format", "nomo-tactics-log"},
                            {"version", 1},
                            {"field", {{"length", field.length_m}, {"width", field.width_m}, {"goal_width", field.goal_width_m}}},
                            {"left", left},
                            {"right", right},
                            {"seed", seed}};
  std::fprintf(f_, "%s\n", h.dump().c_str());
}

void GameLog::Frame(const State2d& s, const GameState& g) {
  std::fprintf(f_, "{\"t\":%.2f,\"mode\":\"%s\",\"score\":[%d,%d],\"ball\":[%.3f,%.3f],\"robots\":[", g.game_time_s,
               std::string(ToWireString(g.play_mode)).c_str(), g.score_left, g.score_right, s.ball.position_m.x(), s.ball.position_m.y());
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const Robot2d& r = s.robots[i];
    std::fprintf(f_, "%s[%d,%d,%d,%.3f,%.3f,%.3f,%d]", i ? "," : "", r.side == Side::kLeft ? 0 : 1, r.unum, r.type,
                 r.pose.translation().x(), r.pose.translation().y(), r.pose.heading(), r.fallen_s > 0.0 ? 1 : 0);
  }
  std::fprintf(f_, "]}\n");
}

Status GameLog::Close() {
  if (!f_) return Ok{};
  const bool bad = std::ferror(f_) != 0;
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  if (bad || !closed) return Error{"log: write failed"};
  return Ok{};
}

Result<LabWorld> LoadLabWorld(const std::string& config_dir) {
  auto field = LoadFieldGeometry(config_dir + "/field.toml");
  if (!field) return field.error();
  auto rules = LoadRules(config_dir + "/rules.toml");
  if (!rules) return rules.error();
  auto model = field2d::LoadField2dModel(config_dir + "/field2d.toml");
  if (!model) return model.error();
  return LabWorld{*field, *rules, *model};
}

Result<GameResult> PlayGame(const LabWorld& world, const TeamSpec& left, const TeamSpec& right, std::uint64_t seed,
                            const LabOptions& options, GameLog* log) {
  const auto start = std::chrono::steady_clock::now();
  // Independent streams for the two teams' views and kicks and for the world's falls.
  Team2d l(world, left, Side::kLeft, seed * 3 + 1, options), r(world, right, Side::kRight, seed * 3 + 2, options);
  State2d kick_off;
  l.KickOff(kick_off);
  r.KickOff(kick_off);
  field2d::Match2d match(world.field, world.model, world.rules, kick_off, seed * 3 + 3);
  match.set_pass_min_m(options.pass_min_m);
  if (auto st = Run(match, l, r, options, [](const field2d::Match2d&) { return true; }, log, world.field, left.label, right.label, seed); !st) {
    return st.error();
  }
  GameResult g;
  g.seed = seed;
  g.match = match.result();
  g.kicks = {l.kicks()[0], r.kicks()[1]};
  g.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return g;
}

Status PlayFrom(const LabWorld& world, const TeamSpec& left, const TeamSpec& right, const State2d& start, PlayMode mode,
                std::uint64_t seed, const LabOptions& options, const std::function<bool(const field2d::Match2d&)>& on_step, GameLog* log) {
  Team2d l(world, left, Side::kLeft, seed * 3 + 1, options), r(world, right, Side::kRight, seed * 3 + 2, options);
  field2d::Match2d match(world.field, world.model, world.rules, start, seed * 3 + 3);
  match.set_pass_min_m(options.pass_min_m);
  match.SetState(start, mode);
  return Run(match, l, r, options, on_step, log, world.field, left.label, right.label, seed);
}

}  // namespace nomo::tactics
