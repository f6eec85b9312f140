#pragma once
// The one request behaviour makes to locomotion each cycle (one writer for motion), and what
// locomotion can do, published as data for strategy (which never includes locomotion).

#include <cstdint>

namespace nomo {

struct LocomotionRequest {
  enum class Motion : std::uint8_t { kStand, kWalk, kKickRight, kKickLeft, kGetUp };
  Motion motion = Motion::kStand;
  // Walk velocities in the robot's ground frame: forward, to the left, counter-clockwise.
  double forward_m_s = 0.0;
  double side_m_s = 0.0;
  double turn_rad_s = 0.0;
  double head_yaw_rad = 0.0;    // where to look (head scan is a skill filling this)
  double head_pitch_rad = 0.0;
};

struct LocomotionLimits {
  double max_forward_m_s = 0.0;
  double max_backward_m_s = 0.0;
  double max_side_m_s = 0.0;
  double max_turn_rad_s = 0.0;
  double kick_reach_m = 0.0;     // how far in front of the foot the ball may be for a kick
  double kick_distance_m = 0.0;  // how far the kick sends the ball
  // Where the ball must lie for the right-foot kick, relative to the torso's ground point (forward, to
  // the left); the left-foot kick is the mirror image.
  double kick_spot_forward_m = 0.0;
  double kick_spot_left_m = 0.0;
  bool can_get_up = false;       // get-up motions are available for this robot
  // The sprint gear (a faster walk set locomotion shifts into on a long straight run at top speed):
  // whether this robot has one, the most a request may turn and still keep it, and about how far a
  // sprint runs on, straight, after the request for it ends (while it shifts back and slows).
  bool has_sprint = false;
  double sprint_max_turn_rad_s = 0.0;
  double sprint_stop_m = 0.0;
};

// What locomotion did in a cycle, returned from its step as data: the next cycle's world model reads
// the odometry, strategy the motion state.
struct MotionStatus {
  // How the body moved according to the gait (robot ground frame); zero during keyframe motions.
  double forward_m_s = 0.0;
  double side_m_s = 0.0;
  bool kicking = false;     // a kick is running (it ignores new requests until it ends)
  bool getting_up = false;
  bool sprinting = false;   // in the sprint set, or blending into it
  int kicks_started = 0;    // since the start
  int getups_started = 0;
  int sprints_started = 0;
};

}  // namespace nomo
