#pragma once
// The agent's world model: one Update per perception turns what the robot senses into a WorldState.
//  - Orientation: the gyro integrated every cycle, its tilt pulled towards the accelerometer's gravity
//    (a complementary filter), and everything corrected by each vision fix.
//  - Position: between vision frames (two cycles in three) the walk's odometry moves the estimate and
//    grows its covariance; on each vision frame the Localizer solves with that prediction as the prior.
//  - Lost: when the covariance grows past a limit or fixes keep disagreeing with the prediction, the
//    robot is lost (WorldState::self.lost) and relocalises globally from the landmarks.
//  - Ball and players: tracked in world coordinates, published in the team frame.

#include <map>
#include <optional>
#include <string>

#include "nomo/agent/ball_filter.h"
#include "nomo/agent/localizer.h"
#include "nomo/agent/player_tracker.h"
#include "nomo/core/world_state.h"
#include "nomo/core/error.h"
#include "nomo/core/field.h"
#include "nomo/core/attitude.h"
#include "nomo/core/perception.h"
#include "nomo/core/robot_model.h"
#include "nomo/strategy/team_message.h"

namespace nomo::agent {

// config/worldmodel.toml [team]: what team-mates say (strategy/team_message.h).
struct TeamHearingConfig {
  double max_age_s = 3.0;       // a team-mate's message is believed this long
  double ball_margin_s = 1.0;   // the team's ball replaces ours when ours is this much older
  double ball_sigma_m = 0.3;    // ... with this uncertainty
};

struct WorldModelConfig {
  LocalizerConfig localizer;
  TeamHearingConfig team;
  BallFilterConfig ball;
  PlayerTrackerConfig players;
  double odometry_sigma_fraction = 0.3;        // of the distance walked since the last cycle
  double odometry_sigma_m_per_s = 0.01;        // random walk while standing
  double heading_sigma_rad_per_s = 0.02;       // gyro integration (two-decimal rounding)
  double imu_tilt_pull_per_s = 1.0;            // the held tilt's pull towards the IMU attitude's
  double tilt_prior_sigma_rad = 0.05;
  double height_prior_sigma_m = 0.02;
  double fallen_tilt_prior_sigma_rad = 0.15;   // fallen: the attitude is less sure ...
  double fallen_height_prior_sigma_m = 0.15;   // ... and the height is not the stance's
  double fix_max_cost = 25.0;                  // a fix costing more than this (squared sigmas) is suspect too
  double kickoff_ball_sigma_m = 0.05;          // where the rules put the ball for a kick-off
  double lost_position_sigma_m = 0.5;
  double lost_heading_sigma_rad = 0.35;
  double fix_gate_sigmas = 5.0;                // a fix further than this from the prediction is suspect
  int suspect_fixes_to_relocalise = 3;
  double beam_position_sigma_m = 0.04;         // the server's beam noise: U(+-0.05 m), U(+-10 deg)
  double beam_heading_sigma_rad = 0.10;
};

Result<WorldModelConfig> LoadWorldModelConfig(const std::string& file);

// How the robot moved during the last cycle according to locomotion (robot ground frame).
struct Odometry {
  double forward_m_s = 0.0;
  double side_m_s = 0.0;  // to the left
};

class WorldModel {
 public:
  WorldModel(const FieldGeometry& field, const RobotModel& model, const WorldModelConfig& config, std::string team_name);

  // One cycle: the perception, the attitude the agent estimated from its IMU (the tilt and "fallen" are
  // the attitude's), and the gait's odometry.
  const WorldState& Update(const Perception& perception, const Attitude& attitude, const Odometry& odometry);
  // The robot was beamed to `pose_in_team` (the beam target: a strong prior, heading of the forward axis).
  void OnBeam(const Pose2& pose_in_team);
  // Forget the pose (tests, kidnapping): the next vision frame relocalises globally.
  void ForgetPose();

  const WorldState& state() const { return state_; }
  const Pose3& T_world_torso() const { return T_world_torso_; }
  const std::optional<Localization>& last_fix() const { return last_fix_; }
  int relocalisations() const { return relocalisations_; }
  // Messages heard from the own team that were not team messages (garbled, another format).
  int bad_team_messages() const { return bad_team_messages_; }
  int team_messages_heard() const { return team_messages_heard_; }

 private:
  void Predict(const Attitude& attitude, const Odometry& odometry, double dt);
  void Correct(const Vision& vision, const Pose3& T_torso_head, bool fallen, double time_s);
  void TrackBall(const Vision& vision, const Pose3& T_world_head);
  void TrackPlayers(const Vision& vision, const Pose3& T_world_head, double time_s);
  void OnPlayMode(PlayMode previous, PlayMode now);
  void HearTeam(const std::vector<HeardMessage>& heard, double time_s);
  void MergeTeam(double time_s);
  void Publish(double time_s);
  double KinematicHeight(const std::vector<Pose3>& bodies) const;

  FieldGeometry field_;
  RobotModel model_;
  WorldModelConfig config_;
  std::string team_;
  Localizer localizer_;
  BallFilter ball_;
  PlayerTracker players_;
  struct Heard {
    strategy::TeamMessage message;
    double time_s = 0.0;
  };
  std::map<int, Heard> heard_;  // by uniform number
  int bad_team_messages_ = 0;
  int team_messages_heard_ = 0;
  WorldState state_;

  Pose3 T_world_torso_;
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Identity() * 100.0;  // x, y, heading (world)
  bool have_pose_ = false;
  int suspect_fixes_ = 0;
  int relocalisations_ = 0;
  double last_time_s_ = -1.0;
  double ball_last_seen_s_ = -1e9;
  std::optional<Localization> last_fix_;
  std::vector<int> foot_bodies_;
  int head_body_ = -1;
};

}  // namespace nomo::agent
