#pragma once
// Skills turn the strategy's Intent into the one LocomotionRequest of the cycle: walking to a pose,
// dribbling (approach from behind the ball, then walk through it), lining up and kicking, getting up,
// and where the head looks. They keep a little state (which foot, how long the line-up has taken).

#include "nomo/core/intent.h"
#include "nomo/core/locomotion_request.h"
#include "nomo/core/world_state.h"

namespace nomo::agent {

struct SkillConfig {
  double behind_ball_m = 0.30;        // dribble: the approach point behind the ball
  double through_ball_m = 0.40;       // ... and how far past it to aim
  double dribble_corridor_m = 0.12;   // lateral offset from the ball's line that counts as behind it
  double arrive_m = 0.08;             // GoTo: close enough
  double kick_forward_tolerance_m = 0.02;
  double kick_side_tolerance_m = 0.025;
  double kick_heading_tolerance_rad = 0.14;
  double kick_lineup_timeout_s = 6.0; // then dribble for a while instead
  double head_scan_amplitude_rad = 0.8;
  double head_scan_period_s = 6.0;
};

class Skills {
 public:
  explicit Skills(const LocomotionLimits& limits, const SkillConfig& config = {}) : limits_(limits), config_(config) {}

  // `time_s`: the perception's time (for timers and the head scan); `kick_busy`: a kick is running.
  LocomotionRequest Execute(const Intent& intent, const WorldState& world, double time_s);

 private:
  void GoTo(const Pose2& me, const Pose2& target, double speed_fraction, LocomotionRequest& r) const;
  void Dribble(const WorldState& w, const Eigen::Vector2d& target, LocomotionRequest& r) const;
  bool LineUpKick(const WorldState& w, const Eigen::Vector2d& target, LocomotionRequest& r);
  void Head(const Intent& intent, const WorldState& w, double time_s, LocomotionRequest& r) const;

  LocomotionLimits limits_;
  SkillConfig config_;
  double lineup_started_s_ = -1.0;
  double dribble_until_s_ = -1.0;
  bool kick_left_ = false;
};

}  // namespace nomo::agent
