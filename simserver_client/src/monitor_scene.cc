#include "nomo/simserver_client/monitor_scene.h"

#include <charconv>
#include <cstdio>

#include "nomo/core/angles.h"

namespace nomo::wire {
namespace {

Error Bad(const Sexp& where, const std::string& what) {
  return Error{"byte " + std::to_string(where.offset()) + ": monitor: " + what};
}

// Reads (SLT m0 .. m15) into a pose.
bool ReadSlt(const Sexp& slt, Pose3& out) {
  double m[16];
  Sexp c = slt.first().next();
  for (int i = 0; i < 16; ++i, c = c.next()) {
    if (!c.is_atom()) return false;
    const auto v = ParseDouble(c.atom());
    if (!v) return false;
    m[i] = *v;
  }
  if (c.valid()) return false;
  out = Pose3::FromColumnMajor(m);
  return true;
}

// Applies the property lists of an `nd` list to `node`; returns false on a malformed property.
bool ApplyProperties(const Sexp& nd, SceneNode& node, std::string& error) {
  for (Sexp c = nd.first().next(); c.valid(); c = c.next()) {
    if (c.is_atom()) {
      node.type.assign(c.atom());
      continue;
    }
    const std::string_view key = c.head();
    if (key == "nd") continue;
    if (key == "SLT") {
      if (!ReadSlt(c, node.local)) {
        error = "SLT needs 16 numbers";
        return false;
      }
      node.has_transform = true;
    } else if (key == "setVisible") {
      const Sexp v = c.first().next();
      node.visible = !(v.is_atom() && v.atom() == "0");
    } else if (key == "load") {
      const Sexp v = c.first().next();
      if (v.is_atom()) node.mesh.assign(v.atom());
    } else if (key == "resetMaterials" || key == "sMat") {
      node.materials.clear();
      for (Sexp m = c.first().next(); m.valid(); m = m.next()) {
        if (m.is_atom()) node.materials.emplace_back(m.atom());
      }
    }
    // sSc, setTransparent, setDiffuse, ... do not matter for ground truth.
  }
  return true;
}

bool BuildNode(const Sexp& nd, SceneNode& node, std::string& error) {
  if (!ApplyProperties(nd, node, error)) return false;
  for (Sexp c = nd.first().next(); c.valid(); c = c.next()) {
    if (c.is_list() && c.head() == "nd") {
      node.children.emplace_back();
      if (!BuildNode(c, node.children.back(), error)) return false;
    }
  }
  return true;
}

// A partial update has the same shape as the tree; (nd) children match existing children by position.
bool UpdateNode(const Sexp& nd, SceneNode& node, std::string& error) {
  if (!ApplyProperties(nd, node, error)) return false;
  std::size_t i = 0;
  for (Sexp c = nd.first().next(); c.valid(); c = c.next()) {
    if (!c.is_list() || c.head() != "nd") continue;
    if (i >= node.children.size()) {
      error = "partial update has more nodes than the scene";
      return false;
    }
    if (!UpdateNode(c, node.children[i++], error)) return false;
  }
  return true;
}

const SceneNode* FindMesh(const SceneNode& node, std::string_view prefix) {
  if (node.mesh.rfind(prefix, 0) == 0) return &node;
  for (const auto& c : node.children) {
    if (const SceneNode* m = FindMesh(c, prefix)) return m;
  }
  return nullptr;
}

// models/<name>.obj -> body part name; "" if not a robot part mesh.
std::string PartFromMesh(const std::string& mesh) {
  static constexpr std::array<std::string_view, 6> kParts = {"upperarm", "lowerarm", "thigh", "shank", "foot", "head"};
  if (mesh.rfind("models/", 0) != 0) return {};
  std::string base = mesh.substr(7);
  if (base.size() > 4 && base.substr(base.size() - 4) == ".obj") base.resize(base.size() - 4);
  while (!base.empty() && base.back() >= '0' && base.back() <= '9') base.pop_back();  // type suffix
  if (base == "naohead") return "head";
  for (auto p : kParts) {
    if (base.size() == p.size() + 1 && (base[0] == 'l' || base[0] == 'r') && base.substr(1) == p) return base;
  }
  return {};
}

}  // namespace

const RobotTruth* GroundTruth::Find(Side side, int unum) const {
  for (const auto& r : robots) {
    if (r.side == side && r.unum == unum) return &r;
  }
  return nullptr;
}

Status MonitorScene::ApplyHeader(const Sexp& header) {
  header_.pass_mode_score_wait_s = {0.0, 0.0};
  for (Sexp c = header.first(); c.valid(); c = c.next()) {
    if (!c.is_list()) return Bad(c, "header expects (key value) lists");
    const std::string_view key = c.head();
    const Sexp v = c.first().next();
    auto number = [&](double& out) -> Status {
      const auto d = v.is_atom() ? ParseDouble(v.atom()) : std::nullopt;
      if (!d) return Bad(c, std::string(key) + " needs a number");
      out = *d;
      return Ok{};
    };
    auto integer = [&](int& out) -> Status {
      const auto n = v.is_atom() ? ParseInt(v.atom()) : std::nullopt;
      if (!n || *n < -1000000 || *n > 1000000) return Bad(c, std::string(key) + " needs an integer");
      out = static_cast<int>(*n);
      return Ok{};
    };
    Status s = Ok{};
    if (key == "time") {
      s = number(header_.game_time_s);
    } else if (key == "play_mode") {
      int index = 0;
      s = integer(index);
      if (s) {
        const auto mode = PlayModeFromIndex(index);
        if (!mode) return Bad(c, "play_mode index " + std::to_string(index) + " out of range");
        header_.play_mode = *mode;
      }
    } else if (key == "score_left") {
      s = integer(header_.score_left);
    } else if (key == "score_right") {
      s = integer(header_.score_right);
    } else if (key == "half") {
      s = integer(header_.half);
    } else if (key == "team_left" || key == "team_right") {
      if (!v.is_atom()) return Bad(c, std::string(key) + " needs a name");
      (key == "team_left" ? header_.team_left : header_.team_right).assign(v.atom());
    } else if (key == "play_modes") {
      header_.play_modes.clear();
      for (Sexp m = v; m.valid(); m = m.next()) {
        if (m.is_atom()) header_.play_modes.emplace_back(m.atom());
      }
    } else if (key == "pass_mode_score_wait_left" || key == "pass_mode_score_wait_right") {
      s = number(header_.pass_mode_score_wait_s[key == "pass_mode_score_wait_left" ? 0 : 1]);
    } else if (key == "foul") {
      // (foul IDX TYPE TEAM UNUM); TEAM is the team index (1 left, 2 right).
      std::array<long, 4> f{};
      Sexp a = v;
      for (auto& x : f) {
        const auto n = a.is_atom() ? ParseInt(a.atom()) : std::nullopt;
        if (!n) return Bad(c, "foul needs four integers");
        x = *n;
        a = a.next();
      }
      Foul foul{static_cast<int>(f[0]), static_cast<int>(f[1]), std::nullopt, static_cast<int>(f[3])};
      if (f[2] == 1) foul.side = Side::kLeft;
      if (f[2] == 2) foul.side = Side::kRight;
      header_.fouls.push_back(foul);
    } else if (v.is_atom() && !v.next().valid()) {
      if (const auto d = ParseDouble(v.atom())) header_.constants[std::string(key)] = *d;
    }
    if (!s) return s;
  }
  return Ok{};
}

Status MonitorScene::Apply(std::string_view message) {
  if (auto err = parser_.Parse(message)) return Error{"monitor: " + err->ToString()};
  if (parser_.top_level_count() < 1) return Error{"monitor: empty message"};
  const Sexp header = parser_.top_level(0);
  if (header.first().valid() && !header.first().is_list()) return Bad(header, "expected the header list first");
  if (auto s = ApplyHeader(header); !s) return s;
  if (parser_.top_level_count() == 1) return Ok{};  // header only
  if (parser_.top_level_count() != 3) return Error{"monitor: expected header, (RSG|RDS ...) and the scene"};
  const Sexp kind = parser_.top_level(1);
  const Sexp scene = parser_.top_level(2);
  std::string error;
  if (kind.head() == "RSG") {
    std::vector<SceneNode> roots;
    for (Sexp nd = scene.first(); nd.valid(); nd = nd.next()) {
      if (!nd.is_list() || nd.head() != "nd") return Bad(nd, "scene expects (nd ...) nodes");
      roots.emplace_back();
      if (!BuildNode(nd, roots.back(), error)) return Bad(nd, error);
    }
    roots_ = std::move(roots);
    has_scene_ = true;
    needs_full_state_ = false;
    ++full_states_;
    return Ok{};
  }
  if (kind.head() != "RDS") return Bad(kind, "expected RSG or RDS");
  if (!has_scene_) {
    needs_full_state_ = true;
    return Ok{};  // nothing to update yet
  }
  std::size_t i = 0;
  for (Sexp nd = scene.first(); nd.valid(); nd = nd.next(), ++i) {
    if (!nd.is_list() || nd.head() != "nd") return Bad(nd, "scene expects (nd ...) nodes");
    if (i >= roots_.size() || !UpdateNode(nd, roots_[i], error)) {
      needs_full_state_ = true;
      return Bad(nd, error.empty() ? "partial update does not match the scene" : error);
    }
  }
  ++partial_updates_;
  return Ok{};
}

GroundTruth MonitorScene::Truth() const {
  // Each robot is one root transform whose children are its bodies' transforms (one per physics body,
  // holding a mesh or a primitive); the ball is a root transform holding the ball mesh.
  GroundTruth truth;
  for (const auto& root : roots_) {
    if (FindMesh(root, "models/soccerball")) {
      truth.ball_in_world_m = root.local.translation();
      continue;
    }
    const SceneNode* body = FindMesh(root, "models/naobody");
    if (!body) continue;
    RobotTruth robot;
    const auto digit = body->mesh.find_first_of("0123456789");
    if (digit != std::string::npos) robot.robot_type = body->mesh[digit] - '0';
    for (const auto& m : body->materials) {
      if (m == "matLeft") robot.side = Side::kLeft;
      if (m == "matRight") robot.side = Side::kRight;
      if (m.rfind("matNum", 0) == 0 && m.size() > 6) {
        int n = 0;
        std::from_chars(m.data() + 6, m.data() + m.size(), n);
        robot.unum = n;
      }
    }
    for (const auto& child : root.children) {
      const SceneNode* mesh = FindMesh(child, "models/");
      if (!mesh) continue;
      std::string name = mesh == body ? "torso" : PartFromMesh(mesh->mesh);
      if (name.empty()) continue;
      // The toe of type 4 reuses the foot mesh: the second foot of a side is its toe.
      if ((name == "lfoot" || name == "rfoot") && robot.parts.count(name)) name = std::string(1, name[0]) + "toe";
      robot.parts[name] = root.local * child.local;
    }
    truth.robots.push_back(std::move(robot));
  }
  return truth;
}

namespace trainer {
namespace {

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
std::string Vec(const Eigen::Vector3d& v) { return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z()); }
std::string Who(Side side, int unum) {
  return "(unum " + std::to_string(unum) + ") (team " + std::string(ToTrainerString(side)) + ")";
}

}  // namespace

std::string AgentPos(Side side, int unum, const Eigen::Vector3d& p) {
  return "(agent " + Who(side, unum) + " (pos " + Vec(p) + "))";
}
std::string AgentMove(Side side, int unum, const Eigen::Vector3d& p, double heading_rad) {
  return "(agent " + Who(side, unum) + " (move " + Vec(p) + " " + Num(RadToDeg(heading_rad)) + "))";
}
std::string AgentBattery(Side side, int unum, double battery) {
  return "(agent " + Who(side, unum) + " (battery " + Num(battery) + "))";
}
std::string AgentTemperature(Side side, int unum, double temperature) {
  return "(agent " + Who(side, unum) + " (temperature " + Num(temperature) + "))";
}
std::string BallPos(const Eigen::Vector3d& p) { return "(ball (pos " + Vec(p) + "))"; }
std::string BallPosVel(const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
  return "(ball (pos " + Vec(p) + ") (vel " + Vec(v) + "))";
}
std::string SetPlayMode(PlayMode mode) { return "(playMode " + std::string(ToWireString(mode)) + ")"; }
std::string KickOff(std::optional<Side> side) {
  return "(kickOff " + std::string(side ? ToTrainerString(*side) : "None") + ")";
}
std::string DropBall() { return "(dropBall)"; }
std::string SetTime(double t) { return "(time " + Num(t) + ")"; }
std::string SetScore(int left, int right) {
  return "(score (left " + std::to_string(left) + ") (right " + std::to_string(right) + "))";
}
std::string Select(Side side, int unum) { return "(select " + Who(side, unum) + ")"; }
std::string SelectNext() { return "(select)"; }
std::string Kill(Side side, int unum) { return "(kill " + Who(side, unum) + ")"; }
std::string Repos(Side side, int unum) { return "(repos " + Who(side, unum) + ")"; }
std::string RequestFullState() { return "(reqfullstate)"; }
std::string KillSim() { return "(killsim)"; }
std::string GetAck() { return "(getAck)"; }

}  // namespace trainer
}  // namespace nomo::wire
