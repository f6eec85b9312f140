#pragma once
// Physics experiments in the format of ../shared/traces/physics/ (one JSON object per line: start
// state in record 0, the joint commands sent after each record, and what came back). Replaying one in
// the embedded simulator gives records in the same format, so any experiment recorded on the real
// server can be compared without code changes.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nomo/core/error.h"
#include "nomo/core/joint_id.h"
#include "nomo/core/perception.h"
#include "nomo/core/robot_model.h"

namespace nomo::sim {

struct ExperimentRecord {
  int cycle = 0;
  double t_s = 0.0;
  std::string cmd;                       // sent after this record; applied in step cycle + 2
  PerJoint<double> joint_deg;            // hj
  std::optional<Eigen::Vector3d> gyro_deg_s;
  std::optional<Eigen::Vector3d> accel_m_s2;
  std::array<std::optional<ForceResistance>, kFootSensorCount> frp;  // only feet with contact
  Eigen::Vector3d torso_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d torso_rotation = Eigen::Matrix3d::Identity();
  std::optional<Eigen::Vector3d> ball_m;
  std::optional<Eigen::Vector3d> ball_velocity_m_s;  // optional extension: the ball command's velocity
  std::map<std::string, Eigen::Vector3d> parts;       // world positions of the other bodies
};

// Reads a .jsonl experiment; errors name the file and line.
Result<std::vector<ExperimentRecord>> LoadExperiment(const std::string& path);
std::string ToJsonLine(const ExperimentRecord& record);

struct ReplayOptions {
  // The ball command's velocity (the traces' record 0 has only the position; E5_ball_roll used 3 m/s).
  std::optional<Eigen::Vector3d> ball_velocity_m_s;
};

// Re-runs the experiment: record 0's torso pose (and ball) is the placement before step 1, record n's
// cmd acts in step n+2 as on the real server. Returns one record per input record.
Result<std::vector<ExperimentRecord>> ReplayExperiment(const std::vector<ExperimentRecord>& input,
                                                       const RobotModel& model, const ReplayOptions& options);

}  // namespace nomo::sim
