#include "nomo/simserver_client/action_codec.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>

#include "nomo/core/angles.h"
#include "nomo/core/say.h"

namespace nomo::wire {
namespace {

bool IsTokenChar(char c) { return c > 0x20 && c < 0x7f && c != '(' && c != ')'; }

void AppendNumber(std::string& out, double v, int precision) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::fixed, precision);
  out.append(buf, res.ec == std::errc() ? res.ptr : buf);
}

}  // namespace

Status ValidateSayMessage(std::string_view message) {
  if (message.empty()) return Error{"say: empty message"};
  if (message.size() > kMaxSayLength) {
    return Error{"say: message of " + std::to_string(message.size()) + " characters exceeds " +
                 std::to_string(kMaxSayLength)};
  }
  for (std::size_t i = 0; i < message.size(); ++i) {
    if (!IsTokenChar(message[i])) {
      return Error{"say: character " + std::to_string(i) + " is not printable ASCII without space or parentheses"};
    }
    if (!IsSayChar(message[i])) {
      return Error{"say: character " + std::to_string(i) + " ('" + std::string(1, message[i]) +
                   "') would cut the message in rcssserver3d's parser (\" ' and \\ start a string, a quote, an escape)"};
    }
  }
  if (message.front() == ';') return Error{"say: a message starting with ';' is a comment to rcssserver3d's parser"};
  return Ok{};
}

Status ValidateTeamName(std::string_view name) {
  if (name.empty() || name.size() > 32) return Error{"team name must have 1-32 characters"};
  for (char c : name) {
    if (!IsTokenChar(c)) return Error{"team name \"" + std::string(name) + "\" must be one printable token"};
  }
  return Ok{};
}

Status EncodeActions(const Actions& a, const RobotModel& model, std::string& out) {
  std::string msg;
  msg.reserve(512);
  if (a.scene) {
    if (a.scene->robot_type < 0 || a.scene->robot_type >= kRobotTypeCount) return Error{"scene: robot type must be 0-4"};
    for (char c : a.scene->rsg) {
      if (!IsTokenChar(c)) return Error{"scene: rsg path must be one token"};
    }
    msg += "(scene " + a.scene->rsg + " " + std::to_string(a.scene->robot_type) + ")";
  }
  if (a.init) {
    if (auto s = ValidateTeamName(a.init->team_name); !s) return Error{"init: " + s.error().message};
    if (a.init->unum < 0 || a.init->unum > kMaxUniformNumber) return Error{"init: unum must be 0-11"};
    msg += "(init (unum " + std::to_string(a.init->unum) + ")(teamname " + a.init->team_name + "))";
  }
  if (a.beam) {
    if (!std::isfinite(a.beam->x_m) || !std::isfinite(a.beam->y_m) || !std::isfinite(a.beam->heading_rad)) {
      return Error{"beam: non-finite value"};
    }
    msg += "(beam ";
    AppendNumber(msg, a.beam->x_m, 3);
    msg += ' ';
    AppendNumber(msg, a.beam->y_m, 3);
    msg += ' ';
    AppendNumber(msg, RadToDeg(NormalizeAngle(a.beam->heading_rad)), 3);
    msg += ')';
  }
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (!a.joint_velocity_rad_s.present[i]) continue;
    const auto id = static_cast<JointId>(i);
    const JointModel* joint = model.Joint(id);
    if (!joint) return Error{"joint " + std::string(EffectorName(id)) + " does not exist on robot type " + std::to_string(model.type)};
    const double v = a.joint_velocity_rad_s.value[i];
    if (!std::isfinite(v)) return Error{"joint " + std::string(EffectorName(id)) + ": non-finite velocity"};
    msg += '(';
    msg += EffectorName(id);
    msg += ' ';
    AppendNumber(msg, std::clamp(v, -joint->max_speed_rad_s, joint->max_speed_rad_s), 5);
    msg += ')';
  }
  if (a.say) {
    if (auto s = ValidateSayMessage(*a.say); !s) return s;
    msg += "(say " + *a.say + ")";
  }
  if (a.pass) msg += "(pass)";
  if (a.syn) msg += "(syn)";
  out += msg;
  return Ok{};
}

namespace {

void Warn(DecodedActions& out, const Sexp& where, const std::string& what) {
  out.warnings.push_back("byte " + std::to_string(where.offset()) + ": " + what);
}

// (scene FILE [TYPE])
void DecodeScene(const Sexp& p, DecodedActions& out) {
  const Sexp arg = p.first().next();
  if (!arg.is_atom()) {
    Warn(out, p, "scene: expected (scene FILE [TYPE])");
    return;
  }
  SceneRequest scene;
  scene.rsg.assign(arg.atom());
  if (const Sexp type = arg.next(); type.valid()) {
    const auto t = type.is_atom() ? ParseInt(type.atom()) : std::nullopt;
    if (!t || *t < 0 || *t >= kRobotTypeCount) {
      Warn(out, type, "scene: robot type must be 0-4");
      return;
    }
    scene.robot_type = static_cast<int>(*t);
  }
  out.actions.scene = std::move(scene);
}

// (init (unum N) (teamname NAME)): kept only with a team name and no bad element.
void DecodeInit(const Sexp& p, DecodedActions& out) {
  InitRequest init;
  bool has_team = false;
  bool ok = true;
  for (Sexp c = p.first().next(); c.valid(); c = c.next()) {
    const Sexp v = c.first().next();
    if (c.is_list() && c.head() == "unum" && v.is_atom()) {
      const auto n = ParseInt(v.atom());
      if (!n || *n < 0 || *n > kMaxUniformNumber) {
        Warn(out, v, "init: unum must be 0-11");
        ok = false;
      } else {
        init.unum = static_cast<int>(*n);
      }
    } else if (c.is_list() && c.head() == "teamname" && v.is_atom()) {
      init.team_name.assign(v.atom());
      has_team = true;
    } else {
      Warn(out, c, "init: unexpected element");
    }
  }
  if (!has_team) {
    Warn(out, p, "init: missing (teamname NAME)");
  } else if (ok) {
    out.actions.init = std::move(init);
  }
}

// (beam X Y ROT), the rotation in degrees.
void DecodeBeam(const Sexp& p, DecodedActions& out) {
  std::array<double, 3> v{};
  int n = 0;
  bool numeric = true;
  for (Sexp c = p.first().next(); c.valid() && n < 4; c = c.next(), ++n) {
    const auto d = c.is_atom() ? ParseDouble(c.atom()) : std::nullopt;
    if (!d || n == 3) {
      numeric = false;
      break;
    }
    v[static_cast<std::size_t>(n)] = *d;
  }
  if (!numeric || n != 3) {
    Warn(out, p, "beam: expected (beam X Y ROT) with three numbers; ignored");
    return;
  }
  out.actions.beam = BeamRequest{v[0], v[1], DegToRad(v[2])};
}

// (say MESSAGE)
void DecodeSay(const Sexp& p, DecodedActions& out) {
  const Sexp arg = p.first().next();
  if (!arg.is_atom() || arg.next().valid()) {
    Warn(out, p, "say: expected one token; dropped");
    return;
  }
  if (auto s = ValidateSayMessage(arg.atom()); !s) {
    Warn(out, p, s.error().message + "; dropped");
    return;
  }
  out.actions.say = std::string(arg.atom());
}

// (EFFECTOR VELOCITY) for a hinge joint's motor.
void DecodeJointVelocity(const Sexp& p, JointId joint, DecodedActions& out) {
  const std::string_view name = p.head();
  const Sexp arg = p.first().next();
  const auto v = arg.is_atom() && !arg.next().valid() ? ParseDouble(arg.atom()) : std::nullopt;
  if (!v && !arg.is_atom()) {
    Warn(out, p, std::string(name) + ": motor velocity expected; command ignored, as rcssserver3d does");
    return;
  }
  if (!v) {
    // rcssserver3d reads the first argument with atof: its numeric prefix, or 0 rad/s.
    const double read = std::strtod(std::string(arg.atom()).c_str(), nullptr);
    const double as_atof = std::isfinite(read) ? read : 0.0;
    Warn(out, p, std::string(name) + ": velocity must be one number; read as " + std::to_string(as_atof) + ", as rcssserver3d's atof does");
    out.actions.joint_velocity_rad_s.Set(joint, as_atof);
    return;
  }
  out.actions.joint_velocity_rad_s.Set(joint, *v);
}

// One top-level predicate, by its name.
void DecodePredicate(const Sexp& p, DecodedActions& out) {
  const std::string_view name = p.head();
  if (name == "syn") {
    out.actions.syn = true;
  } else if (name == "pass") {
    out.actions.pass = true;
  } else if (name == "scene") {
    DecodeScene(p, out);
  } else if (name == "init") {
    DecodeInit(p, out);
  } else if (name == "beam") {
    DecodeBeam(p, out);
  } else if (name == "say") {
    DecodeSay(p, out);
  } else if (const auto joint = JointFromEffectorName(name)) {
    DecodeJointVelocity(p, *joint, out);
  } else {
    Warn(out, p, "no effector for predicate \"" + std::string(name) + "\"; ignored");
  }
}

}  // namespace

void ActionDecoder::Decode(std::string_view message, DecodedActions& out) {
  out.actions = Actions{};
  out.warnings.clear();
  // The server skips text outside lists and non-ASCII bytes; so do we, but the caller hears of a
  // structural error (an unbalanced '(' loses the rest of the message on the real server too).
  out.parse_error = parser_.Parse(message, SexpOptions{.allow_top_level_atoms = true, .skip_invalid_bytes = true});
  for (std::size_t i = 0; i < parser_.top_level_count(); ++i) DecodePredicate(parser_.top_level(i), out);
}

}  // namespace nomo::wire
