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
// A robot leaving a touching group is moved this many agent radii from the group's centre.
constexpr double kTouchGroupLeaveRadii = 3.0;

}  // namespace

Referee::Referee(const FieldGeometry& field, const Rules& rules) : field_(field), rules_(rules) {}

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
  r->Place(Pose3(torso.rotation(), Eigen::Vector3d(xy.x(), xy.y(), torso.translation().z())));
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

const Player* Referee::Toucher(const std::vector<Player>& players, int robot_id) const {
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
  fouls_.push_back(wire::Foul{static_cast<int>(fouls_.size()), static_cast<int>(type), p.side, p.unum});
}

void Referee::SelfCollisions(Simulation& sim, const std::vector<Player>& players) {
  for (const Player& p : players) {
    SimRobot* r = sim.Robot(p.robot_id);
    if (!r) continue;
    if (players_[p.robot_id].self_collision.Update(*r, state_.game_time_s, SelfCollisionSettingsOf(rules_))) RecordFoul(FoulType::kSelfCollision, p);
  }
}

void Referee::Fouls(Simulation& sim, const std::vector<Player>& players) {
  const double dt = kCycleSeconds;
  // Incapable: lying (or sitting) too long.
  for (const Player& p : players) {
    SimRobot* r = sim.Robot(p.robot_id);
    if (!r) continue;
    PlayerState& ps = players_[p.robot_id];
    const double z = r->TorsoPose().translation().z();
    const bool goalie = p.unum == kGoalieUniformNumber;
    if (z < rules_.not_standing_height_m) {
      ps.not_standing_s += dt;
      ps.standing_s = 0.0;
    } else {
      ps.standing_s += dt;
      if (ps.standing_s >= rules_.standing_reset_time_s) ps.not_standing_s = ps.on_ground_s = 0.0;
    }
    ps.on_ground_s = z < rules_.ground_height_m ? ps.on_ground_s + dt : (ps.standing_s > 0 ? ps.on_ground_s : 0.0);
    const bool too_long_down = ps.not_standing_s > (goalie ? rules_.not_standing_max_time_goalie_s : rules_.not_standing_max_time_s);
    const bool too_long_ground = ps.on_ground_s > (goalie ? rules_.ground_max_time_goalie_s : rules_.ground_max_time_s);
    if (too_long_down || too_long_ground) {
      r->Place(OffFieldPose(p.side, p.unum, sim, p.robot_id));
      ps.not_standing_s = ps.on_ground_s = ps.standing_s = 0.0;
      RecordFoul(FoulType::kIncapable, p);
    }
  }
  // Illegal defence: more than 3 in the own penalty area; the latest non-goalie entrant leaves.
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
      if (p->unum == kGoalieUniformNumber) continue;
      if (!latest || players_[p->robot_id].area_entry_order > players_[latest->robot_id].area_entry_order) latest = p;
    }
    if (!latest) continue;
    SimRobot* r = sim.Robot(latest->robot_id);
    Eigen::Vector2d xy = r->TorsoPose().translation().head<2>();
    // Just outside the nearest edge of the area.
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
    players_[latest->robot_id].in_own_area = false;
    RecordFoul(FoulType::kIllegalDefence, *latest);
  }
  // Touching: a group of more than 2 robots in contact; a member of the larger team leaves it.
  const auto& contacts = sim.physics().robot_contacts();
  if (!contacts.empty()) {
    std::map<int, int> group;  // union-find over robot ids
    std::function<int(int)> find = [&](int x) {
      if (!group.count(x)) group[x] = x;
      return group[x] == x ? x : group[x] = find(group[x]);
    };
    for (const auto& [a, b] : contacts) group[find(a)] = find(b);
    std::map<int, std::vector<const Player*>> members;
    for (const Player& p : players) {
      if (group.count(p.robot_id)) members[find(p.robot_id)].push_back(&p);
    }
    for (auto& [root, m] : members) {
      if (static_cast<int>(m.size()) <= rules_.max_touch_group_size) continue;
      int left = 0;
      for (const Player* p : m) left += p->side == Side::kLeft ? 1 : 0;
      const Side larger = left * 2 >= static_cast<int>(m.size()) ? Side::kLeft : Side::kRight;
      const Player* leaver = nullptr;
      for (const Player* p : m) {
        if (p->side == larger) leaver = p;  // the last listed of the larger team
      }
      Eigen::Vector2d centre = Eigen::Vector2d::Zero();
      for (const Player* p : m) centre += sim.Robot(p->robot_id)->TorsoPose().translation().head<2>();
      centre /= static_cast<double>(m.size());
      const Eigen::Vector2d xy = sim.Robot(leaver->robot_id)->TorsoPose().translation().head<2>();
      const Eigen::Vector2d d = xy - centre;
      const Eigen::Vector2d dir = d.norm() > 1e-6 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(SignOf(leaver->side), 0.0);
      MovePlayer(sim, *leaver, centre + dir * (rules_.agent_radius_m * kTouchGroupLeaveRadii));
      RecordFoul(FoulType::kTouching, *leaver);
    }
  }
  SelfCollisions(sim, players);
}

void Referee::Update(Simulation& sim, const std::vector<Player>& players) {
  const double dt = kCycleSeconds;
  mode_time_s_ += dt;
  if (state_.play_mode != PlayMode::kBeforeKickOff && state_.play_mode != PlayMode::kGameOver) {
    state_.game_time_s = std::round((state_.game_time_s + dt) * 1e6) / 1e6;
  }
  // Touches this step; the first listed counts as the last toucher.
  std::optional<int> toucher;
  for (const auto& t : sim.physics().ball_touches()) {
    if (Toucher(players, t.robot)) {
      toucher = t.robot;
      break;
    }
  }
  const Player* touching = toucher ? Toucher(players, *toucher) : nullptr;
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
    if (state_.play_mode == PlayMode::kPlayOn) CheckBall(sim, players);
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
  if (!Paused()) Fouls(sim, players);
  previous_ball_ = sim.ball().Position();
}

}  // namespace nomo::sim
