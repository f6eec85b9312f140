#include "nomo/simserver/sim_robot.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "nomo/core/check.h"

namespace nomo::sim {
namespace {

Eigen::Vector3d ToEigen(const dReal* v) { return {v[0], v[1], v[2]}; }

Eigen::Matrix3d RotationOf(dBodyID b) {
  const dReal* r = dBodyGetRotation(b);  // row-major 3x4
  Eigen::Matrix3d m;
  m << r[0], r[1], r[2], r[4], r[5], r[6], r[8], r[9], r[10];
  return m;
}

void SetRotation(dBodyID b, const Eigen::Matrix3d& m) {
  dMatrix3 r = {m(0, 0), m(0, 1), m(0, 2), 0, m(1, 0), m(1, 1), m(1, 2), 0, m(2, 0), m(2, 1), m(2, 2), 0};
  dBodySetRotation(b, r);
}

}  // namespace

SimRobot::SimRobot(PhysicsWorld& world, const RobotModel& model, int id, const Eigen::Vector3d& torso)
    : world_(world), model_(model), id_(id) {
  joint_index_.fill(-1);
  foot_body_.fill(-1);
  linear_drag_ = world.constants().body_linear_drag;
  angular_drag_ = world.constants().body_angular_drag;
  space_ = world.CreateRobotSpace();
  for (std::size_t i = 0; i < model_.bodies.size(); ++i) {
    const BodyPart& part = model_.bodies[i];
    dBodyID b = dBodyCreate(world.world());
    const Eigen::Vector3d p = torso + part.centre_in_torso_m;
    dBodySetPosition(b, p.x(), p.y(), p.z());
    dMass m;
    switch (part.shape) {
      case Shape::kBox:
        dMassSetBoxTotal(&m, part.mass_kg, part.box_size_m.x(), part.box_size_m.y(), part.box_size_m.z());
        break;
      case Shape::kSphere:
        dMassSetSphereTotal(&m, part.mass_kg, part.radius_m);
        break;
      case Shape::kCapsule:
        dMassSetCapsuleTotal(&m, part.mass_kg, 3, part.radius_m, part.length_m);
        break;
    }
    dBodySetMass(b, &m);
    bodies_.push_back(b);
    if (part.force_resistance) foot_body_[static_cast<std::size_t>(*part.force_resistance)] = static_cast<int>(i);
    if (!part.collider) continue;
    dGeomID g = nullptr;
    switch (part.shape) {
      case Shape::kBox:
        g = dCreateBox(space_, part.box_size_m.x(), part.box_size_m.y(), part.box_size_m.z());
        break;
      case Shape::kSphere:
        g = dCreateSphere(space_, part.radius_m);
        break;
      case Shape::kCapsule:
        g = dCreateCapsule(space_, part.radius_m, part.length_m);
        break;
    }
    dGeomSetBody(g, b);
    auto info = std::make_unique<GeomInfo>();
    info->kind = GeomInfo::Kind::kRobotPart;
    info->robot = id;
    info->body_index = static_cast<int>(i);
    info->sensor = part.force_resistance ? static_cast<int>(*part.force_resistance) : -1;
    info->surface = kRobotSurface;
    world.SetGeomInfo(g, info.get());
    geoms_.push_back(g);
    geom_body_.push_back(static_cast<int>(i));
    geom_infos_.push_back(std::move(info));
  }
  const PhysicsConstants& c = world.constants();
  for (const JointModel& jm : model_.joints) {
    Joint j;
    j.id = jm.id;
    j.child = bodies_[static_cast<std::size_t>(jm.child)];
    j.joint = dJointCreateHinge(world.world(), nullptr);
    dJointAttach(j.joint, j.child, bodies_[static_cast<std::size_t>(jm.parent)]);
    const Eigen::Vector3d anchor = torso + jm.anchor_in_torso_m;
    dJointSetHingeAnchor(j.joint, anchor.x(), anchor.y(), anchor.z());
    dJointSetHingeAxis(j.joint, jm.axis.x(), jm.axis.y(), jm.axis.z());
    dJointSetHingeParam(j.joint, dParamLoStop, jm.min_rad);
    dJointSetHingeParam(j.joint, dParamHiStop, jm.max_rad);
    dJointSetHingeParam(j.joint, dParamStopCFM, c.joint_stop_cfm);
    dJointSetHingeParam(j.joint, dParamStopERP, c.joint_stop_erp);
    dJointSetHingeParam(j.joint, dParamCFM, c.joint_cfm);
    dJointSetHingeParam(j.joint, dParamFudgeFactor, c.joint_fudge_factor);
    dJointSetHingeParam(j.joint, dParamBounce, c.joint_bounce);
    dJointSetHingeParam(j.joint, dParamFMax, c.joint_fmax_nm);
    dJointSetHingeParam(j.joint, dParamVel, 0.0);
    j.lo = jm.min_rad;
    j.hi = jm.max_rad;
    j.max_speed = jm.max_speed_rad_s;
    joint_index_[Index(jm.id)] = static_cast<int>(joints_.size());
    joints_.push_back(j);
  }
}

SimRobot::~SimRobot() {
  for (auto& j : joints_) dJointDestroy(j.joint);
  for (dGeomID g : geoms_) dGeomDestroy(g);
  for (dBodyID b : bodies_) dBodyDestroy(b);
  dSpaceDestroy(space_);
}

void SimRobot::SetJointVelocity(JointId id, double v) {
  const int k = joint_index_[Index(id)];
  if (k < 0 || !std::isfinite(v)) return;
  Joint& j = joints_[static_cast<std::size_t>(k)];
  v = std::clamp(v, -j.max_speed, j.max_speed);
  const double angle = dJointGetHingeAngle(j.joint);
  if (!(angle > j.lo && angle < j.hi)) return;  // hingeeffector.cpp: only strictly inside the limits
  if (v != 0.0 && !dBodyIsEnabled(j.child)) dBodyEnable(j.child);
  dJointSetHingeParam(j.joint, dParamVel, v);
  j.commanded = v;
}

double SimRobot::JointAngle(JointId id) const {
  const int k = joint_index_[Index(id)];
  return k < 0 ? 0.0 : dJointGetHingeAngle(joints_[static_cast<std::size_t>(k)].joint);
}

double SimRobot::CommandedVelocity(JointId id) const {
  const int k = joint_index_[Index(id)];
  return k < 0 ? 0.0 : joints_[static_cast<std::size_t>(k)].commanded;
}

Pose3 SimRobot::BodyPose(int body_index) const {
  const dBodyID b = bodies_[static_cast<std::size_t>(body_index)];
  return Pose3(RotationOf(b), ToEigen(dBodyGetPosition(b)));
}

Pose3 SimRobot::TorsoPose() const { return BodyPose(0); }

Eigen::Vector3d SimRobot::TorsoLinearVelocity() const { return ToEigen(dBodyGetLinearVel(bodies_[0])); }

bool SimRobot::AnyBodyEnabled() const {
  return std::any_of(bodies_.begin(), bodies_.end(), [](dBodyID b) { return dBodyIsEnabled(b) != 0; });
}

bool SimRobot::Healthy() const {
  constexpr double kMaxSpeed = 1000.0;       // m/s; nothing in a match moves like that
  constexpr double kMaxAngularSpeed = 1e4;   // rad/s
  for (dBodyID b : bodies_) {
    const dReal* p = dBodyGetPosition(b);
    const dReal* q = dBodyGetQuaternion(b);
    const dReal* v = dBodyGetLinearVel(b);
    const dReal* w = dBodyGetAngularVel(b);
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(p[i]) || !std::isfinite(v[i]) || !std::isfinite(w[i])) return false;
      if (std::abs(v[i]) > kMaxSpeed || std::abs(w[i]) > kMaxAngularSpeed || std::abs(p[i]) > 1e4) return false;
    }
    double qn = 0.0;
    for (int i = 0; i < 4; ++i) {
      if (!std::isfinite(q[i])) return false;
      qn += q[i] * q[i];
    }
    if (qn < 1e-6) return false;
  }
  return true;
}

void SimRobot::Place(const Pose3& T_world_torso) {
  if (!T_world_torso.translation().allFinite() || !T_world_torso.rotation().coeffs().allFinite()) return;
  const Pose3 T_new_old = T_world_torso * TorsoPose().Inverse();
  for (dBodyID b : bodies_) {
    const Pose3 old(RotationOf(b), ToEigen(dBodyGetPosition(b)));
    const Pose3 moved = T_new_old * old;
    // The server moves bodies through its single-precision scene graph (salt::Matrix is float):
    // positions and rotations arrive in ODE rounded to float.
    const Eigen::Vector3d p = moved.translation().cast<float>().cast<double>();
    dBodySetPosition(b, p.x(), p.y(), p.z());
    SetRotation(b, moved.RotationMatrix().cast<float>().cast<double>());
    dBodySetLinearVel(b, 0, 0, 0);
    dBodySetAngularVel(b, 0, 0, 0);
    dBodyEnable(b);
  }
}

void SimRobot::PrePhysics(double gravity_m_s2, double dt_s) {
  // Accelerometer (accelerometer.cpp): finite difference of the torso velocity, minus gravity, in the
  // torso frame, sampled before the step.
  const Eigen::Vector3d v = TorsoLinearVelocity();
  const Eigen::Matrix3d R = RotationOf(bodies_[0]);
  accel_in_torso_ = R.transpose() * ((v - previous_torso_velocity_) / dt_s + Eigen::Vector3d(0, 0, gravity_m_s2));
  previous_torso_velocity_ = v;
  // DragController on every body.
  for (dBodyID b : bodies_) {
    if (!dBodyIsEnabled(b)) continue;
    const dReal* lv = dBodyGetLinearVel(b);
    const dReal* av = dBodyGetAngularVel(b);
    dBodyAddForce(b, -linear_drag_ * lv[0], -linear_drag_ * lv[1], -linear_drag_ * lv[2]);
    dBodyAddTorque(b, -angular_drag_ * av[0], -angular_drag_ * av[1], -angular_drag_ * av[2]);
  }
}

void SimRobot::PostPhysics(const std::vector<SensorContact>& contacts) {
  std::array<Eigen::Vector3d, kFootSensorCount> force_sum;
  std::array<Eigen::Vector3d, kFootSensorCount> weighted_point;
  std::array<double, kFootSensorCount> weight{};
  std::array<bool, kFootSensorCount> seen{};
  for (auto& f : force_sum) f.setZero();
  for (auto& p : weighted_point) p.setZero();
  for (const auto& c : contacts) {
    if (c.robot != id_ || c.sensor < 0) continue;
    const auto s = static_cast<std::size_t>(c.sensor);
    const dReal* f = c.foot_is_body1 ? c.feedback->f1 : c.feedback->f2;
    const Eigen::Vector3d force = ToEigen(f);
    force_sum[s] += force;
    const double w = force.norm();
    weighted_point[s] += w * ToEigen(c.position);
    weight[s] += w;
    seen[s] = true;
  }
  for (std::size_t s = 0; s < kFootSensorCount; ++s) {
    const int index = foot_body_[s];
    if (index < 0) continue;
    const dBodyID foot_body = bodies_[static_cast<std::size_t>(index)];
    // ODE does not step an auto-disabled body, so its contacts get no feedback: the real perceptor
    // then repeats the values of the last active step.
    if (!dBodyIsEnabled(foot_body)) continue;
    if (!seen[s]) {
      frp_[s].reset();
      continue;
    }
    const Pose3 foot = BodyPose(index);
    const Eigen::Vector3d centre_world =
        weight[s] > 0.0 ? Eigen::Vector3d(weighted_point[s] / weight[s]) : foot.translation();
    ForceResistance frp;
    frp.centre_in_foot_m = foot.Inverse() * centre_world;
    frp.force_in_foot_n = foot.RotationMatrix().transpose() * force_sum[s];
    frp_[s] = frp;
  }
}

namespace {

// "upperarm" for "rupperarm", ... ; "" for the torso, neck and head.
std::string Limb(const std::string& name) {
  if (name.size() < 2 || (name[0] != 'l' && name[0] != 'r')) return {};
  return name.substr(1);
}

bool IsArm(const std::string& limb) { return limb == "upperarm" || limb == "lowerarm"; }
bool IsLeg(const std::string& limb) { return limb == "thigh" || limb == "shank" || limb == "foot" || limb == "toe"; }

}  // namespace

std::vector<JointId> SimRobot::SelfCollisionJoints(double tolerance_m, std::vector<SelfContact>* pairs) const {
  std::vector<JointId> freeze;
  auto add_limb = [&](const std::string& name) {
    const std::string limb = Limb(name);
    const bool left = name[0] == 'l';
    if (IsArm(limb)) {
      const JointId first = left ? JointId::kLShoulderPitch : JointId::kRShoulderPitch;
      for (int k = 0; k < 4; ++k) freeze.push_back(static_cast<JointId>(Index(first) + static_cast<std::size_t>(k)));
    } else if (IsLeg(limb)) {
      const JointId first = left ? JointId::kLHipYawPitch : JointId::kRHipYawPitch;
      for (int k = 0; k < 7; ++k) freeze.push_back(static_cast<JointId>(Index(first) + static_cast<std::size_t>(k)));
    }
  };
  static const std::array<std::pair<const char*, const char*>, 4> kNoCollide = {
      {{"thigh", "torso"}, {"shank", "thigh"}, {"foot", "shank"}, {"toe", "foot"}}};
  for (std::size_t a = 0; a < geoms_.size(); ++a) {
    if (dGeomGetClass(geoms_[a]) != dBoxClass) continue;
    for (std::size_t b = a + 1; b < geoms_.size(); ++b) {
      if (dGeomGetClass(geoms_[b]) != dBoxClass) continue;
      const std::string& na = model_.bodies[static_cast<std::size_t>(geom_body_[a])].name;
      const std::string& nb = model_.bodies[static_cast<std::size_t>(geom_body_[b])].name;
      const std::string la = na == "torso" ? "torso" : Limb(na);
      const std::string lb = nb == "torso" ? "torso" : Limb(nb);
      bool skip = false;
      for (const auto& [x, y] : kNoCollide) {
        // Same side only: the right thigh and the left shank may still collide.
        const bool same_side = la == "torso" || lb == "torso" || na[0] == nb[0];
        if (same_side && ((la == x && lb == y) || (la == y && lb == x))) skip = true;
      }
      if (skip || dAreConnected(dGeomGetBody(geoms_[a]), dGeomGetBody(geoms_[b]))) continue;
      dContactGeom c[4];
      const int n = dCollide(geoms_[a], geoms_[b], 4, c, sizeof(dContactGeom));
      double depth = 0.0;
      for (int i = 0; i < n; ++i) depth = std::max(depth, c[i].depth);
      if (n > 0 && depth > tolerance_m) {
        add_limb(na);
        add_limb(nb);
        if (pairs) pairs->push_back({na, nb, depth});
      }
    }
  }
  std::sort(freeze.begin(), freeze.end());
  freeze.erase(std::unique(freeze.begin(), freeze.end()), freeze.end());
  return freeze;
}

void SimRobot::FreezeJoint(JointId id) {
  const int k = joint_index_[Index(id)];
  if (k < 0) return;
  Joint& j = joints_[static_cast<std::size_t>(k)];
  dJointSetHingeParam(j.joint, dParamVel, 0.0);
  j.commanded = 0.0;
}

void SimRobot::Sense(Perception& out) const {
  const Eigen::Matrix3d R = RotationOf(bodies_[0]);
  out.gyro_in_torso_rad_s = R.transpose() * ToEigen(dBodyGetAngularVel(bodies_[0]));
  out.accel_in_torso_m_s2 = accel_in_torso_;
  for (const Joint& j : joints_) out.joint_angle_rad.Set(j.id, dJointGetHingeAngle(j.joint));
  out.force_resistance = frp_;
}

}  // namespace nomo::sim
