#pragma once
// The gait-tuning fitness (the design's eq. 8): a robot of one type stands, then walks at full speed
// from standstill for a fixed window in the embedded simulator (sync-mode timing, wire rounding);
// fitness = D - |d_l|, D the straight-line distance from start to end, d_l the lateral offset, from
// ground truth. Fall rule: the trial ends in the first cycle in which the torso centre is below 0.25 m
// (the referee's "not standing" height), and D and d_l are measured where the robot fell. Optionally
// (window_fall_penalty_m, an extension) such a fall also costs a fixed number of metres.

#include <cstdint>
#include <cstdio>

#include "nomo/core/robot_model.h"
#include "nomo/locomotion/cpg_walk.h"
#include "nomo/locomotion/walk_parameters.h"

namespace nomo::tune {

struct WalkTrialOptions {
  double window_s = 10.0;
  double stand_s = 1.0;      // standing before the walk starts
  double speed_m_s = -1.0;   // forward request; < 0 = the parameter set's own maximum
  // Robust evaluation: start-pose noise (position, heading) and noise on the measured joint angles and
  // gyro, drawn from `seed`. Deterministic evaluation when false.
  bool noisy = false;
  std::uint64_t seed = 1;
  loco::WalkSteering steering;  // from config/locomotion.toml
  AttitudeConfig attitude;       // from config/imu.toml
  // A fall within the window (straight or circle) also costs this much: eq. 8 alone (0) charges a late
  // fall only the little distance it did not walk, and a search trades a late fall for speed.
  double window_fall_penalty_m = 0.0;
  // The referee's self-collision rule (colliding limbs freeze for 1 s), as on the server. Runs before
  // it existed here had it off, which a walk whose legs or arms touch exploits.
  bool self_collision_rule = true;
  // Combined fitness: after the straight window the robot must also stop and stand (3 s) and turn on
  // the spot (4 s at the full turn rate) without falling; each fall there costs `fall_penalty_m`.
  bool combined = false;
  double fall_penalty_m = 5.0;
  // Curve-walk fitness instead: walk a circle of `circle_radius_m` to the left (forward speed and
  // turn rate chosen so that v / w = radius, as fast as the gait allows); fitness = arc length covered
  // about the circle's centre in the window minus the mean radial error. A fall ends it (as above).
  bool circle = false;
  double circle_radius_m = 1.0;
  // Straight walk: print the torso (position, pitch and roll), both feet (position, pitch) and the step
  // amplitude every `trace_every_cycles` 20-ms cycles here (one line each, after a header). nullptr = quiet.
  std::FILE* trace = nullptr;
  int trace_every_cycles = 5;
};

struct WalkTrial {
  double fitness = 0.0;
  double distance_m = 0.0;  // D
  double forward_m = 0.0;   // along the start heading
  double lateral_m = 0.0;   // d_l, to the left of the start heading
  double speed_m_s = 0.0;   // forward / walking time
  // Straight walk: left-leg cycles per second while walking (up to the window's end or the fall);
  // omega / 2 pi while the oscillators hold their locked pattern, more when couplings pull them off it.
  double stride_hz = 0.0;
  bool fell = false;
  double fall_time_s = 0.0;  // since the walk started
  bool fell_stopping = false;  // combined fitness only
  bool fell_turning = false;
  double arc_m = 0.0;            // circle fitness: along the circle
  double radial_error_m = 0.0;   // mean |distance to the centre - radius|
  double laps = 0.0;
  int self_collision_fouls = 0;  // in the whole trial (each froze the colliding limbs for 1 s)
};

WalkTrial EvaluateWalk(const RobotModel& model, const loco::WalkParameters& params, const WalkTrialOptions& options);

}  // namespace nomo::tune
