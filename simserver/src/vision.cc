#include "nomo/simserver/vision.h"

#include <cmath>

#include "nomo/core/angles.h"

namespace nomo::sim {

VisionSensor::VisionSensor(const VisionNoise& noise, const VisionLimits& limits, Rng& rng)
    : noise_(noise), limits_(limits) {
  if (noise_.enabled) {
    const double c = noise_.calibration_max_m;
    calibration_ = Eigen::Vector3d(rng.Uniform(-c, c), rng.Uniform(-c, c), rng.Uniform(-c, c));
  }
}

PolarMeasurement VisionSensor::ToPolar(const Eigen::Vector3d& rel) { return HeadToPolar(rel); }

bool VisionSensor::InView(const Eigen::Vector3d& rel) const {
  const PolarMeasurement p = ToPolar(rel);
  const double cone = DegToRad(limits_.half_cone_deg);
  return p.distance_m > limits_.min_distance_m && std::abs(p.horizontal_rad) <= cone && std::abs(p.vertical_rad) <= cone;
}

bool VisionSensor::ClipToFrustum(Eigen::Vector3d& a, Eigen::Vector3d& b) const {
  // The four side planes of the view pyramid through the camera, as n . p >= 0 (forward = +y).
  const double t = std::tan(DegToRad(limits_.half_cone_deg));
  const std::array<Eigen::Vector3d, 5> normals = {Eigen::Vector3d(-1, t, 0), Eigen::Vector3d(1, t, 0),
                                                  Eigen::Vector3d(0, t, -1), Eigen::Vector3d(0, t, 1),
                                                  Eigen::Vector3d(0, 1, 0)};
  const std::array<double, 5> offsets = {0, 0, 0, 0, -limits_.min_distance_m};  // near plane at y = 0.1
  double t0 = 0.0, t1 = 1.0;
  const Eigen::Vector3d d = b - a;
  for (std::size_t i = 0; i < normals.size(); ++i) {
    const double fa = normals[i].dot(a) + offsets[i];
    const double fd = normals[i].dot(d);
    if (std::abs(fd) < 1e-15) {
      if (fa < 0) return false;
      continue;
    }
    const double s = -fa / fd;
    if (fd > 0) {
      t0 = std::max(t0, s);
    } else {
      t1 = std::min(t1, s);
    }
    if (t0 > t1) return false;
  }
  const Eigen::Vector3d na = a + t0 * d;
  const Eigen::Vector3d nb = a + t1 * d;
  a = na;
  b = nb;
  return true;
}

PolarMeasurement VisionSensor::Measure(const Eigen::Vector3d& rel, Rng& rng) const {
  PolarMeasurement p = ToPolar(rel + calibration_);
  if (noise_.enabled) {
    p.distance_m += rng.Normal(0.0, noise_.distance_sigma_fraction) * p.distance_m;
    p.horizontal_rad += DegToRad(rng.Normal(0.0, noise_.horizontal_sigma_deg));
    p.vertical_rad += DegToRad(rng.Normal(0.0, noise_.vertical_sigma_deg));
  }
  return p;
}

void VisionSensor::See(const Pose3& T_world_head, const FieldGeometry& field,
                       const std::optional<Eigen::Vector3d>& ball, const std::vector<VisibleRobot>& robots, Rng& rng,
                       Vision& out) const {
  out.landmarks = {};
  out.ball.reset();
  out.players.clear();
  out.lines.clear();
  const Pose3 T_head_world = T_world_head.Inverse();
  // The visibility test uses the true relative position; noise and calibration come after it.
  for (std::size_t i = 0; i < kLandmarkCount; ++i) {
    const Eigen::Vector3d rel = T_head_world * field.landmarks[i].position_in_world_m;
    if (InView(rel)) out.landmarks[i] = Measure(rel, rng);
  }
  if (ball) {
    const Eigen::Vector3d rel = T_head_world * *ball;
    if (InView(rel)) out.ball = Measure(rel, rng);
  }
  for (const auto& r : robots) {
    SeenPlayer seen;
    bool any = false;
    for (std::size_t k = 0; k < kSeenBodyPartCount; ++k) {
      const Eigen::Vector3d rel = T_head_world * r.parts_in_world_m[k];
      if (!InView(rel)) continue;
      seen.parts[k] = Measure(rel, rng);
      any = true;
    }
    if (!any) continue;
    seen.team = r.team;
    seen.id = r.unum;
    out.players.push_back(std::move(seen));
  }
  for (const auto& line : field.lines) {
    Eigen::Vector3d a = T_head_world * Eigen::Vector3d(line.begin_in_world_m.x(), line.begin_in_world_m.y(), 0.0);
    Eigen::Vector3d b = T_head_world * Eigen::Vector3d(line.end_in_world_m.x(), line.end_in_world_m.y(), 0.0);
    if (!ClipToFrustum(a, b)) continue;
    if ((b - a).norm() < 1e-9) continue;
    out.lines.push_back(SeenLine{Measure(a, rng), Measure(b, rng)});
  }
}

}  // namespace nomo::sim
