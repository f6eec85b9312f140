#include "nomo/strategy/team_play.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "nomo/core/angles.h"
#include "nomo/core/config.h"
#include "nomo/strategy/ball_decision.h"
#include "nomo/strategy/role_assignment.h"
#include "intents.h"

namespace nomo::strategy {
namespace {

using detail::AwayFromBall;
using detail::GoTo;
using detail::HeadingTo;
using detail::WithBall;

constexpr int kFieldPlayers = kFormationSpots;  // uniform numbers 2-11
constexpr int kBallTarget = 0, kSupportTarget = 1;
constexpr double kMirrorBeyondM = 1.0;
constexpr int kSpecialKey = 100;
// The goalie clears from at least this far on the goal's side of the ball; its spot keeps this gap to
// a ball near the goal and stays at least this far out.
constexpr double kGoalieBehindBallM = 0.1;
constexpr double kGoalieMinFromLineM = 0.2;  // and never nearer its goal line than this
// Support and lurker spots stay this far outside our penalty area and this far inside their goal line.
constexpr double kOutsideAreaM = 0.3;
constexpr double kInsideGoalLineM = 0.5;
// An opponent this near the ball is the ball player's to face, not a marker's.
constexpr double kMarkNotNearBallM = 1.5;
// At their set pieces the ball's target (the wall) stands this far towards our goal before the
// legal distance is applied.
constexpr double kWallBackM = 0.1;
constexpr double kGoalieBallGapM = 0.35;
constexpr double kGoalieMinOutM = 0.15;  // the identities of the ball, support, lurker and marker targets: 100 + rank  // a set play is mirrored for a ball this far right of the middle

// Where each field player is believed to be (rows: uniform numbers 2-11); nullopt if nobody knows.
struct FieldPlayer {
  bool known = false;
  Pose2 pose;
  bool fallen = false;
  int type = 0;
  double age_s = 0.0;  // of the belief (0 for ourselves)
  bool claims_ball = false;  // played the ball last (we did, or it said so just now)
};

// The play mode and since when; the end of our kick-off starts the taker's keeping off the ball.
void TrackMode(const WorldState& w, TeamMemory& m) {
  const PlayMode mode = w.game.play_mode;
  if (mode == m.mode) return;
  if (IsOurKickOff(m.mode, w.side)) m.taker_hands_off_since_s = w.server_time_s;
  m.mode = mode;
  m.mode_since_s = w.server_time_s;
}

// Whether our kick-off's taker still keeps off the ball (the rule: no second touch before another
// player's): for taker_hands_off_s, or until someone else has been at the ball, as this robot sees it
// (the taker itself keeps the same rule in player.cc).
bool TakerKeepsOff(const WorldState& w, const TeamConfig& team, TeamMemory& m) {
  if (w.server_time_s - m.taker_hands_off_since_s >= team.taker_hands_off_s) return false;
  if (!AnotherPlayerAtBall(w, team, team.kickoff_taker)) return true;
  m.taker_hands_off_since_s = -1e9;
  return false;
}


std::array<FieldPlayer, kFieldPlayers> FieldPlayers(const WorldState& w, const TeamContext& c) {
  std::array<FieldPlayer, kFieldPlayers> out{};
  const TeamConfig& team = c.decision.team;
  for (int u = 2; u <= kMaxUniformNumber; ++u) out[static_cast<std::size_t>(u - 2)].type = team.players[static_cast<std::size_t>(u)].robot_type;
  if (w.unum >= 2 && w.unum <= kMaxUniformNumber) {
    FieldPlayer& me = out[static_cast<std::size_t>(w.unum - 2)];
    me.known = true;
    me.pose = w.self.pose_in_team;
    me.fallen = w.self.fallen;
    me.type = c.robot_type;
  }

  for (const PlayerState& p : w.teammates) {
    if (p.unum < 2 || p.unum > kMaxUniformNumber || p.unum == w.unum || p.age_s > team.teammate_max_age_s) continue;
    FieldPlayer& f = out[static_cast<std::size_t>(p.unum - 2)];
    f.known = true;
    f.pose = Pose2(p.position_in_team_m, p.heading_in_team_rad.value_or(0.0));
    f.fallen = p.fallen;
    f.age_s = p.age_s;
    f.claims_ball = p.ball_claim_age_s <= c.decision.team.play.claim_max_age_s;
  }
  return out;
}

// The assignment's cost: the walk at the type's top speed, without the turn, for every player alike
// (a team-mate's heading is often unknown, and costs that use it for some players but not for others
// make two team-mates each believe the other is slower).
double TimeFor(const FieldPlayer& p, const TeamContext& c, const Eigen::Vector2d& point) {
  const field2d::RobotTypeModel& type = field2d::TypeOf(c.model, p.type);
  return (point - p.pose.translation()).norm() / std::max(type.max_forward_m_s, 0.05);
}

// The ball in our penalty area within the goalie's clearing distance of it (as the goalie decides to
// clear, seen or heard of just now): the goalie's to play.
bool GoalieHasIt(const WorldState& w, const DecisionContext& d) {
  const Eigen::Vector2d ball = w.ball.position_in_team_m;
  const bool in_area = ball.x() < -d.field.HalfLength() + d.field.penalty_length_m && std::abs(ball.y()) < d.field.PenaltyAreaHalfWidth();
  if (!in_area) return false;
  for (const PlayerState& p : w.teammates) {
    if (p.unum == kGoalieUniformNumber && !p.fallen && p.age_s <= d.team.play.yield_max_age_s &&
        (p.position_in_team_m - ball).norm() < d.team.goalie_clear_distance_m) {
      return true;
    }
  }
  return false;
}

// A team-mate already at the ball, clearly nearer to it than we are: seen or heard just now, standing.
bool TeamMateAtBall(const WorldState& w, const TeamPlayConfig& k) {
  const double mine = (w.ball.position_in_team_m - w.self.pose_in_team.translation()).norm();
  for (const PlayerState& p : w.teammates) {
    if (p.age_s > k.yield_max_age_s || p.fallen || p.unum == kGoalieUniformNumber) continue;
    const double theirs = (w.ball.position_in_team_m - p.position_in_team_m).norm();
    if (theirs < k.yield_at_ball_m && theirs + k.yield_margin_m < mine) return true;
  }
  return false;
}

// The ball player's own check on its role: one who sees a team-mate already at the ball, or the
// goalie about to clear it from our area, leaves it and supports (beliefs differ between team-mates,
// and a coach's view is a moment old).
bool LeavesBallToAnother(const WorldState& w, const TeamContext& c) {
  return TeamMateAtBall(w, c.decision.team.play) || GoalieHasIt(w, c.decision);
}

// The earliest an opponent reaches the ball (their types are unknown: type 0's walk).
double TheirTimeToBall(const WorldState& w, const TeamContext& c) {
  const field2d::RobotTypeModel& type = field2d::TypeOf(c.model, 0);
  double best = std::numeric_limits<double>::infinity();
  for (const PlayerState& o : w.opponents) {
    if (o.age_s > c.decision.team.teammate_max_age_s) continue;
    const Pose2 pose(o.position_in_team_m, o.heading_in_team_rad.value_or(HeadingTo(o.position_in_team_m, w.ball.position_in_team_m)));
    best = std::min(best, TimeToReach(pose, w.ball.position_in_team_m, type.max_forward_m_s, type.max_turn_rad_s) + (o.fallen ? c.decision.team.play.fallen_penalty_s : 0.0));
  }
  return best;
}

// The set play of our set piece in `mode`, mirrored to the ball's side.
const SetPlay& SetPlayFor(const SetPlays& plays, PlayMode mode) {
  switch (mode) {
    case PlayMode::kKickOffLeft: case PlayMode::kKickOffRight: return plays.kick_off;
    case PlayMode::kKickInLeft: case PlayMode::kKickInRight: return plays.kick_in;
    case PlayMode::kCornerKickLeft: case PlayMode::kCornerKickRight: return plays.corner_kick;
    case PlayMode::kGoalKickLeft: case PlayMode::kGoalKickRight: return plays.goal_kick;
    default: return plays.free_kick;
  }
}

// Mirrored for a ball clearly on the right half only: near the middle (the kick-off, a goal kick) the
// belief's noise would flip it from cycle to cycle.
Eigen::Vector2d OnBallSide(const Eigen::Vector2d& ball, const Eigen::Vector2d& offset) {
  return ball + Eigen::Vector2d(offset.x(), ball.y() >= -kMirrorBeyondM ? offset.y() : -offset.y());
}

// The supporter's spot: behind the ball and to the side with more room.
Eigen::Vector2d SupportSpot(const Eigen::Vector2d& ball, const FieldGeometry& field, const TeamPlayConfig& k) {
  const double side = ball.y() > 0.0 ? -1.0 : 1.0;  // towards the middle
  Eigen::Vector2d s(ball.x() - k.support_behind_m, ball.y() + side * k.support_side_m);
  s.x() = std::clamp(s.x(), -field.HalfLength() + field.penalty_length_m + kOutsideAreaM, field.HalfLength() - kInsideGoalLineM);
  return s;
}

Intent Goalie(const WorldState& w, const TeamContext& c) {
  const DecisionContext& d = c.decision;
  const Eigen::Vector2d ball = w.ball.position_in_team_m;
  const Eigen::Vector2d goal(-d.field.HalfLength(), 0.0);
  const bool in_area = ball.x() < -d.field.HalfLength() + d.field.penalty_length_m && std::abs(ball.y()) < d.field.PenaltyAreaHalfWidth();
  const Eigen::Vector2d me = w.self.pose_in_team.translation();
  const double dist = (ball - me).norm();
  // Clear from the goal's side of the ball only: walking round a ball between us and the goal line
  // pushes it in. Until then, the spot below (between the ball and the goal) is walked to round it.
  const bool goal_side = me.x() < ball.x() - kGoalieBehindBallM;
  if (in_area && goal_side && dist < d.team.goalie_clear_distance_m && w.game.play_mode == PlayMode::kPlayOn) {
    return WithBall(Intent::Kind::kKick, Eigen::Vector2d(0.0, ball.y() >= 0 ? d.team.goalie_clear_y_m : -d.team.goalie_clear_y_m));
  }
  // On its line goalie_line_offset_m in front of the goal, where the line from the goal centre to the
  // ball crosses it (a goalie further back, in the goal mouth, is where a touch scores for them); for
  // a ball nearer the goal line than that, between the ball and the goal centre.
  const Eigen::Vector2d to_ball = ball - goal;
  const double line_x = goal.x() + d.team.goalie_line_offset_m;
  Eigen::Vector2d spot;
  if (ball.x() > line_x + kGoalieBallGapM) {
    spot = Eigen::Vector2d(line_x, ball.y() * (line_x - goal.x()) / (ball.x() - goal.x()));
  } else {
    const double out = std::clamp(to_ball.norm() - kGoalieBallGapM, kGoalieMinOutM, c.decision.team.play.goalie_out_m);
    spot = goal + (to_ball.norm() > 1e-6 ? to_ball.normalized() : Eigen::Vector2d(1.0, 0.0)) * out;
  }
  const double y_max = d.field.goal_width_m * d.team.goalie_max_fraction;
  spot.y() = std::clamp(spot.y(), -y_max, y_max);
  spot.x() = std::max(spot.x(), goal.x() + kGoalieMinFromLineM);
  Intent i = GoTo(spot, HeadingTo(spot, ball));
  return i;
}

}  // namespace

Situation CurrentSituation(const WorldState& w, const TeamContext& c, bool was_attacking) {
  const PlayMode mode = w.game.play_mode;
  if (IsOurKickOff(mode, w.side)) return Situation::kOurKickOff;
  if (IsOurKickOff(mode, Opponent(w.side))) return Situation::kTheirKickOff;
  if (IsOurSetPiece(mode, w.side)) return Situation::kOurSetPiece;
  if (IsTheirSetPiece(mode, w.side)) return Situation::kTheirSetPiece;
  double ours = std::numeric_limits<double>::infinity();
  for (const FieldPlayer& p : FieldPlayers(w, c)) {
    if (p.known) ours = std::min(ours, TimeFor(p, c, w.ball.position_in_team_m) + (p.fallen ? c.decision.team.play.fallen_penalty_s : 0.0));
  }
  const double theirs = TheirTimeToBall(w, c);
  const double m = c.decision.team.play.possession_margin_s;
  const bool attack = was_attacking ? !(theirs + m < ours) : ours + m < theirs;
  return attack ? Situation::kAttack : Situation::kDefence;
}

TeamPicture Picture(const WorldState& w, const TeamContext& c, TeamMemory& memory) {
  TrackMode(w, memory);
  TeamPicture pic;
  const FieldGeometry& field = c.decision.field;
  const TeamPlayConfig& k = c.decision.team.play;
  const Eigen::Vector2d ball = w.ball.position_in_team_m;
  pic.situation = CurrentSituation(w, c, memory.attacking);
  memory.attacking = pic.situation == Situation::kAttack;
  const Formation& formation = c.formations.Get(pic.situation);
  const FormationSpots spots = formation.Spots(ball);

  // The targets: the ball, the support (the set play's receiver at our set pieces), markers in
  // defence, and the formation's spots nearest to them dropped to make room.
  std::vector<Eigen::Vector2d> special;  // reserved once: every player builds this every decision
  std::vector<const char*> names;
  special.reserve(kFormationSpots);
  names.reserve(kFormationSpots);
  special.push_back(ball);
  names.push_back("ball");
  const bool ours_to_take = pic.situation == Situation::kOurKickOff || pic.situation == Situation::kOurSetPiece;
  if (ours_to_take) {
    special.push_back(OnBallSide(ball, SetPlayFor(c.set_plays, w.game.play_mode).receiver_at_m));
    names.push_back("receiver");
  } else {
    special.push_back(SupportSpot(ball, field, k));
    names.push_back("support");
  }
  if ((pic.situation == Situation::kAttack || pic.situation == Situation::kDefence) && k.lurk_ahead_m > 0.0) {
    // Ahead of the ball, where a ball squeezed out of a scramble towards their goal goes.
    const double side = ball.y() > 0.0 ? -1.0 : 1.0;
    Eigen::Vector2d s(std::min(ball.x() + k.lurk_ahead_m, field.HalfLength() - field.penalty_length_m - kOutsideAreaM), ball.y() + side * k.lurk_side_m);
    special.push_back(s);
    names.push_back("lurker");
  }
  if (pic.situation == Situation::kDefence) {
    // Mark the opponents nearest our goal, other than the one at the ball, in our half.
    std::vector<std::pair<double, Eigen::Vector2d>> threats;
    threats.reserve(w.opponents.size());
    for (const PlayerState& o : w.opponents) {
      if (o.age_s > c.decision.team.teammate_max_age_s || o.position_in_team_m.x() > k.mark_max_x_m) continue;
      if ((o.position_in_team_m - ball).norm() < kMarkNotNearBallM) continue;
      const Eigen::Vector2d goal(-field.HalfLength(), 0.0);
      threats.emplace_back((o.position_in_team_m - goal).norm(), o.position_in_team_m + (goal - o.position_in_team_m).normalized() * k.marker_gap_m);
    }
    std::sort(threats.begin(), threats.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (int i = 0; i < k.markers && i < static_cast<int>(threats.size()) && special.size() < static_cast<std::size_t>(kFormationSpots); ++i) {
      special.push_back(threats[static_cast<std::size_t>(i)].second);
      names.push_back("marker");
    }
  }
  std::array<bool, kFormationSpots> dropped{};
  for (const Eigen::Vector2d& s : special) {
    int best = -1;
    for (int i = 0; i < kFormationSpots; ++i) {
      if (!dropped[static_cast<std::size_t>(i)] && (best < 0 || (spots[static_cast<std::size_t>(i)] - s).norm() < (spots[static_cast<std::size_t>(best)] - s).norm())) best = i;
    }
    dropped[static_cast<std::size_t>(best)] = true;
  }
  // Each target's identity from cycle to cycle (for the hysteresis): a spot's index, or its role and
  // its rank among the role's targets.
  std::array<int, kFormationSpots> key{};
  std::size_t n = 0;
  for (std::size_t i = 0; i < special.size(); ++i, ++n) {
    pic.targets[n] = special[i];
    pic.role_names[n] = names[i];
    key[n] = kSpecialKey + static_cast<int>(i);
  }
  for (int i = 0; i < kFormationSpots; ++i) {
    if (dropped[static_cast<std::size_t>(i)]) continue;
    Eigen::Vector2d s = spots[static_cast<std::size_t>(i)];
    if (pic.situation == Situation::kTheirSetPiece || pic.situation == Situation::kTheirKickOff) s = AwayFromBall(s, ball, c.set_plays.their_distance_m);
    pic.targets[n] = s;
    pic.role_names[n] = formation.spot_names()[static_cast<std::size_t>(i)].c_str();
    key[n] = i;
    ++n;
  }
  if (pic.situation == Situation::kTheirSetPiece || pic.situation == Situation::kTheirKickOff) {
    // Every target the legal distance off the ball; the ball's becomes the wall between it and our goal.
    pic.targets[kBallTarget] += Eigen::Vector2d(-kWallBackM, 0.0);
    for (Eigen::Vector2d& t : pic.targets) t = AwayFromBall(t, ball, c.set_plays.their_distance_m);
    pic.role_names[kBallTarget] = "wall";
  }

  // The ball player first: the one who reaches the ball first; whoever played it last (by our own
  // memory for ourselves, by what team-mates said for them: the same for every one of us) keeps it
  // unless another is ball_hysteresis_s sooner; at our kick-off the taker, beamed at the ball. Then the SCRAM
  // assignment of the other nine to the other targets, the support's cost weighted.
  const auto players = FieldPlayers(w, c);
  const TeamConfig& team = c.decision.team;
  int ball_row = -1;
  const int taker_row = team.kickoff_taker - 2;
  if (pic.situation == Situation::kOurKickOff && taker_row >= 0 && taker_row < kFieldPlayers && players[static_cast<std::size_t>(taker_row)].known) {
    ball_row = taker_row;
  } else {
    double best = std::numeric_limits<double>::infinity();
    const bool taker_off = TakerKeepsOff(w, team, memory);
    for (int r = 0; r < kFieldPlayers; ++r) {
      const FieldPlayer& p = players[static_cast<std::size_t>(r)];
      if (!p.known || (taker_off && r == taker_row)) continue;
      // An old belief counts slower: where it was may not be where it is.
      double t = TimeFor(p, c, ball) + (p.fallen ? k.fallen_penalty_s : 0.0) + team.chase_tie_break_s_per_unum * (r + 2) + k.stale_penalty_per_s * p.age_s;
      const bool was_it = r + 2 == w.unum ? memory.ball_player == w.unum : p.claims_ball;
      if (was_it) t -= k.ball_hysteresis_s;
      if (t < best) {
        best = t;
        ball_row = r;
      }
    }
  }
  if (ball_row < 0) ball_row = 0;  // nobody known (not from TeamDecide: we know ourselves)
  memory.ball_player = ball_row + 2;
  Eigen::MatrixXd cost(kFieldPlayers - 1, kFieldPlayers - 1);
  std::array<int, kFieldPlayers - 1> row_player{};
  for (int r = 0, i = 0; r < kFieldPlayers; ++r) {
    if (r != ball_row) row_player[static_cast<std::size_t>(i++)] = r;
  }
  // A team-mate nobody knows of costs nothing anywhere: it takes what is left, and the longest walk
  // (the assignment's first criterion, and the hysteresis's) is the known players' alone.
  for (int i = 0; i < kFieldPlayers - 1; ++i) {
    const FieldPlayer& p = players[static_cast<std::size_t>(row_player[static_cast<std::size_t>(i)])];
    for (int t = 0; t < kFieldPlayers - 1; ++t) {
      const double weight = t + 1 == kSupportTarget ? k.support_role_weight : 1.0;
      cost(i, t) = p.known ? weight * (TimeFor(p, c, pic.targets[static_cast<std::size_t>(t + 1)]) + (p.fallen ? k.fallen_penalty_s : 0.0)) : 0.0;
    }
  }
  // The last assignment in this cycle's rows and columns: each player's last target by its identity.
  std::vector<int> previous(static_cast<std::size_t>(kFieldPlayers - 1), -1);
  for (int i = 0; i < kFieldPlayers - 1; ++i) {
    const int last = memory.target_key[static_cast<std::size_t>(row_player[static_cast<std::size_t>(i)])];
    for (int t = 0; t < kFieldPlayers - 1; ++t) {
      if (key[static_cast<std::size_t>(t + 1)] == last) previous[static_cast<std::size_t>(i)] = t;
    }
  }
  // Who has no target among this cycle's (the old ball player, one whose marker is gone) takes the
  // free ones in order, so that the last assignment is a whole one to compare with.
  std::vector<char> taken(static_cast<std::size_t>(kFieldPlayers - 1), 0);
  for (const int t : previous) {
    if (t >= 0) taken[static_cast<std::size_t>(t)] = 1;
  }
  for (int& t : previous) {
    if (t >= 0) continue;
    for (int f = 0; f < kFieldPlayers - 1; ++f) {
      if (!taken[static_cast<std::size_t>(f)]) {
        t = f;
        taken[static_cast<std::size_t>(f)] = 1;
        break;
      }
    }
  }
  const Assignment a = AssignRolesWithHysteresis(cost, previous, k.assignment_hysteresis_s);
  memory.target_key.fill(-1);
  memory.target_key[static_cast<std::size_t>(ball_row)] = key[kBallTarget];
  for (int i = 0; i < kFieldPlayers - 1; ++i) {
    memory.target_key[static_cast<std::size_t>(row_player[static_cast<std::size_t>(i)])] = key[static_cast<std::size_t>(a.target_of[static_cast<std::size_t>(i)] + 1)];
  }
  pic.target_of.fill(-1);
  pic.target_of[static_cast<std::size_t>(ball_row)] = kBallTarget;
  for (int i = 0; i < kFieldPlayers - 1; ++i) pic.target_of[static_cast<std::size_t>(row_player[static_cast<std::size_t>(i)])] = a.target_of[static_cast<std::size_t>(i)] + 1;
  if (w.unum >= 2 && w.unum <= kMaxUniformNumber) pic.my_target = pic.target_of[static_cast<std::size_t>(w.unum - 2)];
  const int forced = pic.situation == Situation::kOurKickOff && ball_row == taker_row ? team.kickoff_taker : 0;
  pic.plays_ball = pic.my_target == kBallTarget && pic.situation != Situation::kTheirSetPiece && pic.situation != Situation::kTheirKickOff;
  if (pic.plays_ball && forced == 0 && LeavesBallToAnother(w, c)) {
    pic.plays_ball = false;
    pic.my_target = kSupportTarget;
    memory.ball_player = 0;
  }
  return pic;
}

bool AnotherPlayerAtBall(const WorldState& w, const TeamConfig& team, int taker) {
  const Eigen::Vector2d ball = w.ball.position_in_team_m;
  if (w.unum != taker && (w.self.pose_in_team.translation() - ball).norm() < team.hands_off_release_m) return true;
  for (const auto* players : {&w.teammates, &w.opponents}) {
    for (const PlayerState& p : *players) {
      if (p.teammate && p.unum == taker) continue;
      if (p.age_s < team.hands_off_seen_max_age_s && (p.position_in_team_m - ball).norm() < team.hands_off_release_m) return true;
    }
  }
  return false;
}

std::optional<Situation> SituationOfName(const std::string& name) {
  for (int s = 0; s <= static_cast<int>(Situation::kTheirSetPiece); ++s) {
    if (name == SituationName(static_cast<Situation>(s))) return static_cast<Situation>(s);
  }
  return std::nullopt;
}

namespace {

// The picture a coach's plan gives this robot: its own target, and whether it plays the ball.
TeamPicture PlanPicture(const WorldState& w, const TeamContext& c, const CoachPlan& plan, TeamMemory& memory) {
  TeamPicture pic;
  pic.situation = SituationOfName(plan.situation).value_or(CurrentSituation(w, c, memory.attacking));
  memory.attacking = pic.situation == Situation::kAttack;
  const bool theirs = pic.situation == Situation::kTheirSetPiece || pic.situation == Situation::kTheirKickOff;
  pic.plays_ball = plan.ball_player == w.unum && !theirs;
  pic.my_target = pic.plays_ball ? kBallTarget : kSupportTarget;
  pic.targets[static_cast<std::size_t>(kBallTarget)] = w.ball.position_in_team_m;
  pic.targets[static_cast<std::size_t>(kSupportTarget)] = *plan.target_m[static_cast<std::size_t>(w.unum)];
  pic.role_names[static_cast<std::size_t>(pic.my_target)] = plan.role[static_cast<std::size_t>(w.unum)].c_str();
  // The plan's ball player keeps its own picture's check (not our kick-off's taker, lined up to kick).
  const bool taker = pic.situation == Situation::kOurKickOff && w.unum == c.decision.team.kickoff_taker;
  if (pic.plays_ball && !taker && LeavesBallToAnother(w, c)) {
    pic.plays_ball = false;
    pic.my_target = kSupportTarget;
    pic.targets[static_cast<std::size_t>(kSupportTarget)] = SupportSpot(w.ball.position_in_team_m, c.decision.field, c.decision.team.play);
    pic.role_names[static_cast<std::size_t>(kSupportTarget)] = "support";
  }
  // Back on its own, this robot goes on from the plan's ball player.
  memory.ball_player = plan.ball_player;
  return pic;
}

}  // namespace

Intent TeamDecide(const WorldState& w, const TeamContext& c, TeamMemory& memory, TeamPicture* picture, const CoachPlan* plan) {
  const DecisionContext& d = c.decision;
  TrackMode(w, memory);
  memory.followed_plan = false;
  const PlayMode mode = w.game.play_mode;
  if (mode == PlayMode::kGameOver || BeamAllowed(mode) || w.self.lost || !w.ball.known) {
    Intent i;  // stand; scan for landmarks and the ball when lost
    i.watch_ball = !(w.self.lost || !w.ball.known);
    return i;
  }
  const Eigen::Vector2d ball = w.ball.position_in_team_m;
  if (w.unum == kGoalieUniformNumber) {
    memory.role = "goalie";
    return Goalie(w, c);
  }
  const bool planned = plan && w.unum >= 1 && w.unum <= kMaxUniformNumber && plan->target_m[static_cast<std::size_t>(w.unum)];
  const TeamPicture pic = planned ? PlanPicture(w, c, *plan, memory) : Picture(w, c, memory);
  memory.followed_plan = planned;
  if (picture) *picture = pic;
  memory.role = pic.my_target >= 0 && pic.role_names[static_cast<std::size_t>(pic.my_target)] ? pic.role_names[static_cast<std::size_t>(pic.my_target)] : "";
  if (pic.my_target < 0) return Intent{};
  if (!pic.plays_ball) {
    const Eigen::Vector2d spot = pic.targets[static_cast<std::size_t>(pic.my_target)];
    return GoTo(spot, HeadingTo(spot, ball));
  }
  if (pic.situation == Situation::kOurKickOff || pic.situation == Situation::kOurSetPiece) {
    // The kick-off's taker is beamed lined up and may not touch the ball twice: it kicks. Other set
    // pieces: kick while there is time, then a touch towards the target starts play.
    const bool kick = pic.situation == Situation::kOurKickOff || w.server_time_s - memory.mode_since_s < c.set_plays.kick_within_s;
    return WithBall(kick ? Intent::Kind::kKick : Intent::Kind::kDribble, OnBallSide(ball, SetPlayFor(c.set_plays, mode).kick_to_m));
  }
  std::vector<BallAction> actions = ScoreBallActions(w, d.field, d.team, c.model, c.robot_type);
  // Keep to the last choice unless another is clearly better: a dribble's direction that changes
  // every cycle goes nowhere.
  for (BallAction& a : actions) {
    // The same kind, aimed within keep_within_deg of the last aim (seen from the ball).
    const Eigen::Vector2d now = a.target_m - ball, last = memory.last_target_m - ball;
    const double apart = std::abs(AngleDifference(std::atan2(now.y(), now.x()), std::atan2(last.y(), last.x())));
    if (a.kind == memory.last_action && apart < d.team.ball.keep_within_rad) a.value += d.team.ball.keep_bonus;
  }
  const BallAction& best = *std::max_element(actions.begin(), actions.end(), [](const BallAction& x, const BallAction& y) { return x.value < y.value; });
  memory.last_action = best.kind;
  memory.last_target_m = best.target_m;
  Intent i = WithBall(best.kind == BallAction::Kind::kDribble ? Intent::Kind::kDribble : Intent::Kind::kKick, best.target_m);
  return i;
}

Result<TeamData> LoadTeamData(const std::string& config_dir, const FieldGeometry& field) {
  auto formations = LoadFormationSet(config_dir + "/formations", field);
  if (!formations) return formations.error();
  auto plays = LoadSetPlays(config_dir + "/setplays.toml");
  if (!plays) return plays.error();
  auto model = field2d::LoadField2dModel(config_dir + "/field2d.toml");
  if (!model) return model.error();
  return TeamData{*formations, *plays, *model};
}

Result<SetPlays> LoadSetPlays(const std::string& file) {
  auto doc = ConfigDocument::Load(file);
  if (!doc) return doc.error();
  ConfigTable root = (*doc)->Root();
  SetPlays s;
  const auto read = [&](const char* name, SetPlay& p) {
    ConfigTable t = root.Table(name);
    p.kick_to_m = t.Vector2("kick_to_m", -30.0, 30.0);
    p.receiver_at_m = t.Vector2("receiver_at_m", -30.0, 30.0);
  };
  read("kick_off", s.kick_off);
  read("kick_in", s.kick_in);
  read("corner_kick", s.corner_kick);
  read("goal_kick", s.goal_kick);
  read("free_kick", s.free_kick);
  s.their_distance_m = root.Double("their_distance_m", 2.0, 10.0, s.their_distance_m);
  s.kick_within_s = root.Double("kick_within_s", 0.0, 15.0, s.kick_within_s);
  if (auto st = (*doc)->Finish(); !st) return st.error();
  return s;
}

}  // namespace nomo::strategy
