#pragma once
// The monitor stream (port 3200): header predicates plus the scene graph, as full states (RSG) and
// partial updates (RDS) that must be applied to a running tree (reference section 4f). From the tree
// the world pose of every robot body part and of the ball can be read: ground truth for tests and
// tools.

#include <array>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "nomo/core/error.h"
#include "nomo/core/game_state.h"
#include "nomo/core/pose3.h"
#include "nomo/simserver_client/sexp.h"

namespace nomo::wire {

struct Foul {
  int index = 0;
  int type = 0;  // 0 crowding, 1 touching, 2 illegal defence, 3 illegal attack, 4 incapable, 5 kick-off,
                 // 6 charging, 7 self-collision
  std::optional<Side> side;
  int unum = 0;
};

struct MonitorHeader {
  double game_time_s = 0.0;
  PlayMode play_mode = PlayMode::kBeforeKickOff;
  int score_left = 0;
  int score_right = 0;
  std::string team_left;
  std::string team_right;
  int half = 1;
  std::vector<Foul> fouls;                   // all fouls seen so far, in order
  // Seconds each team (left, right) must still wait to score after its pass mode; 0 when not
  // waiting (the server sends it in every message while a team waits).
  std::array<double, 2> pass_mode_score_wait_s{};
  std::map<std::string, double> constants;   // FieldLength, BallRadius, ... from full states
  std::vector<std::string> play_modes;       // the server's play-mode list, from full states
};

struct SceneNode {
  std::string type;  // TRF, StaticMesh, SMN, Light, BN, ...
  Pose3 local;       // from SLT (identity if none)
  bool has_transform = false;
  std::string mesh;  // argument of (load ...), e.g. "models/naobody0.obj" or "StdUnitSphere"
  std::vector<std::string> materials;  // resetMaterials / sMat
  bool visible = true;
  std::vector<SceneNode> children;
};

struct RobotTruth {
  std::optional<Side> side;  // from matLeft/matRight; unset before init
  int unum = 0;              // from matNum<N>; 0 before init
  int robot_type = 0;        // from naobody<T>
  // World pose of each body part, by name: torso, head, [lr]upperarm, [lr]lowerarm, [lr]thigh,
  // [lr]shank, [lr]foot, [lr]toe (type 4).
  std::map<std::string, Pose3> parts;
};

struct GroundTruth {
  std::optional<Eigen::Vector3d> ball_in_world_m;
  std::vector<RobotTruth> robots;
  const RobotTruth* Find(Side side, int unum) const;
};

class MonitorScene {
 public:
  // Applies one monitor message. A malformed message is an error and leaves the state unchanged where
  // it could not be read; a partial update that does not fit the tree asks for a full state
  // (needs_full_state()).
  Status Apply(std::string_view message);

  const MonitorHeader& header() const { return header_; }
  const std::vector<SceneNode>& roots() const { return roots_; }
  bool has_scene() const { return has_scene_; }
  bool needs_full_state() const { return needs_full_state_; }
  int full_states() const { return full_states_; }
  int partial_updates() const { return partial_updates_; }

  GroundTruth Truth() const;

 private:
  Status ApplyHeader(const Sexp& header);

  SexpParser parser_;
  MonitorHeader header_;
  std::vector<SceneNode> roots_;
  bool has_scene_ = false;
  bool needs_full_state_ = false;
  int full_states_ = 0;
  int partial_updates_ = 0;
};

// Trainer commands (monitor -> server), reference section 4f. Positions in world coordinates.
namespace trainer {
std::string AgentPos(Side side, int unum, const Eigen::Vector3d& torso_in_world_m);
std::string AgentMove(Side side, int unum, const Eigen::Vector3d& torso_in_world_m, double heading_rad);
std::string AgentBattery(Side side, int unum, double battery);
std::string AgentTemperature(Side side, int unum, double temperature);
std::string BallPos(const Eigen::Vector3d& ball_in_world_m);
std::string BallPosVel(const Eigen::Vector3d& ball_in_world_m, const Eigen::Vector3d& velocity_m_s);
std::string SetPlayMode(PlayMode mode);
std::string KickOff(std::optional<Side> side);  // nullopt = None (coin toss / next-half logic)
std::string DropBall();
std::string SetTime(double game_time_s);
std::string SetScore(int left, int right);
std::string Select(Side side, int unum);
std::string SelectNext();
std::string Kill(Side side, int unum);
std::string Repos(Side side, int unum);
std::string RequestFullState();
std::string KillSim();
std::string GetAck();
}  // namespace trainer

}  // namespace nomo::wire
