#include "nomo/core/attitude.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "nomo/core/angles.h"
#include "nomo/core/config.h"

namespace nomo {
namespace {

constexpr double kMinFirstReadingM_S2 = 1.0;

}  // namespace

const char* PostureName(Posture p) {
  switch (p) {
    case Posture::kUpright: return "upright";
    case Posture::kFalling: return "falling";
    case Posture::kLyingOnFront: return "lying on front";
    case Posture::kLyingOnBack: return "lying on back";
    case Posture::kLyingOnSide: return "lying on side";
  }
  return "?";
}

Result<AttitudeConfig> LoadAttitudeConfig(const std::string& file) {
  auto doc = ConfigDocument::Load(file);
  if (!doc) return doc.error();
  AttitudeConfig c;
  ConfigTable f = (*doc)->Root().Table("filter");
  AttitudeFilterConfig& a = c.filter;
  a.accel_correction_per_s = f.Double("accel_correction_per_s", 0.0, 50.0, a.accel_correction_per_s);
  a.static_correction_per_s = f.Double("static_correction_per_s", 0.0, 50.0, a.static_correction_per_s);
  a.static_rate_rad_s = f.Double("static_rate_rad_s", 0.0, 5.0, a.static_rate_rad_s);
  a.accel_min_m_s2 = f.Double("accel_min_m_s2", 0.0, 9.8, a.accel_min_m_s2);
  a.accel_max_m_s2 = f.Double("accel_max_m_s2", 9.9, 100.0, a.accel_max_m_s2);
  a.rate_filter_s = f.Double("rate_filter_s", 0.0, 1.0, a.rate_filter_s);
  ConfigTable p = (*doc)->Root().Table("posture");
  PostureConfig& q = c.posture;
  q.upright_max_tilt_rad = DegToRad(p.Double("upright_max_tilt_deg", 5.0, 85.0, RadToDeg(q.upright_max_tilt_rad)));
  q.fallen_tilt_rad = DegToRad(p.Double("fallen_tilt_deg", 5.0, 90.0, RadToDeg(q.fallen_tilt_rad)));
  q.lying_tilt_rad = DegToRad(p.Double("lying_tilt_deg", 5.0, 90.0, RadToDeg(q.lying_tilt_rad)));
  q.spinning_rate_rad_s = p.Double("spinning_rate_rad_s", 0.1, 50.0, q.spinning_rate_rad_s);
  if (q.fallen_tilt_rad < q.upright_max_tilt_rad) p.Fail("fallen_tilt_deg", "must not be below upright_max_tilt_deg");
  if (q.lying_tilt_rad < q.fallen_tilt_rad) p.Fail("lying_tilt_deg", "must not be below fallen_tilt_deg");
  if (auto st = (*doc)->Finish(); !st) return st.error();
  return c;
}

const Attitude& AttitudeFilter::Update(const Perception& p, double dt_s) {
  return Update(p.accel_in_torso_m_s2, p.gyro_in_torso_rad_s, dt_s);
}

const Attitude& AttitudeFilter::Update(const std::optional<Eigen::Vector3d>& accel, const std::optional<Eigen::Vector3d>& gyro,
                                       double dt) {
  const AttitudeFilterConfig& c = config_.filter;
  const bool have_gyro = gyro && gyro->allFinite();
  const bool have_accel = accel && accel->allFinite();
  if (have_gyro) {
    a_.gyro_rad_s = *gyro;
    const double k = c.rate_filter_s > 0.0 ? std::min(1.0, dt / c.rate_filter_s) : 1.0;
    a_.rate_rad_s += k * (*gyro - a_.rate_rad_s);
    // A world-fixed direction seen from the rotating torso turns the other way: u' = -w x u.
    const double angle = gyro->norm() * dt;
    if (angle > 1e-12) a_.up_in_torso = Eigen::AngleAxisd(-angle, *gyro / gyro->norm()) * a_.up_in_torso;
  }
  if (have_accel) {
    const double n = accel->norm();
    if (!a_.valid && n > kMinFirstReadingM_S2) {
      a_.up_in_torso = *accel / n;  // the first reading: believed outright (a zero one says nothing)
    } else if (n > c.accel_min_m_s2 && n < c.accel_max_m_s2) {
      const bool still = have_gyro && gyro->norm() < c.static_rate_rad_s;
      const double rate = still ? c.static_correction_per_s : c.accel_correction_per_s;
      const double k = std::min(1.0, rate * dt);
      a_.up_in_torso = ((1.0 - k) * a_.up_in_torso + k * (*accel / n)).normalized();
    }
  }
  a_.up_in_torso.normalize();
  a_.valid = a_.valid || have_accel;
  const Eigen::Vector3d& u = a_.up_in_torso;
  a_.tilt_rad = std::acos(std::clamp(u.z(), -1.0, 1.0));
  a_.pitch_rad = std::atan2(u.y(), u.z());
  a_.roll_rad = std::atan2(-u.x(), u.z());
  Classify();
  return a_;
}

void AttitudeFilter::Classify() {
  const PostureConfig& c = config_.posture;
  const bool spinning = a_.rate_rad_s.head<2>().norm() > c.spinning_rate_rad_s;
  a_.fallen = a_.tilt_rad >= c.fallen_tilt_rad;
  if (a_.tilt_rad < c.upright_max_tilt_rad && !spinning) {
    a_.posture = Posture::kUpright;
  } else if (a_.tilt_rad < c.lying_tilt_rad || spinning) {
    a_.posture = Posture::kFalling;
  } else if (std::abs(a_.up_in_torso.y()) >= std::abs(a_.up_in_torso.x())) {
    // Face down: the torso's forward axis (+y) points at the ground, so "up" has a negative y component.
    a_.posture = a_.up_in_torso.y() < 0 ? Posture::kLyingOnFront : Posture::kLyingOnBack;
  } else {
    a_.posture = Posture::kLyingOnSide;
  }
}

}  // namespace nomo
