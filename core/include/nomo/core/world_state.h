#pragma once
// What the agent believes about the world after one perception: the hand-off from the world model to
// strategy and skills. Plain data; positions in the team frame (own goal at negative x, see
// nomo/core/field.h) so that strategy never cares which side we play on.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "nomo/core/game_state.h"
#include "nomo/core/pose2.h"

namespace nomo {

struct SelfState {
  Pose2 pose_in_team;                                        // torso: position and heading of its forward axis
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  // x, y (m^2), heading (rad^2), team frame
  double torso_height_m = 0.0;
  double tilt_rad = 0.0;    // angle between the torso's up axis and the vertical
  bool localized = false;   // the pose has been fixed by vision at least once since the last reset
  bool lost = false;        // the pose is too uncertain to act on (the agent says so)
  bool fallen = false;
  double last_fix_s = -1e9; // server time of the last vision fix
};

struct BallState {
  bool known = false;
  Eigen::Vector2d position_in_team_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_in_team_m_s = Eigen::Vector2d::Zero();
  Eigen::Matrix2d position_covariance = Eigen::Matrix2d::Identity();
  double age_s = 1e9;       // since it was last seen
  double distance_m = 0.0;  // from the torso
};

struct PlayerState {
  int unum = 0;
  bool teammate = false;
  Eigen::Vector2d position_in_team_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_in_team_m_s = Eigen::Vector2d::Zero();
  std::optional<double> heading_in_team_rad;  // when both arms or both feet were seen
  bool fallen = false;
  double age_s = 1e9;
  // A team-mate that said it plays the ball (team messages): how long ago (1e9: it did not).
  double ball_claim_age_s = 1e9;
};

struct WorldState {
  double server_time_s = 0.0;
  GameState game;  // last known play mode, score, game time
  Side side = Side::kLeft;
  int unum = 0;
  SelfState self;
  BallState ball;
  std::vector<PlayerState> teammates;  // without ourselves
  std::vector<PlayerState> opponents;
};

}  // namespace nomo
