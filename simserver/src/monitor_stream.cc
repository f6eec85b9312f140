#include "nomo/simserver/monitor_stream.h"

#include <cmath>
#include <cstdio>

namespace nomo::sim {
namespace {

// Default iostream formatting, as the real monitor stream uses (6 significant digits).
void AppendG(std::string& out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  out += buf;
}

void AppendMatrix(std::string& out, const double (&m)[16]) {
  out += "(SLT";
  for (double v : m) {
    out += ' ';
    AppendG(out, v);
  }
  out += ')';
}

void ToColumnMajor(const Pose3& pose, double (&m)[16]) {
  const Eigen::Matrix4d M = pose.Matrix();
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) m[c * 4 + r] = M(r, c);
  }
}

// Fixed mesh orientation of the torso and head meshes (rotation -90, 0, 180), as the real scene has it.
constexpr const char* kMeshOrientation = "(SLT -1 0 0 0 0 0 1 0 0 1 0 0 0 0 0 1)";

std::string Trf(double x, double y, double z) {
  std::string s = "(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 ";
  AppendG(s, x);
  s += ' ';
  AppendG(s, y);
  s += ' ';
  AppendG(s, z);
  s += " 1)";
  return s;
}

// The visual for one body part of a robot of `type`, side material `team_mat`.
std::string PartMesh(const BodyPart& part, int type, int unum, const std::string& team_mat, bool first_foot_seen) {
  const std::string& n = part.name;
  const std::string t = std::to_string(type);
  if (n == "torso") {
    return std::string("(nd TRF ") + kMeshOrientation + "(nd StaticMesh (setVisible 1) (load models/naobody" + t +
           ".obj) (sSc 0.1 0.1 0.1)(resetMaterials matNum" + (unum > 0 ? std::to_string(unum) : std::string()) + " " +
           team_mat + " matType" + t + " naowhite)))";
  }
  if (n == "head") {
    return std::string("(nd TRF ") + kMeshOrientation + "(nd StaticMesh (setVisible 1) (load models/naohead.obj) (sSc 0.1 0.1 0.1)(resetMaterials " +
           team_mat + " naoblack naogrey naowhite)))";
  }
  if (n == "neck") return "(nd SMN (setVisible 1) (load StdCapsule 0.015 0.08) (sSc 1 1 1) (sMat matDarkGrey))";
  const std::string limb = n.size() > 1 ? n.substr(1) : n;
  const char s = n[0];
  auto mesh = [&](const std::string& file, const std::string& scale, bool typed) {
    return "(nd StaticMesh (setVisible 1) (load models/" + file + ".obj) (sSc " + scale + ")(resetMaterials " + team_mat +
           (typed ? " matType" + t : std::string()) + " naowhite))";
  };
  if (limb == "upperarm") return mesh(std::string(1, s) + "upperarm" + t, "0.07 0.07 0.07", true);
  if (limb == "lowerarm") return mesh(std::string(1, s) + "lowerarm", "0.05 0.05 0.05", false);
  if (limb == "thigh") return mesh(std::string(1, s) + "thigh", "0.07 0.07 0.07", false);
  if (limb == "shank") return mesh(std::string(1, s) + "shank" + t, "0.08 0.08 0.08", true);
  if (limb == "foot") return mesh(std::string(1, s) + "foot", type == 4 ? "0.08 0.062241 0.08" : "0.08 0.08 0.08", false);
  if (limb == "toe") return mesh(std::string(1, s) + "foot", "0.08 0.0228259 0.04", false);
  (void)first_foot_seen;
  char buf[160];
  std::snprintf(buf, sizeof buf, "(nd SMN (setVisible 1) (load StdUnitSphere) (sSc %g %g %g) (sMat matYellow))", part.radius_m,
                part.radius_m, part.radius_m);
  return buf;
}

}  // namespace

MonitorStream::MonitorStream(const FieldGeometry& field, const Rules& rules, const PhysicsConstants& physics)
    : field_(field), rules_(rules), physics_(physics) {
  std::string& s = static_full_;
  s += "(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 -10 10 10 1)(nd Light (setDiffuse 1 1 1 1) (setAmbient 0.8 0.8 0.8 1) (setSpecular 0.1 0.1 0.1 1)))";
  s += "(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 10 -10 10 1)(nd Light (setDiffuse 1 1 1 1) (setAmbient 0 0 0 1) (setSpecular 0.1 0.1 0.1 1)))";
  s += "(nd TRF (SLT -1 0 0 0 0 0 1 0 0 1 0 0 0 0 0 1)(nd StaticMesh (setVisible 1) (load models/naosoccerfield.obj) (sSc 2.5 1 2.5)(resetMaterials None_rcs-naofield.png)))";
  s += "(nd TRF (SLT -1 0 0 0 0 0 1 0 0 1 0 0 0 0 0 1)(nd StaticMesh (setVisible 1) (load models/skybox.obj) (sSc 10 10 10)(resetMaterials Material_skyrender_0001.tif Material_skyrender_0002.tif Material_skyrender_0003.tif Material_skyrender_0004.tif Material_skyrender_0005.tif Material_skyrender_0006.tif)))";
  const double gx = field.HalfLength() + field.goal_depth_m / 2.0;
  s += Trf(-gx, 0, field.goal_height_m / 2.0) +
       "(nd StaticMesh (setVisible 1) (setTransparent) (load models/leftsoccergoal.obj) (sSc 2.18 0.88 0.68)(resetMaterials naogoalnet yellow)))";
  s += Trf(gx, 0, field.goal_height_m / 2.0) +
       "(nd StaticMesh (setVisible 1) (setTransparent) (load models/rightsoccergoal.obj) (sSc 2.18 0.88 0.68)(resetMaterials naogoalnet sky-blue)))";
  for (double sign : {-1.0, 1.0}) {
    s += Trf(sign * field.wall_x_m, 0, 0) + "(nd SMN (setVisible 1) (load StdUnitBox) (sSc 1 51 1) (sMat matGrey)))";
  }
  for (double sign : {-1.0, 1.0}) {
    s += Trf(0, sign * field.wall_y_m, 0) + "(nd SMN (setVisible 1) (load StdUnitBox) (sSc 51 1 1) (sMat matGrey)))";
  }
  static_partial_ = "(nd(nd))(nd(nd))(nd(nd))(nd(nd))(nd(nd))(nd(nd))(nd(nd))(nd(nd))(nd(nd))(nd(nd))";
}

bool MonitorStream::SceneChanged(const std::vector<MonitorRobot>& robots) const {
  if (robots.size() != scene_robots_.size()) return true;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const MonitorRobot& a = robots[i];
    const MonitorRobot& b = scene_robots_[i];
    if (a.robot_id != b.robot_id || a.side != b.side || a.unum != b.unum) return true;
  }
  return false;
}

void MonitorStream::Header(const MonitorGame& g, bool full, std::string& out) {
  out += '(';
  if (full) {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "(FieldLength %g)(FieldWidth %g)(FieldHeight 40)(GoalWidth %g)(GoalDepth %g)(GoalHeight %g)(BorderSize 0)"
                  "(FreeKickDistance %g)(WaitBeforeKickOff 30)(AgentRadius %g)(BallRadius %g)(BallMass %g)"
                  "(RuleGoalPauseTime %g)(RuleKickInPauseTime %g)(RuleHalfTime %g)(PassModeMinOppBallDist %g)(PassModeDuration %g)",
                  field_.length_m, field_.width_m, field_.goal_width_m, field_.goal_depth_m, field_.goal_height_m,
                  rules_.free_kick_distance_m, rules_.agent_radius_m, physics_.ball_radius_m, physics_.ball_mass_kg,
                  rules_.goal_pause_s, rules_.kick_in_pause_s, rules_.half_time_s, rules_.pass_mode_min_opp_ball_dist_m,
                  rules_.pass_mode_duration_s);
    out += buf;
    out += "(play_modes";
    for (std::size_t i = 0; i < kPlayModeCount; ++i) {
      out += ' ';
      out += kPlayModeNames[i];
    }
    out += ')';
  }
  out += "(time ";
  AppendG(out, g.state.game_time_s);
  out += ')';
  if ((full || sent_team_left_ != g.team_left) && !g.team_left.empty()) out += "(team_left " + g.team_left + ")";
  if ((full || sent_team_right_ != g.team_right) && !g.team_right.empty()) out += "(team_right " + g.team_right + ")";
  if (full || sent_half_ != g.half) out += "(half " + std::to_string(g.half) + ")";
  if (full || sent_score_left_ != g.state.score_left) out += "(score_left " + std::to_string(g.state.score_left) + ")";
  if (full || sent_score_right_ != g.state.score_right) out += "(score_right " + std::to_string(g.state.score_right) + ")";
  if (full || sent_mode_ != g.state.play_mode) out += "(play_mode " + std::to_string(static_cast<int>(g.state.play_mode)) + ")";
  // Sent in every message while a team waits (GameStateItem).
  for (int i = 0; i < 2; ++i) {
    if (g.pass_mode_score_wait_s[static_cast<std::size_t>(i)] <= 0.0) continue;
    out += i == 0 ? "(pass_mode_score_wait_left " : "(pass_mode_score_wait_right ";
    AppendG(out, g.pass_mode_score_wait_s[static_cast<std::size_t>(i)]);
    out += ')';
  }
  if (g.fouls) {
    for (std::size_t i = sent_fouls_; i < g.fouls->size(); ++i) {
      const auto& f = (*g.fouls)[i];
      out += "(foul " + std::to_string(f.index) + " " + std::to_string(f.type) + " " +
             std::to_string(f.side ? (*f.side == Side::kLeft ? 1 : 2) : 0) + " " + std::to_string(f.unum) + ")";
    }
    sent_fouls_ = g.fouls->size();
  }
  out += ')';
  sent_team_left_ = g.team_left;
  sent_team_right_ = g.team_right;
  sent_half_ = g.half;
  sent_score_left_ = g.state.score_left;
  sent_score_right_ = g.state.score_right;
  sent_mode_ = g.state.play_mode;
}

void MonitorStream::AppendTransform(const Pose3& pose, int key, bool full, std::string& out) {
  Transform t;
  ToColumnMajor(pose, t.m);
  auto it = sent_.find(key);
  bool changed = full || it == sent_.end();
  if (!changed) {
    for (int i = 0; i < 16 && !changed; ++i) changed = std::abs(t.m[i] - it->second.m[i]) > 0.005;
  }
  if (!changed) return;
  if (!full) out += ' ';
  AppendMatrix(out, t.m);
  sent_[key] = t;
}

void MonitorStream::Dynamic(const Simulation& sim, const std::vector<MonitorRobot>& robots, bool full, std::string& out) {
  const Eigen::Vector3d b = sim.ball().Position();
  out += full ? "(nd TRF " : "(nd";
  AppendTransform(Pose3::FromTranslation(b), -1, full, out);
  out += full ? "(nd StaticMesh (setVisible 1) (load models/soccerball.obj) (sSc 0.042 0.042 0.042)(resetMaterials soccerball_rcs-soccerball.png)))"
              : "(nd))";
  for (const MonitorRobot& mr : robots) {
    const SimRobot* robot = sim.Robot(mr.robot_id);
    if (!robot) continue;
    const RobotModel& model = robot->model();
    const std::string team_mat = mr.side ? (*mr.side == Side::kLeft ? "matLeft" : "matRight") : "matTeam";
    out += full ? "(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1)" : "(nd";
    for (std::size_t i = 0; i < model.bodies.size(); ++i) {
      out += full ? "(nd TRF " : "(nd";
      AppendTransform(robot->BodyPose(static_cast<int>(i)), mr.robot_id * 64 + static_cast<int>(i), full, out);
      if (full) {
        out += PartMesh(model.bodies[i], model.type, mr.unum, team_mat, false);
      } else {
        const std::string& n = model.bodies[i].name;
        out += (n == "torso" || n == "head") ? "(nd(nd))" : "(nd)";
      }
      out += ')';
    }
    out += ')';
  }
}

std::string MonitorStream::Full(const Simulation& sim, const std::vector<MonitorRobot>& robots, const MonitorGame& game) {
  std::string out;
  out.reserve(16384);
  sent_.clear();
  sent_fouls_ = game.fouls ? std::min(sent_fouls_, game.fouls->size()) : 0;
  Header(game, true, out);
  out += "(RSG 0 1)(";
  out += static_full_;
  Dynamic(sim, robots, true, out);
  out += ')';
  scene_robots_ = robots;
  return out;
}

std::string MonitorStream::Partial(const Simulation& sim, const std::vector<MonitorRobot>& robots, const MonitorGame& game) {
  std::string out;
  out.reserve(4096);
  Header(game, false, out);
  out += "(RDS 0 1)(";
  out += static_partial_;
  Dynamic(sim, robots, false, out);
  out += ')';
  return out;
}

}  // namespace nomo::sim
