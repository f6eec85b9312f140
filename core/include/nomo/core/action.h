#pragma once
// What an agent sends in one cycle, in SI units. The codec turns it into the wire format.

#include <optional>
#include <string>

#include "nomo/core/joint_id.h"

namespace nomo {

struct SceneRequest {
  std::string rsg = "rsg/agent/nao/nao_hetero.rsg";
  int robot_type = 0;
};

struct InitRequest {
  int unum = 0;  // 0 = next free number
  std::string team_name;
};

// Beam in the own team's frame: own goal at x = -15, heading 0 = facing the opponent goal.
struct BeamRequest {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
};

struct Actions {
  std::optional<SceneRequest> scene;
  std::optional<InitRequest> init;
  std::optional<BeamRequest> beam;
  PerJoint<double> joint_velocity_rad_s;  // hinge motor targets; persist on the server until changed
  std::optional<std::string> say;
  bool pass = false;
  bool syn = false;  // sync mode: always sent last so nothing can swallow it
};

}  // namespace nomo
