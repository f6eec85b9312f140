#pragma once
// The 2D model's kick and get-up data, measured by running the agent's own skills and motion
// controller in nomo-sim's physics (LockstepWorld), on the ground truth instead of the world model:
// what the 2D field needs is what the motions do, not how well the robot sees.

#include <string>

#include "nomo/core/error.h"
#include "nomo/core/robot_model.h"

namespace nomo::tactics {

struct KickTrial {
  bool kicked = false;      // the kick started within the time allowed
  bool fell = false;
  double lineup_s = 0.0;    // from the kick intent to the kick's start
  double motion_s = 0.0;    // the kick motion, start to end
  double distance_m = 0.0;  // where the ball came to rest, from where it lay
  double direction_error_rad = 0.0;  // its direction of travel against the aimed one
};

// The kick intent (aimed along +x) from `distance_m` away from the ball, standing at `bearing_rad`
// about it from straight behind (0) and facing it.
Result<KickTrial> RunKickTrial(const std::string& config_dir, const RobotModel& model, double bearing_rad, double distance_m);

struct GetUpTrial {
  bool up = false;       // standing (StoodUp, the motion over) for 0.5 s within 8 s of the request
  double seconds = 0.0;  // from the request to standing
};

// A robot dropped on its front or back (variant k: heading, a few degrees of roll and pitch), settled
// for 1 s, then asked to get up.
Result<GetUpTrial> RunGetUpTrial(const std::string& config_dir, const RobotModel& model, bool front, int variant);

// The walk through the motion controller from standing: the time to cover 5 m at the envelope's
// forward limit, and to turn 180 deg on the spot at its turn limit (0 when not reached within 60 s).
struct WalkTrial {
  double walk_5m_s = 0.0;
  double turn_180_s = 0.0;
};
Result<WalkTrial> RunWalkTrial(const std::string& config_dir, const RobotModel& model);

}  // namespace nomo::tactics
