#pragma once
// The measured dynamics of the 2D field (config/field2d.toml), written by `nomo-tactics calibrate`
// from the embedded simulator: how the ball slows, what each robot type's walk can do. Data, so a new
// walk or a new ball model is one command away from a new 2D model.

#include <array>
#include <string>
#include <vector>

#include "nomo/core/error.h"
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

// One robot type's walk, from the locomotion's published limits and its own footprint.
struct RobotTypeModel {
  double radius_m = 0.2;  // the disc a robot is in the 2D world
  double max_forward_m_s = 0.0;
  double max_backward_m_s = 0.0;
  double max_side_m_s = 0.0;
  double max_turn_rad_s = 0.0;
  double accel_m_s2 = 1.0;  // how fast it reaches a commanded speed
  double kick_reach_m = 0.3;  // the ball's centre this close to the robot's can be kicked
};

struct Field2dModel {
  BallModel ball;
  std::array<RobotTypeModel, kRobotTypeCount> types{};
};

// The model of robot type `type` (clamped to the known types).
const RobotTypeModel& TypeOf(const Field2dModel& model, int type);

Result<Field2dModel> LoadField2dModel(const std::string& file);
// The TOML text of a model (the calibration tool writes it; LoadField2dModel reads it back exactly).
std::string FormatField2dModel(const Field2dModel& model, const std::string& header_comment);

// The roll distance of a ball launched at `v0_m_s` under the model (closed form of dv/dt = -a - b v).
double RollDistance(const BallModel& ball, double v0_m_s);

// One step of `dt_s` of the roll from `speed_m_s`, exactly: the speed after it (0 once below the stop
// speed) and the distance covered.
struct RollStep {
  double speed_m_s = 0.0;
  double distance_m = 0.0;
};
RollStep Roll(const BallModel& ball, double speed_m_s, double dt_s);

}  // namespace nomo::field2d
