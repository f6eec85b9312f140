#pragma once
// Skills turn the strategy's Intent into the one LocomotionRequest of the cycle: walking to a pose,
// dribbling (approach from behind the ball, then walk through it), lining up and kicking, getting up,
// and where the head looks. They keep a little state (which foot, how long the line-up has taken,
// whether a long run is holding straight for the sprint gear).

#include <string>

#include "nomo/core/error.h"
#include "nomo/core/intent.h"
#include "nomo/core/locomotion_request.h"
#include "nomo/core/world_state.h"
#include "nomo/strategy/path_planner.h"

namespace nomo::agent {

// config/skills.toml; defaults = that file.
// Walking round robots ([path] of skills.toml): a go-to (and the walk to the ball before a dribble or a
// kick) farther than min_distance_m plans a path (strategy/path_planner.h) round the robots seen
// within max_age_s (opponents margin_m off, team-mates teammate_margin_m, the ball ball_margin_m) and
// heads for the path's next point beyond lookahead_m.
struct PathConfig {
  bool enabled = true;
  double min_distance_m = 0.6;
  double lookahead_m = 0.5;
  double robot_radius_m = 0.2;
  double margin_m = 0.3;
  double teammate_margin_m = 0.05;
  double ball_margin_m = 0.1;
  // At their set pieces (their kick-off too) a go-to keeps this far off the ball, centre to centre:
  // the referee moves a player that comes inside the free-kick distance.
  double set_piece_ball_clearance_m = 2.6;
  double max_age_s = 1.0;
  double goal_tolerance_m = 0.3;  // a target moved less than this keeps the path
  int max_iterations = 2000;
  double max_time_s = 0.002;
  double min_velocity_m_s = 0.2;  // a robot tracked slower than this stands (the rest is the track's noise)
  int attempts = 3;               // seeds tried for a new path, one a cycle, the shortest kept
  int review_every = 10;          // a kept path is compared with a fresh plan this often (cycles)
};

struct SkillConfig {
  double far_m = 0.6;                 // GoTo: beyond this, turn towards the target and walk
  double far_turn_gain_per_s = 1.5;   // ... turn rate per radian of bearing
  double near_gain_per_s = 1.2;       // near: speed per metre of offset, turn rate per radian
  double behind_ball_m = 0.30;        // dribble: the approach point behind the ball
  double around_ball_m = 0.45;        // ... sideways offset when going around a ball we are in front of
  double dribble_min_speed_fraction = 0.5;  // of the top speed, while pushing the ball
  double through_ball_m = 0.40;       // ... and how far past it to aim
  double dribble_corridor_m = 0.12;   // lateral offset from the ball's line that counts as behind it
  double arrive_m = 0.08;             // GoTo: close enough ...
  double arrive_heading_rad = 0.15;   // ... and facing the target heading within this
  double far_stop_bearing_rad = 1.0;  // far: the forward speed falls linearly to 0 at this bearing
  double min_speed_fraction = 0.1;    // the least of the top speed a go-to asks for
  // Dribble: behind the ball means at least dribble_behind_m behind it, within the corridor (widening
  // by dribble_corridor_widening per metre beyond dribble_corridor_from_m behind), facing the target
  // within dribble_heading_rad; in front of it (less than around_from_m behind) means going around.
  double dribble_behind_m = 0.05;
  double dribble_corridor_widening = 0.1;
  double dribble_corridor_from_m = 0.3;
  double dribble_heading_rad = 0.6;
  double around_from_m = 0.15;
  double kick_forward_tolerance_m = 0.02;
  double kick_side_tolerance_m = 0.025;
  double kick_heading_tolerance_rad = 0.14;
  double kick_lineup_timeout_s = 6.0; // fine steps onto the spot this long: then dribble for kick_fallback_dribble_s
  double kick_fallback_dribble_s = 3.0;
  double kick_settle_s = 0.4;         // in the window: stand this long, then kick if still in it ...
  double kick_settle_widening = 1.5;  // ... in it widened by this factor meanwhile
  double kick_behind_tolerance_m = 0.005;  // how far short of the foot's ball spot the ball may be
  double lineup_near_m = 0.6;         // line-up: within this of the kick spot, fine steps onto it ...
  double lineup_in_front_m = 0.1;     // ... unless less than this behind the ball (then around it first)
  double lineup_speed_fraction = 0.3; // the fine steps' share of the top speed
  double lineup_forward_m_s = 0.08;   // the fine steps onto the kick spot
  double lineup_side_m_s = 0.06;
  double lineup_min_m_s = 0.04;       // ... and at least this while off by more than half the tolerance
  // A far go-to at full speed on a robot with a sprint gear: when the target is at least
  // sprint_run_min_m away and within sprint_bearing_rad, run straight (turning no more than the gear
  // allows) so that locomotion shifts up; keep it while the bearing stays within sprint_keep_bearing_rad
  // and the target is farther than the sprint needs to shift back and slow down (then the usual steering).
  double sprint_run_min_m = 4.0;
  double sprint_bearing_rad = 0.14;
  double sprint_keep_bearing_rad = 0.35;
  double watch_ball_within_m = 4.0;   // the head tracks a ball this near, else scans
  double head_pitch_offset_rad = 0.35;  // look this much above the ball (keeps landmarks in view)
  double head_scan_amplitude_rad = 0.8;
  double head_scan_period_s = 6.0;
  // Watching the ball: the head's yaw within +-head_track_max_yaw_rad, its pitch within these limits;
  // the eye height assumed is the torso's (at least head_track_min_torso_m) plus head_above_torso_m.
  double head_track_max_yaw_rad = 1.5;
  double head_track_min_pitch_rad = -0.6;
  double head_track_max_pitch_rad = 0.2;
  double head_track_min_torso_m = 0.3;
  double head_above_torso_m = 0.1;
  double head_track_min_range_m = 0.1;  // the ball's distance is taken as at least this for the pitch
  double head_scan_pitch_rad = -0.25;  // the pitch while scanning for landmarks
  PathConfig path;
};


Result<SkillConfig> LoadSkillConfig(const std::string& file);

class Skills {
 public:
  explicit Skills(const LocomotionLimits& limits, const SkillConfig& config = {})
      : limits_(limits), config_(config), path_(config.path.goal_tolerance_m, config.path.review_every) {}

  // `time_s`: the perception's time (for timers and the head scan); `kick_busy`: a kick is running.
  LocomotionRequest Execute(const Intent& intent, const WorldState& world, double time_s);
  // The last path planned round robots, and how many robots (and the ball) it went round.
  const strategy::PlannedPath& path() const { return path_.path(); }
  int path_obstacles() const { return path_obstacles_; }

 private:
  void GoTo(const Pose2& me, const Pose2& target, double speed_fraction, LocomotionRequest& r);
  // The go-to's target, or on a path round the robots in the way a point ahead on it (the target's
  // heading kept for the last leg); `ball_in_way`: the ball is one more obstacle.
  Pose2 Around(const WorldState& w, const Pose2& target, bool ball_in_way);
  void Dribble(const WorldState& w, const Eigen::Vector2d& target, LocomotionRequest& r);
  // Where the line-up stands: still on the way to the ball, in the fine steps onto the kick spot, or
  // kicking (the request is the kick).
  enum class LineUp { kApproaching, kStepping, kKicking };
  LineUp LineUpKick(const WorldState& w, const Eigen::Vector2d& target, double time_s, LocomotionRequest& r);
  void Head(const Intent& intent, const WorldState& w, double time_s, LocomotionRequest& r) const;

  LocomotionLimits limits_;
  SkillConfig config_;
  strategy::PathKeeper path_;
  int path_obstacles_ = 0;
  double lineup_started_s_ = -1.0;
  double in_window_since_s_ = -1.0;  // the ball has been in the kick's window since
  double dribble_until_s_ = -1.0;
  bool kick_left_ = false;
  bool straight_run_ = false;  // a far go-to running straight for the sprint gear (SkillConfig::sprint_*)
};

}  // namespace nomo::agent
