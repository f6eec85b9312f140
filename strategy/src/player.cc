#include "nomo/strategy/player.h"

#include "nomo/strategy/team_message.h"

namespace nomo::strategy {
namespace {

Intent ChallengeIntent(const WorldState& w, const PlayerContext& c, PlayerMemory& m) {
  Intent i;
  const PlayMode mode = w.game.play_mode;
  const bool playing = !BeamAllowed(mode) && mode != PlayMode::kGameOver;
  switch (c.behavior) {
    case Behavior::kPlay:
      if (c.decision.kind == StrategyKind::kPlay && c.team_play) return TeamDecide(w, *c.team_play, m.team, nullptr, c.plan);
      return Decide(w, c.decision);
    case Behavior::kStand:
      break;
    case Behavior::kWalkForward:
      if (playing) i.kind = Intent::Kind::kWalkForward;
      break;
    case Behavior::kKick:
      // One kick at the opponent goal, then stand.
      if (playing && w.ball.known && (c.motion.kicks_started == 0 || c.motion.kicking)) {
        i.kind = Intent::Kind::kKick;
        i.ball_target_in_team_m = Eigen::Vector2d(c.decision.field.HalfLength(), 0.0);
      }
      break;
  }
  return i;
}

// After its kick-off kick the taker keeps off the ball for taker_hands_off_s, or until someone else
// has been at the ball (as far as it can see).
bool HandsOff(const WorldState& w, const PlayerContext& c, PlayerMemory& m) {
  const TeamConfig& team = c.decision.team;
  if (c.motion.kicking && IsOurKickOff(w.game.play_mode, w.side)) m.hands_off_until_s = w.server_time_s + team.taker_hands_off_s;
  if (w.server_time_s >= m.hands_off_until_s) return false;
  // The taker is this robot: anyone else (a team-mate or an opponent) at the ball releases it.
  if (!AnotherPlayerAtBall(w, team, w.unum)) return true;
  m.hands_off_until_s = w.server_time_s;
  return false;
}

// Beams on entering a mode that allows it, and again every rebeam_interval_s while it lasts (a robot
// knocked over keeps its spot). The kick-off taker (and the kick challenge) stand lined up behind the
// ball for the right-foot kick, taker_behind_ball_m back: in BeforeKickOff a robot within AgentRadius
// (0.4 m) of the halfway line is pushed back to 2.5 m, and beams carry 5 cm of noise.
std::optional<Pose2> Beam(const WorldState& w, const PlayerContext& c, PlayerMemory& m) {
  const PlayMode mode = w.game.play_mode;
  if (!BeamAllowed(mode) || w.unum == 0) return std::nullopt;  // the server has not named our side yet
  if (mode == m.last_mode && w.server_time_s - m.last_beam_s < c.decision.team.rebeam_interval_s) return std::nullopt;
  const TeamConfig& team = c.decision.team;
  Pose2 target = KickOffPose(team, w.unum);
  const bool taker = c.behavior == Behavior::kKick || (c.behavior == Behavior::kPlay && w.unum == team.kickoff_taker);
  if (taker) {
    // Facing the kick: the team strategy's kick-off set play, else straight at their goal. The beam
    // must keep the robot 0.4 m behind the halfway line, so the set play's kick is a forward one.
    Eigen::Vector2d dir(1.0, 0.0);
    const bool team_play = c.behavior == Behavior::kPlay && c.decision.kind == StrategyKind::kPlay && c.team_play;
    if (team_play && c.team_play->set_plays.kick_off.kick_to_m.norm() > 1e-6) dir = c.team_play->set_plays.kick_off.kick_to_m.normalized();
    const Eigen::Vector2d n(-dir.y(), dir.x());
    Eigen::Vector2d at = -dir * team.taker_behind_ball_m - n * c.decision.limits.kick_spot_left_m;
    at.x() = std::min(at.x(), team.kickoff_beam_max_x_m);
    target = Pose2(at, std::atan2(dir.y(), dir.x()));
  }
  m.last_beam_s = w.server_time_s;
  ++m.beams;
  return target;
}

// In its turn, a playing robot that knows where it is tells the team where it is and where the ball
// is (the chase baseline keeps quiet).
std::optional<std::string> TeamSay(const WorldState& w, const PlayerContext& c, bool plays_ball) {
  if (c.decision.kind == StrategyKind::kChase || w.unum == 0 || !w.self.localized || w.self.lost) return std::nullopt;
  if (!SpeaksThisCycle(w.unum, w.server_time_s)) return std::nullopt;
  TeamMessage m;
  m.unum = w.unum;
  m.position_in_team_m = w.self.pose_in_team.translation();
  m.heading_in_team_rad = w.self.pose_in_team.heading();
  m.fallen = w.self.fallen;
  m.plays_ball = plays_ball;
  m.ball_known = w.ball.known;
  m.ball_in_team_m = w.ball.position_in_team_m;
  m.ball_age_s = w.ball.age_s;
  return EncodeTeamMessage(m);
}

}  // namespace

Result<Behavior> ParseBehavior(const std::string& name) {
  if (name == "play") return Behavior::kPlay;
  if (name == "stand") return Behavior::kStand;
  if (name == "walk-forward") return Behavior::kWalkForward;
  if (name == "kick") return Behavior::kKick;
  return Error{"unknown behavior \"" + name + "\" (play, stand, walk-forward, kick)"};
}

Result<StrategyKind> ParseStrategy(const std::string& name) {
  if (name == "play") return StrategyKind::kPlay;
  if (name == "simple") return StrategyKind::kSimple;
  if (name == "chase") return StrategyKind::kChase;
  return Error{"unknown strategy \"" + name + "\" (play, simple, chase)"};
}

Intent PlayerIntent(const WorldState& w, const PlayerContext& c, PlayerMemory& m) {
  const std::optional<Pose2> beam = Beam(w, c, m);
  m.last_mode = w.game.play_mode;
  Intent i = ChallengeIntent(w, c, m);
  if (HandsOff(w, c, m) && (i.kind == Intent::Kind::kKick || i.kind == Intent::Kind::kDribble)) i = Intent{};
  i.beam_in_team = beam;
  i.say = TeamSay(w, c, i.plays_ball);
  return i;
}

}  // namespace nomo::strategy
