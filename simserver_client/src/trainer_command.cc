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

Result<TrainerCommand> Decode(const Sexp& p) {
  const std::string_view name = p.head();
  auto bad = [&](const std::string& what) {
    // Appended piecewise: g++ 12 warns (falsely, -Wrestrict) about the chained operator+.
    std::string m = "(";
    m.append(name).append(" ...): ").append(what);
    return Error{std::move(m)};
  };
  if (name == "agent" || name == "kill" || name == "repos" || name == "select") {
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
        if (!n || *n < -1 || *n > 1000) return bad("unum must be an integer");
        a.unum = static_cast<int>(*n);
      } else if (key == "team") {
        a.side = v.is_atom() ? TeamOf(v.atom()) : std::nullopt;
        if (!a.side) return bad("team must be Left or Right");
      } else if (key == "pos") {
        a.pos_m = Vec3(c);
        if (!a.pos_m) return bad("pos needs three numbers");
      } else if (key == "move") {
        std::array<double, 4> m{};
        Sexp x = v;
        for (auto& e : m) {
          const auto d = x.is_atom() ? ParseDouble(x.atom()) : std::nullopt;
          if (!d) return bad("move needs X Y Z ANG");
          e = *d;
          x = x.next();
        }
        a.move = m;
      } else if (key == "battery" || key == "temperature") {
        // AgentState values: not modelled (no battery); accepted.
      } else {
        return bad("unknown element (" + std::string(key) + " ...)");
      }
    }
    if (a.action != TrainerAgent::Action::kSelect && (!a.unum || !a.side)) return bad("needs (unum N) and (team Left|Right)");
    return TrainerCommand{a};
  }
  if (name == "ball") {
    TrainerBall b;
    for (Sexp c = p.first().next(); c.valid(); c = c.next()) {
      const auto v = Vec3(c);
      if (!v) return bad("expected (pos X Y Z) and optionally (vel X Y Z)");
      if (c.head() == "pos") {
        b.pos_m = v;
      } else if (c.head() == "vel") {
        b.vel_m_s = v;
      } else {
        return bad("unknown element (" + std::string(c.head()) + " ...)");
      }
    }
    return TrainerCommand{b};
  }
  const Sexp arg = p.first().next();
  if (name == "playMode") {
    const auto mode = arg.is_atom() ? ParsePlayMode(arg.atom()) : std::nullopt;
    if (!mode || *mode == PlayMode::kUnknown) return bad("unknown play mode");
    return TrainerCommand{TrainerPlayMode{*mode}};
  }
  if (name == "kickOff") {
    if (!arg.is_atom()) return bad("expected Left, Right or None");
    if (arg.atom() == "None") return TrainerCommand{TrainerKickOff{}};
    const auto side = TeamOf(arg.atom());
    if (!side) return bad("expected Left, Right or None");
    return TrainerCommand{TrainerKickOff{side}};
  }
  if (name == "dropBall") return TrainerCommand{TrainerDropBall{}};
  if (name == "time") {
    const auto t = arg.is_atom() ? ParseDouble(arg.atom()) : std::nullopt;
    if (!t || *t < 0) return bad("expected a non-negative time");
    return TrainerCommand{TrainerTime{*t}};
  }
  if (name == "score") {
    TrainerScore s;
    for (Sexp c = arg; c.valid(); c = c.next()) {
      const Sexp v = c.first().next();
      const auto n = v.is_atom() ? ParseInt(v.atom()) : std::nullopt;
      if (!n || *n < 0 || *n > 1000000) return bad("scores must be non-negative integers");
      if (c.head() == "left") s.left = static_cast<int>(*n);
      if (c.head() == "right") s.right = static_cast<int>(*n);
    }
    return TrainerCommand{s};
  }
  if (name == "reqfullstate") return TrainerCommand{TrainerRequestFullState{}};
  if (name == "killsim") return TrainerCommand{TrainerKillSim{}};
  if (name == "getAck") return TrainerCommand{TrainerGetAck{}};
  return bad("unknown trainer command");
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
