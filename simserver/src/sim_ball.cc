#include "nomo/simserver/sim_ball.h"

namespace nomo::sim {

SimBall::SimBall(PhysicsWorld& world, const Eigen::Vector3d& p) : world_(world) {
  const PhysicsConstants& c = world.constants();
  body_ = dBodyCreate(world.world());
  dMass m;
  dMassSetSphereTotal(&m, c.ball_mass_kg, c.ball_radius_m);
  dBodySetMass(body_, &m);
  geom_ = dCreateSphere(world.space(), c.ball_radius_m);
  dGeomSetBody(geom_, body_);
  info_.kind = GeomInfo::Kind::kBall;
  info_.surface = kBallSurface;
  world.SetGeomInfo(geom_, &info_);
  SetPosition(p);
}

SimBall::~SimBall() {
  dGeomDestroy(geom_);
  dBodyDestroy(body_);
}

Eigen::Vector3d SimBall::Position() const {
  const dReal* p = dBodyGetPosition(body_);
  return {p[0], p[1], p[2]};
}

Eigen::Vector3d SimBall::Velocity() const {
  const dReal* v = dBodyGetLinearVel(body_);
  return {v[0], v[1], v[2]};
}

void SimBall::SetPosition(const Eigen::Vector3d& p) {
  dBodySetPosition(body_, p.x(), p.y(), p.z());
  dBodyEnable(body_);
}

void SimBall::SetVelocity(const Eigen::Vector3d& v) {
  dBodySetLinearVel(body_, v.x(), v.y(), v.z());
  dBodySetAngularVel(body_, 0, 0, 0);
  dBodyEnable(body_);
}

void SimBall::PrePhysics() {
  if (!dBodyIsEnabled(body_)) return;
  const PhysicsConstants& c = world_.constants();
  const dReal* lv = dBodyGetLinearVel(body_);
  const dReal* av = dBodyGetAngularVel(body_);
  dBodyAddForce(body_, -c.ball_linear_drag * lv[0], -c.ball_linear_drag * lv[1], -c.ball_linear_drag * lv[2]);
  dBodyAddTorque(body_, -c.ball_angular_drag * av[0], -c.ball_angular_drag * av[1], -c.ball_angular_drag * av[2]);
}

}  // namespace nomo::sim
