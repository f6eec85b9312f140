#pragma once
// Synthetic perceptions from ground truth for the world-model tests and benchmark: a robot of a given
// type at a given torso pose and head angles, seen through the simulator's VisionSensor (the real
// noise model and calibration offset) and passed through the wire format (two decimals) and back.

#include <cstdio>
#include <string>

#include <Eigen/Geometry>

#include "nomo/core/field.h"
#include "nomo/core/perception.h"
#include "nomo/core/robot_model.h"
#include "nomo/core/rng.h"
#include "nomo/locomotion/kinematics.h"
#include "nomo/simserver/vision.h"
#include "nomo/simserver_client/perception_codec.h"

namespace nomo::agent::testing {

struct TruthPose {
  double x = 0, y = 0, heading = 0;  // torso forward axis in the world
  double tilt_roll = 0, tilt_pitch = 0;
  double head_yaw = 0, head_pitch = 0;
};

// Upright torso facing `heading`, then tilted about its own x (pitch) and y (roll) axes.
inline Pose3 TorsoPose(const RobotModel& model, const TruthPose& t) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(t.heading - 1.5707963267948966, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                            Eigen::AngleAxisd(t.tilt_pitch, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                            Eigen::AngleAxisd(t.tilt_roll, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return Pose3(R, Eigen::Vector3d(t.x, t.y, model.LowestPointBelowTorsoM()));
}

class SyntheticCamera {
 public:
  SyntheticCamera(const FieldGeometry& field, const RobotModel& model, std::uint64_t seed)
      : field_(field), model_(model), rng_(seed), sensor_(sim::VisionNoise{}, sim::VisionLimits{}, rng_) {}

  // The perception (joints, vision) of a robot standing in its zero pose at `t`.
  Perception See(const TruthPose& t, const std::optional<Eigen::Vector3d>& ball = std::nullopt,
                 const std::vector<sim::VisibleRobot>& robots = {}) {
    Perception p;
    for (std::size_t i = 0; i < kJointCount; ++i) {
      if (model_.Joint(static_cast<JointId>(i))) p.joint_angle_rad.Set(static_cast<JointId>(i), 0.0);
    }
    p.joint_angle_rad.Set(JointId::kHeadYaw, t.head_yaw);
    p.joint_angle_rad.Set(JointId::kHeadPitch, t.head_pitch);
    const std::vector<Pose3> bodies = loco::ForwardKinematics(model_, p.joint_angle_rad);
    const Pose3 T_world_head = TorsoPose(model_, t) * bodies[static_cast<std::size_t>(model_.BodyIndex("head"))];
    p.vision.emplace();
    sensor_.See(T_world_head, field_, ball, robots, rng_, *p.vision);
    p.gyro_in_torso_rad_s = Eigen::Vector3d::Zero();
    p.accel_in_torso_m_s2 = TorsoPose(model_, t).RotationMatrix().transpose() * Eigen::Vector3d(0, 0, 9.81);
    wire_.clear();
    wire::FormatPerception(p, model_, wire_);
    Perception decoded;
    const Status st = decoder_.Decode(wire_, decoded);
    if (!st) std::fprintf(stderr, "synthetic perception does not decode: %s\n", st.error().message.c_str());
    return decoded;
  }

  Rng& rng() { return rng_; }

 private:
  const FieldGeometry& field_;
  const RobotModel& model_;
  Rng rng_;
  sim::VisionSensor sensor_;
  std::string wire_;
  wire::PerceptionDecoder decoder_;
};

}  // namespace nomo::agent::testing
