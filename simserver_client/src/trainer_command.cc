#include "nomo/simserver_client/trainer_command.h"

#include <string>

#include "nomo/simserver_client/sexp.h"

namespace nomo::wire {
namespace {

std::optional<Eigen::Vector3d> Vec3(const Sexp& list) {
  std::array<double, 3> v{};
  Sexp c = list.first().next();
  for (auto& x : v) {
    const auto d = c.is_atom() ? ParseDouble(c.atom()) : std::nullopt;
    if (!d) return std::nullopt;
    x = *d;
    c = c.next();
  }
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

std::optional<Side> TeamOf(std::string_view t) {
  if (t == "Left" || t == "left") return Side::kLeft;
  if (t == "Right" || t == "right") return Side::kRight;
  return std::nullopt;
}

// The error of a bad predicate: names it, then what is wrong.
Error Bad(const Sexp& p, const std::string& what) {
  // Appended piecewise: g++ 12 warns (falsely, -Wrestrict) about the chained operator+.
  std::string m = "(";
  m.append(p.head()).append(" ...): ").append(what);
  return Error{std::move(m)};
}

// The four numbers X Y Z ANG from `first` on.
std::optional<std::array<double, 4>> Move(const Sexp& first) {
  std::array<double, 4> m{};
  Sexp x = first;
  for (auto& e : m) {
    const auto d = x.is_atom() ? ParseDouble(x.atom()) : std::nullopt;
    if (!d) return std::nullopt;
    e = *d;
    x = x.next();
  }
  return m;
}

// (agent ...), (kill ...), (repos ...) and (select ...): every one but select names its player.
Result<TrainerCommand> DecodeAgent(const Sexp& p) {
  const std::string_view name = p.head();
  TrainerAgent a;
  a.action = name == "kill"    ? TrainerAgent::Action::kKill
             : name == "repos" ? TrainerAgent::Action::kRepos
             : name == "select" ? TrainerAgent::Action::kSelect
                                : TrainerAgent::Action::kPlace;
  for (Sexp c = p.first().next(); c.valid(); c = c.next()) {
    const std::string_view key = c.head();
    const Sexp v = c.first().next();
    if (key == "unum") {
      const auto n = v.is_atom() ? ParseInt(v.atom()) : std::nullopt;
      if (!n || *n < -1 || *n > 1000) return Bad(p, "unum must be an integer");
      a.unum = static_cast<int>(*n);
    } else if (key == "team") {
      a.side = v.is_atom() ? TeamOf(v.atom()) : std::nullopt;
      if (!a.side) return Bad(p, "team must be Left or Right");
    } else if (key == "pos") {
      a.pos_m = Vec3(c);
      if (!a.pos_m) return Bad(p, "pos needs three numbers");
    } else if (key == "move") {
      a.move = Move(v);
      if (!a.move) return Bad(p, "move needs X Y Z ANG");
    } else if (key == "battery" || key == "temperature") {
      // AgentState values: not modelled (no battery); accepted.
    } else {
      return Bad(p, "unknown element (" + std::string(key) + " ...)");
    }
  }
  if (a.action != TrainerAgent::Action::kSelect && (!a.unum || !a.side)) return Bad(p, "needs (unum N) and (team Left|Right)");
  return TrainerCommand{a};
}

Result<TrainerCommand> DecodeBall(const Sexp& p) {
  TrainerBall b;
  for (Sexp c = p.first().next(); c.valid(); c = c.next()) {
    const auto v = Vec3(c);
    if (!v) return Bad(p, "expected (pos X Y Z) and optionally (vel X Y Z)");
    if (c.head() == "pos") {
      b.pos_m = v;
    } else if (c.head() == "vel") {
      b.vel_m_s = v;
    } else {
      return Bad(p, "unknown element (" + std::string(c.head()) + " ...)");
    }
  }
  return TrainerCommand{b};
}

Result<TrainerCommand> DecodePlayMode(const Sexp& p) {
  const Sexp arg = p.first().next();
  const auto mode = arg.is_atom() ? ParsePlayMode(arg.atom()) : std::nullopt;
  if (!mode || *mode == PlayMode::kUnknown) return Bad(p, "unknown play mode");
  return TrainerCommand{TrainerPlayMode{*mode}};
}

Result<TrainerCommand> DecodeKickOff(const Sexp& p) {
  const Sexp arg = p.first().next();
  if (!arg.is_atom()) return Bad(p, "expected Left, Right or None");
  if (arg.atom() == "None") return TrainerCommand{TrainerKickOff{}};
  const auto side = TeamOf(arg.atom());
  if (!side) return Bad(p, "expected Left, Right or None");
  return TrainerCommand{TrainerKickOff{side}};
}

Result<TrainerCommand> DecodeTime(const Sexp& p) {
  const Sexp arg = p.first().next();
  const auto t = arg.is_atom() ? ParseDouble(arg.atom()) : std::nullopt;
  if (!t || *t < 0) return Bad(p, "expected a non-negative time");
  return TrainerCommand{TrainerTime{*t}};
}

Result<TrainerCommand> DecodeScore(const Sexp& p) {
  TrainerScore s;
  for (Sexp c = p.first().next(); c.valid(); c = c.next()) {
    const Sexp v = c.first().next();
    const auto n = v.is_atom() ? ParseInt(v.atom()) : std::nullopt;
    if (!n || *n < 0 || *n > 1000000) return Bad(p, "scores must be non-negative integers");
    if (c.head() == "left") s.left = static_cast<int>(*n);
    if (c.head() == "right") s.right = static_cast<int>(*n);
  }
  return TrainerCommand{s};
}

Result<TrainerCommand> Decode(const Sexp& p) {
  const std::string_view name = p.head();
  if (name == "agent" || name == "kill" || name == "repos" || name == "select") return DecodeAgent(p);
  if (name == "ball") return DecodeBall(p);
  if (name == "playMode") return DecodePlayMode(p);
  if (name == "kickOff") return DecodeKickOff(p);
  if (name == "dropBall") return TrainerCommand{TrainerDropBall{}};
  if (name == "time") return DecodeTime(p);
  if (name == "score") return DecodeScore(p);
  if (name == "reqfullstate") return TrainerCommand{TrainerRequestFullState{}};
  if (name == "killsim") return TrainerCommand{TrainerKillSim{}};
  if (name == "getAck") return TrainerCommand{TrainerGetAck{}};
  return Bad(p, "unknown trainer command");
}

}  // namespace

DecodedTrainerCommands DecodeTrainerCommands(std::string_view message) {
  DecodedTrainerCommands out;
  SexpParser parser;
  if (auto err = parser.Parse(message)) out.errors.push_back("trainer command: " + err->ToString());
  for (std::size_t i = 0; i < parser.top_level_count(); ++i) {
    auto c = Decode(parser.top_level(i));
    if (c) {
      out.commands.push_back(std::move(c).value());
    } else {
      out.errors.push_back(c.error().message);
    }
  }
  return out;
}

}  // namespace nomo::wire
