#include "nomo/locomotion/kinematics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>

#include "nomo/core/check.h"

namespace nomo::loco {
namespace {

Eigen::Matrix3d Rot(const Eigen::Vector3d& axis, double angle) { return Eigen::AngleAxisd(angle, axis).toRotationMatrix(); }

// The screw motion of a hinge about `axis` through `point` (both in the zero-pose torso frame).
Pose3 HingeMotion(const JointModel& j, double angle) {
  const Eigen::Matrix3d R = Rot(j.axis, angle);
  return Pose3(R, j.anchor_in_torso_m - R * j.anchor_in_torso_m);
}

Eigen::Vector3d LogRotation(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

struct Chain {
  std::array<const JointModel*, 6> joints{};
  Eigen::Vector3d hip = Eigen::Vector3d::Zero();
  Eigen::Vector3d ankle = Eigen::Vector3d::Zero();  // lj5 anchor, zero pose
};

Chain LegChain(const RobotModel& model, Side leg) {
  Chain c;
  const auto ids = LegJoints(leg);
  for (std::size_t i = 0; i < 6; ++i) {
    c.joints[i] = model.Joint(ids[i]);
    NOMO_CHECK(c.joints[i] != nullptr);
  }
  c.hip = c.joints[2]->anchor_in_torso_m;
  c.ankle = c.joints[4]->anchor_in_torso_m;
  return c;
}

// Ankle point and foot rotation (relative to the zero pose) for six angles, with the Jacobian.
void LegFk(const Chain& c, const std::array<double, 6>& q, Eigen::Vector3d& ankle, Eigen::Matrix3d& foot,
           Eigen::Matrix<double, 6, 6>* jacobian) {
  Pose3 T;  // accumulated motion
  std::array<Eigen::Vector3d, 6> axis, point;
  for (std::size_t i = 0; i < 6; ++i) {
    axis[i] = T.Rotate(c.joints[i]->axis);
    point[i] = T * c.joints[i]->anchor_in_torso_m;
    T = T * HingeMotion(*c.joints[i], q[i]);
    if (i == 3) ankle = T * c.ankle;  // the ankle point rides on the shank (joints 1-4)
  }
  foot = T.RotationMatrix();
  if (!jacobian) return;
  for (std::size_t i = 0; i < 6; ++i) {
    const Eigen::Vector3d v = i < 4 ? Eigen::Vector3d(axis[i].cross(ankle - point[i])) : Eigen::Vector3d::Zero();
    jacobian->block<3, 1>(0, static_cast<Eigen::Index>(i)) = v;
    jacobian->block<3, 1>(3, static_cast<Eigen::Index>(i)) = axis[i];
  }
}

// Analytic seed with the hip yaw-pitch at 0: roll about y, then a planar 2-link leg with the
// model's anchor offsets (the knee sits a few mm ahead of the hip).
std::array<double, 6> AnalyticSeed(const Chain& c, const Eigen::Vector3d& p, const Eigen::Matrix3d& foot) {
  std::array<double, 6> q{};
  // Roll: R_y(t) maps down (0,0,-1) to (-sin t, 0, -cos t).
  q[1] = std::atan2(-p.x(), -p.z());
  const Eigen::Vector3d pr = Rot(Eigen::Vector3d::UnitY(), q[1]).transpose() * p;  // into the leg plane
  const Eigen::Vector3d thigh = c.joints[3]->anchor_in_torso_m - c.hip;    // hip -> knee, zero pose
  const Eigen::Vector3d shank = c.ankle - c.joints[3]->anchor_in_torso_m;  // knee -> ankle
  const double lt = std::hypot(thigh.y(), thigh.z());
  const double ls = std::hypot(shank.y(), shank.z());
  const double at = std::atan2(thigh.y(), -thigh.z());  // zero-pose forward lean of each link
  const double as = std::atan2(shank.y(), -shank.z());
  const double d = std::clamp(std::hypot(pr.y(), pr.z()), std::abs(lt - ls) + 1e-9, lt + ls - 1e-9);
  const double cos_knee = std::clamp((lt * lt + ls * ls - d * d) / (2 * lt * ls), -1.0, 1.0);
  const double interior = std::acos(cos_knee);
  const double cos_beta = std::clamp((lt * lt + d * d - ls * ls) / (2 * lt * d), -1.0, 1.0);
  const double beta = std::acos(cos_beta);
  // Pitch about +x moves a link forward (+y). The thigh leads the hip-ankle line; the knee bends back.
  const double line = std::atan2(pr.y(), -pr.z());
  const double thigh_dir = line + beta;
  const double shank_dir = thigh_dir - (3.14159265358979323846 - interior);
  q[2] = thigh_dir - at;
  q[3] = (shank_dir - as) - q[2];
  // Foot pitch and roll from the target orientation (small-angle split of pitch about x, roll about y).
  const Eigen::Vector3d fy = foot.col(1);
  const double foot_pitch = std::atan2(fy.z(), fy.y());
  q[4] = foot_pitch - (q[2] + q[3]);
  const Eigen::Vector3d fx = foot.col(0);
  q[5] = std::atan2(-fx.z(), fx.x()) - q[1];
  return q;
}

}  // namespace

std::array<JointId, 6> LegJoints(Side leg) {
  using J = JointId;
  if (leg == Side::kLeft) return {J::kLHipYawPitch, J::kLHipRoll, J::kLHipPitch, J::kLKneePitch, J::kLAnklePitch, J::kLAnkleRoll};
  return {J::kRHipYawPitch, J::kRHipRoll, J::kRHipPitch, J::kRKneePitch, J::kRAnklePitch, J::kRAnkleRoll};
}

std::vector<Pose3> ForwardKinematics(const RobotModel& model, const PerJoint<double>& angles) {
  // Motion of each body = the motion of its parent composed with its own joint's screw motion.
  std::vector<Pose3> motion(model.bodies.size());
  std::vector<bool> done(model.bodies.size(), false);
  done[0] = true;
  for (bool progress = true; progress;) {
    progress = false;
    for (const auto& j : model.joints) {
      const auto child = static_cast<std::size_t>(j.child);
      const auto parent = static_cast<std::size_t>(j.parent);
      if (done[child] || !done[parent]) continue;
      motion[child] = motion[parent] * HingeMotion(j, angles.Has(j.id) ? angles[j.id] : 0.0);
      done[child] = true;
      progress = true;
    }
  }
  std::vector<Pose3> out(model.bodies.size());
  for (std::size_t i = 0; i < model.bodies.size(); ++i) {
    out[i] = motion[i] * Pose3::FromTranslation(model.bodies[i].centre_in_torso_m);
  }
  return out;
}

double SoleDepthBelowTorsoM(const RobotModel& model, const PerJoint<double>& angles) {
  const std::vector<Pose3> bodies = ForwardKinematics(model, angles);
  double depth = 0.0;
  for (const char* name : {"lfoot", "rfoot"}) {
    const auto i = static_cast<std::size_t>(model.BodyIndex(name));
    const Eigen::Matrix3d R = bodies[i].RotationMatrix();
    const Eigen::Vector3d half = model.bodies[i].box_size_m / 2.0;
    // The foot box's lowest corner along the torso z axis.
    const double lowest = bodies[i].translation().z() - (R.row(2).cwiseAbs() * half)(0);
    depth = std::max(depth, -lowest);
  }
  return depth;
}

Eigen::Vector3d ZeroPoseAnkleInHip(const RobotModel& model, Side leg) {
  const Chain c = LegChain(model, leg);
  return c.ankle - c.hip;
}

Eigen::Vector3d AnkleInHip(const RobotModel& model, Side leg, const std::array<double, 6>& q) {
  const Chain c = LegChain(model, leg);
  Eigen::Vector3d ankle;
  Eigen::Matrix3d foot;
  LegFk(c, q, ankle, foot, nullptr);
  return ankle - c.hip;
}

namespace {

// Levenberg-Marquardt on the six-joint chain from `q`: returns the final error norm.
double Refine(const Chain& c, const Eigen::Vector3d& goal, const Eigen::Matrix3d& foot, std::array<double, 6>& q,
              int& iterations) {
  auto residual = [&](const std::array<double, 6>& x, Eigen::Matrix<double, 6, 1>& e, Eigen::Matrix<double, 6, 6>* J) {
    Eigen::Vector3d ankle;
    Eigen::Matrix3d rot;
    LegFk(c, x, ankle, rot, J);
    e.head<3>() = goal - ankle;
    e.tail<3>() = LogRotation(foot * rot.transpose());  // world-frame rotation error
  };
  Eigen::Matrix<double, 6, 1> e;
  Eigen::Matrix<double, 6, 6> J;
  residual(q, e, &J);
  double err = e.norm();
  double lambda = 1e-6;
  for (iterations = 0; iterations < 300 && err > 1e-13; ++iterations) {
    const Eigen::Matrix<double, 6, 6> JtJ = J.transpose() * J;
    Eigen::Matrix<double, 6, 6> A = JtJ;
    A.diagonal() += lambda * (JtJ.diagonal().array() + 1e-9).matrix();
    Eigen::Matrix<double, 6, 1> dq = A.ldlt().solve(J.transpose() * e);
    if (!dq.allFinite()) break;
    const double step = dq.cwiseAbs().maxCoeff();
    if (step > 0.5) dq *= 0.5 / step;  // no wild jumps across branches
    std::array<double, 6> trial = q;
    for (std::size_t i = 0; i < 6; ++i) trial[i] += dq[static_cast<Eigen::Index>(i)];
    Eigen::Matrix<double, 6, 1> e_trial;
    Eigen::Matrix<double, 6, 6> J_trial;
    residual(trial, e_trial, &J_trial);
    if (e_trial.norm() < err) {
      q = trial;
      e = e_trial;
      J = J_trial;
      err = e.norm();
      lambda = std::max(lambda / 10.0, 1e-12);
    } else {
      lambda *= 10.0;
      if (lambda > 1e8) break;
    }
  }
  return err;
}

}  // namespace

LegSolution SolveLegIk(const RobotModel& model, Side leg, const LegTarget& target) {
  const Chain c = LegChain(model, leg);
  LegSolution s;
  Eigen::Vector3d p = target.ankle_in_hip_m;
  if (!p.allFinite()) p = c.ankle - c.hip;
  // Reach: the ankle cannot be farther from the hip than the straight leg.
  const double reach = (c.ankle - c.hip).norm();
  if (p.norm() > reach) {
    s.reachable = false;
    p *= (reach - 1e-9) / p.norm();
  }
  Eigen::Matrix3d foot = target.foot_in_torso;
  if (!foot.allFinite()) foot.setIdentity();
  const Eigen::Vector3d goal = c.hip + p;
  // Seeds: the analytic solution with the hip yaw-pitch at 0, and one with it set from the foot's
  // yaw (the 45-degree axis turns the foot by about 0.71 of its angle about z).
  const double yaw = std::atan2(foot(1, 0), foot(0, 0));
  const double axis_z = c.joints[0]->axis.z();
  // Fixed-size seed list: the walk calls this twice per 20 ms cycle, so no heap allocation here.
  std::array<std::array<double, 6>, 5> seeds{};
  std::size_t seed_count = 0;
  seeds[seed_count++] = AnalyticSeed(c, p, foot);
  for (double k : {1.0, 1.4, 0.6, 2.0}) {
    if (std::abs(axis_z) < 1e-6) break;
    std::array<double, 6> seed{};
    seed[0] = std::clamp(k * yaw / axis_z, c.joints[0]->min_rad, c.joints[0]->max_rad);
    // Undo the yaw-pitch joint's motion on the target before the analytic part.
    const Pose3 m = HingeMotion(*c.joints[0], seed[0]);
    const Eigen::Vector3d p1 = m.Inverse() * goal - c.hip;
    const std::array<double, 6> rest = AnalyticSeed(c, p1, m.RotationMatrix().transpose() * foot);
    for (std::size_t i = 1; i < 6; ++i) seed[i] = rest[i];
    seeds[seed_count++] = seed;
  }
  double best = std::numeric_limits<double>::infinity();
  std::array<double, 6> q = seeds[0];
  for (std::size_t si = 0; si < seed_count; ++si) {
    std::array<double, 6> seed = seeds[si];
    int iterations = 0;
    const double err = Refine(c, goal, foot, seed, iterations);
    bool inside = true;
    for (std::size_t i = 0; i < 6; ++i) inside &= seed[i] >= c.joints[i]->min_rad - 1e-9 && seed[i] <= c.joints[i]->max_rad + 1e-9;
    const double score = err + (inside ? 0.0 : 1.0);  // prefer a solution inside the limits
    if (score < best) {
      best = score;
      q = seed;
      s.iterations = iterations;
    }
    if (err < 1e-12 && inside) break;
  }
  // Near a singularity (roll axes aligned) LM can crawl: restart from a nudged pose.
  for (int attempt = 1; attempt <= 3 && best > 1e-11; ++attempt) {
    std::array<double, 6> nudged = q;
    for (std::size_t i = 0; i < 6; ++i) nudged[i] += 0.05 * attempt * ((i % 2) ? 1.0 : -1.0);
    int iterations = 0;
    const double err = Refine(c, goal, foot, nudged, iterations);
    bool inside = true;
    for (std::size_t i = 0; i < 6; ++i) inside &= nudged[i] >= c.joints[i]->min_rad - 1e-9 && nudged[i] <= c.joints[i]->max_rad + 1e-9;
    const double score = err + (inside ? 0.0 : 1.0);
    if (score < best) {
      best = score;
      q = nudged;
      s.iterations += iterations;
    }
  }
  for (std::size_t i = 0; i < 6; ++i) {
    const double lo = c.joints[i]->min_rad, hi = c.joints[i]->max_rad;
    if (!std::isfinite(q[i])) q[i] = 0.0;
    if (q[i] < lo - 1e-9 || q[i] > hi + 1e-9) s.within_limits = false;
    q[i] = std::clamp(q[i], lo, hi);
  }
  s.angles_rad = q;
  Eigen::Vector3d ankle;
  Eigen::Matrix3d rot;
  LegFk(c, q, ankle, rot, nullptr);
  s.position_error_m = (goal - ankle).norm() + (s.reachable ? 0.0 : (target.ankle_in_hip_m - p).norm());
  s.orientation_error_rad = LogRotation(foot * rot.transpose()).norm();
  return s;
}

}  // namespace nomo::loco
