#pragma once
// The measured dynamics of the 2D field (config/field2d.toml), written by `nomo-tactics calibrate`
// from the embedded simulator: how the ball slows, what each robot type's walk can do. Data, so a new
// walk or a new ball model is one command away from a new 2D model.

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nomo/core/error.h"
#include "nomo/core/rng.h"
#include "nomo/core/robot_model.h"

namespace nomo::field2d {

// The ball slows as dv/dt = -decel_m_s2 - drag_per_s * v on the ground (a roll fitted to launches in
// nomo-sim); it stops below stop_speed_m_s.
struct BallModel {
  double radius_m = 0.042;
  double mass_kg = 0.026;
  double decel_m_s2 = 0.0;
  double drag_per_s = 0.0;
  double stop_speed_m_s = 0.01;
  double restitution = 0.5;  // off posts, walls and robots
  // The launches the fit was made from: speed and where it stopped in nomo-sim (the calibration test
  // holds the 2D ball to them).
  std::vector<std::pair<double, double>> measured_stop_m;  // (launch speed m/s, roll distance m)
};

// One kick as measured: where the ball rolled, and its direction against the aimed one.
struct KickSample {
  double distance_m = 0.0;
  double direction_error_rad = 0.0;
};

// One robot type's walk, from the locomotion's published limits and its own footprint.
struct RobotTypeModel {
  double radius_m = 0.2;  // the disc a robot is in the 2D world
  double max_forward_m_s = 0.0;
  double max_backward_m_s = 0.0;
  double max_side_m_s = 0.0;
  double max_turn_rad_s = 0.0;
  double accel_m_s2 = 1.0;  // how fast it reaches a commanded speed
  double kick_reach_m = 0.3;  // the ball's centre this close to the robot's can be kicked
  // The kick skill as run in nomo-sim from 1 m away (the agent's skills and motion controller on the
  // ground truth): how long the line-up takes until the kick starts, how long the kick motion then
  // holds the robot, and where the ball goes: roll distance (mean and spread) and the spread of its
  // direction about the aimed one.
  double kick_lineup_s = 0.0;
  double kick_motion_s = 0.0;
  double kick_distance_m = 0.0;
  double kick_distance_sd_m = 0.0;
  double kick_direction_sd_rad = 0.0;
  // Get-ups in nomo-sim (front and back, through the motion controller): the mean time from the
  // request to standing, and the share that stood up within 8 s.
  double getup_s = 0.0;
  double getup_success = 0.0;
  // The walk in nomo-sim from standing (the calibration test holds the 2D robot to them): 5 m at the
  // forward limit, 180 deg on the spot at the turn limit.
  double measured_walk_5m_s = 0.0;
  double measured_turn_180_s = 0.0;
  // The kicks as measured in nomo-sim: a drawn kick is one of them (their distances are far from
  // normal: a clean kick rolls about 3 m, a scuffed one under 0.5 m).
  std::vector<KickSample> kicks;
};

// How wrong a 2D robot's belief is when noise is asked for (ToWorldState): normal errors on its own
// pose, and on the ball's and the other players' positions growing with their distance. The values are
// the world model's measured accuracy in nomo-sim (docs/results/localisation.md: position p95 3.7 cm,
// heading p95 0.1 deg, ball p95 1.9 cm within 5 m), not measured by the calibration tool, which keeps
// them as it finds them.
struct ObservationModel {
  double self_sigma_m = 0.019;
  double self_heading_sigma_rad = 0.05 * 3.14159265358979323846 / 180.0;  // 0.05 deg
  double ball_sigma_m = 0.005;
  double ball_sigma_per_m = 0.002;
  double player_sigma_m = 0.05;  // a player's position is the mean of its seen parts: coarser
  double player_sigma_per_m = 0.01;
};

// Robots that run into each other: the share of contacts that end with the robot on the ground (within
// a couple of seconds), from nomo-sim match records (nomo-match's "contacts"), and how many robot
// contacts that share was counted from.
struct ContactModel {
  double fall_rate = 0.0;
  int contacts_measured = 0;
};

struct Field2dModel {
  BallModel ball;
  ObservationModel observation;
  ContactModel contacts;
  std::array<RobotTypeModel, kRobotTypeCount> types{};
};

// The model of robot type `type` (clamped to the known types).
// Inline: the strategy asks for a type's model millions of times a 2D game.
inline const RobotTypeModel& TypeOf(const Field2dModel& model, int type) {
  return model.types[static_cast<std::size_t>(std::clamp(type, 0, kRobotTypeCount - 1))];
}

Result<Field2dModel> LoadField2dModel(const std::string& file);
// The TOML text of a model (the calibration tool writes it; LoadField2dModel reads it back exactly).
std::string FormatField2dModel(const Field2dModel& model, const std::string& header_comment);

// The roll distance of a ball launched at `v0_m_s` under the model (closed form of dv/dt = -a - b v).
double RollDistance(const BallModel& ball, double v0_m_s);
// Its inverse: the launch speed that rolls `distance_m` (0 for a distance of 0 or less).
double LaunchSpeedFor(const BallModel& ball, double distance_m);

// The ball's velocity (world frame) a kick of robot type `type` aimed along `direction_rad` gives it:
// with `rng`, one of the type's measured kicks drawn at random (its distance, its direction error);
// without, the mean distance exactly along the aim.
Eigen::Vector2d KickVelocity(const Field2dModel& model, int type, double direction_rad, Rng* rng);

// One step of `dt_s` of the roll from `speed_m_s`, exactly: the speed after it (0 once below the stop
// speed) and the distance covered.
struct RollStep {
  double speed_m_s = 0.0;
  double distance_m = 0.0;
};
RollStep Roll(const BallModel& ball, double speed_m_s, double dt_s);

}  // namespace nomo::field2d
