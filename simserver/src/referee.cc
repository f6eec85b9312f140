#include "nomo/simserver/referee.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>

#include "nomo/core/angles.h"

namespace nomo::sim {
namespace {

bool IsGoalMode(PlayMode m) { return m == PlayMode::kGoalLeft || m == PlayMode::kGoalRight; }

bool IsSetPiece(PlayMode m) {
  switch (m) {
    case PlayMode::kKickInLeft:
    case PlayMode::kKickInRight:
    case PlayMode::kCornerKickLeft:
    case PlayMode::kCornerKickRight:
    case PlayMode::kGoalKickLeft:
    case PlayMode::kGoalKickRight:
    case PlayMode::kFreeKickLeft:
    case PlayMode::kFreeKickRight:
    case PlayMode::kDirectFreeKickLeft:
    case PlayMode::kDirectFreeKickRight:
      return true;
    default:
      return false;
  }
}

// The team a mode favours (kick-off, set piece, goal: the scoring team).
std::optional<Side> ModeSide(PlayMode m) {
  switch (m) {
    case PlayMode::kKickOffLeft:
    case PlayMode::kKickInLeft:
    case PlayMode::kCornerKickLeft:
    case PlayMode::kGoalKickLeft:
    case PlayMode::kFreeKickLeft:
    case PlayMode::kDirectFreeKickLeft:
    case PlayMode::kGoalLeft:
    case PlayMode::kPassLeft:
    case PlayMode::kOffsideLeft:
      return Side::kLeft;
    case PlayMode::kKickOffRight:
    case PlayMode::kKickInRight:
    case PlayMode::kCornerKickRight:
    case PlayMode::kGoalKickRight:
    case PlayMode::kFreeKickRight:
    case PlayMode::kDirectFreeKickRight:
    case PlayMode::kGoalRight:
    case PlayMode::kPassRight:
    case PlayMode::kOffsideRight:
      return Side::kRight;
    default:
      return std::nullopt;
  }
}

PlayMode ForSide(Side s, PlayMode left, PlayMode right) { return s == Side::kLeft ? left : right; }

// +1 for the right team's half / goal, -1 for the left's.
double SignOf(Side s) { return s == Side::kLeft ? -1.0 : 1.0; }

// SoccerRuleAspect's off-field spot: x = +-kOffFieldXStepM (kOffFieldXBase - unum), just past the touch line.
constexpr double kOffFieldXStepM = 0.6;
constexpr int kOffFieldXBase = 7;
constexpr double kOffFieldBeyondTouchLineM = 0.5;
constexpr int kOffFieldMaxRows = 12;  // an occupied spot moves out at most this many rows (OffFieldPose)
// A removed player is held with its torso at 1.0 + 0.01 * foul cycles (ClearPlayersAutomatic).
constexpr double kLiftBaseM = 1.0;
constexpr double kLiftStepM = 0.01;
// After a reset the player counts as standing for 5 s ("5/0.02" in ResetFoulCounterPlayer).
constexpr int kStandingAfterReset = 250;
// The standing counters only run with the torso within this of the touch lines' |y|.
constexpr double kInFieldMarginM = 0.1;

// In pass mode opponents inside the circle are moved this far past its edge (RepelPlayers).
constexpr double kPassModeRepelMarginM = 0.1;

// The referee's timers count cycles; its seconds convert at 0.02 s a cycle.
int Cycles(double seconds) { return static_cast<int>(std::lround(seconds / kCycleSeconds)); }

// The server shuffles teams and players before some rules (random_shuffle); seeded here.
void Shuffle(std::vector<const Player*>& v, Rng& rng) {
  for (std::size_t i = v.size(); i > 1; --i) {
    const auto j = static_cast<std::size_t>(rng.Uniform01() * static_cast<double>(i));
    std::swap(v[i - 1], v[std::min(j, i - 1)]);
  }
}

}  // namespace

std::string_view ToString(PassModeAnswer a) {
  switch (a) {
    case PassModeAnswer::kStarted: return "pass mode started";
    case PassModeAnswer::kNotPlayOn: return "not in PlayOn";
    case PassModeAnswer::kTooSoon: return "the team's last pass mode was too recent";
    case PassModeAnswer::kTeammateTouching: return "a teammate touches the ball";
    case PassModeAnswer::kBallMoving: return "the ball is moving";
    case PassModeAnswer::kTooFar: return "the player is too far from the ball";
    case PassModeAnswer::kOpponentNear: return "an opponent is too near the ball";
  }
  return "?";
}

Referee::Referee(const FieldGeometry& field, const Rules& rules, std::uint64_t seed)
    : field_(field), rules_(rules), charging_(ChargingSettingsOf(rules)), rng_(seed) {}

bool Referee::BeamAllowed() const {
  return state_.play_mode == PlayMode::kBeforeKickOff || IsGoalMode(state_.play_mode);
}

bool Referee::Paused() const {
  return state_.play_mode == PlayMode::kBeforeKickOff || IsGoalMode(state_.play_mode) ||
         state_.play_mode == PlayMode::kGameOver;
}

bool Referee::JointFrozen(int robot_id, JointId joint) const {
  auto it = players_.find(robot_id);
  return it != players_.end() && it->second.self_collision.Frozen(joint, state_.game_time_s);
}

Status Referee::CheckComposition(const std::vector<int>& types, int type) const {
  std::array<int, kRobotTypeCount> count{};
  for (int t : types) ++count[static_cast<std::size_t>(t)];
  ++count[static_cast<std::size_t>(type)];
  const int n = static_cast<int>(types.size()) + 1;
  if (n > rules_.max_players_per_team) return Error{"the team is full"};
  if (count[static_cast<std::size_t>(type)] > rules_.max_robots_of_one_type) {
    return Error{"more than " + std::to_string(rules_.max_robots_of_one_type) + " robots of type " + std::to_string(type)};
  }
  for (int a = 0; a < kRobotTypeCount; ++a) {
    for (int b = a + 1; b < kRobotTypeCount; ++b) {
      if (count[static_cast<std::size_t>(a)] + count[static_cast<std::size_t>(b)] > rules_.max_robots_in_two_types) {
        return Error{"more than " + std::to_string(rules_.max_robots_in_two_types) + " robots in types " +
                     std::to_string(a) + " and " + std::to_string(b)};
      }
    }
  }
  const int distinct = static_cast<int>(std::count_if(count.begin(), count.end(), [](int c) { return c > 0; }));
  const int remaining = rules_.max_players_per_team - n;
  if (distinct + remaining < rules_.min_robot_types) {
    return Error{"the team needs at least " + std::to_string(rules_.min_robot_types) + " robot types"};
  }
  return Ok{};
}

Pose3 Referee::OffFieldPose(Side side, int unum, const Simulation& sim, int robot_id) const {
  const double x = SignOf(side) * kOffFieldXStepM * (kOffFieldXBase - unum);
  const double away = sim.ball().Position().y() > 0 ? -1.0 : 1.0;
  double y = away * (field_.HalfWidth() + kOffFieldBeyondTouchLineM);
  const auto occupied = [&](double at_y) {
    for (const auto& [id, robot] : sim.robots()) {
      if (id == robot_id) continue;
      for (std::size_t b = 0; b < robot->model().bodies.size(); ++b) {
        const Eigen::Vector3d p = robot->BodyPose(static_cast<int>(b)).translation();
        if (std::hypot(p.x() - x, p.y() - at_y) < rules_.agent_radius_m) return true;
      }
    }
    return false;
  };
  // At most kOffFieldMaxRows rows of two agent radii past the first spot (9.6 m at the rules' 0.4 m):
  // well inside the outer walls at 25 m.
  for (int row = 0; row < kOffFieldMaxRows && occupied(y); ++row) y += away * 2.0 * rules_.agent_radius_m;
  return Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(side == Side::kLeft ? -kPi / 2 : kPi / 2, Eigen::Vector3d::UnitZ())),
               Eigen::Vector3d(x, y, rules_.agent_radius_m));
}

void Referee::ChangeMode(PlayMode mode) {
  state_.play_mode = mode;
  mode_time_s_ = 0.0;
}

void Referee::HoldBall(Simulation& sim, const Eigen::Vector2d& spot) {
  sim.ball().SetPosition(Eigen::Vector3d(spot.x(), spot.y(), rules_.ball_radius_m));
  sim.ball().SetVelocity(Eigen::Vector3d::Zero());
}

void Referee::SetPlayMode(PlayMode mode, Simulation& sim) {
  ChangeMode(mode);
  if (mode == PlayMode::kKickOffLeft || mode == PlayMode::kKickOffRight) {
    HoldBall(sim, Eigen::Vector2d::Zero());
    kick_off_side_ = ModeSide(mode);
    kick_off_taker_.reset();
    for (PassModeTeam& t : pass_) t.last_time_s = -1000.0;  // ResetKickChecks
  }
  if (IsSetPiece(mode)) {
    const Eigen::Vector3d b = sim.ball().Position();
    spot_ = Eigen::Vector2d(b.x(), b.y());
  }
}

void Referee::KickOff(std::optional<Side> side, Simulation& sim) {
  if (!side) {
    // (kickOff None): the first half starts with Left, the second with the other team.
    side = half_ == 1 ? Side::kLeft : Opponent(first_kick_off_.value_or(Side::kLeft));
  }
  if (half_ == 1 && !first_kick_off_) first_kick_off_ = side;
  SetPlayMode(ForSide(*side, PlayMode::kKickOffLeft, PlayMode::kKickOffRight), sim);
}

void Referee::StartSetPiece(PlayMode mode, const Eigen::Vector2d& spot, Simulation& sim) {
  ChangeMode(mode);
  spot_ = spot;
  HoldBall(sim, spot);
}

void Referee::MovePlayer(Simulation& sim, const Player& p, const Eigen::Vector2d& xy) {
  SimRobot* r = sim.Robot(p.robot_id);
  if (!r) return;
  const Pose3 torso = r->TorsoPose();
  PlacePlayer(sim, p, Pose3(torso.rotation(), Eigen::Vector3d(xy.x(), xy.y(), torso.translation().z())));
}

void Referee::DropBall(Simulation& sim, const std::vector<Player>& players, bool at_current_position) {
  Eigen::Vector3d b = sim.ball().Position();
  Eigen::Vector2d spot(b.x(), b.y());
  if (!at_current_position) {
    // Into the field and out of the penalty areas.
    const double r = rules_.ball_radius_m;
    spot.x() = std::clamp(spot.x(), -field_.HalfLength() + r, field_.HalfLength() - r);
    spot.y() = std::clamp(spot.y(), -field_.HalfWidth() + r, field_.HalfWidth() - r);
    for (Side s : {Side::kLeft, Side::kRight}) {
      if (field_.InPenaltyArea(s, spot)) spot.x() = SignOf(s) * (field_.HalfLength() - field_.penalty_length_m - r);
    }
    HoldBall(sim, spot);
  }
  // Players within the free-kick distance are cleared.
  for (const Player& p : players) {
    SimRobot* r = sim.Robot(p.robot_id);
    if (!r) continue;
    const Eigen::Vector2d xy = r->TorsoPose().translation().head<2>();
    const Eigen::Vector2d d = xy - spot;
    if (d.norm() < rules_.free_kick_distance_m) {
      const Eigen::Vector2d dir = d.norm() > 1e-6 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(SignOf(p.side), 0.0);
      MovePlayer(sim, p, spot + dir * rules_.free_kick_move_dist_m);
    }
  }
  ChangeMode(PlayMode::kPlayOn);
}

const Player* Referee::PlayerOf(const std::vector<Player>& players, int robot_id) const {
  for (const Player& p : players) {
    if (p.robot_id == robot_id) return &p;
  }
  return nullptr;
}

void Referee::KeepAway(Simulation& sim, const std::vector<Player>& players, Side kicking, const Eigen::Vector2d& ball,
                       double own_repel_m, double opponent_min_m, bool opponents_out_of_area) {
  for (const Player& p : players) {
    SimRobot* r = sim.Robot(p.robot_id);
    if (!r) continue;
    Eigen::Vector2d xy = r->TorsoPose().translation().head<2>();
    const Eigen::Vector2d d = xy - ball;
    const double dist = d.norm();
    const Eigen::Vector2d dir = dist > 1e-6 ? Eigen::Vector2d(d / dist) : Eigen::Vector2d(SignOf(p.side), 0.0);
    bool move = false;
    if (p.side == kicking) {
      if (own_repel_m > 0.0 && dist < own_repel_m) {
        xy = ball + dir * own_repel_m;
        move = true;
      }
    } else {
      if (dist < opponent_min_m) {
        xy = ball + dir * rules_.free_kick_move_dist_m;
        move = true;
      }
      if (opponents_out_of_area && field_.InPenaltyArea(Opponent(p.side), xy)) {
        // Goal kick: the kicking team's area (the opponents' attacking area) is cleared.
        xy.x() = SignOf(kicking) * (field_.HalfLength() - field_.penalty_length_m - rules_.agent_radius_m);
        move = true;
      }
    }
    if (move) MovePlayer(sim, p, xy);
  }
}

void Referee::KickOffPositions(Simulation& sim, const std::vector<Player>& players, Side kicking) {
  const double keep = field_.centre_circle_radius_m + rules_.agent_radius_m;
  for (const Player& p : players) {
    SimRobot* r = sim.Robot(p.robot_id);
    if (!r) continue;
    Eigen::Vector2d xy = r->TorsoPose().translation().head<2>();
    const double own_sign = SignOf(p.side);  // own half has x * own_sign > 0
    bool move = false;
    if (p.side != kicking) {
      // Opponents stay in their half and out of the centre circle.
      if (xy.x() * own_sign < rules_.agent_radius_m) {
        xy.x() = own_sign * std::max(rules_.agent_radius_m, std::abs(xy.x()));
        move = true;
      }
      if (xy.norm() < keep) {
        xy = (xy.norm() > 1e-6 ? Eigen::Vector2d(xy.normalized()) : Eigen::Vector2d(own_sign, 0.0)) *
             rules_.free_kick_move_dist_m;
        if (xy.x() * own_sign < 0) xy.x() = -xy.x();
        move = true;
      }
    } else if (xy.x() * own_sign < 0.0 && xy.norm() > field_.centre_circle_radius_m) {
      xy.x() = own_sign * rules_.agent_radius_m;  // back into the own half unless inside the circle
      move = true;
    }
    if (move) MovePlayer(sim, p, xy);
  }
}

void Referee::PushOutOfOpponentHalf(Simulation& sim, const std::vector<Player>& players) {
  for (const Player& p : players) {
    SimRobot* r = sim.Robot(p.robot_id);
    if (!r) continue;
    const Eigen::Vector2d xy = r->TorsoPose().translation().head<2>();
    // The robot's bounding circle reaches into the opponent half: pushed to x = -+2.5.
    if (SignOf(p.side) * xy.x() < rules_.agent_radius_m) {
      MovePlayer(sim, p, Eigen::Vector2d(SignOf(p.side) * rules_.free_kick_move_dist_m, xy.y()));
    }
  }
}

void Referee::CheckBall(Simulation& sim, const std::vector<Player>& players) {
  const Eigen::Vector3d b = sim.ball().Position();
  const double hl = field_.HalfLength();
  const double hw = field_.HalfWidth();
  // Goal: the ball centre inside a goal box, or crossing the goal line between the posts under the bar.
  for (Side defending : {Side::kLeft, Side::kRight}) {
    const double goal_sign = defending == Side::kLeft ? -1.0 : 1.0;
    const bool in_box = std::abs(goal_sign * b.x() - rules_.goal_box_centre_x_m) <= rules_.goal_box_depth_m / 2.0 &&
                        goal_sign * b.x() > 0 && std::abs(b.y()) <= rules_.goal_box_width_m / 2.0 &&
                        b.z() <= rules_.goal_box_height_m;
    const bool crossed = goal_sign * previous_ball_.x() < hl && goal_sign * b.x() >= hl &&
                         std::abs(b.y()) < field_.goal_width_m / 2.0 && b.z() < field_.goal_height_m;
    if (!(in_box || crossed)) continue;
    const Side scorer = Opponent(defending);
    const PassModeTeam& pm = pass_[scorer == Side::kLeft ? 0 : 1];
    if (state_.game_time_s - pm.last_time_s < rules_.pass_mode_score_wait_time_s && !pm.cleared_to_score) {
      // Scored out of its pass mode without a pass that took the ball out of the circle: goal kick.
      StartSetPiece(ForSide(defending, PlayMode::kGoalKickLeft, PlayMode::kGoalKickRight),
                    Eigen::Vector2d(goal_sign * rules_.goal_kick_x_m, 0.0), sim);
      return;
    }
    if (kick_off_team_may_not_score_ && kick_off_side_ == scorer) {
      // A kick-off goal that nobody else touched does not count: goal kick instead.
      kick_off_team_may_not_score_ = false;
      StartSetPiece(ForSide(defending, PlayMode::kGoalKickLeft, PlayMode::kGoalKickRight),
                    Eigen::Vector2d(goal_sign * rules_.goal_kick_x_m, 0.0), sim);
      return;
    }
    (scorer == Side::kLeft ? state_.score_left : state_.score_right) += 1;
    ChangeMode(ForSide(scorer, PlayMode::kGoalLeft, PlayMode::kGoalRight));
    return;
  }
  const double limit_x = hl + rules_.out_margin_m;
  const double limit_y = hw + rules_.out_margin_m;
  if (std::abs(b.y()) >= limit_y) {
    const Side kicker = last_touch_side_ ? Opponent(*last_touch_side_) : (b.x() < 0 ? Side::kRight : Side::kLeft);
    const double r = rules_.ball_radius_m;
    StartSetPiece(ForSide(kicker, PlayMode::kKickInLeft, PlayMode::kKickInRight),
                  Eigen::Vector2d(std::clamp(b.x(), -hl + r, hl - r), (b.y() > 0 ? 1.0 : -1.0) * (hw - r)), sim);
    return;
  }
  if (std::abs(b.x()) >= limit_x) {
    const Side defending = b.x() < 0 ? Side::kLeft : Side::kRight;
    const double goal_sign = defending == Side::kLeft ? -1.0 : 1.0;
    if (last_touch_side_ == defending) {
      const Side attacker = Opponent(defending);
      StartSetPiece(ForSide(attacker, PlayMode::kCornerKickLeft, PlayMode::kCornerKickRight),
                    Eigen::Vector2d(goal_sign * (hl - rules_.ball_radius_m), (b.y() > 0 ? 1.0 : -1.0) * rules_.corner_y_m),
                    sim);
    } else {
      StartSetPiece(ForSide(defending, PlayMode::kGoalKickLeft, PlayMode::kGoalKickRight),
                    Eigen::Vector2d(goal_sign * rules_.goal_kick_x_m, 0.0), sim);
    }
  }
  (void)players;
}

void Referee::RecordFoul(FoulType type, const Player& p) {
  // Numbered from 1, as the server's records.
  fouls_.push_back(wire::Foul{static_cast<int>(fouls_.size()) + 1, static_cast<int>(type), p.side, p.unum});
}

std::optional<Referee::FoulCounters> Referee::Counters(int robot_id) const {
  auto it = players_.find(robot_id);
  if (it == players_.end()) return std::nullopt;
  return it->second.counters;
}

// ResetFoulCounterPlayer: after a removal, a touching or illegal-defence foul, and for everyone in
// every paused cycle.
void Referee::ResetFoulCounters(PlayerState& ps) const {
  FoulCounters& c = ps.counters;
  c.ground = 0;
  c.not_standing = 0;
  c.standing = kStandingAfterReset;
  c.foul_cycles = 0;
  c.foul.reset();
  c.since_ball_touch = static_cast<int>(charging_.immunity_cycles);
  c.charging = static_cast<int>(charging_.collision_min_cycles);
}

bool Referee::Enforceable(int robot_id) const {
  auto it = players_.find(robot_id);
  if (it == players_.end() || !it->second.counters.foul) return false;
  // MaxFoulTime is 0 in the server (its Ruby line is commented out): every counted foul is enforced.
  const FoulCounters& c = it->second.counters;
  return c.foul_cycles > 0 || *c.foul == FoulType::kCharging || *c.foul == FoulType::kTouching;
}

void Referee::SampleVelocities(Simulation& sim, const std::vector<Player>& players) {
  for (const Player& p : players) {
    SimRobot* r = sim.Robot(p.robot_id);
    if (!r) continue;
    PlayerState& ps = players_[p.robot_id];
    ps.velocities[static_cast<std::size_t>(ps.velocity_slot)] = r->TorsoLinearVelocity().head<2>();
    ps.velocity_slot = (ps.velocity_slot + 1) % kVelocitySamples;
  }
}

void Referee::PlacePlayer(Simulation& sim, const Player& p, const Pose3& T_world_torso) {
  SimRobot* r = sim.Robot(p.robot_id);
  if (!r) return;
  r->Place(T_world_torso);
  players_[p.robot_id].counters.since_moved = 0;  // every referee move (SoccerRuleAspect::MoveAgent)
}

// ProcessAgentState: the standing counters from the torso height, and the charging timers.
void Referee::CountStanding(Simulation& sim, const std::vector<Player>& players) {
  const int standing_reset = Cycles(rules_.standing_reset_time_s);
  for (const Player& p : players) {
    SimRobot* r = sim.Robot(p.robot_id);
    if (!r) continue;
    FoulCounters& c = players_[p.robot_id].counters;
    const Eigen::Vector3d torso = r->TorsoPose().translation();
    // Off the field beside a touch line, lying neither counts nor resets.
    const bool in_field = std::abs(torso.y()) < field_.HalfWidth() + kInFieldMarginM;
    if (torso.z() < rules_.not_standing_height_m && in_field) {
      ++c.not_standing;
      c.standing = 0;
    }
    if (torso.z() < rules_.ground_height_m && in_field) ++c.ground;
    if (torso.z() >= rules_.not_standing_height_m) {
      ++c.standing;
      c.ground = 0;
    }
    // The not-standing count is cumulative: only a stretch of standing clears it.
    if (c.standing > standing_reset) c.not_standing = 0;
    ++c.since_ball_touch;
    ++c.charging;
    ++c.since_moved;
  }
}

// AnalyseChargingFouls: every pair of opponents in contact, judged once, with the timer updates of
// all pairs applied together at the end.
void Referee::Charging(Simulation& sim, const std::vector<Player>& players) {
  std::map<int, FoulCounters> next;
  for (const Player& p : players) next[p.robot_id] = players_[p.robot_id].counters;
  const Eigen::Vector2d ball = sim.ball().Position().head<2>();
  const int recently_moved = Cycles(rules_.recently_moved_time_s);
  const double area_x = field_.HalfLength() - field_.penalty_length_m;
  for (const RobotContact& contact : sim.physics().robot_contacts()) {
    const Player* a = PlayerOf(players, contact.robot_a);
    const Player* b = PlayerOf(players, contact.robot_b);
    if (!a || !b || a->side == b->side || contact.points == 0) continue;
    const std::array<const Player*, 2> pair = a->side == Side::kLeft ? std::array{a, b} : std::array{b, a};
    bool skip = false;
    for (const Player* q : pair) {
      const FoulCounters& c = players_[q->robot_id].counters;
      // A fallen or just-moved player, or one already called, is not judged (nor is its opponent).
      skip |= c.not_standing != 0 || c.since_moved < recently_moved || Enforceable(q->robot_id);
    }
    if (skip) continue;
    std::array<ChargingPlayer, 2> in;
    for (std::size_t i = 0; i < 2; ++i) {
      const PlayerState& ps = players_[pair[i]->robot_id];
      ChargingPlayer& cp = in[i];
      cp.torso_m = sim.Robot(pair[i]->robot_id)->TorsoPose().translation().head<2>();
      cp.velocity_m_s = Eigen::Vector2d::Zero();
      for (const Eigen::Vector2d& v : ps.velocities) cp.velocity_m_s += v / kVelocitySamples;
      cp.charging_cycles = ps.counters.charging;
      cp.since_ball_touch_cycles = ps.counters.since_ball_touch;
      const double own_x = SignOf(pair[i]->side) * cp.torso_m.x();  // > 0 on the own half
      cp.protected_goalie = pair[i]->unum == kGoalieUniformNumber && own_x >= area_x &&
                            std::abs(cp.torso_m.y()) <= field_.PenaltyAreaHalfWidth();
    }
    // The server stops looking once the left goalie is found protected and leaves the right flag
    // unset (uninitialised); here it is false.
    if (in[0].protected_goalie) in[1].protected_goalie = false;
    const Eigen::Vector2d point(contact.point_sum_m[0] / contact.points, contact.point_sum_m[1] / contact.points);
    const ChargingVerdict v = JudgeCollision(in, ball, point, charging_);
    for (std::size_t i = 0; i < 2; ++i) {
      FoulCounters& victim = next[pair[1 - i]->robot_id];
      if (v.victim_since_ball_touch[i]) victim.since_ball_touch = std::min(victim.since_ball_touch, *v.victim_since_ball_touch[i]);
      if (v.victim_charging_cycles[i]) victim.charging = std::min(victim.charging, *v.victim_charging_cycles[i]);
      if (v.foul[i]) {
        FoulCounters& me = next[pair[i]->robot_id];
        me.foul_cycles = players_[pair[i]->robot_id].counters.foul_cycles + 1;
        me.foul = FoulType::kCharging;
      }
    }
    if (v.neutral) {
      for (const Player* q : pair) next[q->robot_id].charging = 0;
    }
  }
  for (const auto& [id, c] : next) {
    FoulCounters& now = players_[id].counters;
    now.since_ball_touch = c.since_ball_touch;
    now.charging = c.charging;
    now.foul_cycles = c.foul_cycles;
    now.foul = c.foul;
  }
}

void Referee::SelfCollisions(Simulation& sim, const std::vector<Player>& players) {
  for (const Player& p : players) {
    SimRobot* r = sim.Robot(p.robot_id);
    if (!r) continue;
    if (players_[p.robot_id].self_collision.Update(*r, state_.game_time_s, SelfCollisionSettingsOf(rules_))) RecordFoul(FoulType::kSelfCollision, p);
  }
}

// More than 3 in the own penalty area: the latest non-goalie entrant is moved just outside it.
void Referee::IllegalDefence(Simulation& sim, const std::vector<Player>& players) {
  for (Side side : {Side::kLeft, Side::kRight}) {
    std::vector<const Player*> inside;
    for (const Player& p : players) {
      if (p.side != side) continue;
      SimRobot* r = sim.Robot(p.robot_id);
      if (!r) continue;
      PlayerState& ps = players_[p.robot_id];
      const bool in = field_.InPenaltyArea(side, r->TorsoPose().translation().head<2>());
      if (in && !ps.in_own_area) ps.area_entry_order = ++area_entries_;
      ps.in_own_area = in;
      if (in) inside.push_back(&p);
    }
    if (static_cast<int>(inside.size()) <= rules_.max_players_in_own_area) continue;
    const Player* latest = nullptr;
    for (const Player* p : inside) {
      if (p->unum == kGoalieUniformNumber || Enforceable(p->robot_id)) continue;
      if (!latest || players_[p->robot_id].area_entry_order > players_[latest->robot_id].area_entry_order) latest = p;
    }
    if (!latest) continue;
    SimRobot* r = sim.Robot(latest->robot_id);
    Eigen::Vector2d xy = r->TorsoPose().translation().head<2>();
    const double edge_x = SignOf(side) * (field_.HalfLength() - field_.penalty_length_m);
    const double hy = field_.PenaltyAreaHalfWidth();
    const double to_front = std::abs(xy.x() - edge_x);
    const double to_side = hy - std::abs(xy.y());
    if (to_front <= to_side) {
      xy.x() = edge_x - SignOf(side) * rules_.agent_radius_m;
    } else {
      xy.y() = (xy.y() > 0 ? 1.0 : -1.0) * (hy + rules_.agent_radius_m);
    }
    MovePlayer(sim, *latest, xy);
    PlayerState& ps = players_[latest->robot_id];
    ps.in_own_area = false;
    ps.counters.foul = FoulType::kIllegalDefence;
    ps.counters.foul_cycles += 1;
  }
}

// The else-if chain of AnalyseFouls after illegal defence: lying or sitting too long.
void Referee::Incapable(const std::vector<Player>& players) {
  for (const Player& p : players) {
    if (Enforceable(p.robot_id)) continue;
    FoulCounters& c = players_[p.robot_id].counters;
    const bool goalie = p.unum == kGoalieUniformNumber;
    const int ground_limit = Cycles(goalie ? rules_.ground_max_time_goalie_s : rules_.ground_max_time_s);
    const int down_limit = Cycles(goalie ? rules_.not_standing_max_time_goalie_s : rules_.not_standing_max_time_s);
    if (c.ground > ground_limit || c.not_standing > down_limit) {
      ++c.foul_cycles;
      c.foul = FoulType::kIncapable;
    } else {
      c.foul_cycles = 0;
      c.foul.reset();
    }
  }
}

// AnalyseTouchGroups: robots in contact (teammates too) form groups; a player who was alone last
// cycle and whose joining makes a group larger than allowed is moved away, or an opponent is, if
// the other team has the majority in it. Goalies are never picked.
void Referee::TouchGroups(Simulation& sim, const std::vector<Player>& players) {
  std::map<int, int> parent;
  std::function<int(int)> find = [&](int x) {
    if (!parent.count(x)) parent[x] = x;
    return parent[x] == x ? x : parent[x] = find(parent[x]);
  };
  for (const RobotContact& c : sim.physics().robot_contacts()) {
    if (PlayerOf(players, c.robot_a) && PlayerOf(players, c.robot_b)) parent[find(c.robot_a)] = find(c.robot_b);
  }
  std::map<int, std::vector<const Player*>> groups;  // root -> members
  for (const Player& p : players) groups[find(p.robot_id)].push_back(&p);
  const auto group_of = [&](const Player& p) -> std::vector<const Player*>& { return groups[find(p.robot_id)]; };
  const auto erase = [&](const Player& p) {
    auto& g = group_of(p);
    g.erase(std::remove(g.begin(), g.end(), &p), g.end());
  };
  const int max_size = rules_.max_touch_group_size;
  const auto analyse = [&](Side side, bool only_newcomers) {
    std::vector<const Player*> team;
    for (const Player& p : players) {
      if (p.side == side) team.push_back(&p);
    }
    Shuffle(team, rng_);
    for (const Player* me : team) {
      auto& group = group_of(*me);
      if (std::find(group.begin(), group.end(), me) == group.end()) continue;  // already moved out
      if (Enforceable(me->robot_id)) {
        if (group.size() > 1) erase(*me);
        continue;
      }
      if (!(players_[me->robot_id].touched_alone_last_cycle || !only_newcomers) || static_cast<int>(group.size()) <= max_size) continue;
      std::vector<const Player*> members = group;
      Shuffle(members, rng_);
      int counted = 0, own = 0;
      const Player* last_opponent = nullptr;
      const Player* last_teammate = nullptr;
      Eigen::Vector2d centre = Eigen::Vector2d::Zero();
      for (const Player* m : members) {
        if (Enforceable(m->robot_id)) continue;
        ++counted;
        centre += sim.Robot(m->robot_id)->TorsoPose().translation().head<2>();
        own += m->side == side ? 1 : 0;
        if (m->unum != kGoalieUniformNumber || max_size < 2) (m->side == side ? last_teammate : last_opponent) = m;
      }
      if (counted <= max_size) continue;
      centre /= counted;
      const Player* offender = nullptr;
      if (own >= counted - own) {
        offender = me->unum == kGoalieUniformNumber && max_size > 1 ? last_teammate : me;
      } else {
        offender = last_opponent;
      }
      if (!offender) continue;
      const Eigen::Vector2d xy = sim.Robot(offender->robot_id)->TorsoPose().translation().head<2>();
      const Eigen::Vector2d away = xy - centre;
      const Eigen::Vector2d dir = away.norm() > 1e-9 ? Eigen::Vector2d(away.normalized()) : Eigen::Vector2d(SignOf(offender->side), 0.0);
      MovePlayer(sim, *offender, xy + dir * rules_.agent_radius_m);
      FoulCounters& c = players_[offender->robot_id].counters;
      ++c.foul_cycles;
      c.foul = FoulType::kTouching;
      erase(*offender);
    }
  };
  const bool left_first = rng_.Uniform01() < 0.5;
  for (Side side : left_first ? std::array{Side::kLeft, Side::kRight} : std::array{Side::kRight, Side::kLeft}) {
    analyse(side, true);
    // A group still too large: every member is checked, not only newcomers.
    const bool still_large = std::any_of(groups.begin(), groups.end(),
                                         [&](const auto& g) { return static_cast<int>(g.second.size()) > max_size; });
    if (still_large) analyse(side, false);
  }
  for (const Player& p : players) players_[p.robot_id].touched_alone_last_cycle = group_of(p).size() <= 1;
}

// ClearPlayersAutomatic: one record per cycle while a foul is enforced. Touching and illegal defence
// were moved when called and are done; charging and incapable are held up in the air for
// FoulHoldTime, then moved off the field.
void Referee::ClearPlayers(Simulation& sim, const std::vector<Player>& players) {
  const int hold = Cycles(rules_.foul_hold_time_s);
  std::vector<const Player*> order;
  const bool left_first = rng_.Uniform01() < 0.5;
  for (Side side : left_first ? std::array{Side::kLeft, Side::kRight} : std::array{Side::kRight, Side::kLeft}) {
    for (const Player& p : players) {
      if (p.side == side) order.push_back(&p);
    }
  }
  for (const Player* p : order) {
    if (!Enforceable(p->robot_id)) continue;
    PlayerState& ps = players_[p->robot_id];
    RecordFoul(*ps.counters.foul, *p);
    if (*ps.counters.foul == FoulType::kTouching || *ps.counters.foul == FoulType::kIllegalDefence) {
      ResetFoulCounters(ps);
      continue;
    }
    SimRobot* r = sim.Robot(p->robot_id);
    if (!r) continue;
    if (ps.counters.foul_cycles <= hold) {
      ++ps.counters.foul_cycles;
      const Pose3 torso = r->TorsoPose();
      PlacePlayer(sim, *p, Pose3(torso.rotation(), Eigen::Vector3d(torso.translation().x(), torso.translation().y(),
                                                                    kLiftBaseM + kLiftStepM * ps.counters.foul_cycles)));
    } else {
      PlacePlayer(sim, *p, OffFieldPose(p->side, p->unum, sim, p->robot_id));
      ResetFoulCounters(ps);
    }
  }
}

// AutomaticSimpleReferee, unpaused, in the server's order.
void Referee::Fouls(Simulation& sim, const std::vector<Player>& players) {
  CountStanding(sim, players);
  for (const auto& t : sim.physics().ball_touches()) {
    if (PlayerOf(players, t.robot)) players_[t.robot].counters.since_ball_touch = 0;
  }
  if (rules_.charging) Charging(sim, players);
  SelfCollisions(sim, players);
  IllegalDefence(sim, players);
  Incapable(players);
  TouchGroups(sim, players);
  ClearPlayers(sim, players);
}

PassModeAnswer Referee::RequestPassMode(const Player& p, Simulation& sim, const std::vector<Player>& players) {
  if (state_.play_mode != PlayMode::kPlayOn) return PassModeAnswer::kNotPlayOn;
  const PassModeTeam& team = pass_[p.side == Side::kLeft ? 0 : 1];
  if (state_.game_time_s - team.last_time_s < rules_.pass_mode_retry_wait_time_s) return PassModeAnswer::kTooSoon;
  for (const auto& t : sim.physics().ball_touches()) {
    const Player* q = PlayerOf(players, t.robot);
    if (q && q->side == p.side) return PassModeAnswer::kTeammateTouching;
  }
  if (sim.ball().Velocity().norm() > rules_.pass_mode_max_ball_speed_m_s) return PassModeAnswer::kBallMoving;
  const Eigen::Vector2d ball = sim.ball().Position().head<2>();
  const SimRobot* me = sim.Robot(p.robot_id);
  if (!me || (me->TorsoPose().translation().head<2>() - ball).norm() > rules_.pass_mode_max_ball_dist_m) {
    return PassModeAnswer::kTooFar;
  }
  for (const Player& q : players) {
    const SimRobot* r = q.side != p.side ? sim.Robot(q.robot_id) : nullptr;
    if (r && (r->TorsoPose().translation().head<2>() - ball).norm() < rules_.pass_mode_min_opp_ball_dist_m) {
      return PassModeAnswer::kOpponentNear;
    }
  }
  ChangeMode(ForSide(p.side, PlayMode::kPassLeft, PlayMode::kPassRight));
  return PassModeAnswer::kStarted;
}

double Referee::PassModeScoreWait(Side side) const {
  const PassModeTeam& t = pass_[side == Side::kLeft ? 0 : 1];
  const double since = state_.game_time_s - t.last_time_s;
  if (state_.play_mode != PlayMode::kPlayOn || since >= rules_.pass_mode_score_wait_time_s || t.cleared_to_score) return 0.0;
  return rules_.pass_mode_score_wait_time_s - since;
}

// After a pass mode the team may score only once two different teammates have touched the ball,
// one of them after it left the pass mode's circle (UpdatePassModeScoringCheckValues).
void Referee::PassModeScoring(const std::vector<const Player*>& touching, const Eigen::Vector2d& ball) {
  std::optional<std::size_t> waiting;
  for (std::size_t i = 0; i < 2 && !waiting; ++i) {
    if (state_.game_time_s - pass_[i].last_time_s < rules_.pass_mode_score_wait_time_s && !pass_[i].cleared_to_score) waiting = i;
  }
  if (!waiting) return;
  PassModeTeam& t = pass_[*waiting];
  const Side side = *waiting == 0 ? Side::kLeft : Side::kRight;
  if (!t.ball_left_circle && (ball - t.ball_m).norm() >= rules_.pass_mode_min_opp_ball_dist_m) t.ball_left_circle = true;
  for (const Player* p : touching) {
    if (p->side != side) continue;
    if (t.last_toucher_unum > 0 && (t.last_toucher_unum != p->unum || t.two_touched)) {
      t.two_touched = true;
      if (t.ball_left_circle) t.cleared_to_score = true;
      break;
    }
    t.last_toucher_unum = p->unum;
  }
}

void Referee::Update(Simulation& sim, const std::vector<Player>& players) {
  const double dt = kCycleSeconds;
  mode_time_s_ += dt;
  if (state_.play_mode != PlayMode::kBeforeKickOff && state_.play_mode != PlayMode::kGameOver) {
    state_.game_time_s = std::round((state_.game_time_s + dt) * 1e6) / 1e6;
  }
  // The players touching the ball this step; the first listed counts as the last toucher.
  std::vector<const Player*> touchers;
  for (const auto& t : sim.physics().ball_touches()) {
    const Player* p = PlayerOf(players, t.robot);
    if (p && std::find(touchers.begin(), touchers.end(), p) == touchers.end()) touchers.push_back(p);
  }
  const Player* touching = touchers.empty() ? nullptr : touchers.front();
  if (touching) {
    // Kick-off restrictions are lifted by an opponent's touch or a teammate's outside the circle.
    const Eigen::Vector3d b = sim.ball().Position();
    if (kick_off_team_may_not_score_ &&
        (touching->side != kick_off_side_ ||
         (touching->robot_id != kick_off_taker_ && b.head<2>().norm() > field_.centre_circle_radius_m))) {
      kick_off_team_may_not_score_ = false;
    }
  }

  const PlayMode mode = state_.play_mode;
  const Eigen::Vector3d ball = sim.ball().Position();
  if (mode == PlayMode::kBeforeKickOff) {
    if (!players.empty()) HoldBall(sim, Eigen::Vector2d::Zero());
    PushOutOfOpponentHalf(sim, players);
  } else if (mode == PlayMode::kKickOffLeft || mode == PlayMode::kKickOffRight) {
    const Side kicking = *ModeSide(mode);
    KickOffPositions(sim, players, kicking);
    if (touching) {
      kick_off_taker_ = touching->side == kicking ? std::optional<int>(touching->robot_id) : std::nullopt;
      kick_off_side_ = kicking;
      kick_off_team_may_not_score_ = players.size() > 2 && touching->side == kicking;
      ChangeMode(PlayMode::kPlayOn);
    } else if (mode_time_s_ > rules_.drop_ball_time_s) {
      DropBall(sim, players, false);
    }
  } else if (mode == PlayMode::kPlayOn) {
    if (touching && kick_off_taker_) {
      if (*kick_off_taker_ == touching->robot_id && last_toucher_ && *last_toucher_ == touching->robot_id &&
          players.size() > 2 && mode_time_s_ > 2 * dt) {
        // The kick-off taker touched the ball again before anyone else: indirect free kick.
        const Player& p = *touching;
        kick_off_taker_.reset();
        RecordFoul(FoulType::kKickOff, p);
        StartSetPiece(ForSide(Opponent(p.side), PlayMode::kFreeKickLeft, PlayMode::kFreeKickRight), ball.head<2>(), sim);
      } else if (*kick_off_taker_ != touching->robot_id) {
        kick_off_taker_.reset();
      }
    }
    PassModeScoring(touchers, ball.head<2>());
    if (state_.play_mode == PlayMode::kPlayOn) CheckBall(sim, players);
  } else if (mode == PlayMode::kPassLeft || mode == PlayMode::kPassRight) {
    // UpdatePassMode: the team's pass mode restarts its scoring wait every cycle it lasts, and
    // cancels the opponents'.
    const Side side = *ModeSide(mode);
    PassModeTeam& t = pass_[side == Side::kLeft ? 0 : 1];
    t = PassModeTeam{state_.game_time_s, t.ball_m, false, -1, false, false};
    pass_[side == Side::kLeft ? 1 : 0].last_time_s = -1000.0;
    if (mode_time_s_ >= rules_.pass_mode_duration_s || touching) ChangeMode(PlayMode::kPlayOn);
    PassModeScoring(touchers, ball.head<2>());
    CheckBall(sim, players);
    if (state_.play_mode == mode) {
      t.ball_m = ball.head<2>();
      // Opponents are kept out of the circle, just past its edge.
      const double keep = rules_.pass_mode_min_opp_ball_dist_m;
      for (const Player& p : players) {
        SimRobot* r = p.side != side ? sim.Robot(p.robot_id) : nullptr;
        if (!r) continue;
        const Eigen::Vector2d d = r->TorsoPose().translation().head<2>() - ball.head<2>();
        if (d.norm() >= keep) continue;
        const Eigen::Vector2d dir = d.norm() > 1e-9 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(SignOf(p.side), 0.0);
        MovePlayer(sim, p, ball.head<2>() + dir * (keep + kPassModeRepelMarginM));
      }
    }
  } else if (IsGoalMode(mode)) {
    if (mode_time_s_ >= rules_.goal_pause_s) {
      // Kick-off for the team that conceded.
      const Side conceded = Opponent(*ModeSide(mode));
      SetPlayMode(ForSide(conceded, PlayMode::kKickOffLeft, PlayMode::kKickOffRight), sim);
    }
  } else if (IsSetPiece(mode)) {
    const Side kicking = *ModeSide(mode);
    const bool goal_kick = mode == PlayMode::kGoalKickLeft || mode == PlayMode::kGoalKickRight;
    const bool holding = mode_time_s_ < rules_.kick_in_pause_s;
    if (holding) HoldBall(sim, spot_);
    KeepAway(sim, players, kicking, spot_, holding ? rules_.kick_repel_dist_m : 0.0, rules_.free_kick_distance_m, goal_kick);
    if (touching && mode_time_s_ >= rules_.kick_in_pause_s + 0.03) {
      ChangeMode(PlayMode::kPlayOn);
    } else if (mode_time_s_ > rules_.drop_ball_time_s) {
      DropBall(sim, players, false);
    }
  }

  if (touching) {
    last_toucher_ = touching->robot_id;
    last_touch_side_ = touching->side;
  }
  // Halves.
  if (half_ == 1 && state_.game_time_s >= rules_.half_time_s && state_.play_mode != PlayMode::kBeforeKickOff) {
    state_.game_time_s = rules_.half_time_s;
    half_ = 2;
    ChangeMode(PlayMode::kBeforeKickOff);
  } else if (half_ == 2 && state_.game_time_s >= 2 * rules_.half_time_s && state_.play_mode != PlayMode::kGameOver) {
    state_.game_time_s = 2 * rules_.half_time_s;
    ChangeMode(PlayMode::kGameOver);
  }
  SampleVelocities(sim, players);
  if (Paused()) {
    // Paused (before kick-off, goal pauses): the counters start afresh, a lifted player is let go.
    for (const Player& p : players) ResetFoulCounters(players_[p.robot_id]);
  } else {
    Fouls(sim, players);
  }
  previous_ball_ = sim.ball().Position();
}

}  // namespace nomo::sim
