#include "nomo/field2d/match.h"

#include <algorithm>
#include <cmath>

namespace nomo::field2d {
namespace {

bool IsSetPiece(PlayMode m) {
  return m == PlayMode::kKickInLeft || m == PlayMode::kKickInRight || m == PlayMode::kCornerKickLeft || m == PlayMode::kCornerKickRight ||
         m == PlayMode::kGoalKickLeft || m == PlayMode::kGoalKickRight;
}
std::optional<Side> Kicking(PlayMode m) {
  switch (m) {
    case PlayMode::kKickOffLeft: case PlayMode::kKickInLeft: case PlayMode::kCornerKickLeft: case PlayMode::kGoalKickLeft:
      return Side::kLeft;
    case PlayMode::kKickOffRight: case PlayMode::kKickInRight: case PlayMode::kCornerKickRight: case PlayMode::kGoalKickRight:
      return Side::kRight;
    default:
      return std::nullopt;
  }
}
PlayMode For(Side s, PlayMode left, PlayMode right) { return s == Side::kLeft ? left : right; }

}  // namespace

Match2d::Match2d(const FieldGeometry& field, const Field2dModel& model, const Rules& rules, State2d kick_off, std::uint64_t seed)
    : field_(field), rules_(rules), world_(field, model), kick_off_(std::move(kick_off)) {
  world_.Seed(seed);
  rng_.Seed(seed ^ 0x5bd1e995ULL);
  KickOff(Side::kLeft);
}

void Match2d::SetState(const State2d& state, PlayMode mode) {
  State2d s = state;
  s.time_s = world_.state().time_s;
  world_.Reset(s);
  last_toucher_ = -1;
  Mode(mode);
}

std::optional<std::pair<Side, int>> Match2d::last_toucher() const {
  const auto& robots = world_.state().robots;
  if (last_toucher_ < 0 || static_cast<std::size_t>(last_toucher_) >= robots.size()) return std::nullopt;
  const Robot2d& r = robots[static_cast<std::size_t>(last_toucher_)];
  return std::make_pair(r.side, r.unum);
}

void Match2d::Mode(PlayMode m) {
  game_.play_mode = m;
  mode_time_s_ = 0.0;
}

void Match2d::KickOff(Side side) {
  State2d s = kick_off_;
  s.time_s = world_.state().time_s;
  s.ball = Ball2d{};
  world_.Reset(s);
  last_toucher_ = -1;
  Mode(For(side, PlayMode::kKickOffLeft, PlayMode::kKickOffRight));
}

void Match2d::Fouls(const State2d& s, const StepEvents& events) {
  const std::size_t n = s.robots.size();
  if (alone_.size() != n) {
    alone_.assign(n, 1);
    in_area_.assign(n, 0);
    area_entry_.assign(n, 0);
  }
  const auto side_index = [](Side side) { return side == Side::kLeft ? 0 : 1; };
  const auto sign = [](Side side) { return side == Side::kLeft ? -1.0 : 1.0; };  // towards the own goal
  std::vector<char> moved(n, 0);
  // Illegal defence first, as the 3D referee judges it.
  const double area_x = field_.HalfLength() - field_.penalty_length_m, area_y = field_.PenaltyAreaHalfWidth();
  for (const Side side : {Side::kLeft, Side::kRight}) {
    std::vector<std::size_t> inside;
    for (std::size_t i = 0; i < n; ++i) {
      if (s.robots[i].side != side) continue;
      const bool in = field_.InPenaltyArea(side, s.robots[i].pose.translation());
      if (in && !in_area_[i]) area_entry_[i] = ++area_entries_;
      in_area_[i] = in;
      if (in) inside.push_back(i);
    }
    if (static_cast<int>(inside.size()) <= rules_.max_players_in_own_area) continue;
    std::optional<std::size_t> latest;
    for (const std::size_t i : inside) {
      if (s.robots[i].unum != 1 && (!latest || area_entry_[i] > area_entry_[*latest])) latest = i;
    }
    if (!latest) continue;
    Eigen::Vector2d xy = s.robots[*latest].pose.translation();
    const double edge_x = sign(side) * area_x;
    if (std::abs(xy.x() - edge_x) <= area_y - std::abs(xy.y())) {
      xy.x() = edge_x - sign(side) * rules_.agent_radius_m;
    } else {
      xy.y() = (xy.y() > 0 ? 1.0 : -1.0) * (area_y + rules_.agent_radius_m);
    }
    world_.MoveRobot(*latest, xy);
    moved[*latest] = 1;
    in_area_[*latest] = 0;
    ++result_.illegal_defence[side_index(side)];
  }
  // Touch groups: union-find over the robots in contact (a robot just moved is out of its group).
  std::vector<std::size_t> parent(n);
  for (std::size_t i = 0; i < n; ++i) parent[i] = i;
  const auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& [a, b] : events.robot_contacts) parent[find(static_cast<std::size_t>(a))] = find(static_cast<std::size_t>(b));
  // Group sizes only; a group's members (in index order) are gathered when one is too large, which is
  // rare: this runs every step.
  std::vector<int> group_size(n, 0);
  for (std::size_t i = 0; i < n; ++i) ++group_size[find(i)];
  const auto member_count = [&](std::size_t i) {
    const std::size_t root = find(i);
    if (group_size[root] <= 1) return moved[i] ? 0 : 1;
    int c = 0;
    for (std::size_t k = 0; k < n; ++k) c += !moved[k] && find(k) == root;
    return c;
  };
  const auto members_of = [&](std::size_t i) {
    std::vector<std::size_t> m;
    const std::size_t root = find(i);
    for (std::size_t k = 0; k < n; ++k) {
      if (!moved[k] && find(k) == root) m.push_back(k);
    }
    return m;
  };
  const int max_size = rules_.max_touch_group_size;
  // One pass over a team in shuffled order: a robot (alone the step before, unless `every`) in a group
  // larger than allowed, or an opponent, is moved away from the group's centre.
  const auto analyse = [&](Side side, bool every) {
    std::vector<std::size_t> team;
    for (std::size_t i = 0; i < n; ++i) {
      if (s.robots[i].side == side) team.push_back(i);
    }
    for (std::size_t k = team.size(); k > 1; --k) std::swap(team[k - 1], team[rng_.NextU64() % k]);
    for (const std::size_t me : team) {
      if (moved[me] || (!every && !alone_[me])) continue;
      if (member_count(me) <= max_size) continue;
      std::vector<std::size_t> members = members_of(me);
      for (std::size_t k = members.size(); k > 1; --k) std::swap(members[k - 1], members[rng_.NextU64() % k]);
      int own = 0;
      std::optional<std::size_t> last_teammate, last_opponent;
      Eigen::Vector2d centre = Eigen::Vector2d::Zero();
      for (const std::size_t m : members) {
        centre += s.robots[m].pose.translation();
        const bool mate = s.robots[m].side == side;
        own += mate;
        if (s.robots[m].unum != 1 || max_size < 2) (mate ? last_teammate : last_opponent) = m;
      }
      centre /= static_cast<double>(members.size());
      const int counted = static_cast<int>(members.size());
      std::optional<std::size_t> offender;
      if (own >= counted - own) {
        offender = s.robots[me].unum == 1 && max_size > 1 ? last_teammate : std::optional<std::size_t>(me);
      } else {
        offender = last_opponent;
      }
      if (!offender) continue;
      const Eigen::Vector2d xy = s.robots[*offender].pose.translation();
      const Eigen::Vector2d away = xy - centre;
      const Eigen::Vector2d dir = away.norm() > 1e-9 ? Eigen::Vector2d(away.normalized()) : Eigen::Vector2d(sign(s.robots[*offender].side), 0.0);
      world_.MoveRobot(*offender, xy + dir * rules_.agent_radius_m);
      moved[*offender] = 1;
      ++result_.touching_fouls[side_index(s.robots[*offender].side)];
    }
  };
  const bool left_first = rng_.Uniform01() < 0.5;
  for (const Side side : left_first ? std::array{Side::kLeft, Side::kRight} : std::array{Side::kRight, Side::kLeft}) {
    analyse(side, false);
    // A group still too large (two pairs that merged: nobody was alone): every member is checked.
    bool still_large = false;
    for (std::size_t i = 0; i < n && !still_large; ++i) still_large = !moved[i] && member_count(i) > max_size;
    if (still_large) analyse(side, true);
  }
  for (std::size_t i = 0; i < n; ++i) alone_[i] = group_size[find(i)] <= 1;
}

void Match2d::KeepOpponentsOff(Side kicking, const Eigen::Vector2d& spot) {
  State2d s = world_.state();
  bool moved = false;
  for (Robot2d& r : s.robots) {
    if (r.side == kicking) continue;
    const Eigen::Vector2d d = r.pose.translation() - spot;
    if (d.norm() >= rules_.free_kick_distance_m) continue;
    const Eigen::Vector2d dir = d.norm() > 1e-9 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(kicking == Side::kLeft ? 1.0 : -1.0, 0.0);
    r.pose = Pose2(spot + dir * rules_.free_kick_move_dist_m, r.pose.heading());
    r.velocity_m_s.setZero();
    moved = true;
  }
  if (moved) world_.Reset(s);
}

void Match2d::SetPiece(PlayMode mode, const Eigen::Vector2d& spot) {
  State2d s = world_.state();
  s.ball = Ball2d{spot, Eigen::Vector2d::Zero()};
  world_.Reset(s);
  Mode(mode);
  KeepOpponentsOff(*Kicking(mode), spot);
}

Status Match2d::Step(const Policy& left, const Policy& right, double dt) {
  if (game_.play_mode == PlayMode::kGameOver) return Ok{};
  const State2d before = world_.state();
  commands_.assign(before.robots.size(), Command2d{});
  right_commands_.assign(before.robots.size(), Command2d{});
  if (left) left(before, game_, commands_);
  if (right) right(before, game_, right_commands_);
  if (commands_.size() != before.robots.size() || right_commands_.size() != before.robots.size()) {
    return Error{"match2d: a policy must leave one command per robot"};
  }
  for (std::size_t i = 0; i < before.robots.size(); ++i) {
    if (before.robots[i].side == Side::kRight) commands_[i] = right_commands_[i];
  }
  const bool paused = game_.play_mode == PlayMode::kGoalLeft || game_.play_mode == PlayMode::kGoalRight;
  if (paused) std::fill(commands_.begin(), commands_.end(), Command2d{});
  auto events = world_.Step(dt, commands_);
  if (!events) return events.error();
  ++result_.steps;
  mode_time_s_ += dt;
  game_.game_time_s += dt;
  std::optional<Side> toucher;
  if (!events->ball_touched_by.empty()) toucher = before.robots[static_cast<std::size_t>(events->ball_touched_by.front())].side;
  if (toucher) last_touch_ = toucher;
  for (const int i : events->ball_touched_by) {
    const Robot2d& r = before.robots[static_cast<std::size_t>(i)];
    const Eigen::Vector2d at = before.ball.position_m;
    ++result_.touches[r.side == Side::kLeft ? 0 : 1];
    if (last_toucher_ >= 0 && last_toucher_ != i && static_cast<std::size_t>(last_toucher_) < before.robots.size() &&
        before.robots[static_cast<std::size_t>(last_toucher_)].side == r.side && (at - last_touch_at_).norm() >= pass_min_m_) {
      ++result_.passes[r.side == Side::kLeft ? 0 : 1];
    }
    last_toucher_ = i;
    last_touch_at_ = at;
  }
  for (const int i : events->fell) ++result_.falls[before.robots[static_cast<std::size_t>(i)].side == Side::kLeft ? 0 : 1];
  if (game_.play_mode == PlayMode::kPlayOn) {
    for (const auto& pair : events->robot_contacts) {
      if (std::find(contacts_.begin(), contacts_.end(), pair) == contacts_.end()) result_.robot_contacts += 2;
    }
  }
  contacts_ = events->robot_contacts;
  const State2d after = world_.state();
  if (!paused && !events->goal_for) Fouls(after, *events);  // a goal pauses play before the referee looks

  const PlayMode mode = game_.play_mode;
  const Eigen::Vector2d ball = after.ball.position_m;  // the referee's moves are robots only
  if (mode == PlayMode::kGoalLeft || mode == PlayMode::kGoalRight) {
    if (mode_time_s_ >= rules_.goal_pause_s) KickOff(mode == PlayMode::kGoalLeft ? Side::kRight : Side::kLeft);
  } else if (events->goal_for && mode != PlayMode::kKickOffLeft && mode != PlayMode::kKickOffRight) {
    (*events->goal_for == Side::kLeft ? game_.score_left : game_.score_right) += 1;
    Mode(For(*events->goal_for, PlayMode::kGoalLeft, PlayMode::kGoalRight));
  } else if (events->ball_out || events->goal_for) {
    const double hl = field_.HalfLength(), hw = field_.HalfWidth(), r = world_.model().ball.radius_m;
    const Side against = last_touch_ ? *last_touch_ : (ball.x() < 0 ? Side::kLeft : Side::kRight);
    if (std::abs(ball.y()) >= hw) {
      ++result_.kick_ins;
      SetPiece(For(Opponent(against), PlayMode::kKickInLeft, PlayMode::kKickInRight),
               Eigen::Vector2d(std::clamp(ball.x(), -hl + r, hl - r), (ball.y() > 0 ? 1.0 : -1.0) * (hw - r)));
    } else {
      const Side defending = ball.x() < 0 ? Side::kLeft : Side::kRight;
      const double sign = defending == Side::kLeft ? -1.0 : 1.0;
      if (against == defending) {
        ++result_.corners;
        SetPiece(For(Opponent(defending), PlayMode::kCornerKickLeft, PlayMode::kCornerKickRight),
                 Eigen::Vector2d(sign * (hl - r), (ball.y() > 0 ? 1.0 : -1.0) * rules_.corner_y_m));
      } else {
        ++result_.goal_kicks;
        SetPiece(For(defending, PlayMode::kGoalKickLeft, PlayMode::kGoalKickRight), Eigen::Vector2d(sign * rules_.goal_kick_x_m, 0.0));
      }
    }
  } else if (mode == PlayMode::kKickOffLeft || mode == PlayMode::kKickOffRight) {
    if (toucher) {
      Mode(PlayMode::kPlayOn);
    } else if (mode_time_s_ > rules_.drop_ball_time_s) {
      ++result_.drop_balls;
      Mode(PlayMode::kPlayOn);
    }
  } else if (IsSetPiece(mode)) {
    if (mode_time_s_ < rules_.kick_in_pause_s) KeepOpponentsOff(*Kicking(mode), ball);
    if (toucher && mode_time_s_ >= rules_.kick_in_pause_s) {
      Mode(PlayMode::kPlayOn);
    } else if (mode_time_s_ > rules_.drop_ball_time_s) {
      ++result_.drop_balls;
      Mode(PlayMode::kPlayOn);
    }
  }
  if (half_ == 1 && game_.game_time_s >= rules_.half_time_s) {
    half_ = 2;
    KickOff(Side::kRight);
  } else if (half_ == 2 && game_.game_time_s >= 2.0 * rules_.half_time_s) {
    Mode(PlayMode::kGameOver);
  }
  result_.score_left = game_.score_left;
  result_.score_right = game_.score_right;
  result_.game_time_s = game_.game_time_s;
  return Ok{};
}

Result<MatchResult> Match2d::Play(const Policy& left, const Policy& right, double dt) {
  while (game_.play_mode != PlayMode::kGameOver) {
    if (auto s = Step(left, right, dt); !s) return s.error();
  }
  return result_;
}

}  // namespace nomo::field2d
