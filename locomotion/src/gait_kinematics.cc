#include "nomo/locomotion/gait_kinematics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "nomo/core/angles.h"
#include "nomo/core/sim_clock.h"
#include "nomo/locomotion/cpg_walk.h"
#include "nomo/locomotion/kinematics.h"

namespace nomo::loco {
namespace {

std::array<double, 6> LegAngles(const PerJoint<double>& targets, Side leg) {
  std::array<double, 6> q{};
  const auto ids = LegJoints(leg);
  for (std::size_t i = 0; i < 6; ++i) q[i] = targets[ids[i]];
  return q;
}

}  // namespace

GaitKinematics AnalyseGaitKinematics(const RobotModel& model, const WalkParameters& params) {
  WalkParameters p = params;
  p.feedback = {};
  p.alpha0_m = p.alpha_max_m;  // at full amplitude from the first step: no ramp to wait for
  WalkSteering s;
  s.forward_accel_m_s2 = 1e3;
  s.start_ramp_s = kCycleSeconds;
  s.heading_gain_per_s = 0.0;
  CpgWalk walk(model, p, s);
  const WalkRequest request{walk.Limits().max_forward_m_s, 0.0, 0.0};
  const double dt = kCycleSeconds;

  GaitKinematics g;
  g.commanded_speed_m_s = walk.Limits().max_forward_m_s;
  const Eigen::Matrix3d ground_in_torso = Eigen::AngleAxisd(p.r_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d torso_to_ground = ground_in_torso.transpose();

  PerJoint<double> previous, targets;
  // Settle: the gait is at full size after a few cycles; then analyse one stride, from one wrap of the
  // left leg's phase to the next.
  for (int i = 0; i < 10; ++i) walk.Step(request, dt, previous);
  const int start_strides = walk.state().strides;
  const int max_cycles = static_cast<int>(std::ceil(2.0 * kTwoPi / std::max(p.omega_rad_s, 0.1) / dt)) + 10;
  bool recording = false;
  double advance_m = 0.0, recorded_s = 0.0;
  double worst_ratio = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 2 * max_cycles; ++i) {
    walk.Step(request, dt, targets);
    const WalkState& st = walk.state();
    if (!recording) {
      if (st.strides > start_strides) recording = true;
      previous = targets;
      continue;
    }
    ++g.cycles;
    recorded_s += dt;
    // Joint rates the walk commands this cycle (the PD controller's feed-forward).
    for (Side leg : {Side::kLeft, Side::kRight}) {
      for (JointId id : LegJoints(leg)) {
        const double rate = std::abs(targets[id] - previous[id]) / dt;
        const JointModel* j = model.Joint(id);
        if (j == nullptr) continue;
        if (rate > g.peak_joint_rate_rad_s) {
          g.peak_joint_rate_rad_s = rate;
          g.peak_joint = id;
          g.peak_joint_limit_rad_s = j->max_speed_rad_s;
        }
        if (rate > 0) worst_ratio = std::min(worst_ratio, j->max_speed_rad_s / rate);
      }
    }
    // The support leg (the lower ankle, ground frame) pushes the body on by its backward motion.
    Eigen::Vector3d now[2], before[2];
    for (int k = 0; k < 2; ++k) {
      const Side leg = k == 0 ? Side::kLeft : Side::kRight;
      now[k] = torso_to_ground * AnkleInHip(model, leg, LegAngles(targets, leg));
      before[k] = torso_to_ground * AnkleInHip(model, leg, LegAngles(previous, leg));
      const double phase = CpgWalk::DesignPhase(leg == Side::kLeft ? st.left_phase : st.right_phase, p.duty_factor);
      const Eigen::Vector3d design = CpgWalk::LegTrajectory(phase, st.alpha_m, p.h_m, p.H_m, p.support_push_m, p.support_push_peak);
      // Sagittal plane only: the sway tilts the leg sideways on purpose.
      g.max_ankle_error_m = std::max(g.max_ankle_error_m, std::hypot(design.y() - now[k].y(), design.z() - now[k].z()));
    }
    // The support leg is the one in its support half (sin phi < 0); the lower one should the phases
    // have drifted off their pattern (both or neither in support).
    const bool left_support = std::sin(CpgWalk::DesignPhase(st.left_phase, p.duty_factor)) < 0.0,
               right_support = std::sin(CpgWalk::DesignPhase(st.right_phase, p.duty_factor)) < 0.0;
    const int support = left_support != right_support ? (left_support ? 0 : 1) : (now[0].z() < now[1].z() ? 0 : 1);
    advance_m -= now[support].y() - before[support].y();
    previous = targets;
    if (st.strides > start_strides + 1) break;
  }
  if (recorded_s > 0) g.sweep_speed_m_s = advance_m / recorded_s;
  g.trackable_speed_m_s = g.sweep_speed_m_s * std::min(1.0, worst_ratio);
  return g;
}

}  // namespace nomo::loco
