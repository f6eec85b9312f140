#include "scenario/scenario.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

#include "nomo/core/angles.h"
#include "nomo/core/config.h"
#include "nomo/core/foul_type.h"

namespace nomo::scenario {
namespace {

struct PredicateInfo {
  PredicateKind kind;
  bool needs_side, needs_unum, needs_area, needs_within;
};
const std::map<std::string, PredicateInfo>& Predicates() {
  static const std::map<std::string, PredicateInfo> k = {
      {"goal", {PredicateKind::kGoal, true, false, false, true}},
      {"no_goal", {PredicateKind::kNoGoal, true, false, false, false}},
      {"ball_in", {PredicateKind::kBallIn, false, false, true, true}},
      {"ball_never_in", {PredicateKind::kBallNeverIn, false, false, true, false}},
      {"no_foul", {PredicateKind::kNoFoul, false, false, false, false}},
      {"touches_ball", {PredicateKind::kTouchesBall, true, false, false, true}},
      {"pass", {PredicateKind::kPass, true, false, false, true}},
      {"stands_again", {PredicateKind::kStandsAgain, true, true, false, true}},
      {"reaches", {PredicateKind::kReaches, true, false, true, true}},
      {"keeps_out", {PredicateKind::kKeepsOut, true, false, true, false}},
      {"no_contact", {PredicateKind::kNoContact, true, false, false, false}},
      {"game_running", {PredicateKind::kGameRunning, false, false, false, false}},
      {"exit_reported", {PredicateKind::kExitReported, true, false, false, false}},
      {"not_moved_by_referee", {PredicateKind::kNotMoved, true, false, false, false}},
  };
  return k;
}

std::string PredicateNames() {
  std::string s;
  for (const auto& [name, info] : Predicates()) s += (s.empty() ? "" : ", ") + name;
  return s;
}

std::optional<Side> ReadSide(ConfigTable& t, const char* key, bool required) {
  if (!t.Has(key)) {
    if (required) t.Fail(key, std::string("missing key ") + key + " (left or right)");
    return std::nullopt;
  }
  const std::string s = t.String(key);
  if (s == "left") return Side::kLeft;
  if (s == "right") return Side::kRight;
  t.Fail(key, std::string(key) + " = \"" + s + "\": left or right");
  return std::nullopt;
}

// A named area of the field, in world coordinates.
std::optional<Area> NamedArea(const std::string& name, const FieldGeometry& f) {
  Area a;
  a.text = name;
  const double hl = f.HalfLength(), hw = f.HalfWidth(), pw = f.PenaltyAreaHalfWidth();
  if (name == "left_penalty_area") {
    a.min_m = {-hl, -pw};
    a.max_m = {-hl + f.penalty_length_m, pw};
  } else if (name == "right_penalty_area") {
    a.min_m = {hl - f.penalty_length_m, -pw};
    a.max_m = {hl, pw};
  } else if (name == "left_half") {
    a.min_m = {-hl, -hw};
    a.max_m = {0.0, hw};
  } else if (name == "right_half") {
    a.min_m = {0.0, -hw};
    a.max_m = {hl, hw};
  } else if (name == "field") {
    a.min_m = {-hl, -hw};
    a.max_m = {hl, hw};
  } else if (name == "left_goal" || name == "right_goal") {
    const double x0 = name == "left_goal" ? -hl - f.goal_depth_m : hl;
    a.min_m = {x0, -f.goal_width_m / 2.0};
    a.max_m = {x0 + f.goal_depth_m, f.goal_width_m / 2.0};
  } else if (name == "centre_circle") {
    a.shape = Area::Shape::kCircle;
    a.radius_m = f.centre_circle_radius_m;
  } else {
    return std::nullopt;
  }
  return a;
}

std::optional<Area> ReadArea(ConfigTable& t, const FieldGeometry& f, bool required) {
  const double lim = 100.0;
  if (t.Has("area")) {
    const std::string name = t.String("area");
    if (auto a = NamedArea(name, f)) return a;
    t.Fail("area", "area = \"" + name +
                       "\": one of left_penalty_area, right_penalty_area, left_half, right_half, left_goal, right_goal, "
                       "centre_circle, field (or x/y ranges, or centre and radius)");
    return std::nullopt;
  }
  if (t.Has("centre") || t.Has("radius")) {
    Area a;
    a.shape = Area::Shape::kCircle;
    a.centre_m = t.Vector2("centre", -lim, lim);
    a.radius_m = t.Double("radius", 0.01, lim);
    a.text = "circle (" + std::to_string(a.centre_m.x()).substr(0, 5) + ", " + std::to_string(a.centre_m.y()).substr(0, 5) +
             ") r " + std::to_string(a.radius_m).substr(0, 4);
    return a;
  }
  if (t.Has("x") || t.Has("y")) {
    Area a;
    if (t.Has("x")) {
      const Eigen::Vector2d x = t.Vector2("x", -lim, lim);
      a.min_m.x() = x.minCoeff();
      a.max_m.x() = x.maxCoeff();
    }
    if (t.Has("y")) {
      const Eigen::Vector2d y = t.Vector2("y", -lim, lim);
      a.min_m.y() = y.minCoeff();
      a.max_m.y() = y.maxCoeff();
    }
    a.text = "x " + (t.Has("x") ? std::to_string(a.min_m.x()).substr(0, 5) + ".." + std::to_string(a.max_m.x()).substr(0, 5) : "any") +
             ", y " + (t.Has("y") ? std::to_string(a.min_m.y()).substr(0, 5) + ".." + std::to_string(a.max_m.y()).substr(0, 5) : "any");
    return a;
  }
  if (required) t.Fail("area", "missing the area: area = NAME, x = [A, B] / y = [C, D], or centre = [X, Y] with radius");
  return std::nullopt;
}

Predicate ReadPredicate(ConfigTable& t, const FieldGeometry& f, double duration_s) {
  Predicate p;
  p.name = t.String("predicate");
  const auto it = Predicates().find(p.name);
  if (it == Predicates().end()) {
    if (!p.name.empty()) t.Fail("predicate", t.path() + ".predicate: unknown predicate \"" + p.name + "\" (" + PredicateNames() + ")");
    return p;
  }
  const PredicateInfo& info = it->second;
  p.kind = info.kind;
  p.side = ReadSide(t, "team", info.needs_side);
  if (t.Has("unum") || info.needs_unum) p.unum = static_cast<int>(t.Int("unum", 1, 11, 1));
  if (t.Has("from")) p.from = static_cast<int>(t.Int("from", 1, 11, 1));
  if (t.Has("to")) p.to = static_cast<int>(t.Int("to", 1, 11, 1));
  if (info.needs_within || t.Has("within_s")) p.within_s = t.Double("within_s", 0.02, duration_s, duration_s);
  if (t.Has("hold_s")) p.hold_s = t.Double("hold_s", 0.0, 60.0, 1.0);
  if (p.kind == PredicateKind::kExitReported) {
    // A player's number, or the team's coach.
    const bool coach = t.Has("coach") && t.Bool("coach");
    if (coach == p.unum.has_value()) t.Fail("unum", "exit_reported names a player (unum = N) or the coach (coach = true)");
    if (coach) p.unum = 0;
  }
  if (p.kind == PredicateKind::kGameRunning) p.until_s = t.Has("until_s") ? t.Double("until_s", 0.02, duration_s, duration_s) : duration_s;
  if (t.Has("jump_m")) p.jump_m = t.Double("jump_m", 0.05, 5.0, 0.25);
  if (t.Has("contact_m")) p.contact_m = t.Double("contact_m", 0.01, 5.0, 0.3);
  if (info.needs_area || t.Has("area") || t.Has("x") || t.Has("y") || t.Has("centre") || t.Has("radius")) p.area = ReadArea(t, f, info.needs_area);
  if (t.Has("except")) {
    for (std::int64_t u : t.IntArray("except", 1, 11)) p.except.push_back(static_cast<int>(u));
  }
  if (t.Has("kinds")) {
    for (const std::string& k : t.StringArray("kinds")) {
      const auto at = std::find(kFoulTypeNames.begin(), kFoulTypeNames.end(), k);
      if (at == kFoulTypeNames.end()) {
        t.Fail("kinds", "unknown foul kind \"" + k + "\" (crowding, touching, illegal_defence, illegal_attack, incapable, kick_off, charging, self_collision)");
      } else {
        p.foul_kinds.push_back(static_cast<int>(at - kFoulTypeNames.begin()));
      }
    }
  }
  if (t.Has("modes")) {
    for (const std::string& m : t.StringArray("modes")) {
      if (auto mode = ParsePlayMode(m)) {
        p.modes.push_back(*mode);
      } else {
        t.Fail("modes", "unknown play mode \"" + m + "\" (the wire's names: PlayOn, KickOff_Left, free_kick_right, ...)");
      }
    }
  }
  return p;
}

}  // namespace

bool Area::Contains(const Eigen::Vector2d& p) const {
  if (shape == Shape::kCircle) return (p - centre_m).norm() <= radius_m;
  return p.x() >= min_m.x() && p.x() <= max_m.x() && p.y() >= min_m.y() && p.y() <= max_m.y();
}

std::string SideWord(Side side) { return side == Side::kLeft ? "left" : "right"; }

bool Scenario::needs_processes() const {
  if (!events.empty()) return true;
  return std::any_of(expect.begin(), expect.end(), [](const Predicate& p) { return p.kind == PredicateKind::kExitReported; });
}

Result<Scenario> LoadScenario(const std::string& file, const FieldGeometry& field) {
  auto doc = ConfigDocument::Load(file);
  if (!doc) return doc.error();
  ConfigTable root = (*doc)->Root();
  Scenario s;
  s.file = file;
  s.name = root.Has("name") ? root.String("name") : std::filesystem::path(file).stem().string();
  if (root.Has("description")) s.description = root.String("description");
  s.duration_s = root.Double("duration_s", 0.5, 3600.0, 30.0);
  if (root.Has("half_time_s")) s.half_time_s = root.Double("half_time_s", 1.0, 3600.0, 300.0);
  s.seeds = static_cast<int>(root.Has("seeds") ? root.Int("seeds", 1, 1000, 1) : 1);
  s.must_pass = static_cast<int>(root.Has("must_pass") ? root.Int("must_pass", 1, 1000, s.seeds) : s.seeds);
  if (s.must_pass > s.seeds) root.Fail("must_pass", "must_pass = " + std::to_string(s.must_pass) + " is more than seeds = " + std::to_string(s.seeds));
  if (root.Has("play_mode")) {
    const std::string m = root.String("play_mode");
    const auto mode = ParsePlayMode(m);
    if (mode && (*mode == PlayMode::kBeforeKickOff || *mode == PlayMode::kGameOver)) {
      root.Fail("play_mode", "play_mode = \"" + m + "\": the game clock stands in it; start in a mode of play (PlayOn, KickOff_Left, ...)");
    } else if (mode && *mode != PlayMode::kUnknown) {
      s.play_mode = *mode;
    } else {
      root.Fail("play_mode", "unknown play mode \"" + m + "\" (the wire's names: PlayOn, KickOff_Left, corner_kick_right, ...)");
    }
  }
  const double lim_x = field.HalfLength() + 2.0, lim_y = field.HalfWidth() + 2.0;
  if (root.Has("teams")) {
    ConfigTable t = root.Table("teams");
    if (t.Has("left")) s.team_names[0] = t.String("left");
    if (t.Has("right")) s.team_names[1] = t.String("right");
    if (s.team_names[0] == s.team_names[1]) t.Fail("right", "the two teams need different names");
    for (int k = 0; k < 2; ++k) {
      const char* key = k == 0 ? "left_strategy" : "right_strategy";
      if (!t.Has(key)) continue;
      s.team_strategy[static_cast<std::size_t>(k)] = t.String(key);
      const std::string& v = s.team_strategy[static_cast<std::size_t>(k)];
      if (v != "play" && v != "simple" && v != "chase") t.Fail(key, std::string(key) + " = \"" + v + "\": play, simple or chase");
    }
    if (t.Has("coach")) {
      for (const std::string& c : t.StringArray("coach")) {
        if (c == "left" || c == "right") {
          s.coach[c == "left" ? 0 : 1] = true;
        } else {
          t.Fail("coach", "coach: \"" + c + "\" is not left or right");
        }
      }
    }
  }
  if (root.Has("ball")) {
    ConfigTable b = root.Table("ball");
    const Eigen::Vector2d p = b.Vector2("pos", -lim_x, lim_x);
    s.ball_m = {p.x(), p.y(), b.Has("z") ? b.Double("z", 0.0, 10.0) : 0.042};
    if (std::abs(p.y()) > lim_y) b.Fail("pos", "ball.pos y is off the field");
    if (b.Has("vel")) s.ball_vel_m_s = b.Vector3("vel", -30.0, 30.0);
  }
  if (!root.Has("player")) root.Fail("player", "a scenario needs at least one [[player]]");
  std::vector<ConfigTable> players = root.Has("player") ? root.TableArray("player") : std::vector<ConfigTable>{};
  for (ConfigTable& t : players) {
    PlayerSetup p;
    p.side = ReadSide(t, "team", true).value_or(Side::kLeft);
    p.unum = static_cast<int>(t.Int("unum", 1, 11, 1));
    if (t.Has("type")) p.robot_type = static_cast<int>(t.Int("type", 0, 4, 0));
    const Eigen::Vector3d pose = t.Vector3("pose", -360.0, 360.0);  // x, y (m), heading (deg)
    if (std::abs(pose.x()) > lim_x || std::abs(pose.y()) > lim_y) t.Fail("pose", "pose is off the field");
    p.pose = {pose.x(), pose.y(), DegToRad(pose.z())};
    if (t.Has("strategy")) {
      p.strategy = t.String("strategy");
      if (p.strategy != "play" && p.strategy != "simple" && p.strategy != "chase") t.Fail("strategy", "strategy = \"" + p.strategy + "\": play, simple or chase");
    }
    if (t.Has("behavior")) {
      p.behavior = t.String("behavior");
      if (p.behavior != "play" && p.behavior != "stand" && p.behavior != "walk-forward" && p.behavior != "kick") {
        t.Fail("behavior", "behavior = \"" + p.behavior + "\": play, stand, walk-forward or kick");
      }
    }
    if (t.Has("lying")) p.lying = t.Bool("lying");
    for (const PlayerSetup& q : s.players) {
      if (q.side == p.side && q.unum == p.unum) t.Fail("unum", "player " + SideWord(p.side) + " " + std::to_string(p.unum) + " is listed twice");
    }
    s.players.push_back(p);
  }
  if (root.Has("event")) {
    for (ConfigTable& t : root.TableArray("event")) {
      TimedEvent e;
      e.at_s = t.Double("at_s", 0.0, s.duration_s);
      const std::string kill = t.String("kill");
      e.side = ReadSide(t, "team", true).value_or(Side::kLeft);
      if (kill == "agent") {
        e.kind = TimedEvent::Kind::kKillAgent;
        e.unum = static_cast<int>(t.Int("unum", 1, 11, 1));
        const bool listed = std::any_of(s.players.begin(), s.players.end(), [&](const PlayerSetup& p) { return p.side == e.side && p.unum == e.unum; });
        if (!listed) t.Fail("unum", "event: player " + SideWord(e.side) + " " + std::to_string(e.unum) + " is not in the scenario");
      } else if (kill == "coach") {
        e.kind = TimedEvent::Kind::kKillCoach;
        if (!s.coach[e.side == Side::kLeft ? 0 : 1]) t.Fail("kill", "event: the " + SideWord(e.side) + " team has no coach (teams.coach)");
      } else if (!kill.empty()) {
        t.Fail("kill", "kill = \"" + kill + "\": agent or coach");
      }
      s.events.push_back(e);
    }
  }
  if (!root.Has("expect")) root.Fail("expect", "a scenario needs at least one [[expect]] predicate");
  std::vector<ConfigTable> expect = root.Has("expect") ? root.TableArray("expect") : std::vector<ConfigTable>{};
  for (ConfigTable& t : expect) s.expect.push_back(ReadPredicate(t, field, s.duration_s));
  if (auto st = (*doc)->Finish(); !st) return st.error();
  return s;
}

}  // namespace nomo::scenario
