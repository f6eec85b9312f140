#include <array>
#include <cstring>

#include "nomo/core/angles.h"
#include "nomo/simserver_client/perception_codec.h"

namespace nomo::wire {
namespace {

Error Bad(const Sexp& where, std::string_view perceptor, std::string_view what) {
  return Error{"byte " + std::to_string(where.offset()) + ": " + std::string(perceptor) + ": " + std::string(what)};
}

// Finds `(key ...)` among the children of `list` (after its head).
Sexp FindSub(const Sexp& list, std::string_view key) {
  for (Sexp c = list.first().next(); c.valid(); c = c.next()) {
    if (c.is_list() && c.head() == key) return c;
  }
  return {};
}

// Reads `count` numbers following the head of `(key v1 v2 ...)`.
template <std::size_t N>
bool ReadNumbers(const Sexp& sub, std::array<double, N>& values) {
  Sexp c = sub.first().next();
  for (std::size_t i = 0; i < N; ++i, c = c.next()) {
    if (!c.is_atom()) return false;
    const auto v = ParseDouble(c.atom());
    if (!v) return false;
    values[i] = *v;
  }
  return !c.valid();
}

std::optional<Eigen::Vector3d> ReadVector(const Sexp& list, std::string_view key) {
  const Sexp sub = FindSub(list, key);
  std::array<double, 3> v{};
  if (!sub.valid() || !ReadNumbers(sub, v)) return std::nullopt;
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

std::string_view NameOf(const Sexp& list) {
  const Sexp n = FindSub(list, "n");
  const Sexp value = n.first().next();
  return value.is_atom() && !value.next().valid() ? value.atom() : std::string_view{};
}

std::optional<PolarMeasurement> ReadPolar(const Sexp& pol) {
  std::array<double, 3> v{};
  if (!pol.is_list() || pol.head() != "pol" || !ReadNumbers(pol, v)) return std::nullopt;
  if (v[0] < 0.0) return std::nullopt;
  return PolarMeasurement{v[0], DegToRad(v[1]), DegToRad(v[2])};
}

// (pol nan nan nan): rcssserver3d 0.7.3 sends this for a field line's end point now and then (seen
// on the wire), a measurement that is not one.
bool IsNanPolar(const Sexp& pol) {
  if (!pol.is_list() || pol.head() != "pol") return false;
  for (Sexp c = pol.first().next(); c.valid(); c = c.next()) {
    if (!c.is_atom()) return false;
    std::string_view a = c.atom();
    if (!a.empty() && (a.front() == '-' || a.front() == '+')) a.remove_prefix(1);
    if (a.size() == 3 && (a[0] | 0x20) == 'n' && (a[1] | 0x20) == 'a' && (a[2] | 0x20) == 'n') return true;
  }
  return false;
}

template <std::size_t N>
int IndexOf(const std::array<const char*, N>& names, std::string_view name) {
  for (std::size_t i = 0; i < N; ++i) {
    if (name == names[i]) return static_cast<int>(i);
  }
  return -1;
}

Status DecodeGameState(const Sexp& gs, Perception& out) {
  for (Sexp c = gs.first().next(); c.valid(); c = c.next()) {
    const Sexp value = c.first().next();
    if (!c.is_list() || !value.is_atom() || value.next().valid()) return Bad(c, "GS", "expected (key value)");
    const std::string_view key = c.head();
    const std::string_view v = value.atom();
    if (key == "unum") {
      const auto n = ParseInt(v);
      if (!n || *n < 0 || *n > 99) return Bad(value, "GS", "unum must be a small integer");
      out.game.unum = static_cast<int>(*n);
    } else if (key == "team") {
      if (v == "left") {
        out.game.side = Side::kLeft;
      } else if (v == "right") {
        out.game.side = Side::kRight;
      } else {
        return Bad(value, "GS", "team must be left or right");
      }
    } else if (key == "sl" || key == "sr") {
      const auto n = ParseInt(v);
      if (!n || *n < 0 || *n > 1000000) return Bad(value, "GS", "score must be a non-negative integer");
      (key == "sl" ? out.game.score_left : out.game.score_right) = static_cast<int>(*n);
    } else if (key == "t") {
      const auto t = ParseDouble(v);
      if (!t || *t < 0.0) return Bad(value, "GS", "t must be a non-negative number");
      out.game.game_time_s = *t;
    } else if (key == "pm") {
      const auto mode = ParsePlayMode(v);
      if (!mode) return Bad(value, "GS", "unknown play mode \"" + std::string(v) + "\"");
      out.game.play_mode = *mode;
    }
    // Other GS keys are ignored, as future server versions may add some.
  }
  return Ok{};
}

Status DecodeVision(const Sexp& see, Vision& vision, int& unknown) {
  for (Sexp obj = see.first().next(); obj.valid(); obj = obj.next()) {
    if (!obj.is_list()) return Bad(obj, "See", "expected an object list");
    const std::string_view name = obj.head();
    if (name == "L") {
      // A line with a not-a-number end point is skipped; the rest of the message is read.
      if ((IsNanPolar(obj.child(1)) || IsNanPolar(obj.child(2))) && !obj.child(3).valid()) continue;
      const auto a = ReadPolar(obj.child(1));
      const auto b = ReadPolar(obj.child(2));
      if (!a || !b || obj.child(3).valid()) return Bad(obj, "See", "L needs two (pol d h v) end points");
      vision.lines.push_back(SeenLine{*a, *b});
    } else if (name == "P") {
      SeenPlayer player;
      bool has_id = false;
      for (Sexp c = obj.first().next(); c.valid(); c = c.next()) {
        if (!c.is_list()) return Bad(c, "See", "P expects lists");
        const std::string_view key = c.head();
        const Sexp value = c.first().next();
        if (key == "team") {
          if (!value.is_atom()) return Bad(c, "See", "P team needs a name");
          player.team.assign(value.atom());
        } else if (key == "id") {
          const auto id = value.is_atom() ? ParseInt(value.atom()) : std::nullopt;
          if (!id || *id < 0 || *id > 99) return Bad(c, "See", "P id must be a small integer");
          player.id = static_cast<int>(*id);
          has_id = true;
        } else {
          const int part = IndexOf(kSeenBodyPartNames, key);
          const auto polar = ReadPolar(value);
          if (!polar || value.next().valid()) return Bad(c, "See", "body part needs (pol d h v)");
          if (part >= 0) {
            player.parts[static_cast<std::size_t>(part)] = *polar;
          } else {
            ++unknown;
          }
        }
      }
      if (!has_id) return Bad(obj, "See", "P without id");
      vision.players.push_back(std::move(player));
    } else {
      const Sexp pol = obj.child(1);
      const auto polar = ReadPolar(pol);
      if (!polar || obj.child(2).valid()) return Bad(obj, "See", std::string(name) + " needs (pol d h v)");
      if (name == "B") {
        vision.ball = *polar;
      } else if (const int lm = IndexOf(kLandmarkNames, name); lm >= 0) {
        vision.landmarks[static_cast<std::size_t>(lm)] = *polar;
      } else {
        ++unknown;
      }
    }
  }
  return Ok{};
}

Status DecodeHear(const Sexp& hear, Perception& out) {
  // (hear TEAM TIME self|DIR MSG); servers without LabelMessages omit TEAM.
  std::array<Sexp, 4> args;
  int n = 0;
  for (Sexp c = hear.first().next(); c.valid(); c = c.next()) {
    if (!c.is_atom() || n == 4) return Bad(c, "hear", "expected (hear TEAM TIME DIR MSG)");
    args[static_cast<std::size_t>(n++)] = c;
  }
  if (n != 3 && n != 4) return Bad(hear, "hear", "expected (hear TEAM TIME DIR MSG)");
  // (hear TEAM TIME DIR ): rcssserver3d passes on a message its parser emptied (one that began with a
  // '"' or a ';'): nothing was heard.
  if (n == 3 && !ParseDouble(args[0].atom()) && ParseDouble(args[1].atom())) return Ok{};
  const int base = n == 4 ? 1 : 0;
  HeardMessage msg;
  if (n == 4) msg.team.assign(args[0].atom());
  const auto t = ParseDouble(args[static_cast<std::size_t>(base)].atom());
  if (!t) return Bad(args[static_cast<std::size_t>(base)], "hear", "time must be a number");
  msg.game_time_s = *t;
  const std::string_view dir = args[static_cast<std::size_t>(base + 1)].atom();
  if (dir == "self") {
    msg.self = true;
  } else {
    const auto d = ParseDouble(dir);
    if (!d) return Bad(args[static_cast<std::size_t>(base + 1)], "hear", "direction must be self or a number");
    msg.direction_rad = DegToRad(*d);
  }
  msg.message.assign(args[static_cast<std::size_t>(base + 2)].atom());
  out.heard.push_back(std::move(msg));
  return Ok{};
}

void Reset(Perception& p) {
  p.server_time_s = 0.0;
  p.game = GameState{};
  p.gyro_in_torso_rad_s.reset();
  p.accel_in_torso_m_s2.reset();
  p.joint_angle_rad = PerJoint<double>{};
  for (auto& f : p.force_resistance) f.reset();
  if (p.vision) {
    // Keep the vectors' capacity: a vision cycle then allocates nothing for lines and players.
    p.vision->landmarks = {};
    p.vision->ball.reset();
    p.vision->players.clear();
    p.vision->lines.clear();
  }
  p.heard.clear();
  p.unknown_perceptors = 0;
}

}  // namespace

Status PerceptionDecoder::Decode(std::string_view message, Perception& out) {
  Reset(out);
  // Park the (cleared) vision storage so that its vectors keep their capacity across cycles.
  if (out.vision) {
    spare_vision_ = std::move(*out.vision);
    out.vision.reset();
  }
  if (auto err = parser_.Parse(message)) return Error{err->ToString()};
  bool has_time = false;
  for (std::size_t i = 0; i < parser_.top_level_count(); ++i) {
    const Sexp p = parser_.top_level(i);
    const std::string_view name = p.head();
    if (name == "time") {
      std::array<double, 1> t{};
      const Sexp now = FindSub(p, "now");
      if (!now.valid() || !ReadNumbers(now, t)) return Bad(p, "time", "expected (time (now T))");
      out.server_time_s = t[0];
      has_time = true;
    } else if (name == "GS") {
      if (auto s = DecodeGameState(p, out); !s) return s;
    } else if (name == "GYR" || name == "ACC") {
      const auto v = ReadVector(p, name == "GYR" ? "rt" : "a");
      if (!v) return Bad(p, name, "expected three numbers");
      if (name == "GYR") {
        out.gyro_in_torso_rad_s = *v * DegToRad(1.0);
      } else {
        out.accel_in_torso_m_s2 = *v;
      }
    } else if (name == "HJ") {
      const auto joint = JointFromPerceptorName(NameOf(p));
      std::array<double, 1> ax{};
      const Sexp sub = FindSub(p, "ax");
      if (!sub.valid() || !ReadNumbers(sub, ax)) return Bad(p, "HJ", "expected (ax DEG)");
      if (joint) {
        out.joint_angle_rad.Set(*joint, DegToRad(ax[0]));
      } else {
        ++out.unknown_perceptors;
      }
    } else if (name == "FRP") {
      const int sensor = IndexOf(kFootSensorNames, NameOf(p));
      const auto c = ReadVector(p, "c");
      const auto f = ReadVector(p, "f");
      if (!c || !f) return Bad(p, "FRP", "expected (c x y z) (f x y z)");
      if (sensor >= 0) {
        out.force_resistance[static_cast<std::size_t>(sensor)] = ForceResistance{*c, *f};
      } else {
        ++out.unknown_perceptors;
      }
    } else if (name == "See") {
      if (!out.vision) out.vision.emplace(std::move(spare_vision_));
      if (auto s = DecodeVision(p, *out.vision, out.unknown_perceptors); !s) return s;
    } else if (name == "hear") {
      if (auto s = DecodeHear(p, out); !s) return s;
    } else {
      ++out.unknown_perceptors;
    }
  }
  if (!has_time) return Error{"byte 0: perception without (time (now T))"};
  return Ok{};
}

}  // namespace nomo::wire
