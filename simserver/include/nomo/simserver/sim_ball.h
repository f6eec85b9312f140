#pragma once
// The ball: a solid sphere with its own contact surface and drag (ball.rsg, naosoccersim.rb).

#include <Eigen/Core>
#include <ode/ode.h>

#include "nomo/simserver/physics_world.h"

namespace nomo::sim {

class SimBall {
 public:
  SimBall(PhysicsWorld& world, const Eigen::Vector3d& position_m);
  ~SimBall();
  SimBall(const SimBall&) = delete;
  SimBall& operator=(const SimBall&) = delete;

  Eigen::Vector3d Position() const;
  Eigen::Vector3d Velocity() const;
  // Trainer (ball (pos ..)): moves the ball; the velocity stays unless set too.
  void SetPosition(const Eigen::Vector3d& position_m);
  // Trainer (ball ... (vel ..)): sets the linear velocity and zeroes the angular velocity.
  void SetVelocity(const Eigen::Vector3d& velocity_m_s);
  void PrePhysics();  // drag
  dBodyID body() const { return body_; }

 private:
  PhysicsWorld& world_;
  dBodyID body_ = nullptr;
  dGeomID geom_ = nullptr;
  GeomInfo info_;
};

}  // namespace nomo::sim
