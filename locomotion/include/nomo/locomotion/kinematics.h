#pragma once
// NAO kinematics as pure functions over the core robot model (any type 0-4). Frames: the torso
// (model) frame, x right, y forward, z up, zero pose = arms forward, legs straight. Joint angles follow
// the server's hinge convention (child relative to parent, right-handed about the axis as given).

#include <array>
#include <vector>

#include <Eigen/Core>

#include "nomo/core/game_state.h"
#include "nomo/core/joint_id.h"
#include "nomo/core/pose3.h"
#include "nomo/core/robot_model.h"

namespace nomo::loco {

// Pose of every body (RobotModel::bodies order) relative to the torso, for the given joint angles
// (absent joints count as 0). Product of exponentials over each body's chain of hinges.
std::vector<Pose3> ForwardKinematics(const RobotModel& model, const PerJoint<double>& angles_rad);

// How far the lower sole lies below the torso centre along the torso's z axis in this pose (the
// torso's standing height when both feet are flat on the ground).
double SoleDepthBelowTorsoM(const RobotModel& model, const PerJoint<double>& angles_rad);

// The six leg joints of one side, hip to ankle: yaw-pitch, roll, pitch, knee, ankle pitch, ankle roll.
std::array<JointId, 6> LegJoints(Side leg);

struct LegTarget {
  // The ankle (ankle-pitch axis point) relative to the hip joint point, in the torso frame.
  Eigen::Vector3d ankle_in_hip_m = Eigen::Vector3d(0, 0, -0.2);
  // Orientation of the foot relative to the torso (identity = sole parallel to the torso's x-y plane).
  Eigen::Matrix3d foot_in_torso = Eigen::Matrix3d::Identity();
};

struct LegSolution {
  std::array<double, 6> angles_rad{};  // LegJoints order, inside the joint limits
  bool reachable = true;       // the target was within reach (else the nearest reachable pose)
  bool within_limits = true;   // the exact solution needed no clamping to the joint limits
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
  int iterations = 0;
};

// Leg inverse kinematics with the coupled hip yaw-pitch joint: an analytic solution of the
// sagittal/roll chain seeds Newton iterations on the full 6-joint chain (position and orientation),
// so the result is exact (FK(IK(p)) == p to 1e-9 m) wherever the target is reachable. Never NaN.
LegSolution SolveLegIk(const RobotModel& model, Side leg, const LegTarget& target);

// Position of the ankle point relative to the hip point in the zero pose, per leg (for targets).
Eigen::Vector3d ZeroPoseAnkleInHip(const RobotModel& model, Side leg);

// Where the ankle point of `leg` is relative to its hip point for the given angles (FK of the leg).
Eigen::Vector3d AnkleInHip(const RobotModel& model, Side leg, const std::array<double, 6>& angles_rad);

}  // namespace nomo::loco
