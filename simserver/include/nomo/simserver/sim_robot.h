#pragma once
// A NAO in the ODE world, built from a core RobotModel: bodies, colliders and hinge joints with the
// server's parameters, velocity motors, and the perceptors as the real server computes them.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ode/ode.h>

#include "nomo/core/perception.h"
#include "nomo/core/pose3.h"
#include "nomo/core/robot_model.h"
#include "nomo/simserver/physics_world.h"

namespace nomo::sim {

class SimRobot {
 public:
  // Builds the robot in its zero pose with the torso at `torso_in_world_m`, unrotated (model frame =
  // world frame), as `(scene ...)` does on the real server (torso at (0, -1, 1.5)).
  SimRobot(PhysicsWorld& world, const RobotModel& model, int id, const Eigen::Vector3d& torso_in_world_m);
  ~SimRobot();
  SimRobot(const SimRobot&) = delete;
  SimRobot& operator=(const SimRobot&) = delete;

  int id() const { return id_; }
  const RobotModel& model() const { return model_; }

  // Motor target velocity, clamped to the joint's max speed, persistent until changed. Like the
  // server's hinge effector it is written only while the angle is strictly inside the limits, and a
  // non-zero command wakes the child body if ODE auto-disabled it. Unknown joints are ignored.
  void SetJointVelocity(JointId id, double velocity_rad_s);
  double JointAngle(JointId id) const;  // rad
  double CommandedVelocity(JointId id) const;

  // Rigid placement: the torso goes to `T_world_torso`, every other body keeps its pose relative to
  // the torso, all velocities become zero (trainer move, beam, init).
  void Place(const Pose3& T_world_torso);
  Pose3 TorsoPose() const;
  Pose3 BodyPose(int body_index) const;
  Eigen::Vector3d TorsoLinearVelocity() const;
  bool AnyBodyEnabled() const;
  // False if any body's pose or velocity is not finite or absurd (the LCP failed on a degenerate
  // configuration). ODE aborts on such a body in the next step, so the simulation rebuilds the robot.
  bool Healthy() const;
  dBodyID body(int body_index) const { return bodies_[static_cast<std::size_t>(body_index)]; }

  // Called before each step: drag forces and the accelerometer sample (acc(n) uses the velocities
  // after steps n-1 and n-2 and the rotation after step n-1).
  void PrePhysics(double gravity_m_s2, double dt_s);
  // Called after each step: collects FRP from this step's foot contacts.
  void PostPhysics(const std::vector<SensorContact>& contacts);

  // Pairs of this robot's box colliders that penetrate each other deeper than `tolerance_m` (the
  // referee's self-collision check; ODE never collides them). Pairs joined by a joint and the
  // server's "not collide" pairs (thigh-torso, shank-thigh, foot-shank, toe-foot) are skipped.
  // Returns the joints to freeze: those listed on both boxes (arm boxes: that arm; leg boxes: that leg).
  // `pairs`, when given, receives the colliding bodies' names and the depth (for diagnostics).
  struct SelfContact {
    std::string body_a, body_b;
    double depth_m = 0.0;
  };
  std::vector<JointId> SelfCollisionJoints(double tolerance_m, std::vector<SelfContact>* pairs = nullptr) const;
  // Forces a joint's motor to zero (self-collision freeze) without changing the stored command rule.
  void FreezeJoint(JointId id);

  // Fills the proprioceptive perceptors (GYR, ACC, HJ, FRP) of `out`.
  void Sense(Perception& out) const;

 private:
  struct Joint {
    JointId id;
    dJointID joint = nullptr;
    dBodyID child = nullptr;
    double lo = 0.0, hi = 0.0, max_speed = 0.0;
    double commanded = 0.0;
  };

  PhysicsWorld& world_;
  RobotModel model_;
  int id_;
  dSpaceID space_ = nullptr;
  std::vector<dBodyID> bodies_;
  std::vector<dGeomID> geoms_;
  std::vector<int> geom_body_;  // body index of each geom
  std::vector<std::unique_ptr<GeomInfo>> geom_infos_;
  std::vector<Joint> joints_;
  std::array<int, kJointCount> joint_index_{};
  double linear_drag_ = 0.01;
  double angular_drag_ = 0.01;

  Eigen::Vector3d previous_torso_velocity_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_in_torso_ = Eigen::Vector3d::Zero();
  std::array<std::optional<ForceResistance>, kFootSensorCount> frp_;
  std::array<int, kFootSensorCount> foot_body_{};  // body index of each FRP sensor, -1 if absent
};

}  // namespace nomo::sim
