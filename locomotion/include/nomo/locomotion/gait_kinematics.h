#pragma once
// What a CPG walk parameter set asks of the legs at full speed, from kinematics alone: the speed the
// support foot's sweep gives the body (after the IK's reach and joint limits), the fastest joint rate
// the walk commands per 20-ms cycle, and the speed that sweep could keep within the joints' speed
// limits (reference: 6.1395 rad/s on every hinge). Time-scaling argument: running the same foot path
// k times slower divides the body speed and every joint rate by k, so a path whose fastest joint needs
// `peak` rad/s can be walked at most at sweep * min(1, limit / peak). All of it is about the targets:
// on the robot the PD-tracked joints swing wider than their targets, and tuned walks go up to 1.29x
// their sweep (docs/results/gait_tuning.md).

#include "nomo/core/joint_id.h"
#include "nomo/core/robot_model.h"
#include "nomo/locomotion/walk_parameters.h"

namespace nomo::loco {

struct GaitKinematics {
  double commanded_speed_m_s = 0.0;  // 4 alpha_max f: what the walk's request mapping assumes
  double sweep_speed_m_s = 0.0;      // body speed over the support foot, from the IK's poses (FK)
  double peak_joint_rate_rad_s = 0.0;
  JointId peak_joint = JointId::kLHipPitch;
  double peak_joint_limit_rad_s = 0.0;  // that joint's speed limit
  // sweep_speed * min(1, limit / peak), the smallest ratio over the leg joints.
  double trackable_speed_m_s = 0.0;
  // Largest sagittal distance between the design's ankle target and the IK's pose (beyond reach or limits).
  double max_ankle_error_m = 0.0;
  int cycles = 0;                  // 20-ms cycles in the analysed stride
};

// One stride of the walk straight ahead at its full speed (step amplitude alpha_max, lift and sway at
// full size, feedback off), sampled at the server's 20-ms cycle as the walk runs on the robot.
GaitKinematics AnalyseGaitKinematics(const RobotModel& model, const WalkParameters& params);

}  // namespace nomo::loco
